"""One benchmark run in a fresh Python process, so that an exception, a MemoryError, a crash
of the helper or a time limit ends that run only and is recorded:

    from isolated_run import run_isolated   # bench/ is on sys.path when a script in bench/
    row = run_isolated([__file__, "--one", name], timeout=600)      # runs

The script runs itself with `args` and prints its result as JSON on the last line of its
standard output. run_isolated returns that dict, or {"error": ...}: "timeout after T s", or
the last line of standard error with the exit status; with "wall_s", the run's wall time.
"""

import json
import subprocess
import sys
import time


def run_isolated(args, timeout):
    start = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, *args], capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"timeout after {timeout:g} s", "wall_s": time.perf_counter() - start}
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"])[-1]
        return {"error": f"{last} (exit status {proc.returncode}, after {wall:.0f} s)",
                "wall_s": wall}
    return dict(json.loads(proc.stdout.strip().splitlines()[-1]), wall_s=wall)
