"""The paper's side: its Table 1 and Table 2 (lsb/data/paper_tables.csv) and the parameters and
scenes its claims name, the constants every comparison with it uses."""
from lsb.results import params_dict

PAPER_COLUMNS = ("table", "scene", "structure", "params", "time_s", "memory_mb")
STRUCTURES = ("grid", "octree", "ntree", "linespace")
NAME = {"grid": "grid", "octree": "octree", "ntree": "N-tree", "linespace": "line space", "embree": "Embree"}
# The equal-resolution comparison of section 4: 512 cells per axis each (view 0).
EQUAL_RESOLUTION = (("grid", "res=512", "lean", "grid 512³"), ("octree", "depth=9", "lean", "octree d 9"),
                    ("ntree", "N=8,d=3", "lean", "N-tree N 8, d 3"), ("linespace", "N=8,d=3", "lean", "line space N 8, d 3"))
# Claim (d): the paper's small and big scenes (section 4).
SMALL_SCENES, BIG_SCENES = ("bunny", "sponza"), ("dragon", "conference")
# Claim (c): the optimal N and d of section 4.
OPTIMAL_N, OPTIMAL_D = (6, 10), (3, 4)


def paper_table1(paper):
    """{scene: {structure: paper row}} of Table 1, in the paper's order."""
    out = {}
    for r in paper:
        if r["table"] == "1":
            out.setdefault(r["scene"], {})[r["structure"]] = r
    return out


def paper_table2(paper):
    """[(N, d, ntree row, linespace row)] of Table 2."""
    rows = [r for r in paper if r["table"] == "2"]
    out = []
    for r in rows:
        if r["structure"] != "ntree":
            continue
        ls = next(x for x in rows if x["structure"] == "linespace" and x["params"] == r["params"])
        p = params_dict(r["params"])
        out.append((int(p["N"]), int(p["d"]), r, ls))
    return out


def paper_inner_nodes(n, ntree_mb, ls_mb):
    """The paper's inner nodes, from 15 N^4 bits of line space per inner node (`lsb paper-tree`)."""
    return (ls_mb - ntree_mb) * 1e6 * 8 / (15 * n ** 4)

