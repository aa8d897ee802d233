"""Where the split panels are (issue 13 item 2): per panel split into triangles by the
planarity rule (planarize), its place and the field and map there, against the quads kept.

    /usr/bin/python3 bench/split_locations.py holes@20000 holes@2000 tripod

Per shell: remesh and planarise as convert does at its default panel size (mm), then for
every remeshed quad (split or kept):
  boundary   distance of the quad's centroid to the nearest boundary vertex of the map mesh
             (holes and outer boundary), / h
  cone       distance to the nearest interior singularity of the field, / h, and its index
  edge angle largest angle (deg) between a mid-edge vector of the quad (projected onto the
             tangent plane) and the nearer of the field's directions u, v at the quad
  field conj |u^T C v| / max(|k1|, |k2|) of the field at the quad, C the curvature tensor
             averaged over the map faces within h / 2 of the centroid (panel scale)
  twist      |e1^T C e2| / 4 of the quad's mid-edge vectors e1, e2 (mm): the bilinear
             patch's out-of-plane offset of its corners, against span / 500
  size, skew max(|e1|, |e2|) / h, min / h, and |90 - angle(e1, e2)| (deg): the map's local
             distortion
  offplane   the quad's own corner offset from its plane before planarisation (mm)
  k ratio    k_small / k_large of C (panel scale): about 0 near a parabolic line, < 0
             anticlastic
  aniso      h^2 |k1 - k2| / 4 (mm): the twist a square panel turned by 45 degrees would have
Prints per shell the medians of the split and the kept quads, and the share of quads split
in bins of each measure (the table of docs/benchmarks/corpus.md, "Where the split panels
are"); --weight=W makes the map with direction weight W. The rows go to
/tmp/split_locations_<shell>.json.
"""

import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _shell(shell):
    from sspq_workbench import sample
    from sspq_workbench.samples import corpus_shell
    if "@" in shell:
        name, faces = shell.split("@")
        return sample(name, faces=int(faces))
    corpus = corpus_shell(shell)
    return corpus.V * 1000.0, corpus.F


def analyse(shell, direction_weight=None):
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.fabrication.planarize import planarize
    from sspq_workbench.field.conjugate_field import conjugate_field
    from sspq_workbench.remesh.remesh import remesh

    V, F = _shell(shell)
    h = default_panel_size(V, F)
    kwargs = {} if direction_weight is None else {"direction_weight": direction_weight}
    rem = remesh(V, F, panel_size=h, **kwargs)
    ref = rem.reference
    plan = planarize(rem.quads, ref.V, ref.F)
    split = set(int(f) for f in plan.split_faces)
    span = float(np.max(V.max(axis=0) - V.min(axis=0)))

    V1, F1 = rem.refined_V, rem.refined_F
    fld = conjugate_field(V1, F1)
    cur = fld.curvature
    C = (cur.k1[:, None, None] * np.einsum("fi,fj->fij", cur.d1, cur.d1)
         + cur.k2[:, None, None] * np.einsum("fi,fj->fij", cur.d2, cur.d2))
    fc = V1[F1].mean(axis=1)
    fa = 0.5 * np.linalg.norm(np.cross(V1[F1[:, 1]] - V1[F1[:, 0]],
                                       V1[F1[:, 2]] - V1[F1[:, 0]]), axis=1)
    fn = np.cross(V1[F1[:, 1]] - V1[F1[:, 0]], V1[F1[:, 2]] - V1[F1[:, 0]])
    fn /= np.linalg.norm(fn, axis=1, keepdims=True)
    tree = cKDTree(fc)
    edges = np.sort(np.concatenate([F1[:, [0, 1]], F1[:, [1, 2]], F1[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    bverts = np.unique(uniq[counts == 1])
    btree = cKDTree(V1[bverts])
    interior_cones = ~fld.singular_on_boundary
    cones = fld.singular_vertices[interior_cones]
    cone_index = fld.singular_indices[interior_cones]
    ctree = cKDTree(V1[cones]) if len(cones) else None

    Q = rem.quads
    rows = []
    for f in range(Q.face_count):
        idx = Q.index[Q.start[f]:Q.start[f + 1]]
        if len(idx) != 4:
            continue
        P = Q.V[idx]
        c = P.mean(axis=0)
        e1 = 0.5 * (P[1] + P[2] - P[0] - P[3])
        e2 = 0.5 * (P[2] + P[3] - P[0] - P[1])
        near = tree.query_ball_point(c, 0.5 * h)
        if not near:
            near = [tree.query(c)[1]]
        near = np.asarray(near)
        Cbar = np.einsum("f,fij->ij", fa[near], C[near]) / fa[near].sum()
        g = tree.query(c)[1]
        n, u, v = fn[g], fld.u[g], fld.v[g]
        eig = np.linalg.eigvalsh(Cbar)
        eig = eig[np.argsort(-np.abs(eig))][:2]   # the tangent pair (the normal's is ~0)
        kmax = max(abs(eig[0]), 1e-300)
        d = P[2] - P[0]
        w = np.cross(d, P[3] - P[1])
        flat = abs((P[1] - P[0]) @ w) / max(np.linalg.norm(w), 1e-300) / 2.0
        angles = []
        for e in (e1, e2):
            t = e - n * (e @ n)
            t /= np.linalg.norm(t)
            au = np.degrees(np.arccos(min(1.0, abs(t @ u))))
            av = np.degrees(np.arccos(min(1.0, abs(t @ v))))
            angles.append(min(au, av))
        l1, l2 = np.linalg.norm(e1), np.linalg.norm(e2)
        cos12 = abs(e1 @ e2) / (l1 * l2)
        bd = btree.query(c)[0] / h
        cd, ci = (ctree.query(c) if ctree is not None else (np.inf, None))
        rows.append({
            "face": f, "split": f in split, "boundary": bd,
            "cone": cd / h, "cone_index": float(cone_index[ci]) if ci is not None else None,
            "edge_angle": max(angles), "field_conj": abs(u @ Cbar @ v) / kmax,
            "twist_mm": abs(e1 @ Cbar @ e2) / 4.0, "offplane_mm": flat,
            "aniso_mm": abs(eig[0] - eig[1]) * h * h / 4.0,
            "k_ratio": float(eig[1] / eig[0]) if eig[0] != 0 else 0.0,
            "reason": plan.split_reasons.get(f, ""),
            "size_max": max(l1, l2) / h, "size_min": min(l1, l2) / h,
            "skew": 90.0 - np.degrees(np.arccos(min(1.0, cos12))),
        })
    return {"shell": shell, "h": h, "span": span, "split_distance": span / 500,
            "quads": len(rows), "split": len(split),
            "split_quads": sum(r["split"] for r in rows), "rows": rows}


BINS = (("boundary", [0, 0.5, 1, 2, 3, 99]), ("cone", [0, 1, 2, 3, 5, 99]),
        ("edge_angle", [0, 2, 4, 8, 15, 90]), ("twist_mm", [0, 1, 2, 5, 10, 999]),
        ("size_min", [0, 0.6, 0.8, 1.0, 9]), ("skew", [0, 2, 5, 10, 90]),
        ("k_ratio", [-9, -0.5, -0.2, 0.2, 0.5, 9]))


def summary(res):
    rows = res["rows"]
    s = [r for r in rows if r["split"]]
    k = [r for r in rows if not r["split"]]
    lim = res["split_distance"]
    out = [f"{res['shell']}: h {res['h']:.0f} mm, span/500 {lim:.1f} mm, quads {res['quads']}, "
           f"split {res['split']} (quads among them {res['split_quads']})"]

    def med(group, key):
        return np.median([r[key] for r in group]) if group else float("nan")

    def share(group, test):
        return 100.0 * np.mean([test(r) for r in group]) if group else float("nan")

    for name, group in (("split", s), ("kept", k)):
        near_boundary = share(group, lambda r: r["boundary"] < 1)
        near_cone = share(group, lambda r: r["cone"] < 1)
        twisted = share(group, lambda r: r["twist_mm"] > lim / 2)
        parabolic = share(group, lambda r: abs(r["k_ratio"]) < 0.2)
        out.append(
            f"  {name:5s} n={len(group):4d} boundary<1h {near_boundary:5.1f}% "
            f"cone<1h {near_cone:5.1f}% med boundary {med(group, 'boundary'):.2f}h "
            f"cone {med(group, 'cone'):.2f}h edge angle {med(group, 'edge_angle'):.1f} deg "
            f"field conj {med(group, 'field_conj'):.3f} twist {med(group, 'twist_mm'):.1f} mm "
            f"(>{lim / 2:.0f}: {twisted:.0f}%) size {med(group, 'size_max'):.2f}/"
            f"{med(group, 'size_min'):.2f} skew {med(group, 'skew'):.1f} "
            f"offplane {med(group, 'offplane_mm'):.1f} k_ratio {med(group, 'k_ratio'):.2f} "
            f"(|k_ratio|<0.2: {parabolic:.0f}%)")
    for name, group in (("split", s), ("kept", k)):
        a = np.array([r["aniso_mm"] for r in group])
        out.append(f"  {name:5s} aniso h^2|k1-k2|/4 mm: p25 {np.percentile(a, 25):.1f} median "
                   f"{np.median(a):.1f} p75 {np.percentile(a, 75):.1f}; edge angle p75 "
                   f"{np.percentile([r['edge_angle'] for r in group], 75):.1f}")
    sp = np.array([r["split"] for r in rows])
    for key, bins in BINS:
        x = np.array([r[key] for r in rows])
        cells = []
        for lo, hi in zip(bins[:-1], bins[1:]):
            m = (x >= lo) & (x < hi)
            rate = 100 * sp[m].mean() if m.any() else 0
            cells.append(f"[{lo:g}, {hi:g}) {m.sum()}: {rate:.0f}%")
        out.append(f"  split share by {key}: " + ", ".join(cells))
    reasons = {}
    for r in s:
        reasons[r["reason"]] = reasons.get(r["reason"], 0) + 1
    out.append(f"  reasons {reasons}")
    return "\n".join(out)


if __name__ == "__main__":
    weight = None
    args = sys.argv[1:]
    if args and args[0].startswith("--weight="):
        weight = float(args.pop(0).split("=")[1])
    for shell in args:
        res = analyse(shell, weight)
        Path(f"/tmp/split_locations_{shell}.json").write_text(json.dumps(res, default=float))
        print(summary(res), flush=True)
