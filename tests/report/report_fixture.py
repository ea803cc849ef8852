"""Shared set-up of the report tests: a small animation written as an OBJ
sequence (a waving, twisting grid), a sweep config over it, and helpers to
run famcbench. Only the standard library: the tests run under
/usr/bin/python3 with Debian's python3-selenium for the browser test.
"""
import json
import math
import os
import struct
import subprocess

GRID = 16          # GRID x GRID vertices
FRAMES = 32
FPS = 25


def wave_positions():
    """FRAMES x (GRID*GRID) x 3 positions: a plane that waves and twists."""
    frames = []
    for f in range(FRAMES):
        t = f / FRAMES
        frame = []
        for j in range(GRID):
            for i in range(GRID):
                x = i / (GRID - 1) - 0.5
                y = j / (GRID - 1) - 0.5
                a = 0.6 * t * y
                z = 0.12 * math.sin(2 * math.pi * (x + t)) * math.cos(math.pi * y)
                frame.append((x * math.cos(a) - z * math.sin(a), y, x * math.sin(a) + z * math.cos(a) + 0.3 * t))
        frames.append(frame)
    return frames


def wave_triangles():
    tris = []
    for j in range(GRID - 1):
        for i in range(GRID - 1):
            v = j * GRID + i
            tris.append((v, v + 1, v + GRID))
            tris.append((v + 1, v + GRID + 1, v + GRID))
    return tris


def write_obj_sequence(folder):
    """Writes frame_0001.obj ... and returns the positions as written (repr
    round-trips, so the files hold these doubles exactly)."""
    os.makedirs(folder, exist_ok=True)
    frames = wave_positions()
    tris = wave_triangles()
    for f, frame in enumerate(frames):
        with open(os.path.join(folder, "frame_%04d.obj" % (f + 1)), "w") as out:
            for x, y, z in frame:
                out.write("v %r %r %r\n" % (x, y, z))
            for a, b, c in tris:
                out.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))
    return frames


def config(sequence_folder, name="report-test"):
    return {
        "name": name,
        "description": "famcbench report tests: a small synthetic animation",
        "fps": FPS,
        "threads": 1,
        "repetitions": 1,
        "metrics": {"surface": False},
        "anchor": "lift",
        "sequences": [{"name": "wave", "path": sequence_folder}],
        "coders": [
            {"coder": "none"},
            {"coder": "lift", "ladder": {"qCoord": [4, 6, 8]}},
            {"coder": "dct", "ladder": {"qDCT": [4, 6, 8]}},
            {"coder": "pca", "ladder": {"target_kbps": [20, 40, 80]}},
            {"coder": "quant-zstd", "ladder": {"q": [6, 8, 10]}},
        ],
    }


def run(args, check=True):
    """Runs a command; returns the CompletedProcess (text)."""
    p = subprocess.run(args, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("%s exited %d\nstdout: %s\nstderr: %s" % (args, p.returncode, p.stdout, p.stderr))
    return p


def read_pc2(path):
    """The frames of a PC2 file as lists of (x, y, z)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:12] == b"POINTCACHE2\0", path
    _version, points, _start, _rate, samples = struct.unpack_from("<iiffi", data, 12)
    values = struct.unpack_from("<%df" % (points * samples * 3), data, 32)
    return [[tuple(values[(s * points + v) * 3:(s * points + v) * 3 + 3]) for v in range(points)] for s in range(samples)]


def make_results(cli, work):
    """The sequence, config and results file of the tests under `work`:
    (frames, config_path, results_path, results JSON)."""
    seq = os.path.join(work, "wave")
    frames = write_obj_sequence(seq)
    cfg = os.path.join(work, "config.json")
    with open(cfg, "w") as f:
        json.dump(config(seq), f, indent=1)
    results = os.path.join(work, "results.json")
    run([cli, "sweep", cfg, "-o", results, "--jobs", "2", "-q"])
    with open(results) as f:
        return frames, cfg, results, json.load(f)


def decode_point(cli, work, point, name):
    """The frames `famcbench decode` gives for the stream `famcbench encode`
    writes with `point`'s coder and parameters (from the results file), and
    the stream's size in bytes."""
    stream = os.path.join(work, name + ".famc")
    sets = []
    for key, value in point["params"].items():
        sets += ["--set", "%s=%s" % (key, value)]
    run([cli, "encode", os.path.join(work, "wave"), "-o", stream, "--coder", point["coder"], "--fps", str(FPS)] + sets)
    pc2 = os.path.join(work, name + ".pc2")
    run([cli, "decode", stream, "-o", pc2])
    return read_pc2(pc2), os.path.getsize(stream)
