"""Markdown tables and the number formats of the reports (`lsb report`, `lsb perf`):
one definition of each, so every table and figure caption writes a number the same way."""
import math

from lsb.results import TimeRatio


def table(header, rows):
    """A Markdown table: the header, its rule and one line per row, each cell str()."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


def names_list(items):
    """"a", "a and b", "a, b and c"."""
    items = list(items)
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else (items[0] if items else "")


def fmt(v, digits=3):
    return "-" if v is None else ("%.*f" % (digits, v))


def fmt_s(v):
    """Seconds to 3 significant digits, never in exponent form."""
    if v is None:
        return "-"
    if v <= 0:
        return "0"
    digits = max(0, 2 - int(math.floor(math.log10(v))))
    return "%.*f" % (digits, v)


def fmt_ft(t, spread=False):
    """A FrameTime's seconds; with `spread`, "s (fastest-slowest)" where it has one."""
    if t is None:
        return "-"
    if spread and t.has_spread:
        return "%s (%s-%s)" % (fmt_s(t.seconds), fmt_s(t.fastest), fmt_s(t.slowest))
    return fmt_s(t.seconds)


def fmt_ratio(r, digits=2):
    """A TimeRatio (or a plain number) to 2 decimals: paired, "1.03 [0.99, 1.06]" with its 95 %
    interval; "(within noise)" after it when its interval (paired or the old one) holds 1."""
    if r is None:
        return "-"
    if isinstance(r, TimeRatio):
        text = "%.*f" % (digits, r.value)
        if r.decides:
            text = "%s [%.*f, %.*f]" % (text, digits, r.low, digits, r.high)
        return text + " (within noise)" if r.within_noise else text
    return "%.*f" % (digits, r)


def fmt_mb(v):
    return "-" if v is None else ("%.1f" % v if v >= 0.95 else "%.2f" % v)


def binary_unit(b):
    """(value, unit) of b bytes in binary units, as lsbench writes them (core/units.h): the largest
    of KiB..TiB that leaves a value >= 1, unit None below 1 KiB."""
    v, unit = float(b), 0
    while v >= 1024.0 and unit < 4:
        v, unit = v / 1024.0, unit + 1
    return v, (None, "KiB", "MiB", "GiB", "TiB")[unit]


def fmt_pct(r):
    return "-" if r is None else "%+.0f %%" % (100 * (r - 1))


def fmt_nd(nd):
    return "N=%d,d=%d" % nd


def fmt_fraction(text):
    """A move_fraction cell as a percentage: "0.01" -> "1 %"."""
    return "%g %%" % (100 * float(text))


def dash(v, form="%.2f"):
    """A number of the future-work tables; "—" where it is missing (no partner row, no data)."""
    if v is None:
        return "—"
    return fmt_ratio(v) if isinstance(v, TimeRatio) else form % v


def ms(seconds):
    """Seconds as milliseconds to 3 significant digits; "—" where missing."""
    return "—" if seconds is None else fmt_s(1e3 * seconds)
