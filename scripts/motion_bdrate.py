#!/usr/bin/python3
"""Tables of the motion sweep (configs/motion.json, issue 18): for every
sequence and FAMC coder, the BD-rate of its motion=rdo curve ("<coder>-rdo")
against its motion=famc curve ("<coder>"), in kg and da_vertex against kbps
(`famcbench compare --anchor <coder> --json`, so there is one BD-rate
implementation); the largest side-information share (global motion,
partition, affine and weights bytes over the stream without frame 0) of each
curve; the BD-rate of pca's prediction=levels curves ("pca-levels",
"pca-levels-rdo") against pca and pca-rdo; and, on Chicken and Cow, each
curve's BD-rate against the MPEG FAMC
reference software's DCT curve (scripts/anchor_bdrate.py's measurement:
kg, bytes without frame 0, 30 clusters, one segment, qAT 12).

usage: motion_bdrate.py RESULTS.json FAMCBENCH [--anchors ANCHORS.json] [-o TABLE.md]
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor_bdrate  # noqa: E402

CODERS = ["dct", "lift", "ld", "pca", "lift-opt"]
# Curves of other settings, each against the curve it differs from by one
# parameter (pca's prediction=levels), in the same tables.
VARIANTS = [("pca-levels", "pca"), ("pca-levels-rdo", "pca-rdo")]
METRICS = ["kg", "da_vertex"]
SIDE = ["global_motion", "partition", "affine", "weights"]


def fail(msg):
    print(f"motion_bdrate.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def compare(famcbench, results, anchor, metric):
    run = subprocess.run([famcbench, "compare", results, "--anchor", anchor, "--metric", metric, "--json"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        fail(f"famcbench compare --anchor {anchor} --metric {metric}: {run.stderr.strip()}")
    out = {}
    for seq in json.loads(run.stdout)["sequences"]:
        for r in seq["results"]:
            out[(seq["sequence"], r["label"])] = r
    return out


def cell(r):
    if r is None:
        return "n/a"
    if r.get("bd_rate_percent") is None:
        return "n/a (" + r.get("unavailable", "?") + ")"
    return f"{r['bd_rate_percent']:+.1f} %"


def side_share(p):
    b = p["rate"]["bytes_by_chunk"]
    total = p["rate"]["bytes"] - p["rate"]["bytes_frame0"]
    return sum(b.get(k, 0) for k in SIDE) / total if total > 0 else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("famcbench")
    ap.add_argument("--anchors", help="the MPEG reference's curves (../shared/anchors/openfamc_rd.json)")
    ap.add_argument("-o", "--output", help="markdown file to write (default: stdout only)")
    args = ap.parse_args()
    results = anchor_bdrate.load(args.results)
    points = results.get("points", [])
    sequences = [s["name"] for s in results["config"]["sequences"]]
    lines = ["## BD-rate of motion=rdo against motion=famc, per coder (negative: rdo needs fewer bits)", "",
             "| sequence | " + " | ".join(f"{c} kg | {c} da_vertex" for c in CODERS) + " |",
             "|---|" + "---:|" * (2 * len(CODERS))]
    tables = {(c, m): compare(args.famcbench, args.results, c, m) for c in CODERS for m in METRICS}
    for seq in sequences:
        cells = [cell(tables[(c, m)].get((seq, c + "-rdo"))) for c in CODERS for m in METRICS]
        lines.append(f"| {seq} | " + " | ".join(cells) + " |")
    present = {p["label"] for p in points}
    curves = [label for c in CODERS for label in (c, c + "-rdo")] + [v for v, _ in VARIANTS if v in present]
    variants = [(v, base) for v, base in VARIANTS if v in present and base in present]
    if variants:
        lines += ["", "## BD-rate of pca's prediction=levels against the same curve without it "
                  "(negative: fewer bits)", "",
                  "| sequence | " + " | ".join(f"{v} vs {b} kg | {v} vs {b} da_vertex" for v, b in variants) + " |",
                  "|---|" + "---:|" * (2 * len(variants))]
        vtables = {(b, m): compare(args.famcbench, args.results, b, m) for _, b in variants for m in METRICS}
        for seq in sequences:
            cells = [cell(vtables[(b, m)].get((seq, v))) for v, b in variants for m in METRICS]
            lines.append(f"| {seq} | " + " | ".join(cells) + " |")
    lines += ["", "## Largest side-information share of the stream without frame 0, over each curve's points",
              "", "| sequence | " + " | ".join(curves) + " |",
              "|---|" + "---:|" * len(curves)]
    for seq in sequences:
        cells = []
        for label in curves:
            shares = [side_share(p) for p in points if p["sequence"] == seq and p["label"] == label]
            cells.append(f"{100 * max(shares):.0f} %" if shares else "n/a")
        lines.append(f"| {seq} | " + " | ".join(cells) + " |")
    if args.anchors:
        anchors = anchor_bdrate.load(args.anchors)
        lines += ["", "## BD-rate against the MPEG FAMC reference software's DCT curve "
                  "(kg, bytes without frame 0; 30 clusters, one segment, qAT 12)", "",
                  "| sequence | " + " | ".join(curves) + " |",
                  "|---|" + "---:|" * len(curves)]
        for seq in anchor_bdrate.SEQUENCES:
            if seq not in sequences:
                continue
            cells = []
            for label in curves:
                bd = anchor_bdrate.bdrate_vs_reference(results, args.results, anchors, args.famcbench, seq,
                                                       label, "dct")
                cells.append(cell(bd[2]["results"][0]) if bd else "n/a")
            lines.append(f"| {seq} | " + " | ".join(cells) + " |")
    anchor_bdrate.emit("\n".join(lines) + "\n", args.output)


if __name__ == "__main__":
    main()
