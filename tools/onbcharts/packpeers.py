"""Packed tangent frames against their peers: largest whole-frame rotation
error against bits per vertex, one point per scheme, the Pareto front and the
information bound (2^(bits - 1) cells cannot cover the rotation group with a
smaller radius; one bit is the handedness). Reads pack-accuracy.json
(`onb pack-accuracy --peers --json`); writes pack_peers.md and pack_peers.png.
"""
import math
import pathlib

import matplotlib.pyplot as plt

from ._common import load_json


def information_bound_deg(bits):
    """Radius r of 2^(bits-1) balls of volume pi r^3 / 6 covering SO(3)
    (volume pi^2 as unit quaternions modulo sign), in degrees."""
    return math.degrees((6 * math.pi / 2.0 ** (bits - 1)) ** (1 / 3))


def pareto(rows):
    """Schemes no other beats on both bits and largest rotation error."""
    front = []
    for r in rows:
        if not any(o is not r and o["bits"] <= r["bits"] and o["rotation_max_deg"] <= r["rotation_max_deg"]
                   and (o["bits"], o["rotation_max_deg"]) != (r["bits"], r["rotation_max_deg"]) for o in rows):
            front.append(r)
    return sorted(front, key=lambda r: r["bits"])


def render(results_dir, out_dir):
    data = load_json(pathlib.Path(results_dir) / "pack-accuracy.json")
    if not data or "peers" not in data:
        return []
    rows = data["peers"]
    front = pareto(rows)
    out_dir = pathlib.Path(out_dir)
    lines = [
        f"Packed tangent frames, {rows[0]['frames']:,} random frames (uniform normal, uniform tangent angle, "
        "random handedness), by `onb pack-accuracy --peers`. Errors in degrees; frame = the rotation taking the "
        "input (t, b, n) to the decoded one. Pareto front in bold.",
        "",
        "| scheme | bits | normal RMS | normal max | frame RMS | frame max | information bound | scheme's source |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in sorted(rows, key=lambda r: (r["bits"], r["rotation_max_deg"])):
        name = f"**{r['name']}**" if r in front else r["name"]
        lines.append(f"| {name} | {r['bits']} | {r['normal_rms_deg']:.3g} | {r['normal_max_deg']:.3g} | "
                     f"{r['rotation_rms_deg']:.3g} | {r['rotation_max_deg']:.3g} | "
                     f"{information_bound_deg(r['bits']):.2g} | {r['source']} |")
    md = out_dir / "pack_peers.md"
    md.write_text("\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(8, 5))
    for r in rows:
        ours = r["name"].startswith("onb")
        ax.scatter(r["bits"], r["rotation_max_deg"], marker="*" if ours else "o", s=140 if ours else 50,
                   color="tab:red" if ours else "tab:blue", zorder=3)
        ax.annotate(r["name"], (r["bits"], r["rotation_max_deg"]), textcoords="offset points", xytext=(8, 0), va="center",
                    fontsize=8)
    ax.step([r["bits"] for r in front], [r["rotation_max_deg"] for r in front], where="post", color="tab:red",
            linewidth=1, label="Pareto front")
    bits = list(range(28, 68))
    ax.plot(bits, [information_bound_deg(b) for b in bits], "k--", linewidth=0.8,
            label="information bound, 2^(bits-1) cells")
    ax.set_yscale("log")
    ax.set_xlabel("bits per vertex")
    ax.set_ylabel("largest frame rotation error (degrees)")
    ax.set_title("Tangent frame packings: largest error against size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    png = out_dir / "pack_peers.png"
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return [md, png]
