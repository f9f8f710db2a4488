"""Progress across the stages of a long run, and the seconds each stage took.

One helper for the classifier's pipeline, the audit and the strips. A progress callback
takes the fraction done (0-1) and may raise :class:`~urban_ground.core.errors.Cancelled`;
these helpers only forward it, so cancelling works wherever a stage reports.
"""
import time

__all__ = ["Stages", "span"]


def span(progress, lo, hi):
    """A progress callback for a step that covers *lo*..*hi* of *progress*, or None.

    Parameters
    ----------
    progress : callable(float) or None
    lo, hi : float
        The part of *progress*'s range (0-1) that the step's own 0-1 maps onto.
    """
    if progress is None:
        return None
    return lambda fraction: progress(lo + (hi - lo) * float(fraction))


class Stages:
    """Named stages, each a share of the whole run.

    Parameters
    ----------
    shares : dict str -> float
        Stage name -> its share of the progress (normalised to sum to 1).
    progress : callable(float), optional
        Gets the fraction of the whole run (or, with *per_stage*, of the current stage).
    on_stage : callable(str), optional
        Called with each stage's name when it starts (a multi-step feedback's next step).
    per_stage : bool
        Report each stage's own 0-1 instead of the run's, and 1.0 when it ends.

    Attributes
    ----------
    seconds : dict str -> float
        Wall seconds of every finished stage.

    Examples
    --------
    >>> st = Stages({"read": 1, "work": 3})
    >>> st.start("read"); st(0.5); st.start("work"); st.finish()
    >>> sorted(st.seconds)
    ['read', 'work']
    """

    def __init__(self, shares, progress=None, on_stage=None, per_stage=False):
        total = float(sum(shares.values()))
        if total <= 0:
            raise ValueError("the stages' shares must add up to more than 0")
        self.shares = {name: share / total for name, share in shares.items()}
        self.progress, self.on_stage, self.per_stage = progress, on_stage, per_stage
        self.seconds = {}
        self.done = 0.0
        self.name = None
        self._t0 = None

    def start(self, name):
        """End the current stage (if any) and start *name*."""
        if name not in self.shares:
            raise ValueError(f"unknown stage {name!r}; the stages are {', '.join(self.shares)}")
        if self.per_stage and self.progress and self.name is not None:
            self.progress(1.0)  # the stage before is complete
        self.finish()
        self.name, self._t0 = name, time.perf_counter()
        if self.on_stage:
            self.on_stage(name)
        self(0.0)

    def __call__(self, fraction):
        """Report *fraction* (0-1) of the current stage."""
        if not self.progress or self.name is None:
            return
        fraction = min(1.0, float(fraction))
        self.progress(fraction if self.per_stage else min(1.0, self.done + self.shares[self.name] * fraction))

    def part(self, lo, hi):
        """A progress callback for a sub-step that covers *lo*..*hi* of the current stage."""
        return lambda fraction: self(lo + (hi - lo) * float(fraction))

    def finish(self):
        """End the current stage: its seconds are recorded and its share is done."""
        if self.name is not None:
            self.seconds[self.name] = time.perf_counter() - self._t0
            self.done += self.shares[self.name]
            self.name = None
