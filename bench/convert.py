"""`convert` end to end at scale (issue 16): time and peak memory per stage.

    /usr/bin/python3 bench/convert.py --side before    # in a checkout of the base commit
    /usr/bin/python3 bench/convert.py --side after     # in this checkout
    /usr/bin/python3 bench/convert.py --report --before out/bench/convert_before.json \
        --after out/bench/convert_after.json           # -> docs/benchmarks/convert.md

A side runs sspq_workbench.convert on the dome and L-shape samples (sample(name,
faces=...)) at 20k and 200k faces, at about 500 and about 2000 panels
(panel_size = default_panel_size(V, F, panels)), and the dome at 1e6 faces at about 500
panels (--large; minutes and several GB), each in a fresh process with a time limit, the
STEP file included; raw numbers go to out/bench/convert_<side>.json. Per run: wall time
per stage of convert (read, remesh, fabricate, self_support) and of the three checks
(input shell, panels on their joints, panels as plates), the remesh's parameterisation,
peak RSS per stage (VmHWM, reset at each stage through /proc/self/clear_refs; the largest
of them is convert's peak; the reset also resets getrusage's maxrss, so that is not
used), CPU time per stage (of every thread: on a busy machine it varies far less than the
wall time), the checks' verdicts, largest relative residuals and interior-point steps.
A failure (exception, MemoryError, time limit) is recorded with its message.

--report writes docs/benchmarks/convert.md: the two sides side by side, and the exponent
p of time ~ faces^p per stage, a least-squares fit of log time against log faces over the
sizes that ran (per shell and panel count). A re-run keeps the hand-written
`## Discussion` section.
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from isolated_run import run_isolated  # noqa: E402
from machine import machine_info, machine_summary  # noqa: E402

SHELLS = ("dome", "lshape")
SIZES = (20000, 200000)
PANELS = (500, 2000)
LARGE = (("dome", 1000000, 500),)
TIME_LIMIT = 1800.0                      # seconds per run
STAGES = ("remesh", "fabricate", "self_support")
CHECKS = ("input", "panels", "panels_as_plates")


def _peak_rss_mb():
    """VmHWM of this process in MB (peak resident set since the last reset)."""
    with open("/proc/self/status") as status:
        line = next(line for line in status if line.startswith("VmHWM:"))
    return int(line.split()[1]) / 1024.0


def _reset_peak_rss():
    with open("/proc/self/clear_refs", "w") as clear:
        clear.write("5")


def one_run(name, faces, panels):
    """convert on sample(name, faces) at about `panels` panels, in this process."""
    import sspq_workbench as sspq
    from sspq_workbench.convert import convert, default_panel_size
    from sspq_workbench.progress import Progress

    class StagePeaks(Progress):
        """Records the peak RSS and the CPU time of each stage of convert."""

        def __init__(self):
            super().__init__()
            self.peaks, self.cpu = {}, {}
            self._cpu_start = time.process_time()

        def stage(self, name):
            self._close()
            super().stage(name)

        def finish(self):
            self._close()
            super().finish()

        def _close(self):
            if self.current is not None and self.current not in self.peaks:
                self.peaks[self.current] = _peak_rss_mb()
                self.cpu[self.current] = time.process_time() - self._cpu_start
            _reset_peak_rss()
            self._cpu_start = time.process_time()

    V, F = sspq.sample(name, faces=faces)
    progress = StagePeaks()
    with tempfile.TemporaryDirectory() as out_dir:
        clock = time.perf_counter()
        result = convert((V, F), out_dir, panel_size=default_panel_size(V, F, panels),
                         progress=progress)
        wall = time.perf_counter() - clock
    s = result.summary
    timings = s["timings_s"]
    return {
        "faces": int(len(F)), "panels": int(result.fabricated.mesh.face_count),
        "wall": wall, "overlap": s.get("overlap"),
        "stages": {k: timings[k] for k in ("read",) + STAGES},
        "parameterisation": timings.get("remesh_parameterisation"),
        "step": timings.get("step"),
        "checks": {k: {"seconds": s["self_support"][k]["seconds"],
                       "self_supporting": s["self_support"][k]["self_supporting"],
                       "max_rel_residual": s["self_support"][k]["max_rel_residual"],
                       "iterations": s["self_support"][k]["solver"]["iterations"],
                       "converged": s["self_support"][k]["solver"]["converged"],
                       "edges": s["self_support"][k]["edges"]} for k in CHECKS},
        "stage_peak_rss_mb": progress.peaks, "stage_cpu": progress.cpu,
        "peak_rss_mb": max(progress.peaks.values()),
    }


def run(name, faces, panels, time_limit):
    """One run in a fresh process; a failure or the time limit is recorded as "error"."""
    return run_isolated([__file__, "--one", name, str(faces), str(panels)], time_limit)


def run_side(side, cases, time_limit):
    rows = []
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"convert_{side}.json"
    for name, faces, panels in cases:
        r = run(name, faces, panels, time_limit)
        r.update(name=name, size=faces, target_panels=panels)
        rows.append(r)
        print(f"{side} {name} {faces} {panels}: "
              + (r["error"] if "error" in r else
                 f"wall {r['wall']:.1f} s, " + ", ".join(f"{k} {v:.1f}" for k, v in
                                                         r["stages"].items())
                 + f", peak {r['peak_rss_mb']:.0f} MB"), flush=True)
        # after every run, so that a long side that is stopped keeps what it did
        path.write_text(json.dumps({"side": side, "machine": machine_info(), "rows": rows},
                                   indent=2))
    print(f"-> {path}")


# --- the report -------------------------------------------------------------------------

def _pair(before, after, fmt="{:.1f}"):
    """'before / after' for two values, '-' for a missing one."""
    return " / ".join("-" if v is None else fmt.format(v) for v in (before, after))


def _stage_values(r):
    """Seconds per reported column of one run (None for a failed run)."""
    if r is None or "error" in r:
        return None
    values = {"remesh": r["stages"]["remesh"], "parameterisation": r["parameterisation"],
              "fabricate": r["stages"]["fabricate"]}
    values.update({f"check {k}": r["checks"][k]["seconds"] for k in CHECKS})
    values["self_support"] = r["stages"]["self_support"]
    values["total"] = r["wall"]
    return values


COLUMNS = ("remesh", "parameterisation", "fabricate", "check input", "check panels",
           "check panels_as_plates", "self_support", "total")


def exponent(points):
    """Least-squares slope of log(seconds) against log(faces) over (faces, seconds) points
    (None for fewer than two sizes)."""
    points = [(f, t) for f, t in points if t is not None and t > 0]
    if len({f for f, _ in points}) < 2:
        return None
    x, y = np.log([f for f, _ in points]), np.log([t for _, t in points])
    return float(np.polyfit(x, y, 1)[0])


def report(sides):
    """The markdown of convert.md from {"before": data, "after": data}."""
    keys = []
    by_side = {}
    for side, data in sides.items():
        for r in data["rows"]:
            key = (r["name"], r["size"], r["target_panels"])
            by_side[side, key] = r
            if key not in keys:
                keys.append(key)
    keys.sort(key=lambda k: (k[2], k[0], k[1]))
    lines = ["# convert end to end at scale (issue 16)", "",
             "Generated by `bench/convert.py --report`; each side ran `bench/convert.py "
             "--side NAME` in its own checkout.", ""]
    for side, data in sides.items():
        m = data["machine"]
        lines.append(f"- **{side}**: commit {m['commit']}, {m['date']}, "
                     f"{machine_summary(m)}, load average at the end "
                     f"{', '.join(str(x) for x in m['load_average'])}.")
    lines += ["", "The machine is shared with other sessions working at the same time: a "
              "timing can be off by up to 2x either way from one run to the next, so read "
              "ratios of 3x or more as real, and smaller ones with care.", "",
              "`sspq.sample(name, faces=N)`, `panel_size = default_panel_size(V, F, P)` for "
              "about P panels, `convert((V, F), out_dir, panel_size=...)` with the STEP file, "
              "one fresh process per run. Cells are **before / after** (s; MB). "
              "parameterisation is part of remesh; the three checks make up self_support "
              "(input: the shell; panels: bars on the joints; plates: panel diagonals too). "
              "Peak RSS: the largest over convert's stages (the sample's generation before "
              "it not counted), and of the self-support stage alone.", "",
              "## Time per stage (s) and peak memory (MB), before / after", "",
              "| shell | faces | panels | " + " | ".join(COLUMNS)
              + " | peak RSS | peak RSS self_support |",
              "|---|---|---|" + "---|" * (len(COLUMNS) + 2)]
    for key in keys:
        b, a = by_side.get(("before", key)), by_side.get(("after", key))
        vb, va = _stage_values(b), _stage_values(a)
        if vb is None and va is None:
            continue
        some = a if va is not None else b
        cells = [_pair(None if vb is None else vb[c], None if va is None else va[c])
                 for c in COLUMNS]
        peaks = [_pair(None if vb is None else max(b["stage_peak_rss_mb"].values()),
                       None if va is None else max(a["stage_peak_rss_mb"].values()), "{:.0f}"),
                 _pair(None if vb is None else b["stage_peak_rss_mb"].get("self_support"),
                       None if va is None else a["stage_peak_rss_mb"].get("self_support"),
                       "{:.0f}")]
        lines.append(f"| {key[0]} | {some['faces']} | {some['panels']} | "
                     + " | ".join(cells + peaks) + " |")
    lines += ["", "## CPU time per stage (s), before / after", "",
              "Process CPU time (all threads) per stage of convert, where the run recorded it: "
              "it depends far less on the other work on the machine than the wall time.", "",
              "| shell | faces | panels | " + " | ".join(STAGES) + " | total |",
              "|---|---|---|" + "---|" * (len(STAGES) + 1)]
    for key in keys:
        b, a = by_side.get(("before", key)), by_side.get(("after", key))
        cpu = [None if r is None or "error" in r or "stage_cpu" not in r else r["stage_cpu"]
               for r in (b, a)]
        if cpu == [None, None]:
            continue
        some = a if cpu[1] is not None else b
        cells = [_pair(*(None if c is None else c[stage] for c in cpu)) for stage in STAGES]
        cells.append(_pair(*(None if c is None else sum(c.values()) for c in cpu)))
        lines.append(f"| {key[0]} | {some['faces']} | {some['panels']} | " + " | ".join(cells) + " |")
    failures = [(side, key, by_side[side, key]["error"]) for key in keys
                for side in sides if "error" in by_side.get((side, key), {})]
    if failures:
        lines += ["", "Failed runs:", ""]
        lines += [f"- {side}: {k[0]}, {k[1]} faces, ~{k[2]} panels: {e}" for side, k, e in failures]

    lines += ["", "## Verdicts of the three checks, before / after", "",
              "self-supporting (yes/no), largest relative residual, interior-point steps.", "",
              "| shell | faces | panels | " + " | ".join(CHECKS) + " |",
              "|---|---|---|" + "---|" * len(CHECKS)]
    for key in keys:
        b, a = by_side.get(("before", key)), by_side.get(("after", key))
        runs = [r for r in (b, a) if r is not None and "error" not in r]
        if not runs:
            continue
        cells = []
        for c in CHECKS:
            cells.append(" / ".join(
                "-" if r is None or "error" in r else
                f"{'yes' if r['checks'][c]['self_supporting'] else 'no'} "
                f"{r['checks'][c]['max_rel_residual']:.3g} ({r['checks'][c]['iterations']})"
                for r in (b, a)))
        lines.append(f"| {key[0]} | {runs[0]['faces']} | {runs[0]['panels']} | "
                     + " | ".join(cells) + " |")

    lines += ["", "## Exponent p of time ~ faces^p per stage, before / after", "",
              "Least-squares fit over the sizes that ran (of 20k, 200k and 1e6 faces); "
              "from two sizes on a loaded machine it is a rough figure.", "",
              "| shell | panels | " + " | ".join(COLUMNS) + " |",
              "|---|---|" + "---|" * len(COLUMNS)]
    for name, panels in sorted({(k[0], k[2]) for k in keys}, key=lambda x: (x[1], x[0])):
        cells = []
        for c in COLUMNS:
            fits = []
            for side in ("before", "after"):
                points = [(by_side[side, k]["faces"], _stage_values(by_side[side, k])[c])
                          for k in keys if k[0] == name and k[2] == panels
                          and _stage_values(by_side.get((side, k))) is not None]
                fits.append(exponent(points))
            cells.append(_pair(*fits, "{:.2f}"))
        lines.append(f"| {name} | ~{panels} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def load_side(paths):
    """The runs of one side from one or more JSON files of run_side (e.g. the large run
    made apart); the machine of the first."""
    parts = [json.loads(Path(path).read_text()) for path in paths]
    return {"machine": parts[0]["machine"], "rows": [r for part in parts for r in part["rows"]]}


def write_report(before_paths, after_paths):
    sides = {"before": load_side(before_paths), "after": load_side(after_paths)}
    target = ROOT / "docs" / "benchmarks" / "convert.md"
    discussion = ""
    if target.exists() and "## Discussion" in target.read_text():
        discussion = "\n## Discussion" + target.read_text().split("## Discussion", 1)[1]
    target.write_text(report(sides) + discussion)
    print(f"-> {target}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--side", help="name of this side (before, after): run the cases")
    parser.add_argument("--report", action="store_true", help="write convert.md from the "
                        "JSON files of --before and --after")
    parser.add_argument("--before", nargs="+", default=[], help="JSON files of the before side")
    parser.add_argument("--after", nargs="+", default=[], help="JSON files of the after side")
    parser.add_argument("--shells", nargs="+", default=SHELLS)
    parser.add_argument("--sizes", nargs="+", type=int, default=SIZES)
    parser.add_argument("--panels", nargs="+", type=int, default=PANELS)
    parser.add_argument("--no-large", action="store_true", help="skip the 1e6-face dome")
    parser.add_argument("--only-large", action="store_true", help="the 1e6-face dome only")
    parser.add_argument("--time-limit", type=float, default=TIME_LIMIT)
    parser.add_argument("--one", nargs=3, metavar=("NAME", "FACES", "PANELS"))
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one_run(args.one[0], int(args.one[1]), int(args.one[2]))))
    elif args.report:
        write_report(args.before, args.after)
    elif args.side:
        cases = [] if args.only_large else [(n, f, p) for p in args.panels
                                            for n in args.shells for f in args.sizes]
        if not args.no_large:
            cases += list(LARGE)
        run_side(args.side, cases, args.time_limit)
    else:
        parser.error("give --side NAME, or --report --before FILES --after FILES")


if __name__ == "__main__":
    main()
