"""The verdicts on the paper's future work (i, j): it gives no figures, so they say what we measured,
or that these results do not measure it (lsb.verdicts has the record)."""
from lsb.decide import MEASURED, NOT_MEASURED
from lsb.future_work import batch_order, is_counting
from lsb.tables import dash, fmt_fraction, ms, names_list
from lsb.verdicts import Verdict, sources_of

PAPER = "future work, no figures"


def span(values, form, unit=""):
    """"1.20-3.40x" (or "1.20x" when the ends agree at that precision) over the numbers given; None for none."""
    values = [v for v in values if v is not None]
    if not values:
        return None
    lo, hi = form % min(values), form % max(values)
    return (lo if lo == hi else "%s-%s" % (lo, hi)) + unit


def approximate_shadows(an):
    """(i): any-hit rays answered from the line-space bits from depth A on: errors and speed."""
    claim = "Approximate shadows (`linespace:...,approx=A`): any-hit rays answered from the line-space bits from depth A on"
    header = ["scene", "structure", "batch", "false occlusions", "false visibilities", "speed-up over exact",
              "speed-up over Embree"]
    es = an.approx
    if not es:
        return Verdict("i", claim, "Approximate shadows from the line-space bits", NOT_MEASURED, PAPER, "-",
                       "these results have no approximate line-space rows", header, [], "", [])
    exact = span([e.exact.value if e.exact else None for e in es], "%.2f", "x")
    ours = "false occlusions %s, %s over exact" % (span([e.occlusions for e in es], "%.0f", " %"), exact or "-")
    seen = [e for e in es if e.visibilities]
    reason = ("the bits are conservative: no shadow ray was answered visible that is occluded; the error is all false "
              "occlusions" if not seen else "false visibilities on %s" % names_list(
                  ["%s %s %s" % (e.group.name, e.run.label, e.batch) for e in seen]))
    rows = [[e.group.name, e.run.label, e.batch, dash(e.occlusions, "%.2f %%"), dash(e.visibilities, "%.2f %%"),
             dash(e.exact), dash(e.embree)] for e in sorted(es, key=lambda e: (e.group.name, e.run.label,
                                                                                 batch_order(e.batch)))]
    return Verdict("i", claim, "Approximate shadows from the line-space bits", MEASURED, PAPER, ours, reason, header,
                   rows, "errors in % of the traced any-hit rays against Embree; speed-ups on the batch",
                   sources_of([e.group for e in es]))


def update_in_place(an):
    """(j): a counting line space updated in place after primitives move, against a rebuild."""
    claim = "A counting line space (`linespace:...,count=1`) updated in place after primitives move instead of rebuilt"
    short = "A counting line space updated in place, not rebuilt"
    header = ["scene", "structure", "moved", "steps", "update ms", "rebuild ms", "rebuild/update", "mismatches",
              "rebuild differences", "throughput updated/rebuilt"]
    es = [e for e in an.updates if is_counting(e.run.label)]
    if not es:
        return Verdict("j", claim, short, NOT_MEASURED, PAPER, "-", "no counting line space in the update CSVs"
                       if an.update_sources else "these results have no update CSVs (`--update`)", header, [], "", [])
    mismatches = sum(e.mismatches or 0 for e in es)
    ours = "%s faster than a rebuild, %d mismatches" % (span([e.rebuild_ratio for e in es], "%.1f", "x") or "-",
                                                         mismatches)
    reason = ("every step answered every ray as Embree and as a rebuild" if not mismatches and
              not sum(e.differences or 0 for e in es) else "some steps answered otherwise than Embree or a rebuild")
    rows = [[e.run.name, e.run.label, fmt_fraction(e.run.fraction), e.steps, ms(e.update), ms(e.rebuild),
             dash(e.rebuild_ratio), dash(e.mismatches, "%d"), dash(e.differences, "%d"), dash(e.throughput)]
            for e in es]
    refit = span([e.embree_ratio for e in an.updates if e.run.label == "embree:refit=1"], "%.2f", "x")
    note = "medians over the steps" + ("; Embree's refit is %s faster than Embree's rebuild" % refit if refit else "")
    return Verdict("j", claim, short, MEASURED, PAPER, ours, reason, header, rows, note, list(an.update_sources))


def future_verdicts(an):
    return [approximate_shadows(an), update_in_place(an)]
