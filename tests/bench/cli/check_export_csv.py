#!/usr/bin/python3
"""Reads the CSV of `famcbench export --csv` with csv.DictReader and with
pandas, unchanged (no options), and checks it against the results file it
came from: one row per point in file order, the identity, parameter, swept,
rate, distortion, timing and memory cells equal to the JSON's values.

Usage: check_export_csv.py POINTS.csv RESULTS.json
Exit status: 0 when every check holds, 1 with the failed checks on stderr.
"""
import csv
import json
import math
import sys

import pandas


def scalars(obj, prefix):
    """Every scalar under obj, by its '.'-joined path (what the CSV names)."""
    if isinstance(obj, dict):
        for key, value in obj.items():
            yield from scalars(value, prefix + "." + key if prefix else key)
    elif not isinstance(obj, list):
        yield prefix, obj


def expected_cells(point):
    cells = {}
    for key in ("sequence", "label", "coder", "descriptor"):
        cells[key] = point[key]
    for key, value in point["params"].items():
        cells["param." + key] = value
    swept = point.get("swept")
    cells["swept.key"] = swept["key"] if swept else None
    cells["swept.value"] = swept["value"] if swept else None
    for key, value in point.items():
        if key in cells or key in ("params", "swept"):
            continue
        cells.update(scalars(value, key))
    return cells


def same(text_or_value, expected):
    """A DictReader cell (text) against the JSON value."""
    if expected is None:
        return text_or_value == ""
    if isinstance(expected, bool):
        return text_or_value == ("true" if expected else "false")
    if isinstance(expected, int):
        return text_or_value == str(expected)
    if isinstance(expected, float):
        return float(text_or_value) == expected
    return text_or_value == expected


def same_pandas(value, expected, exact):
    """A pandas cell against the JSON value. pandas' default float parser may
    be a few units in the last place off the shortest round-trip text;
    float_precision="round_trip" reads it exactly."""
    if expected is None:
        return isinstance(value, float) and math.isnan(value)
    if isinstance(expected, (int, float)) and not isinstance(expected, bool):
        if exact or isinstance(expected, int):
            return float(value) == float(expected)
        return math.isclose(float(value), expected, rel_tol=1e-15, abs_tol=0.0)
    return value == expected


def main(csv_path, results_path):
    with open(results_path) as f:
        points = json.load(f)["points"]
    failures = []

    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) != len(points):
        failures.append("DictReader: %d rows for %d points" % (len(rows), len(points)))
    for i, (row, point) in enumerate(zip(rows, points)):
        for column, value in expected_cells(point).items():
            if column not in row:
                failures.append("DictReader: row %d: no column %s" % (i, column))
            elif not same(row[column], value):
                failures.append("DictReader: row %d: %s = %r, expected %r" % (i, column, row[column], value))

    frame = pandas.read_csv(csv_path)
    exact = pandas.read_csv(csv_path, float_precision="round_trip")
    for name, table, is_exact in (("pandas", frame, False), ("pandas round_trip", exact, True)):
        if table.shape[0] != len(points):
            failures.append("%s: %d rows for %d points" % (name, table.shape[0], len(points)))
        if rows and list(table.columns) != list(rows[0].keys()):
            failures.append("%s: the columns differ from DictReader's" % name)
        for i, point in enumerate(points[:table.shape[0]]):
            for column, value in expected_cells(point).items():
                if column in table.columns and not same_pandas(table.at[i, column], value, is_exact):
                    failures.append("%s: row %d: %s = %r, expected %r"
                                    % (name, i, column, table.at[i, column], value))
    # Integer figures read as integers (a column without gaps).
    for column in ("rate.bytes", "rate.bytes_by_chunk.residual", "peak_rss_bytes", "timings.repetitions"):
        if column in frame.columns and str(frame[column].dtype) != "int64":
            failures.append("pandas: %s has dtype %s, expected int64" % (column, frame[column].dtype))

    for line in failures[:40]:
        print(line, file=sys.stderr)
    if failures:
        print("%d check(s) failed" % len(failures), file=sys.stderr)
        return 1
    print("%d rows x %d columns: DictReader and pandas agree with %s"
          % (frame.shape[0], frame.shape[1], results_path))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
