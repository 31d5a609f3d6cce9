"""The analysis of `lsb report` as named records: the one place their shape is written down.
Built by lsb.analysis and lsb.future_work, read by the verdicts, the sections and the figures."""
# Keys used throughout: a *variant* is "lean" or "faithful" (lsb.groups.VARIANTS); a *structure*
# is "grid", "octree", "ntree" or "linespace" (lsb.paper.STRUCTURES); times are FrameTime, ratios
# TimeRatio (T_X / T_LS, > 1 when the line space is faster), memory MB (10^6 bytes); None where
# not measured.
from dataclasses import dataclass, field
from typing import Optional


@dataclass
class PaperTable1:
    """The paper's Table 1 row of one scene."""
    params: dict          # structure -> its params ("N=9,d=3")
    time: dict            # structure -> seconds per frame on the paper's machine
    mem: dict             # structure -> MB
    ratio: dict           # "ntree", "grid", "octree" -> T_X / T_LS
    mem_ratio: float      # MB line space / MB N-tree


@dataclass
class OursTable1:
    """Our measurement of one Table 1 scene for one variant, at the paper's parameters."""
    runs: dict            # structure -> StructureRun or None (grid and octree: the same in both variants)
    time: dict            # structure -> FrameTime or None
    ratio: dict           # "ntree", "grid", "octree" -> TimeRatio T_X / T_LS or None
    mem: dict             # structure -> MB or None
    mem_ratio: Optional[float]  # MB line space / MB N-tree


@dataclass
class Table1Entry:
    """One scene of the paper's Table 1 beside ours."""
    scene: str
    group: object         # the lsb.groups.Group measured (the scene's with the most Table 1 rows), or None
    paper: PaperTable1
    embree: object        # Embree's FrameTime, or None
    ours: dict = field(default_factory=dict)  # variant -> OursTable1


@dataclass
class EqualResolutionEntry:
    """Section 4's equal-resolution comparison on one scene, on its first view; keyed by the
    labels of lsb.paper.EQUAL_RESOLUTION ("grid 512³", ..., "line space N 8, d 3")."""
    scene: str
    group: object
    view: str
    runs: dict            # label -> StructureRun or None
    time: dict            # label -> FrameTime or None (on `view`)
    mem: dict             # label -> MB or None


@dataclass
class SearchEntry:
    """The best of one structure's measured parameters, and how the paper's choice compares."""
    ranked: list          # [(StructureRun, FrameTime)], fastest first
    best: object          # the fastest StructureRun
    best_time: object     # its FrameTime
    paper_run: object     # the run at the paper's parameters, or None
    paper_time: object    # its FrameTime, or None
    runner_up_noise: bool  # the second fastest is within noise of the best
    match: Optional[str] = None   # "yes", "within noise", "no"; None without the paper's run
    paper_ratio: object = None    # TimeRatio T_paper's / T_best where match is not "yes"


@dataclass
class SearchScene:
    """The best-parameter search on one scene's Table 1 group, on its first view."""
    scene: str
    group: object
    view: str
    structures: dict      # structure -> SearchEntry (structures with at least two parameter sets)


@dataclass
class PaperTable2:
    """The paper's Table 2 row of one (N, d)."""
    ratio: float          # T_ntree / T_LS
    ntree_mb: float
    ls_mb: float
    inner: float          # inner nodes its memory implies (lsb.paper.paper_inner_nodes)
    ntree_s: float
    ls_s: float


@dataclass
class OursTable2:
    """Our N-tree and line space of one (N, d) and variant on the Table 2 group."""
    ntree: object         # StructureRun or None
    linespace: object     # StructureRun or None
    ratio: object         # TimeRatio T_ntree / T_LS or None
    inner: Optional[int]  # inner nodes from the `shape` column
    ntree_mb: Optional[float]
    ls_mb: Optional[float]


@dataclass
class Table2Entry:
    """One (N, d) of the paper's Table 2 beside ours."""
    N: int
    d: int
    paper: PaperTable2
    ours: dict = field(default_factory=dict)  # variant -> OursTable2


@dataclass
class Table2:
    """The paper's Table 2 (Bunny) beside ours."""
    group: object         # the bunny Group with the most Table 2 rows, or None
    rows: list = field(default_factory=list)  # [Table2Entry] in the paper's order
    best: dict = field(default_factory=dict)  # (variant, structure) -> SearchEntry over the group's views


@dataclass
class ApproxEntry:
    """One approximate line space (approx=A) on one any-hit batch, over its views."""
    group: object
    run: object           # the approximate StructureRun
    A: str                # its approx parameter
    batch: str            # "shadow", "ao", ...
    traced: float         # traced rays
    occlusions: Optional[float]    # false occlusions, % of the traced rays
    visibilities: Optional[float]  # false visibilities, % of the traced rays
    exact: object         # TimeRatio T_exact / T_approx on the batch, or None
    embree: object        # TimeRatio T_embree / T_approx on the batch, or None


@dataclass
class UpdateEntry:
    """One structure on one scene at one moved fraction of an update CSV (lsb.future_work.UpdateRun)."""
    run: object           # the UpdateRun
    steps: int
    update: Optional[float]        # median seconds over the steps: update in place
    rebuild: Optional[float]       # ... rebuild of the same structure
    embree: Optional[float]        # ... Embree's rebuild
    first: Optional[float]         # the first step's update (it grows the capacity)
    rebuild_ratio: Optional[float]  # rebuild / update
    embree_ratio: Optional[float]   # Embree's rebuild / update
    mismatches: Optional[float]     # summed over the steps
    differences: Optional[float]    # rays answered otherwise than the rebuild, summed
    memory_mib: Optional[float]     # after the last step, updated
    rebuilt_mib: Optional[float]    # after the last step, rebuilt
    after: Optional[int]            # the step the throughput rows follow
    throughput: Optional[float]     # updated / rebuilt, geometric mean over the batches
