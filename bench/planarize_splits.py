"""Why panels are split into triangles: a diagnosis of planarize's splits (issue 13 item 2).

    /usr/bin/python3 bench/planarize_splits.py cross_vault tripod holes@2000
    /usr/bin/python3 bench/planarize_splits.py --cache /tmp/sspq_splits cross_vault

Per shell (a corpus name or sample@faces, as bench/corpus.py), at convert's default panel
size: the remesh stage's quads and reference surface (cached in --cache, so that the
planariser can be run again without the remesh), then `planarize` with its defaults. Per
split panel: why (a vertex farther than the split distance, or above the tolerance where the
planariser stalled or stopped before a fold), where (its corners on the boundary, on the
boundary of a hole, at an irregular vertex), its deviation from its plane before
planarisation over the tolerance, and its gamma (paper Eq. 9) before planarisation.
Printed as a markdown table per shell and a summary line.
"""

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))


def remeshed(shell, cache):
    """(quads PolygonMesh, reference V, F) in mm of `shell` at the default panel size."""
    from sspq_workbench.mesh.polygon_mesh import PolygonMesh

    path = Path(cache) / f"{shell}.npz"
    if path.exists():
        d = np.load(path)
        return PolygonMesh(d["V"], d["start"], d["index"]), d["RV"], d["RF"]
    from corpus import _input
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.fabrication.fabrication import _reference
    from sspq_workbench.remesh.remesh import remesh

    with tempfile.TemporaryDirectory() as workdir:
        _, _, V, F, _ = _input(shell, workdir)
    result = remesh(V, F, panel_size=default_panel_size(V, F))
    reference = _reference(result.reference, V, F, result.quads)
    quads = result.quads
    os.makedirs(cache, exist_ok=True)
    np.savez(path, V=quads.V, start=quads.start, index=quads.index, RV=reference.V,
             RF=reference.F)
    return quads, reference.V, reference.F


def face_gamma(mesh):
    """(m,) paper Eq. 9 per quad (tetrahedron volume / area^1.5), NaN for other faces."""
    gamma = np.full(mesh.face_count, np.nan)
    quads = np.flatnonzero(mesh.corner_counts() == 4)
    P = mesh.V[mesh.index[mesh.start[quads][:, None] + np.arange(4)]]
    volume = np.abs(np.einsum("ij,ij->i", P[:, 1] - P[:, 0],
                              np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 0]))) / 6
    area = 0.5 * np.linalg.norm(np.cross(P[:, 2] - P[:, 0], P[:, 3] - P[:, 1]), axis=1)
    gamma[quads] = volume / area ** 1.5
    return gamma


def topology(mesh):
    """(boundary vertex mask, hole-boundary vertex mask, irregular vertex mask)."""
    faces = mesh.faces()
    edges = {}
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            edges[(min(a, b), max(a, b))] = edges.get((min(a, b), max(a, b)), 0) + 1
    n = len(mesh.V)
    boundary_edges = [e for e, c in edges.items() if c == 1]
    on_boundary = np.zeros(n, bool)
    parent = np.arange(n)

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for a, b in boundary_edges:
        on_boundary[[a, b]] = True
        parent[find(a)] = find(b)
    loops = {}
    for a, b in boundary_edges:
        loops.setdefault(find(a), []).append(np.linalg.norm(mesh.V[a] - mesh.V[b]))
    outer = max(loops, key=lambda r: sum(loops[r])) if loops else None
    on_hole = np.array([on_boundary[v] and find(v) != outer for v in range(n)])
    valence = np.zeros(n, int)
    for f in faces:
        valence[f] += 1
    irregular = (~on_boundary & (valence != 4)) | (on_boundary & (valence > 3))
    return on_boundary, on_hole, irregular


def diagnose(mesh, RV, RF, tolerance=0.5, **planarize_options):
    """planarize with its defaults (or planarize_options): (one row per split panel, the
    Planarization)."""
    from sspq_workbench._native import helper
    from sspq_workbench.fabrication.planarize import planarize

    result = planarize(mesh, RV, RF, tolerance, **planarize_options)
    deviation = helper.polygon_planes(mesh.V, mesh.start, mesh.index)[2]
    gamma = face_gamma(mesh)
    on_boundary, on_hole, irregular = topology(mesh)
    rows = []
    for f in result.split_faces:
        corners = mesh.faces()[f]
        rows.append({
            "face": int(f), "reason": result.split_reasons[int(f)],
            "corners": len(corners), "boundary": int(on_boundary[corners].sum()),
            "hole": bool(on_hole[corners].any()), "irregular": bool(irregular[corners].any()),
            "deviation_over_tol": float(deviation[f] / tolerance), "gamma": float(gamma[f])})
    return rows, result


def _counts(rows, key):
    """{value: how many rows have it} of key(row), sorted by value."""
    values = [key(r) for r in rows]
    return {v: values.count(v) for v in sorted(set(values))}


def summary(shell, mesh, RV, RF, rows, result):
    """One line: what was split, why and where, and the final mesh's figures."""
    from sspq_workbench._native import helper

    counts = result.mesh.corner_counts()
    distance, _ = helper.reference_distances(result.mesh.V, RV, RF)
    after = result.mesh
    deviation = helper.polygon_planes(after.V, after.start, after.index)[2]
    median = np.median([r["deviation_over_tol"] for r in rows]) if rows else 0.0
    return (f"{shell}: {mesh.face_count} panels in, {len(rows)} split "
            f"({100 * np.mean(counts == 4):.0f}% quads of {len(counts)}); "
            f"reasons {_counts(rows, lambda r: r['reason'])}; "
            f"boundary corners {_counts(rows, lambda r: r['boundary'])}; "
            f"at a hole {sum(r['hole'] for r in rows)}; "
            f"at an irregular vertex {sum(r['irregular'] for r in rows)}; "
            f"deviation before / tol median {median:.1f}; stop {result.stop_reason}, "
            f"within tol {100 * np.mean(deviation <= result.tolerance_mm):.1f}%, "
            f"max distance {distance.max():.1f} mm "
            f"(split distance {result.split_distance_mm:.1f})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("shells", nargs="+")
    parser.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "sspq_splits"))
    parser.add_argument("--rows", action="store_true", help="print every split panel")
    args = parser.parse_args()
    for shell in args.shells:
        mesh, RV, RF = remeshed(shell, args.cache)
        rows, result = diagnose(mesh, RV, RF)
        if args.rows:
            print("| face | reason | corners | on boundary | hole | irregular | dev/tol | gamma |")
            for r in rows:
                print(f"| {r['face']} | {r['reason']} | {r['corners']} | {r['boundary']} | "
                      f"{r['hole']} | {r['irregular']} | {r['deviation_over_tol']:.1f} | "
                      f"{r['gamma']:.2e} |")
        print(summary(shell, mesh, RV, RF, rows, result), flush=True)


if __name__ == "__main__":
    main()
