"""Curvature accuracy and speed on the paper's torus (Fig. 8 study, paper Sec. 4.1).

    /usr/bin/python3 bench/curvature_torus.py            # full: ~1k to 100k faces, writes
                                                         # docs/benchmarks/curvature.md + .png
    /usr/bin/python3 bench/curvature_torus.py --quick    # 1k to 16k faces, writes out/bench/
    bash bench/setup_venv.sh                             # once, for the libigl peer

Meshes: sspq_workbench.samples.sample("torus", faces=..., **family params), the torus
R = sqrt(10), r = 1 of the paper, in several mesh families (FAMILIES below: regular,
stretched, jittered, right-triangle grids). Anisotropy tau per face from
samples.triangle_anisotropy (mean reported).

Methods: sspq_workbench.curvature.curvature(V, F, method) for every CURVATURE_METHODS entry ("paper",
"ring", "rusinkiewicz"), and libigl's igl.principal_curvature (quadric fit over the
k-ring, per vertex) run by bench/peers/libigl_principal_curvature.py inside bench/.venv,
its vertex values turned into per-face values by averaging the three vertex tensors (see
that file). Two libigl variants: its default neighbourhood (radius 5, "libigl") and the
2-ring ("libigl-r2"). libigl is skipped, with a note, when bench/.venv is missing.

Errors, per face, against the exact values at the face centroid's closest torus point
(samples.analytic_surface("torus").principal_curvature):
  - direction angle: the exact d_i is projected onto the face plane (the plane of the
    estimated d1, d2) and normalised; the error is the angle between it and the estimate,
    modulo pi (the directions are unsigned), in degrees; mean and 95th percentile over the
    faces (unweighted).
  - curvature: k1 crosses zero on the torus, so a pointwise relative error is meaningless
    there. Reported: mean over faces of |k_est - k_exact| / max_torus |k_exact|, i.e.
    normalised by the largest |k| of that principal curvature over the whole torus:
    max |k1| = 1 / (R - r) = 0.461 (inner equator), max |k2| = 1 / r = 1 (so the k2 error
    is the plain relative error). The RMS variant, sqrt(mean (k_est - k_exact)^2) /
    sqrt(mean k_exact^2), goes to the JSON file.

Timing: median of --repeats calls of sspq_workbench.curvature.curvature (the public function, with
its input checks and mesh validation) on the largest mesh of each family, per million
faces; libigl: the median of its own igl.principal_curvature calls timed inside the venv
(the vertex-to-face step is reported separately). Raw results: out/bench/curvature_torus.json.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import sspq_workbench as sspq  # noqa: E402
from sspq_workbench import samples  # noqa: E402
from machine import machine_info  # noqa: E402

VENV_PYTHON = ROOT / "bench" / ".venv" / "bin" / "python"
PEER = ROOT / "bench" / "peers" / "libigl_principal_curvature.py"

# name -> (description for the tables, sample params)
FAMILIES = {
    "regular": ("regular grid, offset rows (isotropic; mirror-symmetric triangles, so every "
                "method gets the directions exactly, by symmetry)", {}),
    "isotropic": ("offset grid, vertices jittered by up to 0.05 cell (isotropic, symmetry broken)",
                  {"jitter": 0.05}),
    "stretched": ("offset grid stretched 4:1 along u (anisotropic, obtuse triangles; symmetric)",
                  {"stretch": 4.0}),
    "stretched-jittered": ("offset grid stretched 4:1 along u, jittered by up to 0.1 cell "
                           "(anisotropic, symmetry broken)", {"stretch": 4.0, "jitter": 0.1}),
    "jittered": ("offset grid, vertices jittered by up to 0.19 cell", {"jitter": 0.19}),
    "right": ("right triangles, consistent diagonals (cocircular pairs, cells along the "
              "principal directions)", {"pattern": "consistent"}),
}
EXACT_DEG = 1e-6  # angle errors below this are round-off (exact by symmetry)
LIBIGL_VARIANTS = {"libigl": 5, "libigl-r2": 2}  # method name -> libigl radius (k-ring)
FULL_SIZES = (1000, 2200, 4600, 10000, 22000, 46000, 100000)
QUICK_SIZES = (1000, 4000, 16000)
TARGET_MS_100K = 50.0


# ---------------------------------------------------------------- estimators

def run_sspq(V, F, method):
    k1, k2, d1, d2 = sspq.curvature(V, F, method=method)
    return {"k1": k1, "k2": k2, "d1": d1, "d2": d2}


def paper_fallback_fraction(V, F):
    """Fraction of faces where the "paper" method fell back to the vertex ring (the helper's
    support flag; not part of the public API, so None if unavailable)."""
    try:
        from sspq_workbench._native import helper
        support = helper.curvature(np.ascontiguousarray(V, dtype=np.float64),
                                   np.ascontiguousarray(F, dtype=np.int32), "paper")[4]
        return float(np.mean(np.asarray(support) != 0))
    except Exception:  # pragma: no cover - private API changed
        return None


def run_libigl(V, F, radius, repeats, workdir):
    inp, out = Path(workdir) / "in.npz", Path(workdir) / "out.npz"
    np.savez(inp, V=V, F=F.astype(np.int64), radius=radius, repeats=repeats)
    proc = subprocess.run([str(VENV_PYTHON), str(PEER), str(inp), str(out)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"libigl peer failed ({proc.returncode}):\n{proc.stderr}")
    r = np.load(out)
    return {"k1": r["k1"], "k2": r["k2"], "d1": r["d1"], "d2": r["d2"],
            "time_s": float(r["time_igl_s"]), "times_s": [float(t) for t in r["times_igl_s"]],
            "time_to_faces_s": float(r["time_to_faces_s"]),
            "bad_vertices": int(len(r["bad_vertices"])), "version": str(r["libigl_version"])}


def libigl_available():
    if not VENV_PYTHON.exists():
        return False, f"{VENV_PYTHON} missing: run `bash bench/setup_venv.sh`"
    proc = subprocess.run([str(VENV_PYTHON), "-c", "import igl"], capture_output=True, text=True)
    if proc.returncode != 0:
        return False, f"the venv cannot import igl: {proc.stderr.strip()[-200:]}"
    return True, ""


# ---------------------------------------------------------------- errors

def face_normals(V, F):
    P = V[F]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def angle_mod_pi(d, d_exact, n):
    """Angle in degrees between unsigned directions, in the face plane (normal n)."""
    def in_plane(x):
        x = x - np.sum(x * n, axis=1, keepdims=True) * n
        return x / np.linalg.norm(x, axis=1, keepdims=True)
    c = np.abs(np.sum(in_plane(d) * in_plane(d_exact), axis=1))
    return np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))


class Reference:
    """Exact values at the face centroids' closest torus points, and the k scales."""

    def __init__(self, surface, V, F):
        self.n = face_normals(V, F)
        self.k1, self.k2, self.d1, self.d2 = surface.principal_curvature(V[F].mean(axis=1))
        self.scale1, self.scale2 = max_abs_curvature(surface)


def max_abs_curvature(surface):
    """max |k1|, max |k2| over the torus, from a dense sampling of its parameters."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 9), np.linspace(0, 2 * np.pi, 20001))
    k1, k2, _, _ = surface.principal_curvature_at(np.column_stack((u.ravel(), v.ravel())))
    return float(np.abs(k1).max()), float(np.abs(k2).max())


def errors(est, ref):
    a1 = angle_mod_pi(est["d1"], ref.d1, ref.n)
    a2 = angle_mod_pi(est["d2"], ref.d2, ref.n)
    e1, e2 = est["k1"] - ref.k1, est["k2"] - ref.k2
    return {
        "d1_mean": float(a1.mean()), "d1_p95": float(np.percentile(a1, 95)),
        "d2_mean": float(a2.mean()), "d2_p95": float(np.percentile(a2, 95)),
        "k1_rel": float(np.mean(np.abs(e1)) / ref.scale1),
        "k2_rel": float(np.mean(np.abs(e2)) / ref.scale2),
        "k1_rms_rel": float(np.sqrt(np.mean(e1 ** 2) / np.mean(ref.k1 ** 2))),
        "k2_rms_rel": float(np.sqrt(np.mean(e2 ** 2) / np.mean(ref.k2 ** 2))),
        "finite": bool(np.all(np.isfinite(est["k1"])) and np.all(np.isfinite(est["d1"]))),
    }


# ---------------------------------------------------------------- the study

def time_sspq(V, F, method, repeats):
    sspq.curvature(V, F, method=method)  # warm-up (page faults, thread pool)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        sspq.curvature(V, F, method=method)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), [float(t) for t in times]


def study(sizes, families, methods, igl_methods, repeats, log=print):
    surface = samples.analytic_surface("torus")
    rows, timings = [], []
    with tempfile.TemporaryDirectory(prefix="sspq_bench_") as workdir:
        for family in families:
            params = FAMILIES[family][1]
            for target in sizes:
                largest = target == sizes[-1]
                V, F = samples.sample("torus", faces=int(target), **params)
                tau = samples.triangle_anisotropy(V, F)
                ref = Reference(surface, V, F)
                mesh = {"family": family, "target": int(target), "faces": int(len(F)),
                        "tau_mean": float(tau.mean()), "tau_p95": float(np.percentile(tau, 95))}
                for method in methods:
                    row = dict(mesh, method=method, **errors(run_sspq(V, F, method), ref))
                    if method == "paper":
                        row["fallback"] = paper_fallback_fraction(V, F)
                    rows.append(row)
                    if largest:
                        t, all_t = time_sspq(V, F, method, repeats)
                        timings.append(dict(mesh, method=method, time_s=t, times_s=all_t,
                                            source="sspq_workbench.curvature.curvature, median"))
                for method in igl_methods:
                    est = run_libigl(V, F, LIBIGL_VARIANTS[method], repeats if largest else 1, workdir)
                    rows.append(dict(mesh, method=method, bad_vertices=est["bad_vertices"],
                                     **errors(est, ref)))
                    if largest:
                        timings.append(dict(mesh, method=method, time_s=est["time_s"],
                                            times_s=est["times_s"],
                                            time_to_faces_s=est["time_to_faces_s"],
                                            source=f"igl.principal_curvature {est['version']} "
                                                   f"(radius {LIBIGL_VARIANTS[method]}), median "
                                                   "inside the venv"))
                log(f"  {family:9s} {len(F):7d} faces  tau {tau.mean():.2f}  " + "  ".join(
                    f"{r['method']} {r['d1_mean']:.2f}" for r in rows[-len(methods) - len(igl_methods):]))
    return rows, timings


def target_timing(repeats, one_thread_too=True):
    """sspq_workbench.curvature.curvature on a ~100k-face regular torus, every method, with the default
    threads (OpenMP, all cores) and, in a subprocess with OMP_NUM_THREADS=1, on one thread."""
    V, F = samples.sample("torus", faces=100000)
    out = []
    for method in sspq.CURVATURE_METHODS:
        t, all_t = time_sspq(V, F, method, repeats)
        out.append({"method": method, "faces": int(len(F)), "threads": "default", "time_s": t,
                    "times_s": all_t})
    if one_thread_too:
        env = dict(os.environ, OMP_NUM_THREADS="1")
        proc = subprocess.run([sys.executable, __file__, "--target-only", "--repeats", str(repeats)],
                              capture_output=True, text=True, env=env)
        if proc.returncode == 0:
            for t in json.loads(proc.stdout.strip().splitlines()[-1]):
                out.append(dict(t, threads="1"))
        else:
            print(f"one-thread timing failed: {proc.stderr[-500:]}", file=sys.stderr)
    return out


def convergence_order(rows, family, method, key="d1_mean"):
    """Least-squares slope of log(error) against log(h), h ~ faces^(-1/2) (so 1 = first
    order, 2 = second order in the edge length)."""
    sel = [r for r in rows if r["family"] == family and r["method"] == method]
    if len(sel) < 2:
        return float("nan")
    h = np.array([r["faces"] for r in sel], dtype=float) ** -0.5
    e = np.array([max(r[key], 1e-300) for r in sel])
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


def sanity_checks(rows, families, methods):
    """Problems worth a human look: a list of strings (empty if none)."""
    problems = []
    for family in families:
        for method in methods:
            sel = [r for r in rows if r["family"] == family and r["method"] == method]
            if not all(r["finite"] for r in sel):
                problems.append(f"{family}/{method}: non-finite results")
            if family in ("regular", "isotropic") and len(sel) >= 2:
                for key in ("d1_mean", "k1_rel", "k2_rel"):
                    if key == "d1_mean" and max(r[key] for r in sel) < EXACT_DEG:
                        continue  # exact by symmetry at every size
                    order = convergence_order(rows, family, method, key)
                    if not (sel[-1][key] < sel[0][key] and order > 0.25):
                        problems.append(f"{family}/{method}: {key} does not converge "
                                        f"({sel[0][key]:.3g} at {sel[0]['faces']} faces, "
                                        f"{sel[-1][key]:.3g} at {sel[-1]['faces']}, "
                                        f"order {order:.2f})")
    return problems


# ---------------------------------------------------------------- output

def fmt_table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in body]
    return "\n".join(lines)


def detail_table(rows, family):
    body = []
    for r in rows:
        if r["family"] != family:
            continue
        body.append([r["faces"], f"{r['tau_mean']:.2f}", r["method"], f"{r['d1_mean']:.2f}",
                     f"{r['d1_p95']:.2f}", f"{r['d2_mean']:.2f}", f"{r['d2_p95']:.2f}",
                     f"{100 * r['k1_rel']:.2f}", f"{100 * r['k2_rel']:.2f}"])
    return fmt_table(["faces", "tau", "method", "d1 mean", "d1 p95", "d2 mean", "d2 p95",
                      "k1 err %", "k2 err %"], body)


def summary_table(rows, families, methods, key, fmt, at="largest"):
    body = []
    for family in families:
        sel = [r for r in rows if r["family"] == family]
        faces = sorted({r["faces"] for r in sel})
        f = faces[-1] if at == "largest" else faces[0]
        line = [family, f, f"{np.mean([r['tau_mean'] for r in sel if r['faces'] == f]):.2f}"]
        for m in methods:
            v = [r[key] for r in sel if r["faces"] == f and r["method"] == m]
            line.append(fmt(v[0]) if v else "")
        body.append(line)
    return fmt_table(["family", "faces", "tau"] + list(methods), body)


def plot(rows, families, methods, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    metrics = [("d1_mean", "mean angle error of d1 (deg, floor 1e-3)"),
               ("k1_rel", "mean |k1 error| / max|k1|"),
               ("k2_rel", "mean |k2 error| / max|k2|")]
    styles = {"paper": ("C3", "o"), "ring": ("C2", "s"), "rusinkiewicz": ("C0", "^"),
              "libigl": ("C1", "v"), "libigl-r2": ("C4", "d")}
    floor = {"d1_mean": 1e-3, "k1_rel": 1e-4, "k2_rel": 1e-4}
    fig, axes = plt.subplots(len(metrics), len(families), figsize=(3.6 * len(families), 9.5),
                             squeeze=False, sharex=True)
    for j, family in enumerate(families):
        sel = [r for r in rows if r["family"] == family]
        tau = np.mean([r["tau_mean"] for r in sel])
        for i, (key, label) in enumerate(metrics):
            ax = axes[i][j]
            for m in methods:
                pts = [(r["faces"], max(r[key], floor[key])) for r in sel if r["method"] == m]
                if pts:
                    c, mk = styles.get(m, ("k", "x"))
                    ax.loglog(*zip(*pts), color=c, marker=mk, label=m)
            ax.grid(True, which="both", alpha=0.3)
            if i == 0:
                ax.set_title(f"{family} (mean tau {tau:.2f})", fontsize=10)
                if max(r[key] for r in sel) < EXACT_DEG:
                    ax.text(0.5, 0.8, "exact by symmetry\n(all methods)", transform=ax.transAxes,
                            ha="center", va="center", fontsize=9)
            if i == len(metrics) - 1:
                ax.set_xlabel("faces")
            if j == 0:
                ax.set_ylabel(label)
    axes[1][0].legend(fontsize=8)
    fig.suptitle("Curvature on the torus R = sqrt(10), r = 1 (paper Fig. 8 study)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_markdown(path, png_name, info, rows, timings, target, families, methods, problems,
                   notes, igl_version, quick):
    per_mf = lambda t: 1e6 * t["time_s"] / t["faces"]  # noqa: E731
    out = []
    out.append("# Curvature accuracy and speed on the torus (paper Fig. 8)\n")
    out.append("Generated by `" + " ".join(["/usr/bin/python3", "bench/curvature_torus.py"] + sys.argv[1:])
               + "`; do not edit by hand, re-run it. "
               "The discussion at the end is hand-written and kept by re-runs: update it when the numbers change.\n")
    out.append(f"- Machine: {info['cpu']}, {info['cores']} cores; date {info['date']}; "
               f"commit {info['commit']} (plus the working tree); OMP_NUM_THREADS "
               f"{info['omp_num_threads']}; load average (1, 5, 15 min) {info['load_average']} at "
               f"the start, {info.get('load_average_end', '?')} at the end (the machine is shared: "
               "timings vary by up to 2x between runs; the minimum is the least disturbed).")
    out.append(f"- Python {info['python']}, numpy {info['numpy']}; libigl {igl_version} "
               "(PyPI, in bench/.venv).")
    out.append("- Torus R = sqrt(10), r = 1, meshes from `sspq_workbench.samples.sample(\"torus\", ...)`:")
    for f in families:
        out.append(f"  - **{f}**: {FAMILIES[f][0]}, params `{FAMILIES[f][1]}`")
    out.append("- Methods: `ring` (the project's variant: face-normal differences fitted over the vertex "
               "ring, each face observed where its normal is exact for the local quadric), `paper` "
               "(Algorithm 2 as printed), `rusinkiewicz` (per-face baseline with vertex normals), "
               "`libigl` (`igl.principal_curvature`, quadric fit, default radius 5 = 5-ring), "
               "`libigl-r2` (the same, 2-ring); libigl's per-vertex output is turned into per-face "
               "values by averaging the three vertex tensors in the face plane and "
               "eigen-decomposing (bench/peers/libigl_principal_curvature.py).")
    out.append("- Errors per face against the exact values at the face centroid's closest torus point. "
               "Angles: the exact direction projected onto the face plane, angle modulo 180 deg, "
               "mean and 95th percentile over faces (unweighted), degrees. d1 is the min-curvature "
               "direction (around the axis), d2 the max-curvature one (around the tube). "
               "Curvature: mean over faces of |k_est - k_exact| / max over the torus of |k_exact| "
               "(k1 crosses zero: its scale is max|k1| = 1/(R - r) = 0.461; max|k2| = 1/r = 1), in %.")
    for n in notes:
        out.append(f"- Note: {n}")
    out.append("")

    out.append("## Summary at the finest mesh\n")
    out.append("Mean angle error of d1 (degrees):\n")
    out.append(summary_table(rows, families, methods, "d1_mean", lambda v: f"{v:.2f}"))
    out.append("\n95th percentile angle error of d1 (degrees):\n")
    out.append(summary_table(rows, families, methods, "d1_p95", lambda v: f"{v:.2f}"))
    out.append("\nMean k1 error (% of max|k1|):\n")
    out.append(summary_table(rows, families, methods, "k1_rel", lambda v: f"{100 * v:.2f}"))
    out.append("\nMean k2 error (% of 1/r):\n")
    out.append(summary_table(rows, families, methods, "k2_rel", lambda v: f"{100 * v:.2f}"))
    out.append("\n## Summary at the coarsest mesh\n")
    out.append("Mean angle error of d1 (degrees):\n")
    out.append(summary_table(rows, families, methods, "d1_mean", lambda v: f"{v:.2f}", at="smallest"))
    out.append("\nMean k1 error (% of max|k1|):\n")
    out.append(summary_table(rows, families, methods, "k1_rel", lambda v: f"{100 * v:.2f}", at="smallest"))

    out.append("\n## Convergence order\n")
    out.append("Least-squares slope of log(error) against log(h), h = faces^(-1/2) "
               "(1 = first order in the edge length). Negative or ~0: no convergence.\n")
    body = []
    for f in families:
        for key in ("d1_mean", "k1_rel", "k2_rel"):
            line = [f, key]
            for m in methods:
                sel = [r[key] for r in rows if r["family"] == f and r["method"] == m]
                exact = key == "d1_mean" and sel and max(sel) < EXACT_DEG
                line.append("exact" if exact else f"{convergence_order(rows, f, m, key):.2f}")
            body.append(line)
    out.append(fmt_table(["family", "error"] + list(methods), body))

    out.append(f"\n![convergence]({png_name})\n")

    out.append("## Timings\n")
    out.append(f"Target: `sspq_workbench.curvature.curvature` under {TARGET_MS_100K:.0f} ms for 100k faces on this "
               "machine. Median of several calls of the public function (input checks, mesh "
               "validation and edge topology included), after one warm-up call:\n")
    out.append(fmt_table(["method", "threads", "faces", "median ms", "min ms", "all runs ms",
                          "target (median)"],
                         [[t["method"], t["threads"], t["faces"], f"{1e3 * t['time_s']:.1f}",
                           f"{1e3 * min(t['times_s']):.1f}",
                           " ".join(f"{1e3 * x:.1f}" for x in t["times_s"]),
                           "met" if 1e3 * t["time_s"] * 1e5 / t["faces"] < TARGET_MS_100K else "MISSED"]
                          for t in target]))
    out.append("\nPer million faces, on the largest mesh of each family (libigl: its own timing of "
               "`igl.principal_curvature` inside the venv, vertex-to-face averaging excluded and "
               "shown separately):\n")
    body = []
    for t in timings:
        extra = f" (+{1e3 * t['time_to_faces_s']:.0f} ms to faces)" if "time_to_faces_s" in t else ""
        body.append([t["family"], t["faces"], t["method"], f"{1e3 * t['time_s']:.1f}{extra}",
                     f"{1e3 * min(t['times_s']):.1f}", f"{per_mf(t):.2f}",
                     f"{1e6 * min(t['times_s']) / t['faces']:.2f}"])
    out.append(fmt_table(["family", "faces", "method", "median ms", "min ms", "s per 1M faces (median)",
                          "(min)"], body))

    out.append("\n## Automatic checks\n")
    if problems:
        out += [f"- PROBLEM: {p}" for p in problems]
    else:
        out.append("- All methods finite everywhere; on the regular and isotropic families every "
                   "method's d1 angle (where not exact by symmetry), k1 and k2 errors decrease from "
                   "the coarsest to the finest mesh.")
    fb = [r for r in rows if r["method"] == "paper" and r.get("fallback") is not None]
    if fb:
        worst = max(fb, key=lambda r: r["fallback"])
        if worst["fallback"] == 0:
            out.append("- `paper`: no face fell back to the vertex ring on any mesh (closed meshes; "
                       "no edge-neighbour system was rank-deficient by the helper's test), so every "
                       "`paper` number above is Algorithm 2 as printed.")
        else:
            out.append(f"- `paper`: fraction of faces that fell back to the vertex ring (rank-deficient "
                       f"edge-neighbour system): at most {100 * worst['fallback']:.2f}% "
                       f"({worst['family']}, {worst['faces']} faces).")
    bad = [r for r in rows if r.get("bad_vertices")]
    if bad:
        out.append("- libigl reported bad vertices on: " + ", ".join(
            f"{r['family']}/{r['faces']}/{r['method']} ({r['bad_vertices']})" for r in bad))

    out.append("\n## Details per family\n")
    for f in families:
        out.append(f"### {f}: {FAMILIES[f][0]}\n")
        out.append(detail_table(rows, f))
        out.append("")

    out.append(DISCUSSION_HEADING)
    out.append(DISCUSSION_PLACEHOLDER)
    Path(path).write_text("\n".join(out) + "\n")


DISCUSSION_PLACEHOLDER = "<!-- discussion -->"
DISCUSSION_HEADING = "## Discussion\n"


def kept_discussion(md_path):
    """The hand-written discussion of an existing curvature.md (everything after its
    '## Discussion' heading), so that a re-run refreshes the numbers and keeps the text."""
    if md_path.exists():
        text = md_path.read_text()
        if DISCUSSION_HEADING in text:
            return text.split(DISCUSSION_HEADING, 1)[1].strip()
    return "(to be written from the numbers above)"


def print_tables(rows, families, methods):
    for f in families:
        print(f"\n== {f}: {FAMILIES[f][0]}")
        print(detail_table(rows, f))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true",
                   help=f"sizes {QUICK_SIZES}, 3 timing runs, output to out/bench/")
    p.add_argument("--sizes", type=int, nargs="+", help="target face counts (override)")
    p.add_argument("--families", nargs="+", choices=list(FAMILIES), default=list(FAMILIES))
    p.add_argument("--no-libigl", action="store_true", help="skip the libigl peer")
    p.add_argument("--repeats", type=int, help="timing runs (default 9, quick 3)")
    p.add_argument("--target-only", action="store_true",
                   help="only time sspq_workbench.curvature.curvature on 100k faces, print JSON (internal)")
    p.add_argument("--outdir", type=Path,
                   help="where curvature.md and the PNG go (default docs/benchmarks, quick out/bench)")
    args = p.parse_args(argv)

    if args.target_only:
        print(json.dumps(target_timing(args.repeats or 9, one_thread_too=False)))
        return 0
    sizes = tuple(sorted(args.sizes)) if args.sizes else (QUICK_SIZES if args.quick else FULL_SIZES)
    repeats = args.repeats or (3 if args.quick else 9)
    outdir = args.outdir or (ROOT / ("out/bench" if args.quick else "docs/benchmarks"))
    outdir.mkdir(parents=True, exist_ok=True)
    jsondir = ROOT / "out" / "bench"
    jsondir.mkdir(parents=True, exist_ok=True)

    methods = list(sspq.CURVATURE_METHODS)
    igl_methods, notes, igl_version = [], [], "not run"
    if not args.no_libigl:
        ok, why = libigl_available()
        if ok:
            igl_methods = list(LIBIGL_VARIANTS)
        else:
            notes.append(f"libigl skipped: {why}")
            print(f"libigl skipped: {why}", file=sys.stderr)

    info = machine_info()
    print(f"{info['cpu']}, {info['cores']} cores, sizes {sizes}, families {args.families}")
    rows, timings = study(sizes, args.families, methods, igl_methods, repeats)
    if igl_methods:
        igl_version = next((t["source"].split()[1] for t in timings if t["method"] in igl_methods), "?")
    target = target_timing(repeats)
    all_methods = methods + igl_methods
    problems = sanity_checks(rows, args.families, all_methods)
    info["load_average_end"] = [round(x, 2) for x in os.getloadavg()]

    print_tables(rows, args.families, all_methods)
    print("\nTimings (median):")
    for t in target:
        print(f"  sspq_workbench.curvature.curvature {t['method']:13s} {t['faces']} faces, threads {t['threads']}: "
              f"median {1e3 * t['time_s']:.1f} ms, min {1e3 * min(t['times_s']):.1f} ms")
    for t in timings:
        print(f"  {t['family']:9s} {t['method']:13s} {t['faces']} faces: {1e3 * t['time_s']:.1f} ms "
              f"= {1e6 * t['time_s'] / t['faces']:.2f} s per 1M faces")
    for prob in problems:
        print("PROBLEM:", prob)

    png = outdir / "curvature_convergence.png"
    plot(rows, args.families, all_methods, png)
    md = outdir / "curvature.md"
    discussion = kept_discussion(md)
    write_markdown(md, png.name, info, rows, timings, target, args.families, all_methods, problems,
                   notes, igl_version, args.quick)
    md.write_text(md.read_text().replace(DISCUSSION_PLACEHOLDER, discussion))
    (jsondir / "curvature_torus.json").write_text(json.dumps(
        {"machine": info, "sizes": sizes, "rows": rows, "timings": timings, "target": target,
         "problems": problems}, indent=1))
    print(f"\nwrote {md}, {png}, {jsondir / 'curvature_torus.json'}")
    return 1 if any("non-finite" in p for p in problems) else 0


if __name__ == "__main__":
    sys.exit(main())
