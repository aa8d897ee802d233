"""The fast subset of the hostile-input corpus (tests/fuzz/cases.py), each case in a worker
process with a time and memory limit: no crash, hang, traceback or non-finite output. The
whole corpus is `make fuzz`."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases as corpus  # noqa: E402
import run_fuzz  # noqa: E402


def test_the_fast_subset_has_no_crash_hang_traceback_or_non_finite_output():
    cases = corpus.all_cases()
    indices = corpus.fast_subset(cases)
    assert len(cases) >= 1000 and 250 <= len(indices) <= 500
    results = run_fuzz.run(indices, jobs=2, timeout=120.0, memory_gb=6.0)
    assert sorted(results) == sorted(indices)
    bad = run_fuzz.failures(cases, results)
    assert not bad, "\n".join(f"{outcome}: {case.name} ({case.op}): {detail}"
                              for _i, case, outcome, detail in bad)
    outcomes = {outcome for outcome, _detail, _seconds in results.values()}
    assert outcomes == {"success", "clean error"}
