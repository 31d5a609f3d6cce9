"""How a verdict decides: a ratio's outcome against a threshold by its paired 95 % interval, the
outcomes of one claim's rows corrected for their number (Holm-Bonferroni over the rows' sign
tests), and a claim's status from the lean and the paper-faithful tree. HARNESS.md, "Paired
ratios" and "Verdicts"."""
import math

HOLDS, DOES_NOT_HOLD, FAITHFUL_ONLY, NOT_MEASURED = ("holds", "does not hold", "holds only for the paper-faithful tree",
                                                     "not measured")
NOT_DECIDED = "not decided"
# The paper's future work claims nothing numeric: its verdicts are facts we measured, or not.
MEASURED = "measured"
# An outcome of one tree: True (holds), False (does not), UNDECIDED, or None (not measured).
UNDECIDED = "undecided"
# Where the rounds a decision needs would pass any run's cap.
MAX_ROUNDS = 1000
# The family-wise error rate of a claim judged over several rows.
ALPHA = 0.05
HOLM_NOTE = ("a row is faster beyond its own 95 %% interval; slower at a family-wise 5 %% over the %d rows with "
             "rounds (Holm-Bonferroni over the rows' one-sided sign tests of the per-round ratios)")


def combine(lean, faithful):
    """A claim's status from its outcome for the lean and the paper-faithful tree (True, False,
    UNDECIDED; None: not measured for that tree)."""
    if lean is None and faithful is None:
        return NOT_MEASURED
    if faithful is False or (faithful is None and lean is False):
        return DOES_NOT_HOLD
    if lean is False and faithful is True:
        return FAITHFUL_ONLY
    if UNDECIDED in (lean, faithful) or lean is False:
        return NOT_DECIDED
    return HOLDS


def judge(outcomes):
    """False if a measured outcome is False, else UNDECIDED if one is, else True; None when none
    is measured."""
    measured = [o for o in outcomes if o is not None]
    if not measured:
        return None
    if False in measured:
        return False
    return UNDECIDED if UNDECIDED in measured else True


def outcome_of(r, threshold=1.0):
    """Of a ratio T_a / T_b against a threshold: "faster" (b: its whole paired interval above the
    threshold), "slower" (whole interval below), "within noise" (the interval holds it), "not
    decided" (no paired interval: too few rounds, or rows not timed in the same rounds)."""
    if r is None:
        return None
    if not r.decides:
        return "not decided"
    if r.low > threshold:
        return "faster"
    return "slower" if r.high < threshold else "within noise"


def as_outcome(outcome):
    """True for "faster", False for "slower", UNDECIDED otherwise (None stays None)."""
    return None if outcome is None else {"faster": True, "slower": False}.get(outcome, UNDECIDED)


def below_p(ratios, threshold=1.0):
    """The one-sided sign test's p-value of "the median per-round ratio is at least the threshold":
    P(Binomial(n, 1/2) >= the rounds below it), rounds equal to it left out; 1 without rounds."""
    below = sum(1 for x in ratios if x < threshold)
    n = below + sum(1 for x in ratios if x > threshold)
    if n == 0:
        return 1.0
    return sum(math.comb(n, j) for j in range(below, n + 1)) / 2.0 ** n


def family_rounds(m, alpha=ALPHA):
    """The fewest rounds, all on one side, with which one of m rows can be decided slower at a
    family-wise alpha (a one-sided sign test's smallest p-value is 1 / 2^n)."""
    return max(1, math.ceil(math.log2(m / alpha)))


def family_outcomes(items, threshold=1.0, alpha=ALPHA):
    """{name: outcome} of a claim's rows [(name, TimeRatio)] with paired rounds, judged together. A
    claim that every row is faster holds only if each row is faster beyond its own 95 % interval (an
    intersection-union test needs no correction); it is refuted by rows slower at a family-wise
    alpha: Holm's step-down over the rows' one-sided sign tests (the smallest p-value against
    alpha / m, the next against alpha / (m - 1), ... until one fails), m the rows with rounds.
    Others with rounds are "within noise"; rows without a paired interval "not decided"."""
    out, tested = {}, []
    for name, r in items:
        if r is None:
            continue
        if not r.decides:
            out[name] = "not decided"
        elif r.low > threshold:
            out[name] = "faster"
        else:
            tested.append((below_p(r.paired.ratios, threshold), name))
    m = len(tested) + sum(1 for o in out.values() if o == "faster")
    rejecting = True
    for i, (p, name) in enumerate(sorted(tested)):
        rejecting = rejecting and p <= alpha / (m - i)
        out[name] = "slower" if rejecting else "within noise"
    return out


def tested_count(items):
    """How many of [(name, TimeRatio)] carry paired rounds (the family Holm corrects over)."""
    return sum(1 for _, r in items if r is not None and r.decides)


def family_rounds_text(r, outcome, threshold, m):
    """Why a row of a family is not decided: the rounds its own interval would need, or, where it lies
    below the threshold alone, the rounds the family-wise test needs."""
    if outcome not in ("within noise", "not decided"):
        return outcome
    if r is not None and r.decides and r.high < threshold:
        return "%s (slower alone; at the family's level needs %d rounds all below)" % (outcome, family_rounds(m))
    return "%s (%s)" % (outcome, rounds_to_decide(r, threshold))


def rounds_to_decide(r, threshold=1.0):
    """"~N rounds" that would make the paired interval of r exclude the threshold at the noise
    its rounds show (lsb.paired.PairedRatio.rounds_needed); why not where it cannot be said."""
    if r is None or r.paired is None:
        return "no rounds to pair"
    width = abs(1 - threshold / r.value)
    if len(r.paired.ratios) < 3:
        return "%d rounds: a 95 %% interval needs 6" % r.rounds
    needed = r.paired.rounds_needed(width, MAX_ROUNDS) if width > 0 else None
    if needed is None:
        return "more than %d rounds: the ratio is too close to %.2f" % (MAX_ROUNDS, threshold)
    return "~%d rounds at this noise (%d run)" % (needed, r.rounds)


def interval_text(r):
    """"0.98 [0.95, 1.01]" (paired), "0.98 (4 rounds, no interval)" or "0.98 (no interval)"."""
    if r is None:
        return "-"
    if r.decides:
        return "%.2f [%.2f, %.2f]" % (r.value, r.low, r.high)
    if r.paired is not None:
        return "%.2f (%d rounds, no interval)" % (r.value, r.rounds)
    return "%.2f (no interval)" % r.value


def span_text(ratios):
    """"0.92-0.98 [0.89, 1.02]": the medians' range over TimeRatios, with the lowest low and the highest
    high of those with a paired interval; "-" for none."""
    ratios = [r for r in ratios if r is not None]
    if not ratios:
        return "-"
    lo, hi = min(r.value for r in ratios), max(r.value for r in ratios)
    text = "%.2f" % lo if "%.2f" % lo == "%.2f" % hi else "%.2f-%.2f" % (lo, hi)
    paired = [r for r in ratios if r.decides]
    if paired:
        text += " [%.2f, %.2f]" % (min(r.low for r in paired), max(r.high for r in paired))
    return text
