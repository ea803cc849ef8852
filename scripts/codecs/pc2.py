"""PC2 point caches for the example external codecs (docs/external_codecs.md).

Layout (little-endian, as codec/io/pc2.h): "POINTCACHE2\\0", int32 version 1,
int32 points P, float32 start frame, float32 sample rate, int32 samples S,
then S x P x 3 float32. Only the standard library: these codecs run under any
python3.
"""
import struct
import sys

MAGIC = b"POINTCACHE2\0"
HEADER = struct.Struct("<12siiffi")


def fail(message):
    print(f"{sys.argv[0]}: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_pc2(path):
    """Returns (frames, vertices, flat list of F*V*3 floats)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < HEADER.size:
        fail(f"{path}: {len(data)} bytes, shorter than a PC2 header")
    magic, version, points, _start, _rate, samples = HEADER.unpack_from(data)
    if magic != MAGIC or version != 1 or points <= 0 or samples <= 0:
        fail(f"{path}: not a version-1 PC2 file")
    if len(data) != HEADER.size + 12 * points * samples:
        fail(f"{path}: {len(data)} bytes, but the header declares {samples} x {points} points")
    values = struct.unpack_from(f"<{3 * points * samples}f", data, HEADER.size)
    return samples, points, values


def write_pc2(path, frames, vertices, values):
    with open(path, "wb") as f:
        f.write(HEADER.pack(MAGIC, 1, vertices, 0.0, 1.0, frames))
        f.write(struct.pack(f"<{3 * frames * vertices}f", *values))


def codec_main(encode, decode, setting):
    """The command line both example codecs share:
    NAME encode INPUT.pc2 STREAM SETTING | NAME decode STREAM OUTPUT.pc2
    (SETTING a whole number: the codec's quantization bits)."""
    args = sys.argv[1:]
    if len(args) == 4 and args[0] == "encode":
        try:
            value = int(args[3])
        except ValueError:
            fail(f"{setting} must be a whole number, not '{args[3]}'")
        encode(args[1], args[2], value)
    elif len(args) == 3 and args[0] == "decode":
        decode(args[1], args[2])
    else:
        name = sys.argv[0].rsplit("/", 1)[-1]
        fail(f"usage: {name} encode INPUT.pc2 STREAM {setting.upper()} | decode STREAM OUTPUT.pc2")
