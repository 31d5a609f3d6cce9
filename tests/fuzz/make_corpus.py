#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets into corpus/<target>/: small valid files of every
form each reader accepts (the fuzzer mutates from there). Deterministic; rerun after a change.
corpus/<target>/regression_* are inputs that once crashed a target: not generated, keep them."""
import gzip
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


VERTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1.25)]
FACES = [(0, 1, 2, 3), (0, 1, 4)]

ASCII_PLY = (
    "ply\nformat ascii 1.0\ncomment a quad and a triangle\n"
    "element vertex 5\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
    "element face 2\nproperty list uchar int vertex_indices\n"
    "element edge 1\nproperty int vertex1\nproperty list uchar float weights\n"
    "end_header\n"
    + "".join(f"{x} {y} {z} 7\n" for x, y, z in VERTS)
    + "".join(f"{len(f)} {' '.join(map(str, f))}\n" for f in FACES)
    + "3 2 0.5 0.25\n"
)


def binary_ply(order, xyz_type="d", index_type="I", index_name="uint"):
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    type_name = {"d": "double", "f": "float", "h": "short"}[xyz_type]
    head = (
        f"ply\nformat {fmt} 1.0\nelement vertex 5\n"
        f"property {type_name} x\nproperty short s\nproperty {type_name} y\nproperty list uchar float extra\n"
        f"property {type_name} z\nelement face 2\nproperty list uchar {index_name} vertex_index\n"
        "property float quality\nend_header\n"
    ).encode()
    body = b""
    for x, y, z in VERTS:
        body += struct.pack(order + xyz_type, x if xyz_type != "h" else int(x))
        body += struct.pack(order + "h", -3)
        body += struct.pack(order + xyz_type, y if xyz_type != "h" else int(y))
        body += struct.pack(order + "Bff", 2, 1.5, 2.5)
        body += struct.pack(order + xyz_type, z if xyz_type != "h" else int(z))
    for f in FACES:
        body += struct.pack(order + "B", len(f)) + b"".join(struct.pack(order + index_type, i) for i in f)
        body += struct.pack(order + "f", 0.5)
    return head + body


put("fuzz_ply", "ascii.ply", ASCII_PLY)
put("fuzz_ply", "ascii_crlf.ply", ASCII_PLY.replace("\n", "\r\n"))
put("fuzz_ply", "triangle.ply",
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
    "element face 1\nproperty list uint8 uint32 vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 -1e-3\n3 0 1 2\n")
put("fuzz_ply", "binary_le.ply", binary_ply("<"))
put("fuzz_ply", "binary_be.ply", binary_ply(">", "f", "i", "int"))
put("fuzz_ply", "binary_short.ply", binary_ply("<", "h", "H", "ushort"))

OBJ = (
    "# a quad and a triangle\nmtllib none.mtl\no thing\n"
    + "".join(f"v {x} {y} {z}\n" for x, y, z in VERTS)
    + "vt 0 0\nvt 1 0.5\nvn 0 0 1\ng quad\nusemtl red\ns 1\nf 1/1/1 2/2/1 3/1/1 4/2/1\n"
    "g tri\ns off\nf -5//1 -4//1 -1//1\nl 1 2\n"
)
put("fuzz_obj", "quad_and_triangle.obj", OBJ)
put("fuzz_obj", "crlf.obj", OBJ.replace("\n", "\r\n"))
put("fuzz_obj", "pentagon.obj",
    "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nv 0 0 1 1\nf 1 2 3 4 5\nf 1/1 2/1 6/1\n"
    "v 1e-3 2e+2 -3.5e-1\nf 7 1 2 \\\n")

put("fuzz_gzip", "ascii_ply.gz", gzip.compress(ASCII_PLY.encode(), mtime=0))
put("fuzz_gzip", "obj.gz", gzip.compress(OBJ.encode(), mtime=0))
put("fuzz_gzip", "two_members.gz", gzip.compress(b"ply\n", mtime=0) + gzip.compress(b"format ascii 1.0\n", mtime=0))
put("fuzz_gzip", "empty_member.gz", gzip.compress(b"", mtime=0))
put("fuzz_gzip", "stored.gz", gzip.compress(OBJ.encode(), compresslevel=0, mtime=0))


# Named .batch, not .rays: the repository ignores *.rays (recorded batches).
# Version 2 (rays/batch_file.h): the 64-byte header with RecordParams; version 1: 48 bytes without.
def batch(kind, rays, scene_hash=0x1234ABCD5678EF90, view=0, resolution=2, version=2, params=(3, 0, 0.0, 7)):
    payload = b"".join(struct.pack("<8f", *r) for r in rays)
    head = struct.pack("<8sIIQQII", b"LSBRAYS\0", version, kind, len(rays), scene_hash, view, resolution)
    if version == 2:
        head += struct.pack("<IIfI", *params)
    head += struct.pack("<I", zlib.crc32(payload))
    return head + struct.pack("<I", zlib.crc32(head)) + payload


INF = float("inf")
RAYS = [
    (0, 0, 5, 0, 0, 0, -1, INF),
    (0.25, 0.5, 5, 0.001, 0.1, 0, -1, 10),
    (-1, -1, -1, 0, 1, 1, 1, INF),
    (0, 0, 0, 0, 0, 0, 0, INF),  # untraceable: zero direction
]
put("fuzz_batch", "primary.batch", batch(0, RAYS))
put("fuzz_batch", "bounce3.batch", batch(3, RAYS[:2], view=2))
put("fuzz_batch", "shadow.batch", batch(11, RAYS[1:3]))
put("fuzz_batch", "empty.batch", batch(0, []))
put("fuzz_batch", "ao.batch", batch(22, RAYS[1:3], params=(0, 4, 0.1, 1)))
put("fuzz_batch", "v1_primary.batch", batch(0, RAYS, version=1))


# fuzz_hits answers one fixed batch (tests/fuzz/fuzz_hits.cpp): primary, RAYS[:3], this hash.
def hits(records, kind=0, scene_hash=0x1234ABCD5678EF90, rays=RAYS[:3]):
    ray_crc = zlib.crc32(b"".join(struct.pack("<8f", *r) for r in rays))
    payload = b"".join(struct.pack("<fI", t, prim) for t, prim in records)
    head = struct.pack("<8sIIQQIII", b"LSBHITS\0", 1, kind, len(records), scene_hash, ray_crc,
                       zlib.crc32(payload), 0)
    return head + struct.pack("<I", zlib.crc32(head)) + payload


MISS = (INF, 0xFFFFFFFF)
put("fuzz_hits", "three.hits", hits([(5.0, 0), MISS, (1.5, 7)]))
put("fuzz_hits", "misses.hits", hits([MISS, MISS, MISS]))
put("fuzz_hits", "other_scene.hits", hits([(5.0, 0), MISS, (1.5, 7)], scene_hash=1))
put("fuzz_hits", "short.hits", hits([(5.0, 0)]))


# fuzz_scene_trace: a scene file, optionally "\n#rays\n" and rays of 7 little-endian floats.
def rays(*rs):
    return b"\n#rays\n" + b"".join(struct.pack("<7f", *r) for r in rs)


CUBE = ("".join(f"v {x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1))
        + "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n")
put("fuzz_scene_trace", "cube.obj", CUBE)
put("fuzz_scene_trace", "quad_and_triangle_rays.obj",
    OBJ.encode() + rays((0.5, 0.5, 3, 0, 0, -1, 10), (-1, 0.5, 0.5, 1, 0, 0, float("inf")), (0.5, 0.5, 0.5, 1, 1e-40, 0, 5)))
put("fuzz_scene_trace", "triangle.ply",
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("fuzz_scene_trace", "flat_and_coincident.obj",
    "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 1 1 0\nf 1 2 3 4\nf 1 2 5\nf 1 2 5\nf 3 4 5\n")
put("fuzz_scene_trace", "large.obj", "v 0 0 0\nv 2e11 0 0\nv 0 2e11 0\nv 0 0 2e11\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
put("fuzz_scene_trace", "small.obj", "v 0 0 0\nv 1e-9 0 0\nv 0 1e-9 0\nv 0 0 1e-9\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")


# fuzz_update: bytes that choose N, d, the leaf threshold, the scene and then 8 bytes a step.
def update_seed(n, d, leaf, triangles, spheres, seed, steps):
    import random
    rng = random.Random(seed)
    head = bytes([n, d, leaf, triangles, spheres])
    geometry = bytes(rng.randrange(256) for _ in range(2 * 3 * (3 * triangles + 4 * spheres)))
    return head + geometry + bytes(rng.randrange(256) for _ in range(8 * steps))


put("fuzz_update", "soup_n4_leaf2.bin", update_seed(2, 2, 1, 38, 0, 1, 10))
put("fuzz_update", "spheres_n3_d3.bin", update_seed(1, 2, 3, 4, 7, 2, 10))
put("fuzz_update", "deep_n2_leaf1.bin", update_seed(0, 2, 0, 30, 5, 3, 12))
put("fuzz_update", "wide_n5.bin", update_seed(3, 1, 11, 39, 3, 4, 8))
