#!/usr/bin/env python3
"""Plants one wrong answer in a copy of a hit folder, for `lsbench check` to catch (exit 1).

  other-prim         primary: a hit ray names the primitive another ray hits far away, same t
  t-scaled           primary: the farthest hit's t times 1.001
  dropped-occluder   shadow: the occluded ray whose blocker is farthest from both ends: a miss
  invented-occluder  shadow: the longest unoccluded segment: blocked at its middle by primitive 0

Each fault is chosen from the rays and answers alone, far beyond the tolerance of HARNESS.md,
"Exactness" (the faults sit far from any segment end and any other hit), so a check that lets
it pass is wrong. Prints the batch and the ray changed.

usage: plant_hit_fault.py FAULT RAY_DIR HIT_DIR OUT_DIR   (lsbench_files on PYTHONPATH)
"""
import math
import os
import shutil
import sys

import lsbench_files as lf


def point(ray, t):
    org, _, d, _ = ray
    return [org[a] + t * d[a] for a in range(3)]


def length(d):
    return math.sqrt(sum(x * x for x in d))


def other_prim(batch, hits):
    hit = [i for i, h in enumerate(hits) if h is not None]
    b = hit[0]
    pb = point(batch.rays[b], hits[b][0])
    a = max(hit, key=lambda i: math.dist(pb, point(batch.rays[i], hits[i][0])))
    hits[b] = (hits[b][0], hits[a][1])
    return b


def t_scaled(batch, hits):
    i = max((i for i, h in enumerate(hits) if h is not None), key=lambda i: hits[i][0])
    hits[i] = (hits[i][0] * 1.001, hits[i][1])
    return i


def dropped_occluder(batch, hits):
    def margin(i):
        _, tnear, d, tfar = batch.rays[i]
        return min(hits[i][0] - tnear, tfar - hits[i][0]) * length(d)
    i = max((i for i, h in enumerate(hits) if h is not None), key=margin)
    hits[i] = None
    return i


def invented_occluder(batch, hits):
    def span(i):
        _, tnear, d, tfar = batch.rays[i]
        return (tfar - tnear) * length(d) if math.isfinite(tfar) else -1.0
    i = max((i for i, h in enumerate(hits) if h is None), key=span)
    _, tnear, _, tfar = batch.rays[i]
    hits[i] = (0.5 * (tnear + tfar), 0)
    return i


FAULTS = {"other-prim": ("primary", other_prim), "t-scaled": ("primary", t_scaled),
          "dropped-occluder": ("shadow", dropped_occluder), "invented-occluder": ("shadow", invented_occluder)}


def main(argv):
    if len(argv) != 5 or argv[1] not in FAULTS:
        sys.exit(__doc__)
    fault, ray_dir, hit_dir, out_dir = argv[1:]
    name, plant = FAULTS[fault]
    shutil.rmtree(out_dir, ignore_errors=True)
    shutil.copytree(hit_dir, out_dir)
    batch = lf.read_batch(os.path.join(ray_dir, name + ".rays"))
    path = os.path.join(out_dir, name + ".hits")
    hits = lf.read_hits(path, batch)
    ray = plant(batch, hits)
    lf.write_hits(path, batch, hits)
    print("%s: %s ray %d" % (fault, name, ray))


if __name__ == "__main__":
    main(sys.argv)
