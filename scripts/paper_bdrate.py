#!/usr/bin/python3
"""The paper's comparisons (issue 4 §4) from a famcbench results file.

For every sequence and every pair (test vs anchor) of DESIGN.md §11 — pca vs
dct and lift, lift-opt vs lift and dct, ld vs dct and lift — the BD-rate
(PCHIP, `famcbench bdrate`) on da_vertex and on kg against kbps, over the
whole overlap of the two curves and over its low-rate half.

Low-rate half: Q = -10 log10(error); with [Qlo, Qhi] the overlap of the two
curves' Q ranges and Qm its midpoint, each curve keeps its points with
Q <= Qm plus its first point above Qm (so that it still reaches Qm), and
BD-rate is computed on those. The integral then covers [Qlo, ~Qm]: the
lower-quality (= lower-rate) half of the common range.

Rate basis (as `famcbench compare`): when a point of either curve of a pair
has rate.frame0_known false (an external encoder that did not report its
frame-0 bytes, so its kbps is null), that pair is compared on
kbps_with_frame0 and its row says so. Failed points ("failed_points") are in
no curve; a line under the table counts them.

--suffix S compares the labels with S appended instead (e.g. --suffix=-rdo:
pca-rdo vs dct-rdo, ... in results/motion, the paper's claims with
motion=rdo).

--metrics M1,M2,... names the error metrics, in the table's order (default
da_vertex,kg; also da_surface, the paper's own Da between surfaces, which a
sweep has only with metrics.surface on, and kg_vertex_mean, rmse_rel). A
point of a compared curve without a value for one of them is an error
naming the point (exit 2, nothing written).

Usage: paper_bdrate.py RESULTS.json FAMCBENCH [--suffix S] [--metrics M,...] [-o OUT.md]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

PAIRS = [("pca", "dct"), ("pca", "lift"), ("lift-opt", "lift"), ("lift-opt", "dct"),
         ("ld", "dct"), ("ld", "lift")]
DEFAULT_METRICS = ["da_vertex", "kg"]
KNOWN_METRICS = ["da_surface", "da_vertex", "kg", "kg_vertex_mean", "rmse_rel"]


def fail(message):
    sys.stderr.write(f"paper_bdrate.py: {message}\n")
    sys.exit(2)


def curves(results, metrics):
    """{sequence: {label: [point]}}, each point {"kbps", "kbps_with_frame0",
    "frame0_known", "descriptor", metric: error or None}."""
    out = {}
    for p in results["points"]:
        err, rate = p["distortion"], p["rate"]
        point = {m: err.get(m) for m in metrics}
        point["descriptor"] = p.get("descriptor", "?")
        point.update({"kbps": rate["kbps"], "kbps_with_frame0": rate.get("kbps_with_frame0"),
                      "frame0_known": rate.get("frame0_known", True)})
        out.setdefault(p["sequence"], {}).setdefault(p["label"], []).append(point)
    return out


def compared_pairs(curves_by_seq, suffix):
    """(sequence, its curves, test label, anchor label) of every pair of
    PAIRS (labels with suffix appended) whose two curves are in the file."""
    for seq, labels in curves_by_seq.items():
        for test, anchor in PAIRS:
            test, anchor = test + suffix, anchor + suffix
            if test in labels and anchor in labels:
                yield seq, labels, test, anchor


def bdrate(famcbench, anchor, test):
    with tempfile.TemporaryDirectory() as d:
        files = []
        for name, pts in (("anchor", anchor), ("test", test)):
            path = os.path.join(d, name + ".csv")
            with open(path, "w") as f:
                f.write("kbps,error\n")
                for r, e in pts:
                    f.write(f"{r!r},{e!r}\n")
            files.append(path)
        run = subprocess.run([famcbench, "bdrate", "--error", "--json", files[0], files[1]],
                             capture_output=True, text=True)
        if run.returncode != 0:
            return None, run.stderr.strip().splitlines()[-1] if run.stderr.strip() else "failed"
        j = json.loads(run.stdout)
        m = j["results"][0]
        return m.get("bd_rate_percent"), None


def low_half(anchor, test):
    q = lambda e: -10 * math.log10(e)
    qa = [q(e) for _, e in anchor]
    qt = [q(e) for _, e in test]
    lo, hi = max(min(qa), min(qt)), min(max(qa), max(qt))
    if hi <= lo:
        return None, None
    mid = (lo + hi) / 2

    def cut(pts):
        pts = sorted(pts, key=lambda p: q(p[1]))
        keep = [p for p in pts if q(p[1]) <= mid]
        above = [p for p in pts if q(p[1]) > mid]
        return keep + above[:1]
    return cut(anchor), cut(test)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("famcbench")
    ap.add_argument("--suffix", default="", help="compare '<label><suffix>' curves (e.g. -rdo)")
    ap.add_argument("--metrics", default=",".join(DEFAULT_METRICS),
                    help="comma list of error metrics, in the table's order (default %(default)s; "
                         "known: " + ", ".join(KNOWN_METRICS) + ")")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    metrics = [m.strip() for m in a.metrics.split(",") if m.strip()]
    if not metrics:
        fail("--metrics: no metric named")
    for m in metrics:
        if m not in KNOWN_METRICS:
            fail(f"--metrics: unknown metric '{m}' (known: {', '.join(KNOWN_METRICS)})")
    if len(set(metrics)) != len(metrics):
        fail(f"--metrics: a metric is named twice in '{a.metrics}'")
    try:
        with open(a.results) as f:
            results = json.load(f)
        c = curves(results, metrics)
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"{a.results}: not a famcbench results file ({type(e).__name__}: {e})")
    # Every compared curve must have every metric asked for: checked before
    # any BD-rate, so that nothing is written for a file that lacks one.
    for seq, labels, test, anchor in compared_pairs(c, a.suffix):
        for label in (anchor, test):
            for p in labels[label]:
                for m in metrics:
                    v = p[m]
                    if not isinstance(v, (int, float)) or isinstance(v, bool) or not v > 0:
                        hint = " (a sweep has it only with metrics.surface on)" if m == "da_surface" else ""
                        fail(f"{a.results}: point {seq} / {label} ({p['descriptor']}) has no positive "
                             f"{m}: {json.dumps(v)}{hint}")
    lines = ["| sequence | test vs anchor | metric | BD-rate, whole overlap | BD-rate, low-rate half |",
             "|---|---|---|---:|---:|"]
    for seq, labels, test, anchor in compared_pairs(c, a.suffix):
        # One rate for both curves: with frame 0 when a point lacks its count.
        both = labels[anchor] + labels[test]
        rate = "kbps" if all(p["frame0_known"] is not False for p in both) else "kbps_with_frame0"
        for m in metrics:
            at = [(p[rate], p[m]) for p in labels[anchor]]
            tt = [(p[rate], p[m]) for p in labels[test]]
            whole, why = bdrate(a.famcbench, at, tt)
            la, lt = low_half(at, tt)
            low, why_low = bdrate(a.famcbench, la, lt) if la else (None, "no overlap")
            fmt = lambda v, w: f"{v:+.1f} %" if v is not None else f"n/a ({w})"
            what = m if rate == "kbps" else f"{m} (vs kbps with frame 0: a frame-0 share unknown)"
            lines.append(f"| {seq} | {test} vs {anchor} | {what} | {fmt(whole, why)} | {fmt(low, why_low)} |")
    failed = results.get("failed_points") or []
    if failed:
        lines += ["", f"{len(failed)} failed point(s) of {a.results} are in no curve (see its \"failed_points\")."]
    text = "\n".join(lines) + "\n"
    if a.output:
        tmp = a.output + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, a.output)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
