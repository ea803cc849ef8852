#!/usr/bin/python3
"""Time per vertex-frame against V x F, for each coder and encoder stage.

    /usr/bin/python3 scripts/plot_scale.py results/scale/results.json -o results/scale/plots

Reads a results file of configs/scale.json (or any sweep with stage timings)
and writes, into the output folder:
  - scale_time.png: one panel per figure (encode, decode, metrics and each
    encoder stage), microseconds per vertex position (V x F) against V x F on
    log axes, one colour per coder (report/web/colors.json, as plot_rd.py);
    filled circles: a sequence refined in V (a "-xN" name or its 1x base),
    squares: stretched in F ("-tN"), open triangles: the other sequences;
  - scale.md: the same figures as tables, and for each coder the ratio of
    the largest to the smallest encode and decode time per vertex-frame over
    the refined sequences (the issue's "at most 2x between V = 3 k and the
    largest V").
Times are the medians the results file holds; nothing is re-measured.
Memory is measured apart, per encode (scripts/scale-memory.sh): a sweep's
peak_rss_bytes also counts every sequence it holds.
"""
import argparse
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_rd import fnv1a, load_colors  # noqa: E402  (one colour table for every plot)

STAGES = ["frame0", "global_motion", "segmentation", "affine", "weights", "prediction", "residual"]


def fail(message):
    print(f"plot_scale.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            results = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    for key in ("sequences", "points"):
        if key not in results:
            fail(f"{path}: no '{key}' (not a famcbench results file)")
    return results


def colour_of(label, fixed, extra):
    """The label's colour in every plot and report (plot_rd.py)."""
    return fixed.get(label) or extra[fnv1a(label) % len(extra)]


def family(name):
    """'v' refined in V, 't' stretched in F, '' other; and the base name."""
    m = re.match(r"^(.*)-x(\d+)$", name)
    if m:
        return "v", m.group(1)
    m = re.match(r"^(.*)-t(\d+)$", name)
    if m:
        return "t", m.group(1)
    return "", name


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="results file (famcbench sweep configs/scale.json)")
    ap.add_argument("-o", "--output", required=True, help="folder for scale_time.png and scale.md")
    args = ap.parse_args()
    results = load(args.results)
    size = {s["name"]: (s["num_vertices"], s["num_frames"]) for s in results["sequences"]}
    refined_bases = {family(n)[1] for n in size if family(n)[0] == "v"}
    rows = []  # (label, sequence, V, F, {figure: seconds})
    for p in results["points"]:
        v, f = size[p["sequence"]]
        t = p["timings"]
        figures = {
            "encode": t["encode_seconds"]["median"],
            "decode": t["decode_seconds"]["median"],
            "metrics": t["metrics_seconds"]["median"],
        }
        for name, st in t.get("stages", {}).items():
            figures[name] = st["median"]
        rows.append((p["label"], p["sequence"], v, f, figures))
    if not rows:
        fail(f"{args.results}: no points")
    labels = list(dict.fromkeys(r[0] for r in rows))
    known, extra = load_colors()
    panels = ["encode", "decode", "metrics"] + [s for s in STAGES if any(s in r[4] for r in rows)]
    os.makedirs(args.output, exist_ok=True)

    cols = 4
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.4 * nrows), squeeze=False)
    for ax, panel in zip(axes.flat, panels):
        for label in labels:
            c = colour_of(label, known, extra)
            mine = [r for r in rows if r[0] == label and panel in r[4]]
            for fam, marker, fill in (("v", "o", True), ("t", "s", True), ("", "^", False)):
                pts = sorted(
                    (r[2] * r[3], r[4][panel] * 1e6 / (r[2] * r[3]))
                    for r in mine
                    if (family(r[1])[0] == fam or (fam == "v" and r[1] in refined_bases))
                    and not (fam == "" and r[1] in refined_bases)
                )
                if not pts:
                    continue
                xs, ys = zip(*pts)
                ax.plot(xs, ys, marker=marker, color=c, linestyle="-" if fam else "none",
                        markerfacecolor=c if fill else "none", label=label if fam == "v" else None)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(panel)
        ax.set_xlabel("V x F (vertex positions)")
        ax.set_ylabel("µs per vertex position")
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("famcbench: time per vertex position against V x F "
                 "(circles: refined in V, squares: stretched in F, triangles: other sequences)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "scale_time.png"), dpi=110)
    plt.close(fig)

    with open(os.path.join(args.output, "scale.md"), "w", encoding="utf-8") as out:
        out.write(f"# Time per vertex position (µs), from {os.path.basename(args.results)}\n\n")
        prov = results.get("provenance", {})
        out.write(f"Commit {prov.get('git_commit', '?')}{' (dirty)' if prov.get('git_dirty') else ''}, "
                  f"config sha256 {prov.get('config_sha256', '?')}.\n\n")
        for label in labels:
            mine = sorted((r for r in rows if r[0] == label), key=lambda r: r[2] * r[3])
            out.write(f"## {label}\n\n| sequence | V | F | " + " | ".join(panels) + " |\n")
            out.write("|---|---:|---:|" + "---:|" * len(panels) + "\n")
            for r in mine:
                n = r[2] * r[3]
                cells = [f"{r[4][p] * 1e6 / n:.3f}" if p in r[4] else "" for p in panels]
                out.write(f"| {r[1]} | {r[2]} | {r[3]} | " + " | ".join(cells) + " |\n")
            refined = [r for r in mine if family(r[1])[0] == "v" or r[1] in refined_bases]
            if len(refined) > 1:
                for fig_name in ("encode", "decode"):
                    per = [r[4][fig_name] / (r[2] * r[3]) for r in refined]
                    out.write(f"\n{fig_name}: largest / smallest time per vertex position over the refined "
                              f"sequences ({min(r[2] for r in refined)} to {max(r[2] for r in refined)} vertices): "
                              f"{max(per) / min(per):.2f}x\n")
            out.write("\n")


if __name__ == "__main__":
    main()
