"""What every libigl peer script does around its one libigl call: read the arguments, time
the call, name the libigl version. Runs inside bench/.venv like the peers themselves."""

import sys
import time


def input_and_output_paths(argv, usage):
    """(IN.npz, OUT.npz) from `prog IN.npz OUT.npz`, or None after printing `usage`."""
    if len(argv) != 3:
        print(usage, file=sys.stderr)
        return None
    return argv[1], argv[2]


def timed_calls(call, repeats):
    """(result of the last call, list of seconds of each call): call() run max(1, repeats)
    times, because the median of a few calls is steadier on the shared machine."""
    times = []
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return result, times


def libigl_version():
    """The installed libigl package version, 'unknown' if its metadata is missing."""
    try:
        from importlib.metadata import version
        return version("libigl")
    except Exception:  # pragma: no cover - metadata missing in an odd install
        return "unknown"

