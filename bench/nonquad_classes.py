"""Where the non-quads are: every final panel that is not a quad, by class (issue 13 item 2).

    /usr/bin/python3 bench/nonquad_classes.py perforated lattice_holes tripod four_lobed

Runs `convert(..., step=False)` at convert's default panel size on each named shell (corpus
names or sample@faces, as bench/corpus.py), and sorts every final panel that is not a quad:

  split       a triangle of a panel the planariser split (planarize's split_from), by the
              corner count of the panel split and whether it had a corner on the boundary
  boundary    a panel with a corner on the boundary of the remeshed panel mesh that is not
              a quad: by corner count (3, 5, 6+) and by which boundary: the outer one, an
              opening at least 2 h across, an opening smaller than 2 h (its largest extent),
              or two boundary loops (two openings, or an opening and the outer boundary,
              closer than a panel); triangles with one edge on the boundary and the third
              corner inside are "corner cut" (the grid runs oblique to the boundary), those
              with two boundary edges "at a boundary corner"
  interior    a panel with no corner on the boundary that is not a quad (singularities,
              extraction)

Prints a markdown table (one row per shell) and the totals per class.
"""

import collections
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))


def boundary_loops(faces):
    """Boundary loops of a polygon mesh (lists of vertex indices) and the loop of each
    boundary vertex (dict)."""
    count = collections.Counter()
    for loop in faces:
        for x, y in zip(loop, loop[1:] + loop[:1]):
            count[(min(x, y), max(x, y))] += 1
    following = {}
    for loop in faces:
        for x, y in zip(loop, loop[1:] + loop[:1]):
            if count[(min(x, y), max(x, y))] == 1:
                following[x] = y
    loops, of = [], {}
    for start in following:
        if start in of:
            continue
        loop, x = [], start
        while x not in of:
            of[x] = len(loops)
            loop.append(x)
            x = following[x]
        loops.append(loop)
    return loops, of, following


def classify(remeshed_mesh, final_mesh, split_from, h):
    """Counter of class -> final panels (module docstring)."""
    faces = remeshed_mesh.faces()
    V = remeshed_mesh.V
    loops, loop_of, following = boundary_loops(faces)
    length = [sum(np.linalg.norm(V[l[i]] - V[l[i - 1]]) for i in range(len(l))) for l in loops]
    outer = int(np.argmax(length))
    extent = [float(np.ptp(V[l], axis=0).max()) for l in loops]
    pieces = collections.Counter(split_from.tolist())
    out = collections.Counter()
    final_faces = final_mesh.faces()
    for f, loop in enumerate(final_faces):
        origin = int(split_from[f])
        source = faces[origin]
        touches = any(x in loop_of for x in source)
        if pieces[origin] > 1:
            kind = {4: "quad"}.get(len(source), f"{len(source)}-gon")
            out[f"split: {kind}, {'boundary' if touches else 'interior'}"] += 1
            continue
        if len(loop) == 4:
            continue
        if not touches:
            out[f"interior: {len(loop)}-gon"] += 1
            continue
        rings = {loop_of[x] for x in loop if x in loop_of}
        if len(rings) > 1:
            where = "two boundary loops"
        elif outer in rings:
            where = "outer"
        elif extent[rings.pop()] >= 2 * h:
            where = "opening >= 2h"
        else:
            where = "opening < 2h"
        n = len(loop)
        if n == 3:
            edges = sum(following.get(x) == y for x, y in zip(loop, loop[1:] + loop[:1]))
            shape = "triangle, corner cut" if edges == 1 else \
                "triangle, at a boundary corner" if edges >= 2 else "triangle, corner only"
        else:
            shape = f"{n}-gon" if n < 6 else "6+-gon"
        out[f"boundary {where}: {shape}"] += 1
    return out


def run(shell):
    from corpus import _input
    from sspq_workbench import convert

    with tempfile.TemporaryDirectory() as workdir:
        source, units, V, F, _ = _input(shell, workdir)
        result = convert(source, str(Path(workdir) / "out"), units=units, step=False)
    s = result.summary
    final = result.fabricated.mesh
    split_from = result.fabricated.planarization.split_from
    classes = classify(result.remeshed.quads, final, split_from, s["panel_size_mm"])
    quads = int(np.sum(final.corner_counts() == 4))
    return {"panels": final.face_count, "quads": quads, "classes": classes,
            "remesh_nonquads": int(np.sum(result.remeshed.quads.corner_counts() != 4)),
            "remesh_panels": result.remeshed.quads.face_count}


def main(shells):
    rows = {shell: run(shell) for shell in shells}
    names = sorted({c for r in rows.values() for c in r["classes"]})
    print("| class | " + " | ".join(shells) + " |")
    print("|---|" + "---|" * len(shells))
    print("| final panels (quads, share) | " + " | ".join(
        f"{r['panels']} ({r['quads']}, {100 * r['quads'] / r['panels']:.1f}%)"
        for r in rows.values()) + " |")
    print("| remeshed panels (not quads) | " + " | ".join(
        f"{r['remesh_panels']} ({r['remesh_nonquads']})" for r in rows.values()) + " |")
    for name in names:
        print(f"| {name} | " + " | ".join(str(r["classes"].get(name, 0))
                                         for r in rows.values()) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
