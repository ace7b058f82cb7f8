"""The one rule by which a measured constant is judged against the thesis's, and the tables that
show the verdicts (each study's README and fits.csv, and the project README's results table).

Every row is a `Constant`: the measured value, its error, the thesis's value and the ``kind`` of
comparison, which decides how the verdict is reached (`verdict`):

=============  =====================================================================================
kind           verdict
=============  =====================================================================================
fit            a free fit of the thesis's form: "agrees" when |measured - thesis| <= 2 error
constrained    a fit with a parameter held at the thesis's value (``note`` says which): the same
               rule, shown as "agrees (constrained fit)": it tests an amplitude, not the law
mean, point,   a weighted mean over points, one point's value, a ratio of two points: the 2-error
ratio          rule
upper, lower   the thesis gives a bound (``thesis``): "agrees" when measured - 2 error <= bound
               (upper) or measured + 2 error >= bound (lower)
trend          a value whose sign the thesis gives (``thesis`` = +1 or -1; a difference, a value
               that must be non-zero): "agrees in trend" with that sign beyond 2 errors of 0,
               "disagrees in trend" with the other sign beyond them, "not resolved" within them
rank           a rank correlation over the points whose sign the thesis gives: "agrees in trend"
               from |rho| >= 0.5 with that sign, "disagrees in trend" otherwise
=============  =====================================================================================

"error" in these rules is the measured value's error combined in quadrature with the thesis's
own quoted uncertainty where the thesis gives one (``thesis_error``: two estimates are compared;
e.g. eq. 5.8's f0 = 1.44 +- 0.1), and the measured error alone where it gives none (the thesis's
value then counts as exact); the bounds, trends and ranks use the measured error only.

Before any of these: a value that is not finite is "not measured", a row without a thesis value
(a measured conversion, say) is "no thesis value"; an error that is not finite
is "no error estimate"; an error above the value's magnitude is "not constrained", except where
the thesis's value is 0 (a test of independence, which the 2-error rule judges). The errors
are, where a row says "blocks", the larger of the spread of independent blocks of the points'
averaging windows (`mesocontact.study.block_errors`) and the fit's own error.
"""
import math
import os
from dataclasses import dataclass

import numpy as np

from . import _files

KINDS = ("fit", "constrained", "mean", "point", "ratio", "upper", "lower", "trend", "rank")
SIGMAS = 2.0  # the one tolerance: two standard errors
RANK = 0.5    # a rank correlation counts as a trend from |rho| = 0.5


def verdict(measured, error, thesis, kind="fit", thesis_error=0.0):
    """The verdict of one comparison (module docstring: the rule of each ``kind``).

    Parameters
    ----------
    measured, error : float
        The value and its standard error (NaN: none).
    thesis : float
        The thesis's value, bound, or sign (+1, -1) for ``kind="trend"``.
    kind : str
        One of `KINDS`.
    thesis_error : float
        The thesis's quoted uncertainty of ``thesis`` (0: none given), combined with ``error`` in
        quadrature for the 2-error rule of fits, means, points and ratios.

    Returns
    -------
    str
    """
    if kind not in KINDS:
        raise ValueError(f"verdict kind must be one of {', '.join(KINDS)}, got {kind!r}")
    m, e, t = float(measured), float(error), float(thesis)
    if not math.isfinite(m):
        return "not measured"
    if not math.isfinite(t):
        return "no thesis value"
    if kind in ("trend", "rank") and t not in (1.0, -1.0):
        raise ValueError(f"a {kind}'s thesis value is its sign, +1 or -1, got {thesis!r}")
    if kind == "rank":
        return "agrees in trend" if m * t > 0 and abs(m) >= RANK else "disagrees in trend"
    if not math.isfinite(e):
        return "no error estimate"
    if kind == "trend":
        if abs(m) <= SIGMAS * e:
            return "not resolved (within 2 errors of 0)"
        return "agrees in trend" if m * t > 0 else "disagrees in trend"
    if e > abs(m) and t != 0.0:  # a null test (thesis 0) is judged by the rule itself
        return "not constrained (error above the value)"
    if kind == "upper":
        return "agrees" if m - SIGMAS * e <= t else "disagrees"
    if kind == "lower":
        return "agrees" if m + SIGMAS * e >= t else "disagrees"
    te = float(thesis_error)
    if not (math.isfinite(te) and te >= 0.0):
        raise ValueError(f"thesis_error must be a finite number >= 0, got {thesis_error!r}")
    ok = abs(m - t) <= SIGMAS * math.hypot(e, te)
    if kind == "constrained":
        return "agrees (constrained fit)" if ok else "disagrees (constrained fit)"
    return "agrees" if ok else "disagrees"


@dataclass
class Constant:
    """One measured constant beside the thesis's; ``verdict`` follows from the others (`verdict`).
    ``headline``: the row goes to the project README's results table; ``error_source`` says what
    the error is ("blocks": the spread of independent blocks; "fit": a fit's statistical error,
    "points": the scatter over the points)."""
    study: str
    quantity: str
    equation: str
    measured: float
    error: float
    thesis: float
    kind: str = "fit"
    note: str = ""
    headline: bool = False
    error_source: str = "fit"
    thesis_error: float = 0.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Constant kind must be one of {', '.join(KINDS)}, got {self.kind!r}")

    @property
    def verdict(self):
        return verdict(self.measured, self.error, self.thesis, self.kind, self.thesis_error)


COLUMNS = ("study", "quantity", "equation", "measured", "error", "error_source", "thesis", "thesis_error", "kind",
           "verdict", "note", "headline")


def write_csv(path, consts):
    """fits.csv: one row per Constant (`COLUMNS`)."""
    import csv

    with _files.written(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for c in consts:
            w.writerow([c.study, c.quantity, c.equation, f"{c.measured:.4g}", f"{c.error:.2g}", c.error_source,
                        f"{c.thesis:.4g}", f"{c.thesis_error:.2g}", c.kind, c.verdict, c.note, int(c.headline)])


def read_csv(path):
    """The Constants of a fits.csv (its verdicts are recomputed by the one rule, never read)."""
    import csv

    out = []
    with open(path) as f:
        for row in csv.DictReader(f):
            missing = [k for k in COLUMNS if k not in row]
            if missing:
                raise ValueError(f"{path} lacks the columns {', '.join(missing)}: an earlier verdicts.py wrote it; "
                                 f"`mesocontact study STUDY.toml --analyse-only` writes it again")
            out.append(Constant(row["study"], row["quantity"], row["equation"], float(row["measured"]), float(row["error"]),
                                float(row["thesis"]), row["kind"], row["note"], row["headline"] == "1",
                                row["error_source"], float(row["thesis_error"])))
    return out


def _value(c):
    m = f"{c.measured:.4g}"
    return m if not math.isfinite(c.error) else f"{m} +- {c.error:.2g} ({c.error_source})"


def thesis_text(c):
    """The thesis column of a Constant: its value (+- its quoted error), bound or sign."""
    if not math.isfinite(c.thesis):
        return ""
    if c.kind in ("trend", "rank"):
        return "positive" if c.thesis > 0 else "negative"
    if c.kind in ("upper", "lower"):
        return ("at most " if c.kind == "upper" else "at least ") + f"{c.thesis:.4g}"
    return f"{c.thesis:.4g}" + (f" +- {c.thesis_error:.2g}" if c.thesis_error > 0 else "")


def markdown(consts, headline_only=False, study_column=False, causes=None):
    """The verdict table of Constants as Markdown rows (the study READMEs and the project README
    use this one function). ``causes``: a function of a Constant giving the text of a last column,
    "what moves it (measured)" (the attribution study's, `study_analysis.attribution_causes`)."""
    head = (["study"] if study_column else []) + ["quantity", "equation", "thesis", "measured", "kind", "verdict", "note"]
    head += ["what moves it (measured)"] if causes else []
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in consts:
        if headline_only and not c.headline:
            continue
        cells = ([c.study] if study_column else []) + [c.quantity, c.equation, thesis_text(c), _value(c), c.kind,
                                                      c.verdict, c.note]
        cells += [causes(c)] if causes else []
        lines.append("| " + " | ".join(x.replace("|", "/") for x in cells) + " |")
    return "\n".join(lines)


def results_table(folders, causes=None):
    """The project README's results table: the headline rows of each study folder's fits.csv
    (``causes``: as `markdown`'s)."""
    consts = []
    for folder in folders:
        p = os.path.join(folder, "fits.csv")
        if not os.path.exists(p):
            raise ValueError(f"{folder} has no fits.csv: run its study (or `--analyse-only`) first")
        consts += read_csv(p)
    return markdown(consts, headline_only=True, study_column=True, causes=causes)


BEGIN = "<!-- results table: made by `mesocontact study --results-table README.md` from results/*/fits.csv -->"
END = "<!-- end of the results table -->"


def update_readme(path, folders, causes=None):
    """Rewrite the block between `BEGIN` and `END` of a README with `results_table`; returns
    whether it changed. ValueError when the README has no such block."""
    with open(path) as f:
        text = f.read()
    if BEGIN not in text or END not in text or text.index(BEGIN) > text.index(END):
        raise ValueError(f"{path} has no results block (a line {BEGIN!r}, later a line {END!r})")
    a, b = text.index(BEGIN) + len(BEGIN), text.index(END)
    new = text[:a] + "\n" + results_table(folders, causes) + "\n" + text[b:]
    if new == text:
        return False
    with _files.written(path, "w") as f:
        f.write(new)
    return True


def combine(values, errors):
    """The weighted mean of values with standard errors, and its error scaled by the Birge ratio
    sqrt(chi^2/(n - 1)) when the values scatter more than their errors allow (so that mutually
    inconsistent points do not give a falsely precise mean). Returns (mean, error, n used)."""
    v, e = np.asarray(values, float), np.asarray(errors, float)
    if v.shape != e.shape:
        raise ValueError(f"values and errors differ in shape: {v.shape} and {e.shape}")
    ok = np.isfinite(v) & np.isfinite(e) & (e > 0)
    v, e = v[ok], e[ok]
    if not v.size:
        return float("nan"), float("nan"), 0
    w = 1 / e ** 2
    mean = float(np.sum(w * v) / w.sum())
    err = 1 / math.sqrt(w.sum())
    if v.size > 1:
        chi2 = float(np.sum(w * (v - mean) ** 2))
        err *= max(1.0, math.sqrt(chi2 / (v.size - 1)))
    return mean, err, int(v.size)


def weighted_line(x, y, e):
    """The straight line y = slope x + intercept through points with standard errors ``e``: the
    weighted least-squares fit, its covariance scaled by the Birge ratio chi^2/(n - 2) when the
    points scatter more than their errors allow (as `combine`). Returns (slope, intercept, cov)."""
    x, y, e = (np.asarray(a, float) for a in (x, y, e))
    (slope, intercept), cov = np.polyfit(x, y, 1, w=1 / e, cov="unscaled")
    chi2 = float(np.sum(((y - slope * x - intercept) / e) ** 2))
    return float(slope), float(intercept), cov * max(1.0, chi2 / max(1, x.size - 2))


def errors_in_both_line(x, y, ex, ey):
    """The straight line y = slope x + intercept through points with standard errors in both
    coordinates (``ex``, ``ey``): orthogonal distance regression (`scipy.odr`), which least squares
    in y alone biases towards a flat line when x scatters comparably to its range (regression
    dilution). Its covariance is scaled by the Birge ratio when the points scatter more than their
    errors allow (as `weighted_line`). Returns (slope, intercept, cov)."""
    from scipy import odr

    x, y, ex, ey = (np.asarray(a, float) for a in (x, y, ex, ey))
    if x.size < 3:
        raise ValueError(f"a line with errors in both coordinates needs at least 3 points, got {x.size}")
    if not (np.all(ex > 0) and np.all(ey > 0)):
        raise ValueError("errors_in_both_line: the errors must be > 0 (a point without an error has no weight)")
    start = np.polyfit(x, y, 1)
    out = odr.ODR(odr.RealData(x, y, sx=ex, sy=ey), odr.unilinear, beta0=start).run()
    slope, intercept = (float(v) for v in out.beta)
    cov = np.asarray(out.cov_beta) * max(1.0, float(out.res_var))
    return slope, intercept, cov


def standard_error(values):
    """The standard error of the mean of the finite ``values``, std(ddof=1)/sqrt(n); NaN with fewer
    than 3 (too few for an error to mean anything)."""
    x = np.asarray(values, float)
    x = x[np.isfinite(x)]
    return float(np.std(x, ddof=1) / math.sqrt(x.size)) if x.size >= 3 else float("nan")

