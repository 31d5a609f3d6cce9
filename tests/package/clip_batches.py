#!/usr/bin/env python3
"""Copies a ray folder's primary and shadow batches with their rays' intervals clipped around
the first answers a tracer gave them, so that a tracer which ignores tnear or tfar answers wrong:
recorded batches all start at tnear = 0 and trace closest hits to tfar = inf.

Of every three rays the tracer's answers name a t for, the first keeps its interval, the second
starts just past that t (tnear = 1.01 t: the answer is a farther surface or none), the third ends
just before it (tfar = 0.99 t: none, or a nearer blocker for any-hit). Writes version-2 batches
with the same header (the payload's and the header's checksums recomputed).

usage: clip_batches.py RAY_DIR HIT_DIR OUT_RAY_DIR      (lsbench_files on PYTHONPATH)
"""
import os
import struct
import sys
import zlib

import lsbench_files as lf

RAY = struct.Struct("<8f")
HEADER = 64  # a version-2 batch header; payload CRC at 56, header CRC at 60


def clipped(batch, hits):
    rays, answered = [], 0
    for (org, tnear, d, tfar), hit in zip(batch.rays, hits):
        if hit is not None:
            answered += 1
            if answered % 3 == 2:
                tnear = hit[0] * 1.01
            elif answered % 3 == 0:
                tfar = hit[0] * 0.99
        rays.append(RAY.pack(*org, tnear, *d, tfar))
    return b"".join(rays)


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    ray_dir, hit_dir, out_dir = argv[1:]
    os.makedirs(out_dir, exist_ok=True)
    for name in ("primary", "shadow"):
        path = os.path.join(ray_dir, name + ".rays")
        batch = lf.read_batch(path)
        payload = clipped(batch, lf.read_hits(os.path.join(hit_dir, name + ".hits"), batch))
        with open(path, "rb") as f:
            head = bytearray(f.read(HEADER))
        assert struct.unpack_from("<I", head, 8)[0] == 2, "a version-2 batch"
        struct.pack_into("<I", head, 56, zlib.crc32(payload))
        struct.pack_into("<I", head, 60, zlib.crc32(bytes(head[:60])))
        with open(os.path.join(out_dir, name + ".rays"), "wb") as f:
            f.write(bytes(head) + payload)
    print("clipped primary and shadow of %s into %s" % (ray_dir, out_dir))


if __name__ == "__main__":
    main(sys.argv)
