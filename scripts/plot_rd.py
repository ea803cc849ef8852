#!/usr/bin/python3
"""Plots of famcbench results files (schema "famcbench-results" v1 or v2,
results/README.md; DESIGN.md section 10 "Analysis").

Per sequence, into OUTDIR:
  <seq>_rd_da_vertex.<fmt>   Da (vertex) vs kbps, one curve per label
  <seq>_rd_kg.<fmt>          KG vs bpvf
  <seq>_rd_da_surface.<fmt>  Da (surface) vs kbps, only when some point has it
  <seq>_per_frame.<fmt>      per-frame RMSE of chosen points
  <seq>_stages.<fmt>         encoder stage medians (stacked) + encode/decode totals
  <seq>_chunks.<fmt>         side information's share of the stream against rate,
                             and the bytes by chunk of each label's middle point
  legend.md                  every curve's full descriptor (the plots name labels only)

Colours: one per coder label, the same in every plot and in `famcbench
report` (report/web/colors.json: a fixed colour per known coder, else one
picked by a hash of the label). The uncompressed reference (coder none) is
left out of the error axes (its error is 0 or float32 rounding); the RD
plots say its rate under the axes.

Usage: plot_rd.py [NAME=]RESULTS.json [...] -o OUTDIR [--formats png,svg]
                  [--per-frame LABEL=DESCRIPTOR|LABEL=SWEPT_VALUE ...]
Several files are runs side by side (before=old.json after=new.json, as
`famcbench compare`): each file's curves are NAME/label, a plain path is
named by its file stem, names must differ; one coder label keeps its colour
and marker in every run, each run has its own line style. With one file the
labels are as in it.

Rate basis (as `famcbench compare`): when a point of a sequence has
rate.frame0_known false (an external encoder that did not report its frame-0
bytes, so its kbps and bpvf are null), every curve of that sequence's plots
is drawn against the rate with frame 0 (kbps_with_frame0, bpvf_with_frame0)
and the axis says so. Failed points ("failed_points") are in no plot: a note
on stderr lists them, and the RD plots' legends count them.
Exit status: 0 ok, 2 bad input (the message names the file and key).
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

# Dashes too, so curves that coincide stay distinguishable.
LINESTYLES = ["-", "--", "-.", ":"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]
COLORS_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "report", "web", "colors.json")
# The motion model's chunks (docs/metrics.md): the side information.
SIDE_CHUNKS = ("global_motion", "partition", "affine", "weights")
KBPS_AXIS = "rate (kbps, 1 kbit = 1024 bits, frame 0 excluded)"
BPVF_AXIS = "rate (bits per vertex and frame, frame 0 excluded)"
KBPS_AXIS_FRAME0 = "rate (kbps, 1 kbit = 1024 bits, frame 0 included)"
BPVF_AXIS_FRAME0 = "rate (bits per vertex and frame, frame 0 included)"
MAX_LISTED = 5  # failed points named per file in the stderr note


class BadInput(Exception):
    """A results file that cannot be plotted; the message names file and key."""


def require(cond, message):
    if not cond:
        raise BadInput(message)


def number(obj, key, where, allow_null=False):
    require(isinstance(obj, dict) and key in obj, "%s.%s: missing" % (where, key))
    v = obj[key]
    if v is None and allow_null:
        return None
    require(isinstance(v, (int, float)) and not isinstance(v, bool),
            "%s.%s: expected a number, got %s" % (where, key, type(v).__name__))
    return float(v)


NAME_CHARS = re.compile(r"^[A-Za-z0-9_.-]+$")


def parse_inputs(words):
    """[(name, path)] of the command-line words NAME=PATH or PATH, with the
    rules of `famcbench compare` (bench/runner/results_runs.h): a word is
    NAME=PATH when it has a '=' and no '/' before it; a plain path is named
    by its file stem; names must differ."""
    inputs = []
    for word in words:
        eq = word.find("=")
        slash = word.find("/")
        if eq < 0 or 0 <= slash < eq:
            name, path = os.path.splitext(os.path.basename(word))[0], word
            require(name, "results file \"%s\": no file name to name it by; give NAME=%s"
                    % (word, word))
        else:
            name, path = word[:eq], word[eq + 1:]
            require(name, "results file \"%s\": '=' without a name before it (NAME=PATH)" % word)
            require(path, "results file \"%s\": no file after \"%s=\" (NAME=PATH)" % (word, name))
            require(NAME_CHARS.match(name), "results file \"%s\": name \"%s\" may hold only "
                    "letters, digits, '_', '.' and '-'" % (word, name))
        for have_name, have_path in inputs:
            require(have_name != name, "results files \"%s\" and \"%s\" have the same name "
                    "\"%s\"; give each its own: NAME=PATH" % (have_path, path, name))
        inputs.append((name, path))
    return inputs


def load(inputs):
    """Reads every (name, path); returns (sequence facts by name, points,
    label order, failed points). With several files every label is
    NAME/label; each point keeps its file's label as p["_coder_label"] and
    the run index as p["_run"]; each failed point has its file as
    f["_file"] (NAME=PATH with several files)."""
    sequences, points, labels, failed = {}, [], [], []
    for run, (name, path) in enumerate(inputs):
        seen, own = set(), set()  # within this file: point identities, sequence names
        try:
            with open(path) as f:
                doc = json.load(f)
        except OSError as e:
            raise BadInput("%s: cannot read: %s" % (path, e.strerror))
        except ValueError as e:
            raise BadInput("%s: not valid JSON: %s" % (path, e))
        require(isinstance(doc, dict), "%s: expected a JSON object" % path)
        schema = doc.get("schema", {})
        require(isinstance(schema, dict) and schema.get("name") == "famcbench-results",
                "%s: schema.name must be \"famcbench-results\"" % path)
        version = schema.get("version")
        require(version in (1, 2), "%s: schema.version must be 1 or 2" % path)
        series = per_frame_series(doc, path) if version == 2 else {}
        require(isinstance(doc.get("sequences"), list), "%s: sequences: expected an array" % path)
        require(isinstance(doc.get("points"), list), "%s: points: expected an array" % path)
        for i, s in enumerate(doc["sequences"]):
            where = "%s: sequences[%d]" % (path, i)
            require(isinstance(s, dict) and isinstance(s.get("name"), str), where + ".name: missing")
            sequences.setdefault(s["name"], s)
            own.add(s["name"])
        for i, p in enumerate(doc["points"]):
            where = "%s: points[%d]" % (path, i)
            require(isinstance(p, dict), where + ": expected an object")
            for key in ("sequence", "label", "coder", "descriptor"):
                require(isinstance(p.get(key), str), "%s.%s: expected a string" % (where, key))
            require(p["sequence"] in own,
                    "%s.sequence: \"%s\" is not in the file's sequences" % (where, p["sequence"]))
            ident = (p["sequence"], p["descriptor"])
            require(ident not in seen, "%s: point %s %s appears twice" % (where, *ident))
            seen.add(ident)
            p["_coder_label"] = p["label"]
            p["_run"] = run
            if len(inputs) > 1:
                p["label"] = "%s/%s" % (name, p["label"])
            rate = p.get("rate")
            dist = p.get("distortion")
            known = rate.get("frame0_known", True) if isinstance(rate, dict) else True
            require(isinstance(known, bool), where + ".rate.frame0_known: expected true or false")
            p["_frame0_known"] = known
            # Without frame 0's byte count the rates without frame 0 are null.
            for key in ("kbps", "bpvf"):
                number(rate, key, where + ".rate", allow_null=not known)
            number(rate, "bytes", where + ".rate")
            for key in ("da_vertex", "kg"):
                number(dist, key, where + ".distortion")
            number(dist, "da_surface", where + ".distortion", allow_null=True)
            p["_where"] = where
            # Version 2 keeps the series in "per_frame", version 1 in the point.
            p["_per_frame_rmse"] = (series.get(ident) if version == 2
                                    else dist.get("per_frame_rmse")) or []
            points.append(p)
            if p["label"] not in labels:
                labels.append(p["label"])
        failed += failed_points(doc, path, name if len(inputs) > 1 else None)
    return sequences, points, labels, failed


def failed_points(doc, path, run_name):
    """The "failed_points" of a file (absent in older files), labels
    NAME/label when `run_name` is given."""
    entries = doc.get("failed_points", [])
    require(isinstance(entries, list), "%s: failed_points: expected an array" % path)
    out = []
    for i, f in enumerate(entries):
        where = "%s: failed_points[%d]" % (path, i)
        require(isinstance(f, dict), where + ": expected an object")
        for key in ("sequence", "label", "descriptor", "message"):
            require(isinstance(f.get(key), str), "%s.%s: expected a string" % (where, key))
        f = dict(f)
        if run_name is not None:
            f["label"] = "%s/%s" % (run_name, f["label"])
        f["_file"] = path if run_name is None else "%s=%s" % (run_name, path)
        out.append(f)
    return out


def failed_note_lines(failed):
    """The stderr note: per file, a count, then up to MAX_LISTED points with
    the first line of their message."""
    lines = []
    for file in dict.fromkeys(f["_file"] for f in failed):
        mine = [f for f in failed if f["_file"] == file]
        lines.append("%s: %d failed point(s), in no plot:" % (file, len(mine)))
        for f in mine[:MAX_LISTED]:
            lines.append("  %s / %s (%s): %s" % (f["sequence"], f["label"], f["descriptor"],
                                                 f["message"].split("\n", 1)[0]))
        if len(mine) > MAX_LISTED:
            lines.append("  ... and %d more: see \"failed_points\" in %s"
                         % (len(mine) - MAX_LISTED, file))
    return lines


def rate_basis(by_label):
    """(kbps key, bpvf key, kbps axis label, bpvf axis label, reason) of one
    sequence's plots: the rates without frame 0, or for every curve the ones
    with frame 0 when a point lacks its frame-0 byte count (reason says
    whose; None otherwise)."""
    unknown = [l for l, pts in by_label.items() if any(not p["_frame0_known"] for p in pts)]
    if not unknown:
        return "kbps", "bpvf", KBPS_AXIS, BPVF_AXIS, None
    named = ", ".join("'%s'" % l for l in unknown[:3]) + (
        " and %d more" % (len(unknown) - 3) if len(unknown) > 3 else "")
    reason = "the frame-0 share of %s %s unknown" % (named, "is" if len(unknown) == 1 else "are")
    tail = "\nevery curve with frame 0: " + reason
    return "kbps_with_frame0", "bpvf_with_frame0", KBPS_AXIS_FRAME0 + tail, BPVF_AXIS_FRAME0 + tail, reason


def rate_of(p, key):
    """rate.<key> of a point as a number (BadInput naming the point if not)."""
    return number(p["rate"], key, p["_where"] + ".rate")


def per_frame_series(doc, path):
    """The per_frame_rmse series of a version 2 file by (sequence, descriptor)."""
    entries = doc.get("per_frame")
    require(isinstance(entries, list), "%s: per_frame: expected an array" % path)
    series = {}
    for i, e in enumerate(entries):
        where = "%s: per_frame[%d]" % (path, i)
        require(isinstance(e, dict) and isinstance(e.get("sequence"), str)
                and isinstance(e.get("descriptor"), str),
                where + ": expected {sequence, descriptor, per_frame_rmse, ...}")
        require(isinstance(e.get("per_frame_rmse"), list), where + ".per_frame_rmse: expected an array")
        series[(e["sequence"], e["descriptor"])] = e["per_frame_rmse"]
    return series


def short_descriptor(p):
    """The descriptor without the swept key: what is common to a curve."""
    swept = p.get("swept")
    desc = p["descriptor"]
    if not swept or ":" not in desc:
        return desc
    name, params = desc.split(":", 1)
    kept = [kv for kv in params.split(",") if kv.split("=", 1)[0] != swept.get("key")]
    return name + (":" + ",".join(kept) if kept else "") + " (%s swept)" % swept.get("key")


def fnv1a(text):
    """32-bit FNV-1a of the UTF-8 bytes (bench/runner/report.cc ColorOf)."""
    h = 2166136261
    for byte in text.encode("utf-8"):
        h = ((h ^ byte) * 16777619) & 0xFFFFFFFF
    return h


def load_colors():
    with open(COLORS_FILE) as f:
        table = json.load(f)
    return table["fixed"], table["extra"]


def style(points, labels):
    """{label: (colour, marker, linestyle)}: colour and marker by the coder
    label (so before/lift and after/lift look alike, and lift has one colour
    in every plot and report: report/web/colors.json), the line style by the
    run."""
    fixed, extra = load_colors()
    coder_of = {p["label"]: (p["_coder_label"], p["_run"]) for p in points}
    fixed_order = list(fixed)
    out = {}
    for l in labels:
        coder, run = coder_of[l]
        colour = fixed.get(coder) or extra[fnv1a(coder) % len(extra)]
        k = fixed_order.index(coder) if coder in fixed else fnv1a(coder)
        out[l] = (colour, MARKERS[k % len(MARKERS)], LINESTYLES[run % len(LINESTYLES)])
    return out


def legend_markdown(sequences, points, labels):
    """legend.md: the full descriptor of every curve, per sequence."""
    lines = ["# Curves of these plots", "",
             "Each plot names curves by label; the full descriptors (every parameter; the swept one named) are:", ""]
    for seq in sequences:
        rows = []
        for l in labels:
            pts = [p for p in points if p["sequence"] == seq and p["label"] == l]
            if pts:
                rows.append("| %s | `%s` | %d |" % (l, short_descriptor(pts[0]), len(pts)))
        if rows:
            lines += ["## " + seq, "", "| label | descriptor | points |", "|---|---|---:|"] + rows + [""]
    return "\n".join(lines)


def title(seq_name, facts, what):
    v, f = facts.get("num_vertices"), facts.get("num_frames")
    size = " (V = %s, F = %s)" % (v, f) if v is not None and f is not None else ""
    return "%s%s: %s" % (seq_name, size, what)


def save(fig, outdir, stem, formats, written):
    for fmt in formats:
        path = os.path.join(outdir, "%s.%s" % (stem, fmt))
        fig.savefig(path, dpi=130, bbox_inches="tight")
        written.append(path)
    plt.close(fig)


def file_stem(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def rd_plot(seq, facts, by_label, styles, rate_key, metric, ylabel, xlabel, what, failed):
    """One RD figure; returns None when no point has the metric. `failed`:
    the sequence's failed points, counted in the legend. Points of the
    coder none are not drawn (their error would stretch the axis over
    decades); their rate is said under the axes."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    drawn = False
    left_out = []
    for label, pts in by_label.items():
        left_out += [p for p in pts if p["coder"] == "none"]
        pts = [p for p in pts if p["coder"] != "none"]
        xy = sorted((rate_of(p, rate_key), p["distortion"].get(metric)) for p in pts)
        xy = [(x, y) for x, y in xy if y is not None and y > 0 and x > 0]
        if not xy:
            continue
        colour, marker, linestyle = styles[label]
        ax.plot([x for x, _ in xy], [y for _, y in xy], marker=marker, color=colour,
                linestyle=linestyle if len(xy) > 1 else "none", markersize=6, linewidth=1.6,
                label=label)
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    if failed:
        names = ", ".join(dict.fromkeys(f["label"] for f in failed))
        ax.plot([], [], " ", label="not plotted: %d failed point(s) (%s)" % (len(failed), names))
    ax.set_xscale("log")
    ax.set_yscale("log")
    caption = xlabel
    if left_out:
        caption += "\nnot drawn: %s (uncompressed) at %s" % (
            ", ".join(p["label"] for p in left_out), ", ".join("%.4g" % rate_of(p, rate_key) for p in left_out))
    ax.set_xlabel(caption, fontsize=11)
    ax.set_ylabel(ylabel, fontsize=11)
    ax.set_title(title(seq, facts, what), fontsize=12)
    ax.grid(True, which="major", alpha=0.45)
    ax.grid(True, which="minor", alpha=0.15)
    ax.legend(fontsize=9, loc="best", framealpha=0.9, ncol=2 if len(by_label) > 6 else 1)
    return fig


def nearest_median_rate(pts, rate_key):
    rates = sorted(rate_of(p, rate_key) for p in pts)
    median = rates[len(rates) // 2]
    return min(pts, key=lambda p: abs(math.log(rate_of(p, rate_key)) - math.log(median)))


def parse_per_frame(specs):
    chosen = {}
    for spec in specs or []:
        require("=" in spec, "--per-frame %s: expected LABEL=DESCRIPTOR or LABEL=VALUE" % spec)
        label, what = spec.split("=", 1)
        chosen.setdefault(label, []).append(what)
    return chosen


def pick_per_frame(seq, by_label, chosen, rate_key):
    """[(label, point)] of the per-frame plot: the asked points, else each
    label's point nearest its median rate."""
    picks = []
    for label, pts in by_label.items():
        if label not in chosen:
            if not chosen:
                picks.append((label, nearest_median_rate(pts, rate_key)))
            continue
        for what in chosen[label]:
            match = [p for p in pts if p["descriptor"] == what or
                     (p.get("swept") and _same_number(p["swept"].get("value"), what))]
            require(match, "--per-frame %s=%s: no such point on sequence %s (descriptors: %s)"
                    % (label, what, seq, ", ".join(p["descriptor"] for p in pts)))
            picks.append((label, match[0]))
    return picks


def _same_number(value, text):
    try:
        return value is not None and float(text) == float(value)
    except ValueError:
        return False


def per_frame_plot(seq, facts, picks, styles, rate_key):
    fig, ax = plt.subplots(figsize=(8, 4.6))
    drawn = False
    for label, p in picks:
        series = p["_per_frame_rmse"]
        series = [v for v in series if isinstance(v, (int, float))]
        if not series:
            continue
        colour, _, linestyle = styles[label]
        swept = p.get("swept")
        tag = ", %s=%g" % (swept["key"], swept["value"]) if swept else ""
        unit = "kbps" if rate_key == "kbps" else "kbps with frame 0"
        ax.plot(range(len(series)), [max(v, 1e-300) for v in series], color=colour,
                linestyle=linestyle, linewidth=1.5,
                label="%s%s (%.4g %s)" % (label, tag, rate_of(p, rate_key), unit))
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_yscale("log")
    ax.set_xlabel("frame", fontsize=11)
    ax.set_ylabel("RMSE of the frame (input units)", fontsize=11)
    ax.set_title(title(seq, facts, "per-frame RMSE"), fontsize=12)
    ax.grid(True, alpha=0.35)
    ax.legend(fontsize=9, loc="best", framealpha=0.9)
    return fig


def stages_plot(seq, facts, by_label, picks_by_label, styles):
    """Stacked encoder-stage medians per label at its representative point,
    with the encode and decode totals beside."""
    labels = list(by_label)
    stage_names = []
    for label in labels:
        for name in (picks_by_label[label].get("timings", {}).get("stages") or {}):
            if name not in stage_names:
                stage_names.append(name)
    fig, ax = plt.subplots(figsize=(max(6.5, 1.9 * len(labels) + 2.5), 5))
    width = 0.27
    xs = range(len(labels))
    bottoms = [0.0] * len(labels)
    cmap = plt.get_cmap("tab20")
    for k, name in enumerate(stage_names):
        vals = []
        for label in labels:
            st = (picks_by_label[label].get("timings", {}).get("stages") or {}).get(name)
            vals.append(float(st["median"]) if isinstance(st, dict) and
                        isinstance(st.get("median"), (int, float)) else 0.0)
        ax.bar([x - width for x in xs], vals, width, bottom=bottoms, color=cmap(k % 20),
               label="stage: " + name, edgecolor="white", linewidth=0.5)
        bottoms = [b + v for b, v in zip(bottoms, vals)]
    for offset, key, colour, name in ((0.0, "encode_seconds", "#555555", "encode (total)"),
                                      (width, "decode_seconds", "#bbbbbb", "decode (total)")):
        vals = []
        for label in labels:
            t = picks_by_label[label].get("timings", {}).get(key) or {}
            vals.append(float(t["median"]) if isinstance(t.get("median"), (int, float)) else 0.0)
        ax.bar([x + offset for x in xs], vals, width, color=colour, label=name,
               edgecolor="white", linewidth=0.5)
    ax.set_xticks(list(xs))
    ax.set_xticklabels(["%s\n%s" % (l, _point_tag(picks_by_label[l])) for l in labels], fontsize=9)
    ax.set_ylabel("wall time, median over repetitions (s)", fontsize=11)
    ax.set_title(title(seq, facts, "encoder stages | encode | decode"), fontsize=12)
    ax.grid(True, axis="y", alpha=0.35)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.9)
    return fig


def _point_tag(p):
    swept = p.get("swept")
    return "%s=%g" % (swept["key"], swept["value"]) if swept else "(one point)"


def chunks_plot(seq, facts, by_label, styles, rate_key, representative):
    """Two panels. Left: the side information's share (global motion,
    partition, affine and weights chunks) of the stream without frame 0
    against rate, one curve per label that has a motion model. Right: the
    bytes of each chunk category (stacked, KiB, frame 0 left out: it is the
    same for every coder and not in kbps) of each label's middle point."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [1.1, 1]})
    for label, pts in by_label.items():
        xy = []
        for p in pts:
            b = p["rate"].get("bytes_by_chunk") or {}
            side = sum(b.get(k, 0) for k in SIDE_CHUNKS)
            total = p["rate"]["bytes"] - (b.get("frame0", 0) if p["_frame0_known"] else 0)
            if side > 0 and total > 0:
                xy.append((rate_of(p, rate_key), 100.0 * side / total))
        if xy:
            xy.sort()
            colour, marker, linestyle = styles[label]
            ax.plot([x for x, _ in xy], [y for _, y in xy], marker=marker, color=colour, linestyle=linestyle,
                    markersize=5, linewidth=1.5, label=label)
    ax.set_xscale("log")
    ax.set_ylim(0, 100)
    ax.set_xlabel(KBPS_AXIS if rate_key == "kbps" else KBPS_AXIS_FRAME0, fontsize=10)
    ax.set_ylabel("side information, % of the stream", fontsize=11)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=9, loc="best", framealpha=0.9)
    labels = [l for l in by_label if by_label[l][0]["coder"] != "none"]
    categories = []
    for l in labels:
        for name in (representative[l]["rate"].get("bytes_by_chunk") or {}):
            if name not in categories and name != "frame0":
                categories.append(name)
    chunk = lambda p, name: float((p["rate"].get("bytes_by_chunk") or {}).get(name, 0)) / 1024
    cmap = plt.get_cmap("tab10")
    lefts = [0.0] * len(labels)
    for k, name in enumerate(categories):
        vals = [chunk(representative[l], name) for l in labels]
        if not any(vals):
            continue
        bx.barh(range(len(labels)), vals, 0.7, left=lefts, color=cmap(k % 10), label=name, edgecolor="white",
                linewidth=0.4)
        lefts = [a + v for a, v in zip(lefts, vals)]
    bx.set_yticks(range(len(labels)))
    bx.set_yticklabels(["%s (%s, %.4g kbps)" % (l, _point_tag(representative[l]), rate_of(representative[l], rate_key))
                        for l in labels], fontsize=9)
    bx.invert_yaxis()
    bx.set_xlabel("KiB (1024 bytes), frame 0 excluded", fontsize=10)
    bx.grid(True, axis="x", alpha=0.3)
    bx.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), framealpha=0.9)
    bx.set_title("bytes by chunk at each coder's middle rate", fontsize=11)
    ax.set_title("side information against rate", fontsize=11)
    fig.suptitle(title(seq, facts, "where the bytes go"), fontsize=12)
    fig.tight_layout()
    return fig


def main(argv):
    parser = argparse.ArgumentParser(
        description="RD curves, per-frame error, stage times and bitstream breakdown of "
                    "famcbench results files, per sequence.")
    parser.add_argument("results", nargs="+", metavar="[NAME=]RESULTS.json",
                        help="results JSON file(s) of famcbench sweep; several are runs side "
                             "by side, their curves NAME/label (a plain path is named by its "
                             "file stem)")
    parser.add_argument("-o", "--output", required=True, help="output folder (created)")
    parser.add_argument("--formats", default="png",
                        help="comma list of image formats, e.g. png,svg (default png)")
    parser.add_argument("--per-frame", action="append", metavar="LABEL=POINT",
                        help="point of LABEL for the per-frame plot: its descriptor or its "
                             "swept value; repeatable (default: each label's point nearest "
                             "its median rate)")
    args = parser.parse_args(argv)
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    try:
        require(formats, "--formats: empty")
        for fmt in formats:
            require(fmt in ("png", "svg", "pdf"), "--formats: unknown format %s (png, svg, pdf)"
                    % fmt)
        sequences, points, labels, failed = load(parse_inputs(args.results))
        chosen = parse_per_frame(args.per_frame)
        for label in chosen:
            require(label in labels, "--per-frame %s: no such label (labels: %s)"
                    % (label, ", ".join(labels)))
        require(points, "%s: no points to plot" % ", ".join(args.results))
        os.makedirs(args.output, exist_ok=True)
        styles = style(points, labels)
        written = []
        notes = failed_note_lines(failed)
        for seq, facts in sequences.items():
            by_label = {l: [p for p in points if p["sequence"] == seq and p["label"] == l]
                        for l in labels}
            by_label = {l: pts for l, pts in by_label.items() if pts}
            if not by_label:
                continue
            stem = file_stem(seq)
            kbps, bpvf, kbps_axis, bpvf_axis, reason = rate_basis(by_label)
            if reason:
                notes.append("%s: every curve against the rate with frame 0 (%s, %s): %s"
                             % (seq, kbps, bpvf, reason))
            lost = [f for f in failed if f["sequence"] == seq]
            fig = rd_plot(seq, facts, by_label, styles, kbps, "da_vertex",
                          "Da (vertex): mean per-frame RMSE / diag0", kbps_axis, "Da vs rate", lost)
            save(fig, args.output, stem + "_rd_da_vertex", formats, written)
            fig = rd_plot(seq, facts, by_label, styles, bpvf, "kg", "KG error (%)", bpvf_axis,
                          "KG vs rate", lost)
            save(fig, args.output, stem + "_rd_kg", formats, written)
            fig = rd_plot(seq, facts, by_label, styles, kbps, "da_surface",
                          "Da (surface): RMS surface distance / diag0", kbps_axis,
                          "surface Da vs rate", lost)
            if fig is not None:
                save(fig, args.output, stem + "_rd_da_surface", formats, written)
            picks = pick_per_frame(seq, by_label, chosen, kbps)
            fig = per_frame_plot(seq, facts, picks, styles, kbps)
            if fig is not None:
                save(fig, args.output, stem + "_per_frame", formats, written)
            representative = {l: nearest_median_rate(pts, kbps) for l, pts in by_label.items()}
            save(stages_plot(seq, facts, by_label, representative, styles), args.output,
                 stem + "_stages", formats, written)
            save(chunks_plot(seq, facts, by_label, styles, kbps, representative), args.output,
                 stem + "_chunks", formats, written)
        legend = os.path.join(args.output, "legend.md")
        with open(legend, "w") as f:
            f.write(legend_markdown(sequences, points, labels) + "\n")
        written.append(legend)
    except BadInput as e:
        print("plot_rd.py: error: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("plot_rd.py: error: %s: %s" % (e.filename or args.output, e.strerror),
              file=sys.stderr)
        return 2
    for line in notes:
        print("plot_rd.py: note: " + line, file=sys.stderr)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
