"""Exact thrust networks over a plan triangulation (Vouga et al. 2012; notes Sec. 8).

A thrust network is a triangle mesh with a force density w_ij >= 0 (compression) on every
edge that carries the loads at each free vertex:

    sum_j w_ij (v_j - v_i) = -P_i e_z,

P_i >= 0 the weight (newtons) acting downwards at vertex i, so the residual is
|P_i e_z + sum_j w_ij (v_j - v_i)|. (The notes' |P_i e_z - sum_j w_ij (v_j - v_i)| reads
P_i as the signed vertical load, negative for weight: the same quantity.) The horizontal
rows hold for any heights when w has linear precision in the plan, which the cotangent
weights (and the FEM weights of a constant stress tensor) have. The vertical row is one
sparse linear system for the heights; since the self-weight depends on the surface area
and so on the heights, the loads are iterated to a fixed point, rescaling w so that the
highest vertex stays at the chosen rise.

Force densities without linear precision (a free, unsupported edge or opening, edge arches,
ribs) first get a plan in which they balance: horizontal_equilibrium moves every free vertex
to the w-weighted mean of its neighbours (the horizontal half of the force density method,
Schek 1974), and the heights follow as above. Lengths are in any one unit (samples.shells:
mm; samples.corpus: m), w and loads in newtons per that unit and newtons.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

LOAD_TOLERANCE = 1e-13   # relative change of the loads at which the fixed point is reached
MAX_ITERATIONS = 200


@dataclass(frozen=True)
class ThrustNetwork:
    """A shell mesh in exact equilibrium under its self-weight.

    V (n, 3) float64 vertex positions (length unit L: mm for samples.shells, m for
    samples.corpus); F (m, 3) int32 faces, counter-clockwise seen from above (normals up);
    edges (k, 2) int32 vertex pairs, i < j, every edge of F once; w (k,) float64 force
    densities (N/L, >= 0, compression); loads (n,) float64 weight at each vertex (N,
    downwards; a third of the adjacent triangles' areas times the areal weight, also given
    at supported vertices); supported (n,) bool, the vertices held at z = 0 (samples.shells:
    every boundary loop), where no equilibrium is asked for.
    """
    V: np.ndarray
    F: np.ndarray
    edges: np.ndarray
    w: np.ndarray
    loads: np.ndarray
    supported: np.ndarray


def cotangent_weights(XY, F):
    """Cotangent weights of a planar triangulation.

    XY (n, 2) positions, F (m, 3) int32. Returns (edges (k, 2) int32 with i < j, w (k,)
    float64): w_ij = (cot a_ij + cot b_ij) / 2 over the angles opposite edge ij, the
    off-diagonal entries of the P1 stiffness matrix of -Laplace (dimensionless). They are
    >= 0 on interior edges of a Delaunay triangulation and reproduce linear functions:
    sum_j w_ij (x_j - x_i) = 0 at interior vertices."""
    P = XY[F]
    corner_cot = np.empty((len(F), 3))
    for k in range(3):  # corner k is opposite the edge (k+1, k+2)
        a, b = P[:, (k + 1) % 3] - P[:, k], P[:, (k + 2) % 3] - P[:, k]
        corner_cot[:, k] = np.sum(a * b, axis=1) / np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    opposite = np.concatenate([F[:, [1, 2]], F[:, [2, 0]], F[:, [0, 1]]])
    edges, index = np.unique(np.sort(opposite, axis=1), axis=0, return_inverse=True)
    w = 0.5 * np.bincount(index.ravel(), weights=corner_cot.T.ravel(), minlength=len(edges))
    return edges.astype(np.int32), w


def force_density_matrix(edges, w, n):
    """The (n, n) sparse matrix L of the force densities w on edges (k, 2): L_ij = -w_ij,
    L_ii = sum_j w_ij, so that (L x)_i = -sum_j w_ij (x_j - x_i)."""
    i, j = edges[:, 0], edges[:, 1]
    return sp.coo_matrix((np.concatenate([-w, -w, w, w]),
                          (np.concatenate([i, j, i, j]), np.concatenate([j, i, i, j]))),
                         shape=(n, n)).tocsc()


def _spd_solver(M):
    """solve(b) for the symmetric positive definite sparse M (a force density matrix
    restricted to the free vertices of a connected network): symmetric ordering, no
    pivoting."""
    return splu(M, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                options=dict(SymmetricMode=True)).solve


def horizontal_equilibrium(XY, edges, w, fixed):
    """The plan in which the force densities balance: XY (n, 2) with the vertices `fixed`
    ((n,) bool, the supports) kept and every other one at the w-weighted mean of its
    neighbours, sum_j w_ij (x_j - x_i) = 0 (edges (k, 2), w (k,) >= 0, every free vertex
    connected to a fixed one through edges of w > 0). Returns (n, 2) float64; the
    horizontal residual is round-off (one step of iterative refinement)."""
    n = len(XY)
    free = np.flatnonzero(~fixed)
    L = force_density_matrix(edges, w, n)
    L_free = L[free][:, free].tocsc()
    solve = _spd_solver(L_free)
    XY = np.array(XY, dtype=np.float64)
    XY[free] = 0.0
    rhs = -(L[free] @ XY)
    for axis in range(2):
        x = solve(rhs[:, axis])
        XY[free, axis] = x + solve(rhs[:, axis] - L_free @ x)
    return XY


def vertex_loads(V, F, areal_weight):
    """Self-weight per vertex, (n,) float64: a third of the area of every adjacent triangle
    (V (n, 3), F (m, 3)) times `areal_weight` (weight per area, e.g. N/mm^2)."""
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    return np.bincount(F.ravel(), weights=np.repeat(area / 3.0, 3), minlength=len(V)) * areal_weight


def thrust_network(XY, F, edges, w, supported, rise, areal_weight):
    """Heights and force densities of the exact self-weight equilibrium over a plan mesh.

    XY (n, 2) plan positions (length unit L); F (m, 3) int32 faces, counter-clockwise in
    the plan; edges (k, 2) and w (k,) >= 0 force densities that balance horizontally at
    every free vertex of the plan (linear precision, or a plan from horizontal_equilibrium;
    their scale is free); supported (n,) bool, held at z = 0; rise > 0 the height of the
    highest vertex (L); areal_weight > 0 the weight per surface area (N/L^2).
    Returns a ThrustNetwork whose w is the given w times the factor that gives the rise,
    with loads = the self-weight of the returned surface; the equilibrium residual is
    round-off (the last load change is below LOAD_TOLERANCE relative). Raises RuntimeError
    if the load iteration does not converge (measured: 8 to 50 steps for rises from 0.05
    to 1 times the short span; it fails for rises of several spans).
    """
    n = len(XY)
    free = np.flatnonzero(~supported)
    L_free = force_density_matrix(edges, w, n)[free][:, free].tocsc()
    solve = _spd_solver(L_free)

    V = np.column_stack((XY, np.zeros(n)))
    loads = vertex_loads(V, F, areal_weight)
    for _ in range(MAX_ITERATIONS):
        # L z = P on the free vertices, for w at unit scale; scaling w by s divides z by s.
        z_unit = solve(loads[free])
        z_unit += solve(loads[free] - L_free @ z_unit)  # one step of iterative refinement
        scale = z_unit.max() / rise
        V[free, 2] = z_unit / scale
        new_loads = vertex_loads(V, F, areal_weight)
        change = np.abs(new_loads - loads).max() / new_loads.max()
        loads = new_loads
        if change < LOAD_TOLERANCE:
            return ThrustNetwork(V, F, edges, w * scale, loads, supported.copy())
    raise RuntimeError(f"self-weight iteration did not converge in {MAX_ITERATIONS} steps "
                       f"(last relative load change {change:.1e}); lower the rise")
