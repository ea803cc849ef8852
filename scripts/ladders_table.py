#!/usr/bin/python3
"""Every point of the chosen coders in a famcbench results file, as Markdown.

One table per sequence: the coder's swept parameter, stream bytes, bpvf and
kbps (FAMC convention: frame 0 excluded, 1024-bit kilobits at the results'
fps), kg (percent), da_vertex, and the median encode and decode seconds.
Every figure is read from the results file (results/README.md defines
them); nothing is computed here but the formatting.

Rate basis (as `famcbench compare`): when a shown point of a sequence has
rate.frame0_known false (an external encoder that did not report its
frame-0 bytes, so its bpvf and kbps are null), that sequence's table gives
bpvf and kbps with frame 0 for every row, and says so. Failed points
("failed_points") have no figures: each table lists its sequence's under it.

Usage: ladders_table.py RESULTS.json [--labels a,b,...] [-o OUT.md]
"""
import argparse
import json
import sys


def param_of(p):
    """"qCoord=6" of a point (or failed point) with a ladder, "—" without."""
    sw = p.get("swept") or {}
    return f"{sw['key']}={sw['value']:g}" if sw else "—"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--labels", default="", help="comma-separated labels (default: all, config order)")
    ap.add_argument("-o", "--output", help="write here instead of stdout")
    args = ap.parse_args()
    try:
        with open(args.results) as f:
            results = json.load(f)
        points = results["points"]
    except (OSError, ValueError, KeyError) as e:
        print(f"ladders_table.py: {args.results}: {e}", file=sys.stderr)
        return 2
    wanted = [x for x in args.labels.split(",") if x]
    known = {p["label"] for p in points}
    unknown = [x for x in wanted if x not in known]
    if unknown:
        print(f"ladders_table.py: {args.results}: no points with label(s) {', '.join(unknown)}", file=sys.stderr)
        return 2
    any_unknown = any(p["rate"].get("frame0_known", True) is False for p in points if not wanted or p["label"] in wanted)
    prov = results.get("provenance", {})
    lines = [f"Points of `{args.results}` (commit {prov.get('git_commit', '?')[:7]}, "
             f"config `{prov.get('config_path', '?')}`); bpvf and kbps without frame 0"
             f"{' unless a table says otherwise' if any_unknown else ''}, kg in percent, "
             "encode / decode: median seconds.", ""]
    failed = results.get("failed_points", [])
    shown = lambda p: not wanted or p["label"] in wanted
    for seq in dict.fromkeys(p["sequence"] for p in points):
        rows = [p for p in points if p["sequence"] == seq and shown(p)]
        unknown = list(dict.fromkeys(p["label"] for p in rows if p["rate"].get("frame0_known", True) is False))
        suffix = "_with_frame0" if unknown else ""
        lines += [f"### {seq}", ""]
        if unknown:
            lines += [f"bpvf and kbps with frame 0 for every coder: the frame-0 share of "
                      f"{', '.join(unknown)} is unknown.", ""]
        lines += [f"| coder | parameter | bytes | bpvf{' (with frame 0)' if unknown else ''} | "
                  f"kbps{' (with frame 0)' if unknown else ''} | kg | da_vertex | encode s | decode s |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for p in rows:
            r, d, t = p["rate"], p["distortion"], p["timings"]
            lines.append(f"| {p['label']} | {param_of(p)} | {r['bytes']} | {r['bpvf' + suffix]:.3f} | "
                         f"{r['kbps' + suffix]:.1f} | {d['kg']:.4g} | {d['da_vertex']:.3g} | "
                         f"{t['encode_seconds']['median']:.2f} | {t['decode_seconds']['median']:.2f} |")
        lost = [f for f in failed if f.get("sequence") == seq and shown(f)]
        if lost:
            lines += ["", f"Failed, so not in the table ({len(lost)}):", ""]
            lines += [f"- {f['label']} {param_of(f)}: {(f.get('message') or '?').splitlines()[0]}" for f in lost]
        lines.append("")
    text = "\n".join(lines)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
