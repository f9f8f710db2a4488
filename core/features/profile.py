"""Profiles: two straight lines meeting at a break, fitted to (distance, height) samples.

Used across a curb: the road and the sidewalk either side of the face (curbs.py).
"""
import numpy as np

__all__ = ["best_break"]


def _line_sse(n, sx, sy, sxx, sxy, syy):
    """Least-squares lines through point sets given by their sums (arrays): intercept,
    slope and sum of squared residuals; nan where fewer than 3 points."""
    with np.errstate(all="ignore"):
        den = n * sxx - sx * sx
        slope = np.where(den > 1e-12, (n * sxy - sx * sy) / den, np.nan)
        icpt = (sy - slope * sx) / n
        sse = syy - icpt * sy - slope * sxy
    bad = n < 3
    return np.where(bad, np.nan, icpt), np.where(bad, np.nan, slope), np.where(bad, np.nan, sse)


def best_break(d, z, candidates, left, right):
    """The break among *candidates* where a line fitted to the samples before it and one
    fitted to those after it leave the least squared residual per sample.

    Parameters
    ----------
    d, z : ndarray (P,)
        Positions along the profile and heights (m).
    candidates : ndarray (C,)
        Break positions to try (m).
    left, right : (float, float)
        The samples of the line before a break *b* are those with d in
        [b - left[0], b - left[1]); after it, d in [b + right[0], b + right[1]) (m; the
        inner bounds leave a gap at the break, e.g. a curb's face).

    Returns
    -------
    (break, (intercept, slope) before, (intercept, slope) after), the lines in d, or None
    when no candidate has 3 samples on each side. O(P log P + C): prefix sums over the
    sorted samples.
    """
    order = np.argsort(d)
    ds, zs = np.asarray(d, dtype=np.float64)[order], np.asarray(z, dtype=np.float64)[order]
    cs = [np.r_[0.0, np.cumsum(v)] for v in (np.ones_like(ds), ds, zs, ds * ds, ds * zs, zs * zs)]
    cand = np.asarray(candidates, dtype=np.float64)

    def sums(lo, hi):
        a, b = np.searchsorted(ds, lo), np.searchsorted(ds, hi)
        return [c[b] - c[a] for c in cs]

    s_left, s_right = sums(cand - left[0], cand - left[1]), sums(cand + right[0], cand + right[1])
    l_icpt, l_slope, l_sse = _line_sse(*s_left)
    r_icpt, r_slope, r_sse = _line_sse(*s_right)
    score = (l_sse + r_sse) / np.maximum(s_left[0] + s_right[0], 1)
    if not np.isfinite(score).any():
        return None
    k = int(np.nanargmin(score))
    return float(cand[k]), (float(l_icpt[k]), float(l_slope[k])), (float(r_icpt[k]), float(r_slope[k]))
