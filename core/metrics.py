"""Point-by-point evaluation against a reference (paper section 4.3, Eqs. 2-4).

precision = TP / (TP + FP), recall = TP / (TP + FN), F1 = 2 P R / (P + R), per class,
over clouds with the same points in the same order. Points whose reference code is in
``UNSCORED`` (ASPRS 0, "never classified": a reference's "label unknown") are left out of
every count.
"""
import dataclasses

import numpy as np

from . import classes as C
from .errors import InputError

__all__ = ["EVALUATED", "UNSCORED", "ClassScores", "Evaluation", "evaluate", "evaluate_files", "pool",
           "format_table", "format_confusion", "PAPER_TABLE9"]

#: classes scored, in the order of the paper's tables
EVALUATED = (C.ROAD, C.SIDEWALK, C.CURB, C.TREAD, C.RISER, C.RAMP)

#: reference codes that are not a label: ASPRS 0 is "created, never classified", and hand-labelled
#: references use it for ground whose class is unknown or ambiguous; such a point is neither a
#: miss nor a false alarm of any class, so it counts in no TP, FP or FN
UNSCORED = (C.UNCLASSIFIED,)

#: the paper's overall results (Table 9): class -> (precision, recall, F1), percent
PAPER_TABLE9 = {C.ROAD: (98.98, 99.38, 99.18), C.SIDEWALK: (96.07, 98.59, 97.31),
                C.TREAD: (96.23, 74.19, 83.78), C.RISER: (93.24, 90.55, 91.88),
                C.CURB: (93.82, 72.54, 81.82)}


@dataclasses.dataclass
class ClassScores:
    code: int
    tp: int
    fp: int
    fn: int

    @property
    def name(self):
        return C.CLASS_NAMES.get(self.code, str(self.code))

    @property
    def precision(self):
        return 100.0 * self.tp / (self.tp + self.fp) if self.tp + self.fp else float("nan")

    @property
    def recall(self):
        return 100.0 * self.tp / (self.tp + self.fn) if self.tp + self.fn else float("nan")

    @property
    def f1(self):
        p, r = self.precision, self.recall
        if not np.isfinite(p) or not np.isfinite(r) or p + r == 0:
            return float("nan") if self.tp + self.fn == 0 else 0.0
        return 2 * p * r / (p + r)


@dataclasses.dataclass
class Evaluation:
    """Scores of one prediction (or of several, pooled) against a reference.

    ``n_points`` counts the points scored; ``n_unscored`` those left out because their
    reference code is in the ``unscored`` codes of :func:`evaluate`.
    """

    scores: list          # ClassScores, in EVALUATED order
    confusion: np.ndarray  # (K, K) reference rows x predicted columns, over `labels`
    labels: tuple          # class codes of the confusion matrix rows/columns
    n_points: int
    n_unscored: int = 0

    def by_name(self):
        return {s.name: s for s in self.scores}

    def as_rows(self):
        return [{"class": s.name, "code": s.code, "TP": s.tp, "FP": s.fp, "FN": s.fn,
                 "precision": round(s.precision, 2), "recall": round(s.recall, 2), "F1": round(s.f1, 2)}
                for s in self.scores]


def _collapse(codes):
    """Map every code outside the ground classes to 'other'."""
    codes = np.asarray(codes).astype(np.int64)
    return np.where(np.isin(codes, EVALUATED), codes, C.OTHER)


def evaluate(predicted, reference, classes=EVALUATED, unscored=UNSCORED):
    """Score *predicted* against *reference*, both (N,) class codes.

    Parameters
    ----------
    predicted, reference : ndarray (N,) int
        Class codes of the same points in the same order; codes outside *classes* count as
        'other'.
    classes : tuple of int
        Classes scored, in the order of the tables.
    unscored : tuple of int
        Reference codes left out of every count (default ``UNSCORED``, code 0): a point the
        reference does not label cannot make a prediction right or wrong. Pass ``()`` to score
        every point (code 0 then counts as 'other').

    Returns
    -------
    Evaluation
        ``n_points`` is the number of points scored, ``n_unscored`` the number left out.
    """
    predicted = np.asarray(predicted)
    reference = np.asarray(reference)
    if predicted.shape != reference.shape:
        raise InputError(f"Prediction and reference have different numbers of points "
                         f"({len(predicted)} and {len(reference)}); they must be the same cloud.")
    scored = ~np.isin(reference, np.asarray(unscored, dtype=np.int64))
    p, r = _collapse(predicted[scored]), _collapse(reference[scored])
    labels = tuple(classes) + (C.OTHER,)
    lut = np.full(256, len(labels) - 1, dtype=np.int64)
    for i, c in enumerate(labels):
        lut[c] = i
    k = len(labels)
    confusion = np.bincount(lut[r] * k + lut[p], minlength=k * k).reshape(k, k)
    return Evaluation(scores=_scores(confusion, classes), confusion=confusion, labels=labels, n_points=len(p),
                      n_unscored=int(len(reference) - len(p)))


def _scores(confusion, classes):
    """Per-class TP, FP, FN of a (K, K) *confusion* matrix (reference rows) whose first
    len(*classes*) rows are *classes*, in that order."""
    scores = []
    for i, c in enumerate(classes):
        tp = int(confusion[i, i])
        scores.append(ClassScores(code=c, tp=tp, fp=int(confusion[:, i].sum() - tp),
                                  fn=int(confusion[i, :].sum() - tp)))
    return scores


def pool(evaluations):
    """One Evaluation over several, as if their points were one cloud (confusion matrices summed).

    Parameters
    ----------
    evaluations : sequence of Evaluation
        Non-empty, all over the same ``labels``.

    Returns
    -------
    Evaluation
    """
    evaluations = list(evaluations)
    labels = evaluations[0].labels
    if any(ev.labels != labels for ev in evaluations):
        raise ValueError("evaluations over different classes cannot be pooled")
    confusion = sum(ev.confusion for ev in evaluations)
    return Evaluation(scores=_scores(confusion, labels[:-1]), confusion=confusion, labels=labels,
                      n_points=sum(ev.n_points for ev in evaluations),
                      n_unscored=sum(ev.n_unscored for ev in evaluations))


def evaluate_files(predicted_path, reference_path, reference_field="classification", unscored=UNSCORED):
    """Evaluate a classified LAS/LAZ against a reference cloud with the same points.

    Points whose reference code is in *unscored* (default code 0, "not labelled") are left out
    of every count, as in :func:`evaluate`.
    """
    from .io import read_cloud

    pred = read_cloud(predicted_path)
    ref = read_cloud(reference_path)
    if ref.n_points != pred.n_points:
        raise InputError(f"'{predicted_path}' has {pred.n_points} points and '{reference_path}' "
                         f"{ref.n_points}; the reference must hold the same points in the same order.")
    names = list(ref.las.point_format.dimension_names)
    if reference_field not in names:
        raise InputError(f"Reference '{reference_path}' has no dimension '{reference_field}'; "
                         f"it has: {', '.join(names)}.")
    if not np.allclose(pred.absolute_xyz()[:: max(1, pred.n_points // 1000)],
                       ref.absolute_xyz()[:: max(1, ref.n_points // 1000)], atol=0.01):
        raise InputError("The reference's points are not those of the prediction (coordinates differ); "
                         "give the reference of the same scan.")
    return evaluate(np.asarray(pred.las.classification), np.asarray(ref.las[reference_field]), unscored=unscored)


def format_table(evaluation, title="Urban Ground", paper=False):
    """The layout of the paper's Tables 5-9: class, precision, recall, F1 (percent)."""
    lines = [f"{title}", f"{'class':10s} {'TP':>9s} {'FP':>8s} {'FN':>8s} {'precision':>9s} {'recall':>7s} {'F1':>7s}"
             + ("   paper P     R     F1" if paper else "")]
    for s in evaluation.scores:
        row = f"{s.name:10s} {s.tp:9d} {s.fp:8d} {s.fn:8d} {s.precision:9.2f} {s.recall:7.2f} {s.f1:7.2f}"
        if paper and s.code in PAPER_TABLE9:
            pp, pr, pf = PAPER_TABLE9[s.code]
            row += f"   {pp:7.2f} {pr:5.2f} {pf:6.2f}"
        lines.append(row)
    return "\n".join(lines)


def format_confusion(evaluation):
    names = [C.CLASS_NAMES.get(c, str(c)) for c in evaluation.labels]
    head = "reference \\ predicted " + " ".join(f"{n:>9s}" for n in names)
    rows = [head]
    for i, n in enumerate(names):
        rows.append(f"{n:21s} " + " ".join(f"{v:9d}" for v in evaluation.confusion[i]))
    return "\n".join(rows)
