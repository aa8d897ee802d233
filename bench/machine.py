"""The machine a benchmark ran on, and the report helpers the bench scripts share.

    from machine import machine_info, machine_summary   # bench/ is on sys.path when a
                                                         # script in bench/ runs

The machine is shared, so the load average goes into every report: it tells the reader how
far the times may be off (up to about 2x on a busy machine).
"""

import datetime
import os
import platform
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def cpu_model():
    """The 'Model name' line of lscpu, or 'unknown' where lscpu is missing."""
    try:
        text = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    except OSError:
        return "unknown"
    return next((line.split(":", 1)[1].strip() for line in text.splitlines()
                 if line.startswith("Model name:")), "unknown")


def git_commit():
    """Short hash of HEAD (the working tree may differ), or '' outside a git checkout."""
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def machine_info():
    """CPU model, cores, load average (1, 5, 15 min) now, software versions, date, commit."""
    return {"cpu": cpu_model(), "cores": os.cpu_count(),
            "load_average": [round(x, 2) for x in os.getloadavg()],
            "python": platform.python_version(), "numpy": np.__version__,
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS", "unset"),
            "date": datetime.date.today().isoformat(), "commit": git_commit()}


def machine_summary(info=None):
    """One line for a report: 'CPU, N cores, Python x, numpy y'."""
    info = info or machine_info()
    return (f"{info['cpu']}, {info['cores']} cores, Python {info['python']}, "
            f"numpy {info['numpy']}")


def kept_tail(path, *headings):
    """The hand-written end of a generated report: the text of `path` from the first of
    `headings` found in it (in the order given), else an empty Discussion to be written."""
    old = path.read_text() if path.exists() else ""
    for heading in headings:
        if heading in old:
            return old[old.index(heading):]
    return "## Discussion\n\n(to be written)\n"


def load_summary(info):
    """'load average a / b / c before and d / e / f after (1/5/15 min; ...)' of a run whose
    machine_info() was taken at its start and os.getloadavg() at its end (info['load_after'])."""
    def triple(load):
        return " / ".join(f"{x:.2f}" for x in load)
    return (f"load average {triple(info['load_average'])} before and "
            f"{triple(info['load_after'])} after (1/5/15 min; the machine is shared)")
