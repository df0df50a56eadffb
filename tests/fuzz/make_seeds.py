#!/usr/bin/env python3
"""Writes the hand-made seed inputs in tests/fuzz/seeds/ (committed; rerun only to change them).

Each seed is a small valid file of its format that reaches a part of the parser the bundled test files do not:
binary and ASCII variants, lists of other index types, comments, options, headers with palettes. The fuzz tests
also seed from tests/data (tetrahedron.off, tetra.md2, SimpleSkin.gltf, the truncated files in bad/).
"""
import base64, json, os, struct, zlib

here = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    folder = os.path.join(here, "seeds", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


square = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1)]
pyramid = [(0, 1, 2, 3), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]

# OFF: with colours and a comment, and a NOFF with normals.
put("off", "pyramid.off", "OFF\n# a pyramid\n5 5 0\n" + "".join("%g %g %g\n" % v for v in square) +
    "".join("%d %s 255 0 0\n" % (len(f), " ".join(map(str, f))) for f in pyramid))
put("off", "noff.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n")

# PLY: ASCII with a uchar/int list, binary little- and big-endian with other list types and an extra element.
def ply_header(fmt, count_type="uchar", index_type="int", extra=""):
    return ("ply\nformat %s 1.0\ncomment seed\nelement vertex 5\nproperty float x\nproperty float y\n"
            "property float z\n%selement face 5\nproperty list %s %s vertex_indices\nend_header\n"
            % (fmt, extra, count_type, index_type))
put("ply", "ascii.ply", ply_header("ascii") + "".join("%g %g %g\n" % v for v in square) +
    "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in pyramid))
for order, tag in (("<", "binary_little_endian"), (">", "binary_big_endian")):
    body = b"".join(struct.pack(order + "fffB", *v, 7) for v in square)
    body += b"".join(struct.pack(order + "B" + "H" * len(f), len(f), *f) for f in pyramid)
    put("ply", tag + ".ply", ply_header(tag, "uchar", "ushort", "property uchar flags\n").encode() + body)

# STL: ASCII and binary, the pyramid's triangles.
tris = [(0, 1, 2), (0, 2, 3), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
put("stl", "ascii.stl", "solid seed\n" + "".join(
    "facet normal 0 0 1\nouter loop\n" + "".join("vertex %g %g %g\n" % square[i] for i in t) + "endloop\nendfacet\n"
    for t in tris) + "endsolid seed\n")
put("stl", "binary.stl", b"binary seed".ljust(80, b" ") + struct.pack("<I", len(tris)) + b"".join(
    struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *square[i]) for i in t) + b"\0\0" for t in tris))

# OBJ: texture coordinates, normals, negative indices, groups, materials, a quad and a polygon.
put("obj", "pyramid.obj", "# seed\nmtllib pyramid.mtl\no pyramid\n" + "".join("v %g %g %g\n" % v for v in square) +
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\ng base\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\ng sides\n"
    "usemtl blue\nf 1//1 2//1 5//1\nf -4 -3 -1\nf 3/3 4/4 5/1\ns off\nf 4 1 5\n")
put("mtl", "pyramid.mtl", "# seed\nnewmtl red\nKd 1 0 0\nKs 0.5\nNs 20\nd 0.9\nmap_Kd -s 1 1 1 -clamp on red.png\n"
    "newmtl blue\nKa 0 0 0.2\nKd 0 0 1\nTr 0.1\nillum 2\n")

# Images, each after the byte that picks its decoder in fuzz_image.cpp (0 PCX, 1 BMP, 2 stb).
def png(w, h, rgba):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    raw = b"".join(b"\0" + rgba[y * w * 4:(y + 1) * w * 4] for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
put("image", "png", b"\x02" + png(2, 2, bytes(range(16))))
put("image", "tga", b"\x02" + struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 2, 2, 24, 0) + bytes(range(12)))
bmp_pixels = b"".join(bytes(range(y * 6, y * 6 + 6)) + b"\0\0" for y in range(2))  # rows padded to 4 bytes
put("image", "bmp", b"\x01" + b"BM" + struct.pack("<IHHI", 54 + len(bmp_pixels), 0, 0, 54) +
    struct.pack("<IiiHHIIiiII", 40, 2, 2, 1, 24, 0, len(bmp_pixels), 2835, 2835, 0, 0) + bmp_pixels)
pcx = struct.pack("<BBBBHHHHHH", 10, 5, 1, 8, 0, 0, 3, 1, 72, 72) + bytes(48) + struct.pack("<BBHHHH", 0, 1, 4, 1, 0, 0)
pcx = pcx.ljust(128, b"\0") + bytes([0xC2, 7, 1, 2]) + bytes([0xC4, 9])  # runs and literals, 2 rows of 4
put("image", "pcx", b"\x00" + pcx + b"\x0c" + bytes(i % 256 for i in range(768)))

# GLB: SimpleSkin.gltf (tests/data/gltf) with its data-URI buffer moved into the binary chunk.
with open(os.path.join(here, "..", "data", "gltf", "SimpleSkin.gltf")) as f:
    gltf = json.load(f)
blob = b""
for buffer in gltf["buffers"]:
    blob += base64.b64decode(buffer.pop("uri").split(",", 1)[1])
gltf["buffers"] = [{"byteLength": len(blob)}]
text = json.dumps(gltf, separators=(",", ":")).encode()
text += b" " * (-len(text) % 4)
blob += b"\0" * (-len(blob) % 4)
chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
put("gltf", "simpleskin.glb", struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks)
