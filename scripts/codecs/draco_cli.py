#!/usr/bin/env python3
"""An external codec around Debian's draco_encoder / draco_decoder tools
(package `draco`): every frame a Draco point cloud, one tool run per frame.

  draco_cli.py encode INPUT.pc2 STREAM QP   (sweep: encode='python3 scripts/codecs/draco_cli.py encode {input} {stream} {qp}')
  draco_cli.py decode STREAM OUTPUT.pc2     (decode='python3 scripts/codecs/draco_cli.py decode {stream} {output}')

The stream: b"DRCX", uint32 frames, uint32 vertices, then per frame a uint32
length and the .drc file draco_encoder wrote. `-point_cloud -cl 0` (speed 10)
selects Draco's sequential point-cloud method, the one that keeps the point
order (any other level reorders the points with a kd-tree, and the decoder
could not put them back). The encoder prints `famcbench: frame0_bytes=N`: the
stream header and frame 0's record.
"""
import os
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pc2 import codec_main, fail, read_pc2, write_pc2  # noqa: E402

MAGIC = b"DRCX"


def run(args):
    done = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if done.returncode != 0:
        fail(f"{' '.join(args)} exited with status {done.returncode}: {done.stderr.decode(errors='replace').strip()}")


def write_ply(path, points):
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\n")
        f.write(f"element vertex {len(points) // 3}\n".encode())
        f.write(b"property float x\nproperty float y\nproperty float z\nend_header\n")
        f.write(struct.pack(f"<{len(points)}f", *points))


def read_ply(path, vertices):
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if end < 0:
        fail(f"{path}: draco_decoder wrote no PLY header")
    header = data[:end].decode(errors="replace").split("\n")
    expected = ["format binary_little_endian 1.0", f"element vertex {vertices}",
                "property float x", "property float y", "property float z"]
    if [line for line in header[1:] if line] != expected:
        fail(f"{path}: unexpected PLY header from draco_decoder: {header}")
    body = data[end + len(b"end_header\n"):]
    if len(body) != 12 * vertices:
        fail(f"{path}: {len(body)} bytes of points, expected {12 * vertices}")
    return struct.unpack(f"<{3 * vertices}f", body)


def encode(input_path, stream_path, qp):
    frames, vertices, values = read_pc2(input_path)
    out = bytearray(MAGIC + struct.pack("<II", frames, vertices))
    frame0_bytes = 0
    with tempfile.TemporaryDirectory() as tmp:
        for f in range(frames):
            ply, drc = os.path.join(tmp, "f.ply"), os.path.join(tmp, "f.drc")
            write_ply(ply, values[3 * vertices * f:3 * vertices * (f + 1)])
            run(["draco_encoder", "-point_cloud", "-i", ply, "-o", drc, "-qp", str(qp), "-cl", "0"])
            with open(drc, "rb") as d:
                blob = d.read()
            out += struct.pack("<I", len(blob)) + blob
            if f == 0:
                frame0_bytes = len(out)
    with open(stream_path, "wb") as s:
        s.write(out)
    print(f"famcbench: frame0_bytes={frame0_bytes}")


def decode(stream_path, output_path):
    with open(stream_path, "rb") as s:
        data = s.read()
    if len(data) < 12 or data[:4] != MAGIC:
        fail(f"{stream_path}: not a draco_cli stream")
    frames, vertices = struct.unpack_from("<II", data, 4)
    pos, values = 12, []
    with tempfile.TemporaryDirectory() as tmp:
        for f in range(frames):
            if pos + 4 > len(data):
                fail(f"{stream_path}: truncated at frame {f}")
            (length,) = struct.unpack_from("<I", data, pos)
            if pos + 4 + length > len(data):
                fail(f"{stream_path}: frame {f} runs past the end")
            drc, ply = os.path.join(tmp, "f.drc"), os.path.join(tmp, "f.ply")
            with open(drc, "wb") as d:
                d.write(data[pos + 4:pos + 4 + length])
            pos += 4 + length
            run(["draco_decoder", "-i", drc, "-o", ply])
            values.extend(read_ply(ply, vertices))
    if pos != len(data):
        fail(f"{stream_path}: {len(data) - pos} bytes after the last frame")
    write_pc2(output_path, frames, vertices, values)


if __name__ == "__main__":
    codec_main(encode, decode, "qp")
