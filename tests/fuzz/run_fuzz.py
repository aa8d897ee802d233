"""Runs the hostile-input corpus (cases.py) in worker processes with a time and a memory
limit per case, and classifies every case: success, clean error, crash (the process died:
a signal or an abort), hang (no answer within the time limit), traceback (an exception that
is not a clean error) or non-finite (NaN or infinity in a result, or JSON a strict parser
refuses). Zero crashes, hangs, tracebacks and non-finite outputs is the bar.

    /usr/bin/python3 tests/fuzz/run_fuzz.py                  # the whole corpus
    /usr/bin/python3 tests/fuzz/run_fuzz.py --subset         # the fast subset (pytest runs it)
    /usr/bin/python3 tests/fuzz/run_fuzz.py --write-docs docs/robustness.md

Workers run batches of cases one after another (starting Python and numpy once per batch);
after a crash or a hang the batch goes on in a new process from the next case. Each worker
has RLIMIT_AS (--memory-gb) and one OpenMP thread; --jobs workers run at once.
"""

import argparse
import collections
import json
import os
import queue
import re
import resource
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import cases as corpus  # noqa: E402

OUTCOMES = ("success", "clean error", "crash", "hang", "traceback", "non-finite")
BAD = ("crash", "hang", "traceback", "non-finite")


def _limits(memory_bytes):
    """The worker's limits. Under AddressSanitizer (make asan preloads libasan), whose
    shadow memory takes terabytes of address space, ASAN_OPTIONS' hard_rss_limit_mb limits
    memory instead of RLIMIT_AS."""
    sanitized = "libasan" in os.environ.get("LD_PRELOAD", "")

    def apply():
        if not sanitized:
            resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return apply


def _reader(stream, lines):
    for line in stream:
        lines.put(line)
    lines.put(None)


def run_batch(indices, timeout, memory_bytes, env):
    """{index: (outcome, detail, seconds)} for the cases `indices`, in order."""
    results = {}
    pending = list(indices)
    while pending:
        process = subprocess.Popen(
            [sys.executable, os.path.join(HERE, "worker.py"), *map(str, pending)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
            preexec_fn=_limits(memory_bytes), cwd=ROOT)
        lines = queue.Queue()
        threading.Thread(target=_reader, args=(process.stdout, lines), daemon=True).start()
        errors = []
        threading.Thread(target=lambda: errors.append(process.stderr.read()), daemon=True).start()
        current, started = None, time.monotonic()
        # The first case also pays for starting Python and importing the helper.
        limit = timeout + 30
        while True:
            try:
                line = lines.get(timeout=max(0.0, started + limit - time.monotonic()))
            except queue.Empty:
                process.kill()
                process.wait()
                if current is None:
                    current = pending[0]
                results[current] = ("hang", f"no answer within {timeout:g} s", timeout)
                pending = pending[pending.index(current) + 1:]
                break
            if line is None:  # the worker is gone
                process.wait()
                if pending and current is not None:
                    tail = (errors[0] if errors else "").strip().splitlines()[-3:]
                    results[current] = ("crash", f"exit status {process.returncode}: "
                                        + " | ".join(tail)[-400:], time.monotonic() - started)
                    pending = pending[pending.index(current) + 1:]
                elif pending:  # died before its first case (cannot start)
                    tail = (errors[0] if errors else "").strip()[-400:]
                    for i in pending:
                        results[i] = ("crash", f"the worker does not start: {tail}", 0.0)
                    pending = []
                break
            match = re.match(r"(START|END) (\d+) ?(\S*) ?(.*)", line.rstrip("\n"))
            if not match:
                continue
            kind, i = match.group(1), int(match.group(2))
            if kind == "START":
                current, started, limit = i, time.monotonic(), timeout + (
                    30 if i == pending[0] else 0)
            else:
                results[i] = (match.group(3).replace("_", " "), json.loads(match.group(4) or '""'),
                              time.monotonic() - started)
                pending = pending[pending.index(i) + 1:]
                current = None
                if not pending:
                    process.wait()
                    break
    return results


def run(indices, jobs=2, timeout=60.0, memory_gb=6.0, batch=25, log=None):
    """{index: (outcome, detail, seconds)} for the cases `indices`."""
    # A PYTHONPATH given first (make asan's sanitized package), then this checkout.
    path = [p for p in (os.environ.get("PYTHONPATH"), ROOT) if p]
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=os.pathsep.join(path),
               MPLBACKEND="Agg")
    batches = [indices[k:k + batch] for k in range(0, len(indices), batch)]
    results, lock = {}, threading.Lock()
    work = queue.Queue()
    for b in batches:
        work.put(b)

    def worker():
        while True:
            try:
                b = work.get_nowait()
            except queue.Empty:
                return
            out = run_batch(b, timeout, int(memory_gb * 2 ** 30), env)
            with lock:
                results.update(out)
                if log:
                    log(f"{len(results)}/{len(indices)} cases")

    threads = [threading.Thread(target=worker) for _ in range(jobs)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def summary_table(cases, results):
    """Markdown table: per group (the part of the group name before its last '/' for file
    formats, else the whole group), the count of each outcome."""
    counts = collections.OrderedDict()
    for i, (outcome, _detail, _seconds) in sorted(results.items()):
        group = cases[i].group
        counts.setdefault(group, collections.Counter())[outcome] += 1
    total = collections.Counter()
    rows = ["| group | cases | " + " | ".join(OUTCOMES) + " |",
            "| --- | ---: | " + " | ".join("---:" for _ in OUTCOMES) + " |"]
    for group in sorted(counts):
        c = counts[group]
        total.update(c)
        rows.append(f"| {group} | {sum(c.values())} | " +
                    " | ".join(str(c[o]) for o in OUTCOMES) + " |")
    rows.append(f"| **all** | **{sum(total.values())}** | " +
                " | ".join(f"**{total[o]}**" for o in OUTCOMES) + " |")
    return "\n".join(rows), total


def failures(cases, results):
    return [(i, cases[i], outcome, detail) for i, (outcome, detail, _s) in sorted(results.items())
            if outcome in BAD]


def write_docs(path, table, total, seconds, args, bad):
    begin, end = "<!-- fuzz summary: begin -->", "<!-- fuzz summary: end -->"
    block = (f"{begin}\n`make fuzz` ({'fast subset' if args.subset else 'whole corpus'}, "
             f"{sum(total.values())} cases, {args.jobs} workers, {args.timeout:g} s and "
             f"{args.memory_gb:g} GB per case), {seconds:.0f} s wall time on "
             f"{time.strftime('%Y-%m-%d')}:\n\n{table}\n")
    if bad:
        block += "\nCases that fail the bar:\n\n" + "\n".join(
            f"- `{case.name}` ({case.op}): {outcome}: {str(detail).splitlines()[0][:200]}"
            for _i, case, outcome, detail in bad) + "\n"
    block += end
    text = open(path).read() if os.path.exists(path) else ""
    if begin in text and end in text:
        text = text[:text.index(begin)] + block + text[text.index(end) + len(end):]
    else:
        text += ("\n" if text else "") + block + "\n"
    with open(path, "w") as out:
        out.write(text)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subset", action="store_true", help="the fast subset only")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per case")
    parser.add_argument("--memory-gb", type=float, default=6.0, help="address space per worker")
    parser.add_argument("--match", help="only the cases whose name contains this text")
    parser.add_argument("--write-docs", metavar="FILE", help="put the summary table into FILE")
    args = parser.parse_args(argv)
    cases = corpus.all_cases()
    indices = corpus.fast_subset(cases) if args.subset else list(range(len(cases)))
    if args.match:
        indices = [i for i in indices if args.match in cases[i].name]
    start = time.monotonic()
    results = run(indices, args.jobs, args.timeout, args.memory_gb,
                  log=lambda text: print(text, end="\r", file=sys.stderr, flush=True))
    seconds = time.monotonic() - start
    table, total = summary_table(cases, results)
    bad = failures(cases, results)
    print(table)
    for i, case, outcome, detail in bad:
        print(f"{outcome}: [{i}] {case.name} ({case.op}): {detail}")
    print(f"{len(indices)} cases in {seconds:.0f} s")
    if args.write_docs:
        write_docs(args.write_docs, table, total, seconds, args, bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
