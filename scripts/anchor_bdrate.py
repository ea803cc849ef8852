#!/usr/bin/python3
"""BD-rate of famcbench's dct and lift curves against the MPEG FAMC reference
software's measured curves (../shared/anchors/openfamc_rd.json, issue 3 §5).

Rate: stream bytes without frame 0 on both sides (the reference writes its
first-frame mesh to a separate file; famcbench's frame-0 chunk is left out);
error: kg (frame-centroid KG, DESIGN.md §7). The reference curve of a mode is
its 30-cluster, one-segment, qAT 12 ladder, as in the issue's table. The BD-rate
itself is computed by `famcbench bdrate --error` (pchip), so there is one
implementation of it. A point whose frame-0 bytes are unknown
(rate.frame0_known false: an external encoder that did not report them) has
no rate without frame 0, so it is left out with a note on stderr; so are
failed points ("failed_points"), which have no figures.

usage: anchor_bdrate.py RESULTS.json ANCHORS.json FAMCBENCH [-o TABLE.md]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

SEQUENCES = {"chicken": "chickenCrossing", "cow": "pcow"}
MODES = {"dct": "dct", "lift": "lifting"}


def fail(msg):
    print(f"anchor_bdrate.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def emit(text, output):
    """Prints text and, when output is set, writes it there atomically."""
    print(text, end="")
    if output:
        tmp_out = output + ".tmp"
        with open(tmp_out, "w") as f:
            f.write(text)
        os.replace(tmp_out, output)


def bdrate_vs_reference(results, results_path, anchors, famcbench, seq, label, mode):
    """(reference points, our points, `famcbench bdrate --json` answer) of
    label's curve on seq against the reference's `mode` curve (30 clusters,
    one segment, qAT 12), or None when either side has no point."""
    ref_seq = SEQUENCES[seq]
    ours = [p for p in results.get("points", [])
            if p.get("sequence") == seq and p.get("label") == label]
    unknown = [p for p in ours if p["rate"].get("frame0_known", True) is False]
    if unknown:
        print(f"anchor_bdrate.py: note: {seq}/{label}: {len(unknown)} point(s) left out: their "
              "frame-0 bytes are unknown, so their bytes without frame 0 are too", file=sys.stderr)
        ours = [p for p in ours if p not in unknown]
    failed = [f for f in results.get("failed_points") or []
              if f.get("sequence") == seq and f.get("label") == label]
    if failed:
        print(f"anchor_bdrate.py: note: {seq}/{label}: {len(failed)} failed point(s) left out "
              f"(see \"failed_points\" in {results_path})", file=sys.stderr)
    ref = [r for r in anchors if r.get("sequence") == ref_seq and r.get("transform") == mode
           and r.get("clusters") == 30 and r.get("sizeAnimSeg") == -1 and r.get("qAT") == 12]
    if not ours or not ref:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        a = os.path.join(tmp, f"{seq}_{label}_ref.csv")
        t = os.path.join(tmp, f"{seq}_{label}_ours.csv")
        with open(a, "w") as f:
            f.write("bytes,kg\n")
            for r in ref:
                f.write(f"{r['bytes']},{r['kg_frame_centroid']}\n")
        with open(t, "w") as f:
            f.write("bytes,kg\n")
            for p in ours:
                rate = p["rate"]
                f.write(f"{rate['bytes'] - rate['bytes_frame0']},{p['distortion']['kg']}\n")
        run = subprocess.run([famcbench, "bdrate", "--error", "--json", a, t], capture_output=True, text=True)
    if run.returncode != 0:
        fail(f"famcbench bdrate for {seq}/{label}: {run.stderr.strip()}")
    return len(ref), len(ours), json.loads(run.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("anchors")
    ap.add_argument("famcbench")
    ap.add_argument("-o", "--output", help="markdown table to write (default: stdout only)")
    args = ap.parse_args()
    results = load(args.results)
    anchors = load(args.anchors)
    rows = []
    for seq in SEQUENCES:
        for label, mode in MODES.items():
            bd = bdrate_vs_reference(results, args.results, anchors, args.famcbench, seq, label, mode)
            if bd:
                rows.append((seq, label) + bd)
    if not rows:
        fail(f"{args.results}: no chicken/cow dct or lift curve to compare")
    lines = ["| sequence | coder | reference points | our points | BD-rate vs reference (kg, bytes w/o frame 0) | quality overlap |",
             "|---|---|---:|---:|---:|---:|"]
    for seq, label, n_ref, n_ours, bd in rows:
        m = bd["results"][0]
        rate = m.get("bd_rate_percent")
        overlap = m.get("overlap_fraction")
        rate_s = "n/a" if rate is None else f"{rate:+.1f} %"
        ov_s = "n/a" if overlap is None else f"{100 * overlap:.0f} %"
        lines.append(f"| {seq} | {label} | {n_ref} | {n_ours} | {rate_s} | {ov_s} |")
    emit("\n".join(lines) + "\n", args.output)


if __name__ == "__main__":
    main()
