"""Progress callbacks from the helper's long calls (the cross field and the planariser):
fractions in order, cancellation through Progress, a callback's own exception, and calls
from another thread."""

import threading

import numpy as np
import pytest

import sspq_workbench as sspq
from lifted_quad_grids import lifted_quad_grid
from sspq_workbench._native import helper
from sspq_workbench.field.conjugate_field import conjugate_field
from sspq_workbench.errors import Cancelled
from sspq_workbench.fabrication.planarize import planarize
from sspq_workbench.progress import Progress


@pytest.fixture(scope="module")
def dome():
    V, F = sspq.sample("dome", faces=20000)
    return V, F, sspq.curvature(V, F)


@pytest.fixture(scope="module")
def panels():
    """A lifted 500 mm grid on a dome: twisted quads the planariser needs many steps for."""
    V, F = sspq.sample("dome", faces=3000)
    return lifted_quad_grid(V, F, 500.0), V, F


def cross_field(dome, **options):
    V, F, (k1, k2, d1, _) = dome
    return helper.cross_field(V, F, k1, k2, d1, 1e4, 3 ** 0.5, 0.05, **options)


def planarize_polygons(panels, **options):
    quads, V, F = panels
    return helper.planarize_polygon_mesh(quads.V, quads.start, quads.index,
                                         helper.ReferenceTree(V, F), 0.5, 1000, 100.0, 1.0,
                                         1000.0, 0.01, 0.1, 5, **options)


class Recorder:
    """A helper callback: records the fractions and the threads it is called on; says stop
    (returns `answer`) from call number stop_at on."""

    def __init__(self, stop_at=None, answer=False):
        self.fractions, self.threads = [], []
        self.stop_at, self.answer = stop_at, answer

    def __call__(self, fraction):
        self.fractions.append(fraction)
        self.threads.append(threading.get_ident())
        return self.answer if len(self.fractions) == self.stop_at else True


class Boom(Exception):
    pass


class ExplodingProgress(Progress):
    def _show(self, stage, fraction):
        raise Boom("from the progress bar")


def test_cross_field_reports_increasing_fractions_and_the_same_field(dome):
    every = Recorder()
    field = cross_field(dome, progress=every, progress_interval=0.0)
    f = np.array(every.fractions)
    # The stages' ends, the solver's levels and its 13 to 23 iterations.
    assert len(f) > 20
    assert f[0] == 0.0 and f[-1] == 1.0
    assert np.all(np.diff(f) >= 0) and np.all((0 <= f) & (f <= 1))
    assert len(np.unique(f)) > 15
    plain = cross_field(dome)
    np.testing.assert_array_equal(field["c1"], plain["c1"])
    np.testing.assert_array_equal(field["smoothed"]["vertices"], plain["smoothed"]["vertices"])
    throttled = Recorder()  # the default interval: the first report and the end get through
    cross_field(dome, progress=throttled)
    assert 2 <= len(throttled.fractions) <= len(f)
    assert throttled.fractions[0] == 0.0 and throttled.fractions[-1] == 1.0


def test_planariser_reports_every_iteration_and_a_none_return_goes_on(panels):
    every = Recorder(stop_at=1, answer=None)  # None is no request to stop
    out = planarize_polygons(panels, progress=every, progress_interval=0.0)
    f = np.array(every.fractions)
    iterations = len(out["max_deviation"]) - 1
    assert out["stop_reason"] == "tolerance" and iterations > 5
    assert len(f) == iterations + 2  # the start, one per iteration, the end
    assert f[0] == 0.0 and f[-1] == 1.0 and np.all(np.diff(f) >= 0)
    np.testing.assert_array_equal(out["V"], planarize_polygons(panels)["V"])


@pytest.mark.parametrize("stop_at", [1, 2, 12])
def test_a_false_return_raises_cancelled_and_the_callback_is_not_called_again(dome, panels,
                                                                               stop_at):
    for run, name in ((cross_field, "cross field"), (planarize_polygons, "planarisation")):
        recorder = Recorder(stop_at=stop_at)
        with pytest.raises(Cancelled, match=f"cancelled during the {name}"):
            run(dome if run is cross_field else panels, progress=recorder,
                progress_interval=0.0)
        assert len(recorder.fractions) == stop_at


def test_a_cancelled_progress_raises_cancelled_from_both_wrappers(dome, panels):
    V, F, _ = dome
    quads, ref_V, ref_F = panels
    for run in (lambda p: conjugate_field(V, F, progress=p),
                lambda p: planarize(quads, ref_V, ref_F, progress=p)):
        progress = Progress()
        progress.start(["work"])
        progress.stage("work")
        progress.cancel()
        # The Progress's own message (as progress.check() says it), not the helper's.
        with pytest.raises(Cancelled, match="^cancelled by the user during work$"):
            run(progress)
        # Not cancelled: the wrappers show the helper's fractions as the stage's.
        progress = Progress()
        progress.start(["before", "work"])
        progress.stage("before")
        progress.stage("work")
        result = run(progress)
        shown = [fraction for stage, fraction in progress.history if stage == "work"]
        assert result is not None and len(shown) >= 2
        assert shown[0] == 0.5 and all(0.5 <= s <= 1.0 for s in shown)


def test_an_exception_in_the_callback_propagates_as_itself(dome, panels):
    V, F, _ = dome
    quads, ref_V, ref_F = panels

    def explode(fraction):
        if fraction > 0.05:
            raise Boom("at %.2f" % fraction)
        return True

    with pytest.raises(Boom, match="at 0"):
        cross_field(dome, progress=explode, progress_interval=0.0)
    with pytest.raises(Boom, match="from the progress bar"):
        conjugate_field(V, F, progress=ExplodingProgress())
    with pytest.raises(Boom, match="from the progress bar"):
        planarize(quads, ref_V, ref_F, progress=ExplodingProgress())
    # Still usable afterwards.
    assert cross_field(dome)["c1"].shape == (len(F), 3)


def test_bad_progress_arguments_are_rejected(dome):
    with pytest.raises(TypeError, match="progress must be a callable"):
        cross_field(dome, progress=3)
    with pytest.raises(ValueError, match="progress interval"):
        cross_field(dome, progress=Recorder(), progress_interval=-1.0)


def test_called_from_a_thread_the_callback_runs_there_and_can_be_cancelled_from_outside(dome):
    V, F, _ = dome
    shown, resume = threading.Event(), threading.Event()

    class BlockingProgress(Progress):
        """Holds the worker inside its first report until the main thread has acted."""

        def __init__(self):
            super().__init__()
            self.threads = set()

        def _show(self, stage, fraction):
            self.threads.add(threading.get_ident())
            if not shown.is_set():
                shown.set()
                assert resume.wait(60)

    outcome = {}

    def work(progress):
        try:
            outcome["field"] = conjugate_field(V, F, progress=progress)
        except Exception as exc:  # noqa: BLE001 (the test inspects it)
            outcome["error"] = exc

    # Not cancelled: the main thread runs Python while the worker waits in the callback.
    progress = BlockingProgress()
    worker = threading.Thread(target=work, args=(progress,))
    worker.start()
    assert shown.wait(60)
    assert sum(range(1000)) == 499500
    resume.set()
    worker.join(60)
    assert not worker.is_alive()
    assert outcome["field"].u.shape == (len(F), 3)
    assert progress.threads == {worker.ident}

    # Cancelled by the main thread while the worker is inside the helper.
    shown.clear(), resume.clear(), outcome.clear()
    progress = BlockingProgress()
    worker = threading.Thread(target=work, args=(progress,))
    worker.start()
    assert shown.wait(60)
    progress.cancel()
    resume.set()
    worker.join(60)
    assert not worker.is_alive()
    assert isinstance(outcome.get("error"), Cancelled) and "field" not in outcome
