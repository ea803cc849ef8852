#!/usr/bin/python3
"""What temporal segments (FAMC's sizeAnimSeg) would give a coder, measured
before building them (issue 18, docs/motion.md "Temporal segments").

The sequence (an OBJ folder 1.obj .. F.obj) is cut into N segments of equal
length. Each segment is coded as a sequence of its own, with its own motion
model and residual, as a segmented stream would code it. Every segment after
the first starts with the sequence's frame 0, so that its motion model is
relative to the same key frame as the whole sequence's: a segmented stream
sends frame 0 once, so frame 0's bytes are left out of every segment's rate,
and the error is summed over each segment's own frames only (per-frame RMSE
of the results, so the prepended frame 0 counts for nothing). The cost of
that prepended frame in the segment's residual is the experiment's one bias
against segments.

Rate: the sum of the segments' bytes without frame 0. Error: the RMSE over
all frames, from the per-frame RMSEs (kg of one sequence is RMSE times a
constant, so a BD-rate in RMSE is the BD-rate in kg). BD-rate of the
segmented curve against the whole-sequence one (N = 1) by `famcbench bdrate
--error` (pchip), so there is one BD-rate implementation.

usage: segments_experiment.py FAMCBENCH --data-dir DIR --sequence NAME
           --segments N [N ...] --coder CODER [--set KEY=VALUE ...]
           --ladder KEY=V1,V2,... [--jobs J] [-o TABLE.md]
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from anchor_bdrate import emit  # noqa: E402
from motion_bdrate import SIDE  # noqa: E402  (the side-information chunks)


def fail(msg):
    print(f"segments_experiment.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def frame_count(folder):
    """F of an OBJ folder holding exactly 1.obj .. F.obj."""
    try:
        names = os.listdir(folder)
    except OSError as e:
        fail(f"{folder}: {e}")
    numbers = sorted(int(m.group(1)) for m in (re.fullmatch(r"(\d+)\.obj", n) for n in names) if m)
    if not numbers or numbers != list(range(1, len(numbers) + 1)):
        fail(f"{folder}: not an OBJ folder of frames 1.obj .. F.obj")
    return len(numbers)


def make_segments(src, frames, n, workdir, name):
    """Folders of the n segments (symlinks to src's frames); returns
    [(sequence name, number of own frames, prepended frame 0?)]."""
    if n > frames // 2:
        fail(f"--segments {n}: {name} has {frames} frames, at most {frames // 2} segments of 2 frames")
    out = []
    for s in range(n):
        first, end = s * frames // n, (s + 1) * frames // n
        seq = f"{name}-{n}x{s}"
        folder = os.path.join(workdir, seq)
        os.mkdir(folder)
        links = ([1] if s > 0 else []) + list(range(first + 1, end + 1))
        for i, frame in enumerate(links, 1):
            os.symlink(os.path.join(src, f"{frame}.obj"), os.path.join(folder, f"{i}.obj"))
        out.append((seq, end - first, s > 0))
    return out


def parse_value(text):
    try:
        return json.loads(text)
    except ValueError:
        return text


def combine(points, per_frame, segments):
    """[(bytes without frame 0, rmse, side share)] per ladder position of
    the segments taken together."""
    ladders = [sorted(points[seq], key=lambda p: p["swept"]["value"]) for seq, _, _ in segments]
    if len({len(lad) for lad in ladders}) != 1:
        fail("the segments' ladders differ in length (a failed point?)")
    curve = []
    for points_at in zip(*ladders):
        size = side = sse = frames = 0
        for p, (seq, own, prepended) in zip(points_at, segments):
            rate = p["rate"]
            size += rate["bytes"] - rate["bytes_frame0"]
            side += sum(rate["bytes_by_chunk"][c] for c in SIDE)
            rmse = per_frame[(seq, p["descriptor"])]
            rmse = rmse[1:] if prepended else rmse
            if len(rmse) != own:
                fail(f"{seq}: {len(rmse)} per-frame RMSEs for {own} frames")
            sse += sum(e * e for e in rmse)
            frames += own
        curve.append((size, math.sqrt(sse / frames), side / size))
    return curve


def bdrate(famcbench, anchor, test, workdir, tag):
    paths = []
    for which, curve in (("anchor", anchor), ("test", test)):
        path = os.path.join(workdir, f"{tag}_{which}.csv")
        with open(path, "w") as f:
            f.write("bytes,rmse\n")
            for size, rmse, _ in curve:
                f.write(f"{size},{rmse!r}\n")
        paths.append(path)
    run = subprocess.run([famcbench, "bdrate", "--error", "--json"] + paths, capture_output=True, text=True)
    if run.returncode != 0:
        fail(f"famcbench bdrate ({tag}): {run.stderr.strip()}")
    return json.loads(run.stdout)["results"][0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("famcbench")
    ap.add_argument("--data-dir", required=True)
    ap.add_argument("--sequence", required=True, help="an OBJ folder under --data-dir")
    ap.add_argument("--segments", type=int, nargs="+", required=True, help="segment counts to try (>= 2)")
    ap.add_argument("--coder", required=True)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a fixed coder parameter")
    ap.add_argument("--ladder", required=True, metavar="KEY=V1,V2,...")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("-o", "--output", help="markdown table to write (default: stdout only)")
    args = ap.parse_args()
    if any(n < 2 for n in args.segments):
        fail("--segments: every count must be >= 2 (1 is the whole sequence, always run)")
    params = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep or not key:
            fail(f"--set {item}: expected KEY=VALUE")
        params[key] = parse_value(value)
    key, sep, values = args.ladder.partition("=")
    if not sep or not key or not values:
        fail(f"--ladder {args.ladder}: expected KEY=V1,V2,...")
    ladder = [parse_value(v) for v in values.split(",")]
    if len(ladder) < 2:
        fail("--ladder: at least 2 values (a BD-rate needs 2 points)")

    src = os.path.abspath(os.path.join(args.data_dir, args.sequence))
    frames = frame_count(src)
    with tempfile.TemporaryDirectory() as workdir:
        layouts = {1: make_segments(src, frames, 1, workdir, args.sequence)}
        for n in args.segments:
            layouts[n] = make_segments(src, frames, n, workdir, args.sequence)
        config = {
            "name": "segments-experiment",
            "description": f"scripts/segments_experiment.py: {args.sequence} in 1 and {args.segments} segments",
            "fps": 25, "threads": 1, "repetitions": 1, "metrics": {"surface": False},
            "sequences": [{"name": seq, "data": seq} for n in layouts for seq, _, _ in layouts[n]],
            "coders": [{"label": "x", "coder": args.coder, "params": params, "ladder": {key: ladder}}],
        }
        config_path = os.path.join(workdir, "config.json")
        with open(config_path, "w") as f:
            json.dump(config, f, indent=1)
        results_path = os.path.join(workdir, "results.json")
        # The sweep's progress and errors go to stderr as they come.
        run = subprocess.run([args.famcbench, "sweep", config_path, "-o", results_path, "--data-dir", workdir,
                              "--jobs", str(args.jobs)], stdout=subprocess.DEVNULL)
        if run.returncode != 0:
            fail(f"famcbench sweep of the segments failed (exit status {run.returncode}, its message above)")
        with open(results_path) as f:
            results = json.load(f)
        if results.get("failed_points"):
            fail(f"famcbench sweep: failed points {results['failed_points']}")
        points = {}
        for p in results["points"]:
            points.setdefault(p["sequence"], []).append(p)
        per_frame = {(r["sequence"], r["descriptor"]): r["per_frame_rmse"] for r in results["per_frame"]}
        curves = {n: combine(points, per_frame, layouts[n]) for n in layouts}
        bd = {n: bdrate(args.famcbench, curves[1], curves[n], workdir, f"{n}") for n in args.segments}

    setting = ", ".join([f"{k}={v}" for k, v in params.items()] + [f"{key} {values}"])
    lines = [f"{args.sequence} ({frames} frames), `{args.coder}` {setting}: segments against one segment",
             "",
             "| segments | frames each | BD-rate (kg = RMSE, bytes w/o frame 0) | quality overlap |",
             "|---:|---:|---:|---:|"]
    for n in args.segments:
        rate, overlap = bd[n].get("bd_rate_percent"), bd[n].get("overlap_fraction")
        lines.append(f"| {n} | {frames // n}–{-(-frames // n)} | "
                     f"{'n/a' if rate is None else f'{rate:+.1f} %'} | "
                     f"{'n/a' if overlap is None else f'{100 * overlap:.0f} %'} |")
    lines += ["", "| " + key + " | " + " | ".join(f"{n} seg.: bytes, RMSE, side" for n in layouts) + " |",
              "|---:|" + "---:|" * len(layouts)]
    for i, v in enumerate(ladder):
        cells = [f"{curves[n][i][0]}, {curves[n][i][1]:.3e}, {100 * curves[n][i][2]:.0f} %" for n in layouts]
        lines.append(f"| {v} | " + " | ".join(cells) + " |")
    emit("\n".join(lines) + "\n", args.output)


if __name__ == "__main__":
    main()
