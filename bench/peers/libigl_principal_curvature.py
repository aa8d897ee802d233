"""libigl's principal curvature as a per-face peer for bench/curvature_torus.py.

Runs INSIDE bench/.venv (made by bench/setup_venv.sh), never in the project's Python:

    bench/.venv/bin/python bench/peers/libigl_principal_curvature.py IN.npz OUT.npz

IN.npz:  V (n, 3) float64, F (m, 3) integer; optional radius (int, libigl's default 5),
         repeats (int, default 3).
OUT.npz: per face k1 <= k2 (m,), d1, d2 (m, 3) unit, in the face plane, d1 x d2 along the
         face normal; per vertex PV1, PV2, PD1, PD2 as libigl returns them; bad_vertices;
         time_igl_s (median over `repeats` calls of igl.principal_curvature alone),
         times_igl_s (all of them), time_to_faces_s (the vertex-to-face step below, numpy);
         libigl_version, radius.

libigl 2.6.3 (Python): igl.principal_curvature(V, F, radius=5, useKring=True) returns
(PD1, PD2, PV1, PV2, bad_vertices) per vertex, PV1 >= PV2 (PD1 the max-curvature
direction), from a quadric fit over the `radius`-ring. Sign (checked on a torus): with
counter-clockwise faces whose normals point out of the solid, convex directions are
positive, the same convention as sspq_workbench.curvature.curvature (+1/R on a sphere); reversing
the faces negates and swaps them. So k1 = PV2, k2 = PV1 before the face step.

Vertex-to-face step: the directions cannot be averaged as vectors (they are defined up to
sign, and the max/min labels may swap between vertices near umbilics or where k1 crosses
k2), so the three vertex tensors are averaged instead:
    T_f = (1/3) sum_{i in f} (PV1_i PD1_i PD1_i^T + PV2_i PD2_i PD2_i^T),
restricted to the face plane (2x2 matrix E^T T_f E in an orthonormal frame (e1, e2) of the
face, i.e. projected with I - n n^T), and its eigen-decomposition gives k1 <= k2 and d1, d2.
"""

import sys
import time

import numpy as np

from libigl_peer import input_and_output_paths, libigl_version, timed_calls


def face_frames(V, F):
    """Unit normals n (cross product) and an orthonormal frame e1 (along the first edge), e2."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    e1 = b - a
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    return n, e1, e2


def vertex_to_face(V, F, PD1, PD2, PV1, PV2):
    """Per-face (k1, k2, d1, d2) from per-vertex libigl output by tensor averaging."""
    n, e1, e2 = face_frames(V, F)
    T = np.zeros((len(F), 3, 3))
    for corner in range(3):
        i = F[:, corner]
        for pd, pv in ((PD1, PV1), (PD2, PV2)):
            d = pd[i]
            T += pv[i][:, None, None] * d[:, :, None] * d[:, None, :]
    T /= 3.0
    # 2x2 in the face frame: a = e1.T.e1, b = e1.T.e2, c = e2.T.e2
    Te1 = np.einsum("fij,fj->fi", T, e1)
    Te2 = np.einsum("fij,fj->fi", T, e2)
    a = np.einsum("fi,fi->f", e1, Te1)
    b = np.einsum("fi,fi->f", e1, Te2)
    c = np.einsum("fi,fi->f", e2, Te2)
    mean = 0.5 * (a + c)
    rad = np.hypot(0.5 * (a - c), b)
    k1, k2 = mean - rad, mean + rad
    # eigenvector of the smaller eigenvalue: angle phi with tan(2 phi) = 2b / (a - c) is the
    # larger one's; the smaller one is perpendicular
    phi = 0.5 * np.arctan2(2.0 * b, a - c)
    d2 = np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2
    d1 = np.cross(d2, n)  # so that d1 x d2 = n
    return k1, k2, d1, d2


def main(argv):
    paths = input_and_output_paths(argv, __doc__)
    if paths is None:
        return 2
    import igl

    data = np.load(paths[0])
    V = np.ascontiguousarray(data["V"], dtype=np.float64)
    F = np.ascontiguousarray(data["F"], dtype=np.int64)
    radius = int(data["radius"]) if "radius" in data else 5
    repeats = int(data["repeats"]) if "repeats" in data else 3

    (PD1, PD2, PV1, PV2, bad), times = timed_calls(
        lambda: igl.principal_curvature(V, F, radius, True), repeats)
    t0 = time.perf_counter()
    k1, k2, d1, d2 = vertex_to_face(V, F, PD1, PD2, PV1, PV2)
    t_faces = time.perf_counter() - t0

    np.savez(paths[1], k1=k1, k2=k2, d1=d1, d2=d2, PD1=PD1, PD2=PD2, PV1=PV1, PV2=PV2,
             bad_vertices=np.asarray(bad, dtype=np.int64),
             time_igl_s=float(np.median(times)), times_igl_s=np.asarray(times),
             time_to_faces_s=t_faces, libigl_version=libigl_version(), radius=radius)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
