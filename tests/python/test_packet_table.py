"""`scripts/lsb packet-table` (lsb/table_commands.py, lsb/packets.py): the packet walks over their
single-ray walks and over Embree's modes, the shares, and the targets' geometric means, on a
synthetic sweep whose per-round rates make the ratios known."""
import os
import subprocess
import sys
import tempfile
import unittest

from fixtures import SCRIPTS, write_csv

SCRIPT = [os.path.join(SCRIPTS, "lsb"), "packet-table"]


def rows(lookup=False):
    """Two scenes, 6 rounds, 1000 rays per batch. Rates (Mrays/s): Embree single 10, packet8 12;
    the N-tree 5 single-ray and 8 in packets on primary (6 and 4.5 on random: packets cost a
    quarter there); the line space 4 and 6. On the second scene everything is twice as fast, so
    every ratio is the same there. lookup: the line space also with lookup=packet, 7.5 on primary
    and 4 on random."""
    rates = {("embree", ""): (10, 10), ("embree", "mode=packet8"): (12, 12), ("ntree", "N=9,d=3"): (5, 6),
             ("ntree", "N=9,d=3,packet=8"): (8, 4.5), ("linespace", "N=9,d=3"): (4, 4),
             ("linespace", "N=9,d=3,packet=8"): (6, 4)}
    if lookup:
        rates[("linespace", "N=9,d=3,packet=8,lookup=packet")] = (7.5, 4)
    out = []
    for scene, scale in (("bunny", 1), ("dragon", 2)):
        for (structure, params), (primary, random) in rates.items():
            for batch, rate in (("primary", primary), ("random", random)):
                rounds = ";".join(str(scale * rate * f) for f in (1.0, 0.9, 1.1, 0.8, 1.0, 0.95))
                packet = "packet=8" in params
                out.append(dict(scene=scene, structure=structure, params=params, batch=batch, view="0", threads="1",
                                rays="1000", round_mrays_per_s=rounds, status="ok", git_sha="abc", cache="warm",
                                packet_ray_share=("1" if batch == "primary" else "0.1") if packet else "",
                                shared_shaft_share="0.25" if packet and structure == "linespace" else "",
                                tile_skip_share=""))
    return out


def faster(row, factor, **changes):
    """The row with `changes` and every per-round rate times `factor`."""
    out = dict(row, **changes)
    out["round_mrays_per_s"] = ";".join(str(factor * float(x)) for x in row["round_mrays_per_s"].split(";"))
    return out


def tiled_bunny():
    """The bunny's rows in tiles, 1.25x as fast on primary rays, the same on random."""
    return [faster(r, 1.25 if r["batch"] == "primary" else 1.0, order="tile8") for r in rows() if r["scene"] == "bunny"]


def table(sweep_rows):
    with tempfile.TemporaryDirectory() as d:
        write_csv(os.path.join(d, "results.csv"), sweep_rows)
        return subprocess.run([sys.executable, *SCRIPT, d], capture_output=True, text=True, check=True).stdout


class PacketTable(unittest.TestCase):
    def test_ratios_shares_and_targets(self):
        out = table(rows())
        self.assertNotIn("lookup=packet", out)
        # primary: packets 8 / 5 = 1.6 over the single-ray walk, 6 / 4 for the line space, 0.8 of
        # Embree single, 8 / 12 of packet8; random: 4.5 / 6 = 0.75.
        self.assertIn("| primary | 1.600 [1.600, 1.600] | 1.500 [1.500, 1.500] |", out)
        self.assertIn("| random | 0.750 [0.750, 0.750] | 1.000 [1.000, 1.000] |", out)
        self.assertIn("| primary | ntree:N=9,d=3,packet=8 | 0.800 [0.800, 0.800] | 0.667 [0.667, 0.667] | 1.00 | - |", out)
        self.assertIn("| primary | linespace:N=9,d=3,packet=8 | 0.600 [0.600, 0.600] | 0.500 [0.500, 0.500] | 1.00 | 0.25 |",
                      out)
        self.assertIn("## dragon", out)
        # The speed targets take each scene's best packet structure (the N-tree on primary rays),
        # the cost bound its worst (the N-tree on random rays, not the line space at 1.0).
        self.assertIn("- primary rays at >= 1.0x Embree single: 0.800 over 2 scenes (not met; "
                      "bunny 0.800 (ntree:N=9,d=3,packet=8)", out)
        self.assertIn("- primary rays at >= 0.7x Embree packet8: 0.667 over 2 scenes (not met", out)
        self.assertIn("- random rays cost at most 10 % over the single-ray walk (the worst structure): 0.750 over 2 "
                      "scenes (not met", out)

    def test_the_recorded_order_over_tiles(self):
        # Every rate in tiles 1.25x the recorded order's on primary, the same on random; Embree's
        # single mode only in tiles is not in the order table (nothing to pair with).
        tiled = tiled_bunny()
        plain = [dict(r, order="recorded") for r in rows() if not (r["scene"] == "bunny" and r["params"] == "")]
        out = table(plain + tiled)
        self.assertIn("## bunny (tile8)", out)
        self.assertIn("## bunny: the recorded order over 8x8 tiles", out)
        self.assertIn("| structure | primary | random |", out)
        self.assertIn("| ntree:N=9,d=3,packet=8 | 1.250 [1.250, 1.250] | 1.000 [1.000, 1.000] |", out)
        self.assertNotIn("| embree: |", out)
        self.assertNotIn("## dragon: the recorded order", out)
        # In tiles, everything 1.25x as fast: the N-tree in packets 8 / 10 of Embree single and
        # 8 / 12 of packet8, Embree's best mode in these rows; the line space 6 / 10 and 6 / 12.
        self.assertIn("## bunny: in 8x8 tiles, over Embree in tiles", out)
        self.assertIn("| primary | ntree:N=9,d=3,packet=8 | 0.800 [0.800, 0.800] | 0.667 [0.667, 0.667] |", out)
        self.assertIn("| primary | linespace:N=9,d=3,packet=8 | 0.600 [0.600, 0.600] | 0.500 [0.500, 0.500] |", out)
        self.assertIn("- primary rays at >= 1.0x Embree single: 0.800 over 1 scenes (not met; bunny 0.800 "
                      "(ntree:N=9,d=3,packet=8))", out)
        self.assertIn("- primary rays at >= 0.8x Embree's best packet or stream mode: 0.667 over 1 scenes (not met",
                      out)
        self.assertNotIn("- shadow rays", out)
        # The recorded order's targets are of the recorded order's scenes only.
        self.assertIn("- primary rays at >= 0.7x Embree packet8: 0.667 over 2 scenes", out)

    def test_tiles_at_two_threads_get_their_own_tables(self):
        # The same rows at 2 threads, tiles 1.5x as fast there: a table of their own, never
        # paired with the 1-thread rows, whose ratios stay 1.25.
        base = [dict(r, order="recorded") for r in rows() if r["scene"] == "bunny"] + tiled_bunny()
        two = [faster(r, 1.2 if r["order"] == "tile8" and r["batch"] == "primary" else 1.0, threads="2") for r in base]
        out = table(base + two)
        self.assertIn("## bunny: the recorded order over 8x8 tiles", out)
        self.assertIn("## bunny at 2 threads: the recorded order over 8x8 tiles", out)
        self.assertIn("| ntree:N=9,d=3,packet=8 | 1.250 [1.250, 1.250] | 1.000 [1.000, 1.000] |", out)
        self.assertIn("| ntree:N=9,d=3,packet=8 | 1.500 [1.500, 1.500] | 1.000 [1.000, 1.000] |", out)
        self.assertIn("## bunny at 2 threads: in 8x8 tiles, over Embree in tiles", out)
        self.assertIn("## Targets in tiles at 2 threads (geometric mean", out)
        self.assertIn("; 1 and 2 threads; paired", out)
        self.assertIn("; 1 thread; paired", table(base))

    def test_lookup_per_packet_over_per_ray_lookups(self):
        out = table(rows(lookup=True))
        # 7.5 / 6 on primary, 4 / 4 on random; the per-packet lookup is also a packet structure
        # over its single-ray walk (7.5 / 4) and over Embree (0.75).
        self.assertIn("| batch | linespace:N=9,d=3,packet=8,lookup=packet / linespace:N=9,d=3,packet=8 | shared |", out)
        self.assertIn("| primary | 1.250 [1.250, 1.250] | 0.25 |", out)
        self.assertIn("| random | 1.000 [1.000, 1.000] | 0.25 |", out)
        self.assertIn("| primary | 1.600 [1.600, 1.600] | 1.500 [1.500, 1.500] | 1.875 [1.875, 1.875] |", out)
        self.assertIn("| primary | linespace:N=9,d=3,packet=8,lookup=packet | 0.750 [0.750, 0.750] |", out)
        self.assertIn("- primary rays at >= 1.0x Embree single: 0.800 over 2 scenes", out)
        # The line space over the N-tree, both in packets: 6 / 8 and 7.5 / 8 on primary.
        self.assertIn("| batch | linespace:N=9,d=3,packet=8 / ntree:N=9,d=3,packet=8 | "
                      "linespace:N=9,d=3,packet=8,lookup=packet / ntree:N=9,d=3,packet=8 |", out)
        self.assertIn("| primary | 0.750 [0.750, 0.750] | 0.938 [0.938, 0.938] |", out)

    def test_tiles_over_packets_and_the_tile_lookup(self):
        # Only in tiles, no single-ray rows: tiles of 64 at 10 on primary (8 in packets of 8),
        # the line space in tiles at 6, with lookup=tile at 7 and a tile-skip share of 0.05.
        tiles = [faster(r, 1.25 if r["batch"] == "primary" else 1.0, params="N=9,d=3,packet=64")
                 for r in rows() if r["scene"] == "bunny" and r["params"] == "N=9,d=3,packet=8"]
        tiled_ls = [dict(r, params="N=9,d=3,packet=64") for r in rows()
                    if r["scene"] == "bunny" and r["structure"] == "linespace" and r["params"] == "N=9,d=3,packet=8"]
        lookup = [faster(r, 7 / 6 if r["batch"] == "primary" else 1.0, params="N=9,d=3,packet=64,lookup=tile",
                         tile_skip_share="0.05") for r in tiled_ls]
        keep = [r for r in rows() if r["scene"] == "bunny" and "packet" in r["params"] or r["structure"] == "embree"]
        out = table([dict(r, order="tile8") for r in keep + tiles + tiled_ls + lookup if r["scene"] == "bunny"])
        self.assertIn("| batch | ntree:N=9,d=3,packet=64 / ntree:N=9,d=3,packet=8 | "
                      "linespace:N=9,d=3,packet=64 / linespace:N=9,d=3,packet=8 |", out)
        self.assertIn("| primary | 1.250 [1.250, 1.250] | 1.000 [1.000, 1.000] |", out)
        self.assertIn("| batch | linespace:N=9,d=3,packet=64,lookup=tile / linespace:N=9,d=3,packet=64 | shared |", out)
        self.assertIn("| primary | 1.167 [1.167, 1.167] |", out)
        self.assertIn("| primary | linespace:N=9,d=3,packet=64,lookup=tile | 0.700 [0.700, 0.700] | "
                      "0.583 [0.583, 0.583] | 1.00 | 0.25 | 0.05 |", out)
        # The tiles are each scene's best member in tiles: 10 / 10 of Embree single.
        self.assertIn("- primary rays at >= 1.0x Embree single: 1.000 over 1 scenes (met; bunny 1.000 "
                      "(ntree:N=9,d=3,packet=64))", out)

    def test_the_readme_line_on_tiles(self):
        # In tiles: Embree single 10, the N-tree 8 in packets of 8 and 12.5 in tiles of 64 on
        # primary; the line space in tiles at 9 (per ray) and 10 (lookup=tile) of the N-tree's
        # 12.5 on primary, and as fast as the N-tree on random; two scenes, the second 2x.
        rates = {("embree", ""): (10, 10), ("ntree", "N=9,d=3,packet=8"): (8, 4),
                 ("ntree", "N=9,d=3,packet=64"): (12.5, 5), ("linespace", "N=9,d=3,packet=64"): (9, 5),
                 ("linespace", "N=9,d=3,packet=64,lookup=tile"): (10, 5)}
        out = []
        for scene, scale in (("bunny", 1), ("dragon", 2)):
            for (structure, params), (primary, random) in rates.items():
                for batch, rate in (("primary", primary), ("random", random)):
                    out.append(dict(scene=scene, structure=structure, params=params, batch=batch, view="0",
                                    threads="1", order="tile8", status="ok", rays="1000", round_mrays_per_s=";".join(
                                        str(scale * rate * f) for f in (1.0, 0.9, 1.1)),
                                    tile_skip_share="0.04" if "tile" in params else ""))
        sys.path.insert(0, SCRIPTS)
        from lsb.packets import tiles_line
        with tempfile.TemporaryDirectory() as d:
            write_csv(os.path.join(d, "tiles64", "results.csv"), out)
            line = tiles_line(os.path.join(d, "tiles64"), d)
            self.assertIsNone(tiles_line(None, d))
        self.assertEqual(line, "A faster walk, measured ([tiles64/](tiles64/)): 8×8 tiles of 64 rays walked as one "
                         "frustum take the N-tree's primary rays to 1.25× Embree single (geometric mean of 2 scenes; "
                         "0.80× in packets of 8); there the paper's line space runs at 0.72-1.00× of its N-tree on "
                         "primary, shadow and bounce rays, and at 0.80-1.00× testing a tile's frustum once, which "
                         "skipped a node on 4-4 % of its tests.")


if __name__ == "__main__":
    unittest.main()
