"""Figure 2: 1/(1 + z) near z = -1 in float (device) and double, and their
ratio, from the "figure2" block of disc.json (`onb disc`)."""
import pathlib

import matplotlib.pyplot as plt
import numpy as np

from ._common import load_json


def render(results_dir, out_dir):
    results_dir, out_dir = pathlib.Path(results_dir), pathlib.Path(out_dir)
    meta = load_json(results_dir / "disc.json")
    if meta is None or "figure2" not in meta:
        return []
    f = meta["figure2"]
    z1 = np.array(f["z"]) + 1.0  # distance from -1, what the axis shows
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(z1, f["single"], color="red", label="single precision", drawstyle="steps-post")
    a.plot(z1, f["double"], color="blue", label="double precision")
    a.set_xlabel("n.z + 1")
    a.set_ylabel("1 / (1 + n.z)")
    a.set_yscale("log")
    a.set_title("(a) 1/(1 + n.z)")
    a.legend()
    b.plot(z1, f["ratio"], color="black")
    b.axhline(1.0, color="grey", lw=0.5)
    b.set_xlabel("n.z + 1")
    b.set_ylabel("double / single")
    b.set_title("(b) ratio")
    ulp = f.get("max_ulp", 0)
    agree = ("device == CPU bit for bit" if ulp == 0 else f"device within {ulp} ulp of CPU") \
        if f.get("device_matches_cpu") else "device differs from CPU"
    fig.suptitle(f"Figure 2 on {meta['device']} ({agree})", fontsize=10)
    fig.tight_layout()
    path = out_dir / "figure2.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [str(path)]
