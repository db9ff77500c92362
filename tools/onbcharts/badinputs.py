"""The bad-input table (markdown): what each method returns for each input
class, from bad-inputs.json (`onb bad-inputs`)."""
import pathlib

from ._common import load_json


def _cell(r):
    s = f"{r['finite_frames']}/{r['inputs']}"
    if r["finite_frames"]:
        err = r["max_error"]
        s += f" · {err:.3g}" if err is not None else " · -"
        hand = ""
        for key, letter in (("right_handed", "R"), ("left_handed", "L"), ("degenerate", "D"),
                            ("undefined_handedness", "U")):
            k = r[key]
            if k:
                hand += letter if k == r["finite_frames"] else f"{k}{letter}"
        s += f" · {hand}"
    if not r.get("agrees", r["differing_bits"] == r["nan_payload_only"]):
        s += " · **device ≠ CPU**"
    return s


def render(results_dir, out_dir):
    results_dir, out_dir = pathlib.Path(results_dir), pathlib.Path(out_dir)
    data = load_json(results_dir / "bad-inputs.json")
    if data is None:
        return []
    methods, classes, cells = [], [], {}
    for r in data["rows"]:
        if r["method"] not in methods:
            methods.append(r["method"])
        if r["class"] not in classes:
            classes.append(r["class"])
        cells[(r["class"], r["method"])] = r
    lines = [
        f"Bad inputs on {data['device']}. Each cell: finite frames / inputs · largest orthonormality error "
        "(footnote 1 over n/|n|, b1, b2; over b1, b2 alone where n/|n| is undefined) · handedness of "
        "det[b1 b2 n/|n|] (R right, L left, D degenerate |det| < 0.1, U undefined).",
        "",
        "| input | " + " | ".join(methods) + " |",
        "|---|" + "---|" * len(methods),
    ]
    for c in classes:
        lines.append(f"| {c} | " + " | ".join(_cell(cells[(c, m)]) if (c, m) in cells else "" for m in methods) + " |")
    payload = sum(r["nan_payload_only"] for r in data["rows"])
    sign = sum(r.get("nan_sign_only", 0) for r in data["rows"])
    lines += [
        "",
        f"Device against CPU: {'identical bit for bit' if data['device_matches_cpu'] else 'DIFFERENT'}"
        + (f", NaN bits aside ({payload} NaN components differ, {sign} in the sign bit only)" if payload else "")
        + f". Random finite unit inputs: {data['unit_inputs_checked']} frames, "
        f"{data['unit_nonfinite_frames']} non-finite. Denormals: {data['denormals']['summary']}.",
    ]
    path = out_dir / "bad-inputs.md"
    path.write_text("\n".join(lines) + "\n")
    return [str(path)]
