#!/usr/bin/env python3
"""A small script codec of famcbench's own, for external-codec tests and as a
template (docs/external_codecs.md): positions on a uniform q-bit grid over
the sequence's bounding box, each vertex's frame-to-frame differences, zlib
(level 9) over everything. It does not say how many bytes frame 0 takes, so
its rate without frame 0 is unknown.

  delta_zlib.py encode INPUT.pc2 STREAM Q
  delta_zlib.py decode STREAM OUTPUT.pc2
"""
import os
import struct
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pc2 import codec_main, fail, read_pc2, write_pc2  # noqa: E402

MAGIC = b"DZL1"


def encode(input_path, stream_path, q):
    if not 1 <= q <= 24:
        fail(f"q = {q} must be in [1, 24] bits")
    frames, vertices, values = read_pc2(input_path)
    lo = [min(values[a::3]) for a in range(3)]
    hi = [max(values[a::3]) for a in range(3)]
    levels = (1 << q) - 1
    step = [(hi[a] - lo[a]) / levels if hi[a] > lo[a] else 1.0 for a in range(3)]
    grid = [round((v - lo[i % 3]) / step[i % 3]) for i, v in enumerate(values)]
    n = 3 * vertices
    deltas = grid[:n] + [grid[i] - grid[i - n] for i in range(n, len(grid))]
    header = MAGIC + struct.pack("<IIB", frames, vertices, q) + struct.pack("<6d", *lo, *step)
    body = zlib.compress(struct.pack(f"<{len(deltas)}i", *deltas), 9)
    with open(stream_path, "wb") as s:
        s.write(header + body)


def decode(stream_path, output_path):
    with open(stream_path, "rb") as s:
        data = s.read()
    head = 4 + struct.calcsize("<IIB") + 48
    if len(data) < head or data[:4] != MAGIC:
        fail(f"{stream_path}: not a delta_zlib stream")
    frames, vertices, _q = struct.unpack_from("<IIB", data, 4)
    lo_step = struct.unpack_from("<6d", data, head - 48)
    lo, step = lo_step[:3], lo_step[3:]
    try:
        raw = zlib.decompress(data[head:])
    except zlib.error as e:
        fail(f"{stream_path}: {e}")
    count = 3 * frames * vertices
    if len(raw) != 4 * count:
        fail(f"{stream_path}: {len(raw)} bytes of differences, expected {4 * count}")
    deltas = struct.unpack(f"<{count}i", raw)
    n = 3 * vertices
    grid = list(deltas[:n])
    for i in range(n, count):
        grid.append(grid[i - n] + deltas[i])
    write_pc2(output_path, frames, vertices, [lo[i % 3] + g * step[i % 3] for i, g in enumerate(grid)])


if __name__ == "__main__":
    codec_main(encode, decode, "q")
