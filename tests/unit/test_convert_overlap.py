"""convert checks the input shell on a worker thread beside the remesh and fabricate
(convert.overlap_rule): the same report as in order, progress from the calling thread only
and in order, each branch's error with its own message, no thread left running, and
sequential runs where the BLAS may not be called from two threads (blas_threads)."""

import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

import sspq_workbench as sspq
from sspq_workbench import blas_threads
from sspq_workbench.errors import InvalidMeshError, ParameterisationError
from sspq_workbench.progress import CallbackProgress
from sspq_workbench.samples import bundled_sample_path

convert_module = sys.modules["sspq_workbench.convert"]
# The folder this process imports sspq_workbench from (a checkout, or a venv's
# site-packages), for the subprocesses.
PACKAGE_PARENT = str(Path(sspq.__file__).resolve().parents[1])
# Debian's reference BLAS and LAPACK (libblas3, liblapack3): safe from any number of threads.
REFERENCE_BLAS = ("/usr/lib/x86_64-linux-gnu/blas", "/usr/lib/x86_64-linux-gnu/lapack")
WORKER = "sspq-input-check"

# Both orders on the 3000-face dome at about 100 panels; prints the two summaries without
# their timings (and the choice itself) as JSON.
BOTH_ORDERS = """
import json, sys, tempfile
import sspq_workbench as sspq
from sspq_workbench.convert import convert, default_panel_size
V, F = sspq.sample("dome", faces=3000)
summaries = []
for overlap in (False, True):
    with tempfile.TemporaryDirectory() as out:
        s = dict(convert((V, F), out, panel_size=default_panel_size(V, F, 100), step=False,
                         overlap=overlap).summary)
    assert s.pop("overlap") is overlap
    s.pop("timings_s")
    for check in s["self_support"].values():
        check.pop("seconds")
    summaries.append(s)
print(json.dumps(summaries, sort_keys=True))
"""


def _both_orders_env():
    """The environment for BOTH_ORDERS: this one if its BLAS may be called from two threads,
    else one on the reference BLAS; None where there is none."""
    env = dict(os.environ, PYTHONPATH=PACKAGE_PARENT)
    if blas_threads.blas_thread_safety()[0]:
        return env
    if not all(os.path.isdir(path) for path in REFERENCE_BLAS):
        return None
    env["LD_LIBRARY_PATH"] = os.pathsep.join(
        [*REFERENCE_BLAS, *filter(None, [os.environ.get("LD_LIBRARY_PATH")])])
    return env


def test_the_concurrent_convert_writes_the_sequential_report_bit_for_bit():
    env = _both_orders_env()
    if env is None:
        pytest.skip("no BLAS here may be called from two threads (blas_threads)")
    run = subprocess.run([sys.executable, "-c", BOTH_ORDERS], capture_output=True, text=True,
                         env=env, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    sequential, concurrent = json.loads(run.stdout.strip().splitlines()[-1])
    assert sequential["self_support"]["input"]["max_rel_residual"] > 0   # a real check ran
    assert concurrent == sequential     # every number, every verdict: the same bits


def test_the_reference_blas_may_be_called_from_two_threads():
    if not all(os.path.isdir(path) for path in REFERENCE_BLAS):
        pytest.skip("Debian's reference BLAS and LAPACK are not installed")
    code = ("import numpy, scipy.linalg, sspq_workbench._sspq\n"
            "from sspq_workbench.blas_threads import blas_thread_safety\n"
            "print(blas_thread_safety()[0])")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=PACKAGE_PARENT,
                                  LD_LIBRARY_PATH=os.pathsep.join(REFERENCE_BLAS)),
                         timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.split()[-1] == "True"


def test_a_single_threaded_openblas_counts_as_unsafe():
    # Debian's libopenblas0-serial is the project's BLAS (tools/install_deps.sh): if this
    # process runs on it, two threads may not call it (wrong products, measured).
    serial = [path for path in blas_threads.loaded_libraries() or []
              if "openblas" in os.path.basename(path) and "openblas-serial" in path]
    if not serial:
        pytest.skip("this process does not run on Debian's libopenblas0-serial")
    assert blas_threads._openblas_build(serial[0]) == 0
    safe, reason = blas_threads.blas_thread_safety()
    assert not safe and "single-threaded OpenBLAS" in reason
    assert convert_module.overlap_rule() == (False, reason)


def test_the_rule_needs_a_safe_blas_and_two_cpus(monkeypatch):
    monkeypatch.setattr(convert_module, "blas_thread_safety", lambda: (False, "not this one"))
    assert convert_module.overlap_rule() == (False, "not this one")
    monkeypatch.setattr(convert_module, "blas_thread_safety", lambda: (True, "safe"))
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {3})
    assert convert_module.overlap_rule() == (False, "this process may use 1 CPU")
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 5})
    assert convert_module.overlap_rule() == (True, "safe, and 2 CPUs")


def test_overlap_on_an_unsafe_blas_is_refused_before_any_work(tmp_path, monkeypatch):
    monkeypatch.setattr(convert_module, "blas_thread_safety",
                        lambda: (False, "the BLAS x is a single-threaded OpenBLAS build"))
    monkeypatch.setattr(convert_module, "remesh", _not_called)
    with pytest.raises(ValueError, match="overlap=True needs a BLAS that two threads may "
                                         "call at once: the BLAS x is a single-threaded"):
        sspq.convert(_small_shell(), tmp_path / "out", overlap=True, step=False)
    with pytest.raises(TypeError, match="overlap must be None, True or False, got 'yes'"):
        sspq.convert(_small_shell(), tmp_path / "out", overlap="yes", step=False)
    assert not (tmp_path / "out").exists()


def test_progress_comes_in_order_from_the_calling_thread_while_the_check_runs(
        tmp_path, monkeypatch):
    # FreeCAD's progress bar pumps GUI events: only the thread that called convert may
    # call it. The check is a stand-in (no BLAS), slower than the small remesh and fabricate,
    # so that the self_support stage waits for the worker.
    checked = _stand_in_check(monkeypatch, seconds=1.0)
    calls = []
    progress = CallbackProgress(lambda stage, fraction: calls.append(
        (stage, fraction, threading.current_thread().name)))
    result = sspq.convert(_small_shell(), tmp_path / "out", panel_size=1500.0, step=False,
                          overlap=True, progress=progress)
    assert result.summary["overlap"] is True
    assert checked == [WORKER]
    assert {name for _, _, name in calls} == {threading.current_thread().name}
    stages = [stage for stage, _, _ in calls]
    assert [s for k, s in enumerate(stages) if k == 0 or s != stages[k - 1]] == [
        "read", "remesh", "fabricate", "self_support"]
    fractions = [fraction for _, fraction, _ in calls]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert result.summary["self_support"]["input"]["max_rel_residual"] == 0.125
    assert _workers() == []


def test_a_failed_remesh_waits_for_the_check_and_raises_its_own_error(tmp_path, monkeypatch):
    checked = _stand_in_check(monkeypatch, seconds=0.5)

    def failing_remesh(*args, **kwargs):
        raise ParameterisationError("no integer-grid map for this panel size")

    monkeypatch.setattr(convert_module, "remesh", failing_remesh)
    with pytest.raises(ParameterisationError, match="no integer-grid map for this panel"):
        sspq.convert(_small_shell(), tmp_path / "out", step=False, overlap=True)
    assert checked == [WORKER] and _workers() == []   # the check ended before convert did
    assert not (tmp_path / "out").exists()


def test_a_failed_check_raises_its_own_error_and_writes_nothing(tmp_path, monkeypatch):
    def failing_check(V, F, **kwargs):
        if kwargs.get("material") == "shell":
            raise InvalidMeshError("face 17 of the shell has zero area")
        return real_check(V, F, **kwargs)

    real_check = convert_module.check_self_supporting
    monkeypatch.setattr(convert_module, "blas_thread_safety", lambda: (True, "stand-in"))
    monkeypatch.setattr(convert_module, "check_self_supporting", failing_check)
    for overlap in (False, True):   # the same error either way
        with pytest.raises(InvalidMeshError, match="face 17 of the shell has zero area"):
            sspq.convert(_small_shell(), tmp_path / "out", panel_size=1500.0, step=False,
                         overlap=overlap)
        assert not (tmp_path / "out").exists() and _workers() == []


def test_when_both_branches_fail_the_remesh_error_comes_first(tmp_path, monkeypatch):
    # As in order: the remesh fails before the check would have run.
    def failing_check(V, F, **kwargs):
        raise InvalidMeshError("the check's error")

    def failing_remesh(*args, **kwargs):
        time.sleep(0.2)       # the check has failed by now
        raise ParameterisationError("the remesh's error")

    monkeypatch.setattr(convert_module, "blas_thread_safety", lambda: (True, "stand-in"))
    monkeypatch.setattr(convert_module, "check_self_supporting", failing_check)
    monkeypatch.setattr(convert_module, "remesh", failing_remesh)
    with pytest.raises(ParameterisationError, match="the remesh's error"):
        sspq.convert(_small_shell(), tmp_path / "out", step=False, overlap=True)
    assert _workers() == []


def _small_shell():
    """The bundled dome (mm)."""
    return sspq.read_mesh(bundled_sample_path("dome"))


def _not_called(*args, **kwargs):
    raise AssertionError("the remesh ran")


def _workers():
    return [t for t in threading.enumerate() if t.name.startswith(WORKER)]


def _stand_in_check(monkeypatch, seconds):
    """Make convert's checks stand-ins (no BLAS, so overlap=True is allowed here): the
    shell's takes `seconds` and records the thread it ran on. Returns that record."""
    checked = []
    real_check = convert_module.check_self_supporting

    def check(V, F, **kwargs):
        if kwargs.get("material") != "shell":
            return real_check(V, F, **kwargs)   # the panels', in the calling thread
        time.sleep(seconds)
        checked.append(threading.current_thread().name.rsplit("_", 1)[0])
        return _CheckStandIn()

    monkeypatch.setattr(convert_module, "blas_thread_safety", lambda: (True, "stand-in"))
    monkeypatch.setattr(convert_module, "check_self_supporting", check)
    return checked


class _CheckStandIn:
    def to_dict(self):
        return {"self_supporting": True, "max_rel_residual": 0.125, "seconds": 0.0}
