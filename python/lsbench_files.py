"""lsbench's ray batches and hit files from Python (standard library; numpy when asked), so that
a tracer outside lsbench can be checked ray by ray against Embree (HARNESS.md, "Ray batches" and
"Hit files"):

    import lsbench_files as lf
    batch = lf.read_batch("rays/bunny/primary.rays")
    answers = [my_tracer.closest(org, dir, tnear, tfar) for org, tnear, dir, tfar in batch.rays]
    lf.write_hits("hits/bunny/primary.hits", batch, answers)   # (t, prim) per ray, None: a miss
    # then: lsbench check --scene bunny --rays rays/bunny --hits hits/bunny --batch primary

For an any-hit batch (batch.any_hit: shadow, ao) an answer is None when nothing blocks the
segment, else (t, prim) of a primitive that blocks it. Primitive ids are the scene's: triangles
in file order, then spheres.

With numpy (Debian's python3-numpy, imported only when asked), no loop over the rays in Python:

    batch = lf.read_batch("rays/bunny/primary.rays", numpy=True)
    batch.rays["org"], batch.rays["dir"]       # (n, 3) float32; batch.rays["tnear"], ["tfar"]: (n,)
    t, prim = my_gpu_tracer.closest(batch.rays)  # prim lf.MISS (or -1) for a miss
    lf.write_hits("hits/bunny/primary.hits", batch, t=t, prim=prim)

batch.rays is then a structured array of RAY_DTYPE over the file's records (the same header
and CRC checks, the same errors); write_hits writes the same bytes as from the list of answers
(a miss's t as +inf). numpy=True without numpy raises ImportError saying so.
"""
import os
import struct
import zlib

MISS = 0xFFFFFFFF
_RAY = struct.Struct("<8f")
_HIT = struct.Struct("<fI")
_BATCH_V2 = struct.Struct("<8sIIQQII16sII")  # 64 bytes: ... params (16), payload_crc, header_crc
_BATCH_V1 = struct.Struct("<8sIIQQIIII")  # 48 bytes
_HITS = struct.Struct("<8sIIQQIIII")  # 48 bytes
# A ray record as numpy sees it (read_batch(numpy=True)): 32 bytes, the layout of _RAY.
RAY_DTYPE = [("org", "<f4", (3,)), ("tnear", "<f4"), ("dir", "<f4", (3,)), ("tfar", "<f4")]


def _numpy(what):
    """numpy, imported on first use only: the standard-library path never needs it."""
    try:
        import numpy
    except ImportError:
        raise ImportError("%s needs numpy (Debian: apt-get install python3-numpy, for /usr/bin/python3); "
                          "without it, use the lists of the default path" % what) from None
    return numpy


def batch_name(kind):
    """'primary', 'bounce3', 'shadow', 'diffuse2', 'ao', 'random' (rays/batch_file.h)."""
    if kind == 0:
        return "primary"
    if 1 <= kind <= 10:
        return "bounce%d" % kind
    if kind == 11:
        return "shadow"
    if 12 <= kind <= 21:
        return "diffuse%d" % (kind - 11)
    return {22: "ao", 23: "random"}.get(kind, "kind %d" % kind)


class Batch:
    """A ray batch: kind, name, scene_hash, view, resolution, rays_crc and rays, a list of
    ((ox, oy, oz), tnear, (dx, dy, dz), tfar) in batch order (read with numpy=True: a numpy
    structured array of RAY_DTYPE, one element per ray)."""

    def __init__(self, kind, scene_hash, view, resolution, rays_crc, rays):
        self.kind, self.scene_hash, self.view, self.resolution = kind, scene_hash, view, resolution
        self.rays_crc, self.rays = rays_crc, rays
        self.name = batch_name(kind)
        self.any_hit = kind in (11, 22)


def read_batch(path, numpy=False):
    """Reads a batch file (versions 1 and 2); raises ValueError when it is not one or is corrupt.
    numpy=True: .rays is a writable numpy structured array of RAY_DTYPE over the records."""
    np = _numpy("read_batch(numpy=True)") if numpy else None
    with open(path, "rb") as f:
        data = bytearray(f.read())  # writable, so the numpy array over it is too
    if data[:8] != b"LSBRAYS\0":
        raise ValueError("%s: not an lsbench ray batch (bad magic)" % path)
    version = struct.unpack_from("<I", data, 8)[0]
    if version == 2:
        magic, _, kind, count, scene_hash, view, resolution, _, payload_crc, header_crc = _BATCH_V2.unpack_from(data)
        header = _BATCH_V2.size
    elif version == 1:
        magic, _, kind, count, scene_hash, view, resolution, payload_crc, header_crc = _BATCH_V1.unpack_from(data)
        header = _BATCH_V1.size
    else:
        raise ValueError("%s: batch format version %d, not 1 or 2" % (path, version))
    if zlib.crc32(data[:header - 4]) != header_crc:
        raise ValueError("%s: corrupt header (checksum mismatch)" % path)
    if len(data) != header + count * _RAY.size:
        raise ValueError("%s: truncated or padded: %d rays, %d bytes" % (path, count, len(data)))
    payload = memoryview(data)[header:]
    if zlib.crc32(payload) != payload_crc:
        raise ValueError("%s: corrupt rays (checksum mismatch)" % path)
    if np is not None:
        rays = np.frombuffer(payload, dtype=np.dtype(RAY_DTYPE))
    else:
        rays = [(v[0:3], v[3], v[4:7], v[7]) for v in _RAY.iter_unpack(payload)]
    return Batch(kind, scene_hash, view, resolution, payload_crc, rays)


def _hit_records(path, batch, t, prim):
    """The records of arrays t (float) and prim (unsigned 32-bit, MISS or -1 for a miss, whose t
    becomes +inf as a None answer's), without a loop over the rays in Python."""
    np = _numpy("write_hits(t=, prim=)")
    t, prim = np.asarray(t), np.asarray(prim)
    if t.shape != (len(batch.rays),) or prim.shape != t.shape:
        raise ValueError("%s: t %s and prim %s for %d rays" % (path, t.shape, prim.shape, len(batch.rays)))
    records = np.empty(len(t), dtype=np.dtype([("t", "<f4"), ("prim", "<u4")]))
    records["prim"] = prim.astype("<u4")
    records["t"] = np.where(records["prim"] == MISS, np.float32(np.inf), t.astype("<f4"))
    return records.tobytes()


def write_hits(path, batch, answers=None, t=None, prim=None):
    """Writes one answer per ray of `batch`, in batch order: (t, prim), or None for a miss (no
    occluder, for an any-hit batch); or, with numpy, arrays t and prim, one element per ray (prim
    MISS or -1 for a miss). Written to a temporary name, then renamed into place."""
    if (answers is None) == (t is None or prim is None):
        raise ValueError("%s: write_hits takes answers, or t and prim" % path)
    if answers is not None:
        if len(answers) != len(batch.rays):
            raise ValueError("%s: %d answers for %d rays" % (path, len(answers), len(batch.rays)))
        payload = b"".join(_HIT.pack(float("inf"), MISS) if a is None else _HIT.pack(a[0], a[1]) for a in answers)
    else:
        payload = _hit_records(path, batch, t, prim)
    head = _HITS.pack(b"LSBHITS\0", 1, batch.kind, len(batch.rays), batch.scene_hash, batch.rays_crc,
                      zlib.crc32(payload), 0, 0)[:44]
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "wb") as f:
        f.write(head + struct.pack("<I", zlib.crc32(head)) + payload)
    os.replace(tmp, path)


def read_hits(path, batch):
    """The answers of a hit file to `batch`: (t, prim) per ray, None for a miss; raises
    ValueError when the file is corrupt or answers another batch."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < _HITS.size or data[:8] != b"LSBHITS\0":
        raise ValueError("%s: not an lsbench hit file" % path)
    _, version, kind, count, scene_hash, rays_crc, payload_crc, _, header_crc = _HITS.unpack_from(data)
    if version != 1 or zlib.crc32(data[:44]) != header_crc:
        raise ValueError("%s: version %d or a corrupt header" % (path, version))
    if (kind, count, scene_hash, rays_crc) != (batch.kind, len(batch.rays), batch.scene_hash, batch.rays_crc):
        raise ValueError("%s: does not answer this batch" % path)
    payload = data[_HITS.size:]
    if len(payload) != count * _HIT.size or zlib.crc32(payload) != payload_crc:
        raise ValueError("%s: truncated or corrupt records" % path)
    return [None if prim == MISS else (t, prim) for t, prim in _HIT.iter_unpack(payload)]
