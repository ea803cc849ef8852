#!/usr/bin/python3
"""Writes results_small.json, the hand-made results fixture of the compare /
check / plot_rd.py tests (schema "famcbench-results" v1, /work/shared schema of
bench/runner/results.h). It is NOT produced by the runner: its curves are
built from formulas so the tests know the answers:

  lift  the anchor; 5 points (qCoord 4..8), error ~ 2^-q
  dct   lift's points with every non-frame-0 byte count x 0.9 and the same
        errors: BD-rate -10 % on every metric and rate axis but bytes
  pca   errors 1000x smaller than lift's: quality ranges disjoint (no overlap)
  none  one point (BD-rate needs 2)

Sequence "chicken40" has da_surface null (not computed). Re-run after
editing: /usr/bin/python3 make_fixtures.py (from this folder).
"""
import hashlib
import json
import math
import os

FPS = 25.0
CHUNKS = ["header", "frame0", "global_motion", "partition", "affine", "weights", "residual"]
STAGES = ["frame0", "global_motion", "segmentation", "affine", "weights", "prediction", "residual"]


def rate_figures(chunks, v, f):
    total = sum(chunks.values())
    b0 = chunks["frame0"]
    rest = total - b0
    return {
        "bytes": total, "bytes_frame0": b0, "bytes_by_chunk": chunks,
        "bpvf": 8.0 * rest / (v * f), "kbps": 8.0 * rest * FPS / (1024.0 * f),
        "kbps_1000": 8.0 * rest * FPS / (1000.0 * f),
        "bpvf_with_frame0": 8.0 * total / (v * f),
        "kbps_with_frame0": 8.0 * total * FPS / (1024.0 * f),
        "kbps_1000_with_frame0": 8.0 * total * FPS / (1000.0 * f), "fps": FPS,
    }


def distortion(da, seq, f, surface):
    diag0 = seq["diag0"]
    rmse = da * diag0
    per_frame = [round(rmse * (0.6 + 0.8 * (i / (f - 1)) + 0.15 * math.sin(i / 3.0)), 9)
                 for i in range(f)]
    per_frame[0] = round(rmse * 0.05, 9)  # frame 0 is sent almost losslessly
    return {
        "kg": da * seq["kg_scale"], "kg_vertex_mean": da * seq["kg_scale"] / 6.2,
        "kg_denominator": seq["kg_den"], "kg_vertex_mean_denominator": seq["kg_den"] * 6.2,
        "rmse": rmse, "rmse_rel": da * 1.02, "da_vertex": da,
        "da_surface": da * 0.55 if surface else None, "max_err": rmse * 4.1, "diag0": diag0,
        "per_frame_rmse": per_frame,
        "per_frame_surface_rms": [round(x * 0.55, 9) for x in per_frame] if surface else [],
    }


def stat(x):
    return {"median": x, "min": round(x * 0.97, 6), "max": round(x * 1.05, 6)}


def point(seq, label, coder, params, swept, chunks, da, enc_stages, dec):
    desc = coder + (":" + ",".join("%s=%g" % kv for kv in params.items()) if params else "")
    stages = {name: stat(s) for name, s in zip(STAGES, enc_stages)}
    enc = round(sum(enc_stages), 6)
    return {
        "sequence": seq["name"], "label": label, "coder": coder, "descriptor": desc,
        "params": params, "swept": {"key": swept, "value": params[swept]} if swept else None,
        "rate": rate_figures(chunks, seq["V"], seq["F"]),
        "distortion": distortion(da, seq, seq["F"], seq["surface"]),
        "timings": {"repetitions": 1, "encode_seconds": stat(enc), "decode_seconds": stat(dec),
                    "metrics_seconds": stat(round(0.01 * seq["F"] / 10, 6)), "stages": stages},
        "peak_rss_bytes": 48 * 1024 * 1024 + 4096 * seq["F"],
    }


def main():
    seqs = [
        {"name": "cow100", "data": "cow", "frames": [0, 100], "V": 2904, "F": 100, "T": 5804,
         "diag0": 0.9131, "kg_scale": 310.0, "kg_den": 41.7, "surface": True, "scale": 1.0},
        {"name": "chicken40", "data": "chicken", "frames": [0, 40], "V": 3030, "F": 40,
         "T": 5664, "diag0": 62.78, "kg_scale": 95.0, "kg_den": 730.1, "surface": False,
         "scale": 0.7},
    ]
    points = []
    for seq in seqs:
        v, f, k = seq["V"], seq["F"], seq["scale"]
        frame0 = 12 * v + 12 * seq["T"] + 40
        for label, coder, rate_factor, err_factor in [("lift", "lift", 1.0, 1.0),
                                                      ("dct", "dct", 0.9, 1.0),
                                                      ("pca", "lift", 1.3, 1e-3)]:
            for q in range(4, 9):
                # Multiples of 10 bytes, so dct's 0.9x is exact in integers.
                base = {"header": 60, "global_motion": 120, "partition": int(round(k * 300)) * 10,
                        "affine": int(round(k * 90 * q)) * 10, "weights": int(round(k * 40)) * 10,
                        "residual": int(round(k * f * 0.9 * 2 ** (0.55 * q))) * 10}
                chunks = {"header": 0, "frame0": frame0}
                for c in CHUNKS:
                    if c != "frame0":
                        chunks[c] = int(round(base[c] * rate_factor))
                chunks = {c: chunks[c] for c in CHUNKS}
                da = err_factor * 0.011 * 2.0 ** (-q) * (1 + 0.02 * k)
                params = {"qCoord": q, "qAT": 12} if label != "pca" else {"qCoord": q, "qAT": 14}
                enc_stages = [round(x * f / 100, 6) for x in
                              (0.004, 0.002, 0.31, 0.05, 0.12, 0.03, 0.02 + 0.004 * q)]
                points.append(point(seq, label, coder, params, "qCoord", chunks, da, enc_stages,
                                    round(0.09 * f / 100, 6)))
        none_chunks = {c: 0 for c in CHUNKS}
        none_chunks.update({"header": 60, "frame0": frame0, "residual": 12 * v * (f - 1)})
        points.append(point(seq, "none", "none", {}, None, none_chunks, 2.1e-8, [0.0] * 7,
                            round(0.002 * f / 100, 6)))
    config = {
        "name": "fixture", "description": "hand-made test fixture (make_fixtures.py)",
        "fps": FPS, "threads": 2, "repetitions": 1, "anchor": "lift",
        "sequences": [{"name": s["name"], "data": s["data"], "frames": s["frames"]} for s in seqs],
        "coders": [{"coder": "lift", "label": "lift", "params": {"qAT": 12},
                    "ladder": {"qCoord": [4, 5, 6, 7, 8]}},
                   {"coder": "dct", "label": "dct", "params": {"qAT": 12},
                    "ladder": {"qCoord": [4, 5, 6, 7, 8]}},
                   {"coder": "lift", "label": "pca", "params": {"qAT": 14},
                    "ladder": {"qCoord": [4, 5, 6, 7, 8]}},
                   {"coder": "none"}],
    }
    sequences = []
    for s in seqs:
        sequences.append({
            "name": s["name"], "data": s["data"], "frames": s["frames"],
            "input_sha256": hashlib.sha256(s["name"].encode()).hexdigest(),
            "source": "data/" + s["data"], "format": "obj", "num_vertices": s["V"],
            "num_frames": s["F"], "num_triangles": s["T"], "fps": FPS,
            "bbox_frame0": {"min": [0, 0, 0], "max": [s["diag0"] / 3 ** 0.5] * 3},
            "bbox_all_frames": {"min": [0, 0, 0], "max": [s["diag0"]] * 3}, "diag0": s["diag0"]})
    results = {
        "schema": {"name": "famcbench-results", "version": 1},
        "provenance": {"git_commit": "0" * 40, "git_dirty": False, "compiler": "GCC 12.2.0",
                       "flags": "-O2", "build_type": "Release", "threads": 2,
                       "date": "2026-12-13T18:00:00Z", "config_path": "configs/fixture.json",
                       "config_sha256": "ab" * 32, "shard": "1/1"},
        "config": config, "sequences": sequences, "points": points,
    }
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "results_small.json"), "w") as out:
        json.dump(results, out, indent=1)
        out.write("\n")


if __name__ == "__main__":
    main()
