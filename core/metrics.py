"""Point-by-point evaluation against a reference (paper section 4.3, Eqs. 2-4).

precision = TP / (TP + FP), recall = TP / (TP + FN), F1 = 2 P R / (P + R), per class,
over clouds with the same points in the same order.
"""
import dataclasses

import numpy as np

from . import classes as C
from .errors import InputError

__all__ = ["EVALUATED", "ClassScores", "Evaluation", "evaluate", "evaluate_files", "format_table",
           "format_confusion", "PAPER_TABLE9"]

#: classes scored, in the order of the paper's tables
EVALUATED = (C.ROAD, C.SIDEWALK, C.CURB, C.TREAD, C.RISER, C.RAMP)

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
    scores: list          # ClassScores, in EVALUATED order
    confusion: np.ndarray  # (K, K) reference rows x predicted columns, over `labels`
    labels: tuple          # class codes of the confusion matrix rows/columns
    n_points: int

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


def evaluate(predicted, reference, classes=EVALUATED):
    """Score *predicted* against *reference*, both (N,) class codes.

    Returns
    -------
    Evaluation
    """
    predicted = np.asarray(predicted)
    reference = np.asarray(reference)
    if predicted.shape != reference.shape:
        raise InputError(f"Prediction and reference have different numbers of points "
                         f"({len(predicted)} and {len(reference)}); they must be the same cloud.")
    p, r = _collapse(predicted), _collapse(reference)
    labels = tuple(classes) + (C.OTHER,)
    lut = np.full(256, len(labels) - 1, dtype=np.int64)
    for i, c in enumerate(labels):
        lut[c] = i
    k = len(labels)
    confusion = np.bincount(lut[r] * k + lut[p], minlength=k * k).reshape(k, k)
    scores = []
    for i, c in enumerate(classes):
        tp = int(confusion[i, i])
        scores.append(ClassScores(code=c, tp=tp, fp=int(confusion[:, i].sum() - tp),
                                  fn=int(confusion[i, :].sum() - tp)))
    return Evaluation(scores=scores, confusion=confusion, labels=labels, n_points=len(p))


def evaluate_files(predicted_path, reference_path, reference_field="classification"):
    """Evaluate a classified LAS/LAZ against a reference cloud with the same points."""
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
    return evaluate(np.asarray(pred.las.classification), np.asarray(ref.las[reference_field]))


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
