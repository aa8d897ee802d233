"""Progress and cancellation of long computations, for scripts, tests and FreeCAD's GUI.

A computation that takes a while is given a Progress and calls, in this order:

    progress.start(["curvature", "field", "shape"])   # the stage names, in order
    progress.stage("curvature")     # a stage begins (checks for cancellation first)
    progress.update(0.5)            # optional: share of the current stage done, 0..1
    progress.check()                # raises sspq_workbench.errors.Cancelled when asked to
    ...
    progress.finish()               # always, also after an exception (use `with`)

`with progress.run(stages):` does start and finish. The base class records what happened
and never cancels; subclasses show it (FreeCAD's progress bar: sspq_workbench.gui.progress)
or call a function (CallbackProgress). `cancel()` asks the computation to stop: the next
stage(), update() or check() raises Cancelled, which the caller reports as one line and
which leaves the document as it was (the commands abort their undo transaction).

Nothing here imports FreeCAD.
"""

import contextlib
import time

from .errors import Cancelled


class Progress:
    """Stage names, the overall fraction done, and a cancellation request (see the module
    docstring). Subclasses override `_show(stage, fraction)` and, to ask the user,
    `_cancel_requested()`."""

    def __init__(self):
        self.stages = []
        self.current = None
        self.fraction = 0.0        # of the whole computation, 0..1
        self.history = []          # (stage, overall fraction) as shown, in order
        self.started_at = None
        self._cancelled = False

    # --- what computations call ---
    def start(self, stages):
        self.stages = list(stages)
        self.current = None
        self.fraction = 0.0
        self.history = []
        self.started_at = time.perf_counter()
        self._cancelled = False

    def stage(self, name):
        """The stage `name` (one of the names given to start) begins."""
        self.check()
        if name not in self.stages:
            self.stages.append(name)
        self.current = name
        self._set(self.stages.index(name) / max(len(self.stages), 1))

    def update(self, stage_fraction):
        """The current stage is `stage_fraction` (0..1) done."""
        self.check()
        index = self.stages.index(self.current) if self.current in self.stages else 0
        share = min(max(float(stage_fraction), 0.0), 1.0)
        self._set((index + share) / max(len(self.stages), 1))

    def check(self):
        """Raise Cancelled if cancellation was asked for."""
        if not self._cancelled and self._cancel_requested():
            self._cancelled = True
        if self._cancelled:
            raise self._cancelled_error()

    def finish(self):
        if not self._cancelled:
            self._set(1.0)
        self.current = None

    @contextlib.contextmanager
    def run(self, stages):
        self.start(stages)
        try:
            yield self
        finally:
            self.finish()

    def reporter(self, min_interval=0.25):
        """A function fraction -> bool for a compiled stage to call from its inner loop
        (e.g. once per solver iteration, with the share of the stage done): it shows the
        fraction at most once per `min_interval` seconds and returns False once
        cancellation was asked for, so that the stage can stop and raise Cancelled. The
        helper's long calls take it as their `progress` argument (cpp_helper/src/
        progress_callback.h): they call it from the calling thread, with the GIL held, at
        most 20 times a second, and raise Cancelled when it returns False."""
        last = [-float("inf")]

        def report(stage_fraction):
            now = time.perf_counter()
            if now - last[0] >= min_interval:
                last[0] = now
                try:
                    self.update(stage_fraction)
                except Cancelled:
                    return False
            return not self._cancelled

        return report

    # --- what the user side calls ---
    def cancel(self):
        """Ask the running computation to stop at its next check."""
        self._cancelled = True

    @property
    def cancelled(self):
        return self._cancelled

    @property
    def elapsed(self):
        return 0.0 if self.started_at is None else time.perf_counter() - self.started_at

    def _cancelled_error(self):
        where = f" during {self.current}" if self.current else ""
        return Cancelled(f"cancelled by the user{where}")

    # --- what subclasses override ---
    def _show(self, stage, fraction):
        pass

    def _cancel_requested(self):
        return False

    def _set(self, fraction):
        self.fraction = fraction
        self.history.append((self.current, fraction))
        self._show(self.current, fraction)


class CallbackProgress(Progress):
    """Calls report(stage, fraction) at each step; cancels when should_cancel() is true (or
    when report returns False)."""

    def __init__(self, report=None, should_cancel=None):
        super().__init__()
        self._report = report
        self._should_cancel = should_cancel

    def _show(self, stage, fraction):
        if self._report is not None and self._report(stage, fraction) is False:
            self._cancelled = True

    def _cancel_requested(self):
        return self._should_cancel is not None and bool(self._should_cancel())


@contextlib.contextmanager
def reporting(progress):
    """`with reporting(progress) as report: helper.call(..., progress=report)`: the reporter
    of the Progress `progress` (None for None) for a helper call, and the helper's Cancelled
    turned into the one progress.check() raises, whose message says who cancelled and in
    which stage."""
    _check_progress(progress)
    try:
        yield None if progress is None else progress.reporter()
    except Cancelled:
        if progress is not None and progress.cancelled:
            raise progress._cancelled_error() from None
        raise


def _check_progress(progress):
    """TypeError unless progress is None or a Progress."""
    if progress is not None and not isinstance(progress, Progress):
        raise TypeError("progress must be None or a sspq_workbench.progress.Progress (e.g. "
                        f"CallbackProgress(report)), got {type(progress).__name__}")


def as_progress(progress):
    """`progress`, or a silent Progress when it is None; TypeError for anything else."""
    _check_progress(progress)
    return Progress() if progress is None else progress
