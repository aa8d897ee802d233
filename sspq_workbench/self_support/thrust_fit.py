"""Compression-only force densities that best balance vertical loads on a fixed mesh.

The thrust network (Block & Ochsendorf 2007; Vouga et al. 2012) of a mesh puts a force
density w_e >= 0 (compression) on every edge e = (i, j); at each free (unsupported)
vertex the edge forces w_e (v_i - v_j) and the load -P_i e_z should cancel:

    sum_j w_ij (v_j - v_i) = -P_i e_z          (three rows per free vertex)

i.e. A w = b with the equilibrium matrix A (3 n_free x k). The geometry is kept as it is
(the notes' fixed-geometry formulation), so the fit is the box-constrained linear least
squares problem

    minimise 1/2 |A w - b|^2  subject to  0 <= w_e <= w_max.

Solver. scipy has no sparse bounded least-squares solver fast enough: lsq_linear's
trf/lsmr takes about a minute on a 20k-face shell, because A is about as ill-conditioned
as a Laplacian, and its bvls is dense. Active-set and pivoting methods (tried: block
principal pivoting) cycle, because the problem is degenerate: a triangle mesh has about
2 x (boundary vertices) more edges than free equations, so an exact thrust network has a
whole family of solutions. This module uses a primal-dual interior-point method with
Mehrotra's predictor-corrector and Gondzio's centrality correctors, which is immune to
that. Each Newton step solves (A^T A + Sigma) dw = r, Sigma the diagonal of the bounds'
barrier: a sparse positive definite matrix over the edges (an edge couples with the
edges at its free ends), factorised by CHOLMOD (the helper's SparseCholesky, supernodal
LL^T). Every factorisation of a fit has the same pattern, that of A^T A with its
diagonal, so CHOLMOD's fill-reducing ordering (AMD, or METIS where that fills less) and
symbolic analysis are computed once per fit and every later factorisation only refactors
(NormalMatrix); the correctors reuse the factorisation. The method starts from the
unconstrained (Tikhonov-shifted) solution clipped to positive values, goes 0.999 of the way
to the boundary of the box at every step (the duality gap falls about a thousandfold per
step near the end) and takes about 4-10 steps on an exact network and 8-16 on a shell that
cannot stand. The result is then polished: on the edges that the interior point leaves
inside the bounds, the least-squares problem is solved again without the barrier, which
removes what the stopping tolerance left of the residual, dropping the edges that it
pushes out of the box (at most POLISH_ROUNDS rounds), so that an exact thrust network
comes out with a relative residual of about 1e-13. A round solves by conjugate gradients
on the normal equations, preconditioned with the last factorisation (that of the last
Newton step: near the end of the method Sigma is small on the edges inside the bounds and
huge on the others, so it is close to the restricted A^T A), which takes a few iterations
(4 on the 200k-face dome), one solve each, instead of a factorisation. The rule: the
iteration stops once an iteration lowers the residual norm |A w - b| by less than 10%
(POLISH_PROGRESS), and its result is kept if that residual is at rounding (within
POLISH_ROUNDING of eps |(|A| |w| + |b|)|: an exact network); if it settles above that (a
shell that cannot stand, or CG creeping where the last Newton matrix is far from the
restricted one, as on free edges) or has not stopped after POLISH_CG_ITERATIONS, the round
refactorises instead, the restricted matrix on the same pattern (the dropped edges
decoupled from the others rather than removed from it), and takes proximal (iterated
Tikhonov) steps on it, which then also precondition the later rounds. Everything
is computed in units of the mean edge length and the mean free load, so the result does
not depend on the units of the input.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ..errors import ResourceLimitError


REGULARISATION = 1e-10        # Tikhonov shift of the unconstrained and polishing solves,
                              # relative to the mean diagonal of A^T A
SHIFT_RETRIES = 8             # a Newton matrix that rounding makes indefinite is factorised
SHIFT_GROWTH = 100.0          # again with the shift added, times this at every retry
START_FLOOR = 0.1             # starting w is at least this times the mean |unconstrained w|
START_DUAL = 0.01             # starting multipliers, relative to max |A^T b|
GAP_TOLERANCE = 1e-10         # the method stops when the duality gap is below this times
GAP_RELATIVE = 1e-6           # 1/2 |b|^2 plus this times the objective 1/2 |A w - b|^2,
DUAL_TOLERANCE = 1e-7         # and the dual residual below this times max |A^T b|
STEP_TO_BOUNDARY = 0.999      # fraction of the step to the boundary of the positive orthant
MAX_ITERATIONS = 80
MAX_STALLED_STEPS = 4         # steps without a better iterate after which it stops, counted
STALL_ZONE = 1e3              # once the merit (1 at the tolerance) is below this
MAX_CORRECTORS = 3            # Gondzio centrality correctors per step, at most
POLISH_ROUNDS = 4             # rounds of the polish, at most
POLISH_PROGRESS = 0.9         # a polish round's conjugate gradients stop at an iteration that
                              # leaves more than this fraction of the residual norm
POLISH_CG_ITERATIONS = 10     # iterations after which a polish round refactorises instead
POLISH_ROUNDING = 1e3         # ... as it does when they settle above this times the rounding
                              # of |A w - b|
POLISH_STEPS = 2              # proximal steps on such a refactorisation


@dataclass(frozen=True)
class ForceDensityFit:
    """Force densities fitted to a mesh.

    force_density (k,) float64, N per length unit, one per edge given to the fit; 0 on the
    edges between two supported vertices, which carry no unknown (their force goes straight
    into the supports). iterations: interior-point steps taken. converged: whether the
    interior-point method met its tolerances (if not, the residual of force_density is still
    what it is, an upper bound of the least residual)."""
    force_density: np.ndarray
    iterations: int
    converged: bool


def fit_force_densities(V, edges, loads, supported, max_force_density=None):
    """Least-squares compression-only force densities for vertical loads on a fixed mesh.

    V (n, 3) float64 vertex positions (length unit L); edges (k, 2) int vertex pairs;
    loads (n,) float64 vertical loads P_i >= 0 in newtons, acting downwards (-z);
    supported (n,) bool, vertices held by the supports (no equilibrium asked there);
    max_force_density: None or an upper bound of every w_e, N/L.
    Returns a ForceDensityFit (force densities in N/L)."""
    free = ~supported
    row_of_vertex = np.full(len(V), -1)
    row_of_vertex[free] = np.arange(np.count_nonzero(free))
    unknown = free[edges[:, 0]] | free[edges[:, 1]]
    fitted = edges[unknown]

    length_scale = np.linalg.norm(V[fitted[:, 1]] - V[fitted[:, 0]], axis=1).mean()
    load_scale = loads[free].mean()
    A = equilibrium_matrix(V / length_scale, fitted, row_of_vertex)
    b = np.zeros(A.shape[0])
    b[2::3] = -loads[free] / load_scale
    upper = None if max_force_density is None else max_force_density * length_scale / load_scale

    w, iterations, converged = bounded_least_squares(A, b, upper)
    force_density = np.zeros(len(edges))
    force_density[unknown] = w * load_scale / length_scale
    return ForceDensityFit(force_density, iterations, converged)


def equilibrium_matrix(V, edges, row_of_vertex):
    """Sparse (3 n_free, k) CSR matrix A with (A w)[3 r + c] = sum_j w_ij (v_j - v_i)_c at the
    free vertex i of row r = row_of_vertex[i] (-1 for a supported vertex, which has no
    rows). V (n, 3) positions, edges (k, 2) int."""
    d = V[edges[:, 1]] - V[edges[:, 0]]
    rows, cols, values = [], [], []
    for end, sign in ((0, 1.0), (1, -1.0)):
        row = row_of_vertex[edges[:, end]]
        has_rows = np.flatnonzero(row >= 0)
        for c in range(3):
            rows.append(3 * row[has_rows] + c)
            cols.append(has_rows)
            values.append(sign * d[has_rows, c])
    n_rows = 3 * (row_of_vertex.max() + 1)
    return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n_rows, len(edges)))


class NormalMatrix:
    """Factorisations of A^T A + diag(d) for the diagonals d >= 0 that a fit asks for, all
    on one pattern (the lower triangle of A^T A with its whole diagonal), so that CHOLMOD
    orders and analyses it once and refactors it for every later d.

    factor(diagonal, keep=None) -> solve(y): the factorisation of A^T A + diag(diagonal);
    with keep (k,) bool, that of the block diagonal matrix with the kept rows and columns of
    it and the identity on the others (whose entries of y must be 0, and of the solution
    are then 0), i.e. of the fit restricted to the kept columns on the same pattern.
    solve(y): the solve of the latest factorisation, whichever it was.
    A matrix that CHOLMOD finds not positive definite (rounding, where the diagonal spans
    many orders of magnitude over a rank-deficient A^T A) is factorised again with
    `shift` added to the diagonal, SHIFT_GROWTH times more at each of at most
    SHIFT_RETRIES retries: a regularised Newton step, which the interior-point method
    tolerates.
    Bounded work: the bars of one row of A (one free vertex's force component) are a dense
    block of A^T A, so its factor has at least d (d + 1) / 2 entries and takes at least
    d^3 / 6 operations for the largest such d; beyond the helper's limits
    (MAX_FACTOR_ENTRIES, MAX_FACTOR_FLOPS, which CHOLMOD's own prediction is checked
    against too) ResourceLimitError, before A^T A is formed (a fan of 10,000 triangles round
    one vertex: 5e7 entries of A^T A, 3.7 GB and 17 s to form it)."""

    def __init__(self, A, shift):
        from .._native import helper

        k = A.shape[1]
        d = float(np.diff(A.tocsr().indptr).max(initial=0))
        if d * (d + 1) / 2 > helper.MAX_FACTOR_ENTRIES or d ** 3 / 6 > helper.MAX_FACTOR_FLOPS:
            raise ResourceLimitError(
                f"the self-support check cannot factor its system: {d:.0f} bars meet at one "
                f"vertex, so the factorisation would take at least {d ** 3 / 6:.3g} operations "
                f"(limit {helper.MAX_FACTOR_FLOPS:.3g}); coarsen the mesh around that vertex")
        lower = sp.tril((A.T @ A).tocsc(), format="csc")
        columns = np.repeat(np.arange(k), np.diff(lower.indptr))
        missing = np.setdiff1d(np.arange(k), columns[lower.indices == columns])
        if len(missing):  # zero columns of A (edges of zero length): store their 0 diagonal
            coo = lower.tocoo()
            lower = sp.csc_matrix((np.r_[coo.data, np.zeros(len(missing))],
                                   (np.r_[coo.row, missing], np.r_[coo.col, missing])),
                                  shape=(k, k))
        lower.sort_indices()
        self.n, self.indptr, self.indices = k, lower.indptr, lower.indices
        self.values = lower.data
        self.column = np.repeat(np.arange(k), np.diff(lower.indptr))
        self.diagonal = np.flatnonzero(self.indices == self.column)
        self.shift = shift
        self._cholesky = None

    def factor(self, diagonal, keep=None):
        values = self.values.copy()
        diagonal = np.broadcast_to(diagonal, (self.n,)).astype(np.float64)
        if keep is not None:
            values[~(keep[self.indices] & keep[self.column])] = 0.0
            diagonal = np.where(keep, diagonal, 1.0)
        values[self.diagonal] += diagonal
        added = 0.0
        for retry in range(SHIFT_RETRIES + 1):
            try:
                if self._cholesky is None:
                    from .._native import helper

                    self._cholesky = helper.SparseCholesky(self.n, self.indptr, self.indices,
                                                           values)
                else:
                    self._cholesky.refactor(self.n, self.indptr, self.indices, values)
                return self._cholesky.solve
            except RuntimeError:
                if retry == SHIFT_RETRIES:
                    raise
                step = self.shift * SHIFT_GROWTH ** retry - added
                values[self.diagonal] += step
                added += step

    def solve(self, y):
        return self._cholesky.solve(y)


def bounded_least_squares(A, b, upper):
    """Minimise 1/2 |A x - b|^2 subject to 0 <= x (<= upper where upper is not None) by the
    interior-point method and polish described in the module docstring.

    A (p, k) sparse, b (p,), upper None or a positive float.
    Returns (x (k,), interior-point steps, converged)."""
    A = A.tocsr()
    At = A.T.tocsr()
    shift = REGULARISATION * np.asarray(A.multiply(A).sum(axis=0)).mean()
    normal = NormalMatrix(A, shift)
    factor = normal.factor

    k = A.shape[1]
    scale = np.abs(At @ b).max()
    if scale == 0.0:
        # No bar can take any share of the loads (a flat mesh under vertical loads):
        # |A x - b|^2 = |A x|^2 + |b|^2 when A^T b = 0, so x = 0 is optimal, and every
        # tolerance below, relative to max |A^T b|, would divide by zero.
        return np.zeros(k), 0, True
    unconstrained = factor(np.full(k, shift))(At @ b)
    floor = START_FLOOR * np.abs(unconstrained).mean()
    if upper is not None:
        floor = min(floor, 0.1 * upper)
    x = np.clip(unconstrained, floor, np.inf if upper is None else upper - floor)
    bound = _Box(x, upper, START_DUAL * scale)

    # Rounding in the Newton solves grows as the iterates approach the bounds (Sigma spans
    # ever more orders of magnitude); past that point the iteration can stall or drift, so
    # the best iterate is kept, and the method stops when it has not improved for a few
    # steps near the tolerance.
    best = None
    steps = stalled = 0
    while True:
        residual = A @ x - b
        dual_residual = At @ residual - bound.z + bound.v
        gap = bound.gap(x)
        merit = max(gap / (GAP_TOLERANCE * 0.5 * (b @ b) + GAP_RELATIVE * 0.5 * (residual @ residual)),
                    np.abs(dual_residual).max() / (DUAL_TOLERANCE * scale))
        if best is None or merit < best[0]:
            best, stalled = (merit, x, bound.z, bound.v), 0
        elif merit < STALL_ZONE:
            stalled += 1
        if merit <= 1.0 or steps == MAX_ITERATIONS or stalled == MAX_STALLED_STEPS:
            break
        steps += 1
        newton = factor(bound.barrier_hessian(x))

        def direction(tau_lower, tau_upper):
            """Newton step (dx, dz, dv) towards the complementarity targets tau, and the
            largest alpha <= 1 that keeps x + alpha dx (and the multipliers) inside."""
            dx = newton(-dual_residual + bound.complementarity_rhs(x, tau_lower, tau_upper))
            dz, dv = bound.dual_steps(x, dx, tau_lower, tau_upper)
            return (dx, dz, dv), bound.step_to_boundary(x, dx, dz, dv)

        (dx, dz, dv), alpha = direction(0.0, 0.0)  # Mehrotra's predictor
        mu = gap / bound.pairs
        mu_affine = bound.gap(x + alpha * dx, bound.z + alpha * dz, bound.v + alpha * dv) / bound.pairs
        target = (mu_affine / mu) ** 3 * mu
        tau = (target - dx * dz, target + dx * dv)
        step, alpha = direction(*tau)
        for _ in range(MAX_CORRECTORS):
            # Gondzio's centrality correctors: move the products that a longer step would
            # give into [0.1, 10] x target, for as long as that lengthens the step.
            trial = min(1.0, 1.5 * alpha + 0.1)
            products = bound.products(x + trial * step[0], bound.z + trial * step[1],
                                      bound.v + trial * step[2])
            corrected = tuple(t + np.maximum(np.clip(p, 0.1 * target, 10 * target) - p, -10 * target)
                              for t, p in zip(tau, products))
            candidate, candidate_alpha = direction(*corrected)
            if candidate_alpha < 1.01 * alpha:
                break
            step, alpha, tau = candidate, candidate_alpha, corrected
        alpha = min(1.0, STEP_TO_BOUNDARY * alpha)
        x = x + alpha * step[0]
        bound.z, bound.v = bound.z + alpha * step[1], bound.v + alpha * step[2]
    merit, x, bound.z, bound.v = best
    return _polish(A, b, x, bound, normal), steps, merit <= 1.0


class _Box:
    """The bounds 0 <= x (<= upper) of the interior-point method and their multipliers:
    z >= 0 for x >= 0 and v >= 0 for x <= upper (v is all zeros without an upper bound)."""

    def __init__(self, x, upper, dual_start):
        self.upper = upper
        self.z = np.full(len(x), dual_start)
        self.v = np.zeros(len(x)) if upper is None else np.full(len(x), dual_start)
        self.pairs = len(x) if upper is None else 2 * len(x)

    def slack(self, x):
        """upper - x, or +inf without an upper bound."""
        return np.full(len(x), np.inf) if self.upper is None else self.upper - x

    def gap(self, x, z=None, v=None):
        """Complementarity x.z + (upper - x).v."""
        z = self.z if z is None else z
        v = self.v if v is None else v
        return x @ z + (0.0 if self.upper is None else self.slack(x) @ v)

    def products(self, x, z, v):
        """The complementarity products (x z, (upper - x) v); the second is 0 without an
        upper bound."""
        return x * z, (np.zeros(len(x)) if self.upper is None else self.slack(x) * v)

    def barrier_hessian(self, x):
        """Sigma = z / x + v / (upper - x), the diagonal the bounds add to A^T A."""
        return self.z / x + (0.0 if self.upper is None else self.v / self.slack(x))

    def complementarity_rhs(self, x, tau_lower, tau_upper):
        """(tau_lower - x z) / x - (tau_upper - t v) / t: the bounds' part of the Newton
        right-hand side for complementarity targets tau (t = upper - x)."""
        rhs = (tau_lower - x * self.z) / x
        if self.upper is not None:
            t = self.slack(x)
            rhs -= (tau_upper - t * self.v) / t
        return rhs

    def dual_steps(self, x, dx, tau_lower, tau_upper):
        """(dz, dv) that go with the primal step dx."""
        dz = (tau_lower - x * self.z - self.z * dx) / x
        if self.upper is None:
            return dz, np.zeros(len(x))
        t = self.slack(x)
        return dz, (tau_upper - t * self.v + self.v * dx) / t

    def step_to_boundary(self, x, dx, dz, dv):
        """Largest alpha <= 1 that keeps x, upper - x, z and v non-negative."""
        alpha = 1.0
        for value, step in ((x, dx), (self.slack(x), -dx), (self.z, dz), (self.v, dv)):
            shrinking = step < 0
            if shrinking.any():
                alpha = min(alpha, float(np.min(-value[shrinking] / step[shrinking])))
        return alpha

    def inside(self, x):
        """Boolean mask of the components the interior point leaves off their bounds:
        x above its multiplier z, and upper - x above v."""
        return (x > self.z) & (self.slack(x) > self.v)


def _polish(A, b, x, bound, normal):
    """Least-squares steps on the set P of components the interior point leaves inside the
    bounds, the others put on their bound: min |A (x + d) - b| over d supported on P.
    Components that the steps push out of the box are clipped and leave P, and the problem
    is solved again (at most POLISH_ROUNDS rounds): where the optimum is degenerate (an
    exact network whose unloaded edges end with both x and z near 0) the interior point
    cannot tell all of them from loaded ones. A round takes conjugate gradients
    preconditioned with the latest factorisation of `normal` (the NormalMatrix of A), or,
    when they do not settle at rounding, refactorises (module docstring).
    Returns the iterate with the smallest residual: a polished one, or x itself."""
    inside = bound.inside(x)
    upper = np.inf if bound.upper is None else bound.upper
    polished = np.where(inside, x, 0.0)
    polished[~inside & (bound.slack(x) <= bound.v)] = upper
    best, best_residual = x, np.linalg.norm(A @ x - b)
    for _ in range(POLISH_ROUNDS):
        if not inside.any():
            break
        solved = restricted_least_squares(A, b, polished, inside, normal.shift, normal.solve)
        if solved is not None:
            polished = solved
        else:
            solve = normal.factor(normal.shift, keep=inside)
            for _ in range(POLISH_STEPS):
                gradient = A.T @ (b - A @ polished)
                gradient[~inside] = 0.0
                polished[inside] += solve(gradient)[inside]
        leaving = inside & ((polished < 0.0) | (polished > upper))
        polished = np.clip(polished, 0.0, upper)
        residual = np.linalg.norm(A @ polished - b)
        if residual <= best_residual:
            best, best_residual = polished.copy(), residual
        if not leaving.any():
            break
        inside &= ~leaving
    return best


def restricted_least_squares(A, b, x, inside, shift, precondition):
    """x + d for the step d (k,), zero off `inside`, that minimises
    |A (x + d) - b|^2 + shift |d|^2, by conjugate gradients on its normal equations
    (A_P^T A_P + shift I) d_P = A_P^T (b - A x) preconditioned with `precondition` (a solve
    with an SPD (k, k) matrix close to A^T A + diag(Sigma)) restricted to P = inside.

    A (p, k) sparse, b (p,), x (k,), inside (k,) bool, shift >= 0.
    Stops at the first iteration that leaves more than POLISH_PROGRESS of the residual
    norm |A (x + d) - b|, evaluated at the rounded x + d (CG lowers it at every iteration
    in exact arithmetic), and returns the best x + d if that residual is within
    POLISH_ROUNDING of its rounding, eps |(|A| |x| + |b|)|: the least-squares problem is then
    solved as far as double precision goes. Returns None if it has settled above that (the
    optimum may be there, or CG may be creeping on a poorly preconditioned system: on a
    shell with free edges the last Newton matrix is far from the restricted one), or has
    not settled after POLISH_CG_ITERATIONS."""
    def preconditioned(g):
        return np.where(inside, precondition(np.where(inside, g, 0.0)), 0.0)

    best, best_norm = x, np.linalg.norm(A @ x - b)
    rounding = np.finfo(float).eps * np.linalg.norm(abs(A) @ np.abs(x) + np.abs(b))
    d = np.zeros(len(x))
    gradient = A.T @ (b - A @ x)
    gradient[~inside] = 0.0
    s = preconditioned(gradient)
    direction, gs = s, gradient @ s
    for _ in range(POLISH_CG_ITERATIONS):
        if gs <= 0.0:  # the gradient is 0: x + d is the least-squares solution
            return best
        Ad = A @ direction
        alpha = gs / (Ad @ Ad + shift * (direction @ direction))
        d += alpha * direction
        trial = x + d
        norm = np.linalg.norm(A @ trial - b)
        settled = norm > POLISH_PROGRESS * best_norm
        if norm < best_norm:
            best, best_norm = trial, norm
        if settled:
            return best if best_norm <= POLISH_ROUNDING * rounding else None
        gradient -= alpha * (A.T @ Ad + shift * direction)
        gradient[~inside] = 0.0
        s = preconditioned(gradient)
        gs_next = gradient @ s
        direction, gs = s + (gs_next / gs) * direction, gs_next
    return None


def equilibrium_heights(V, edges, force_density, loads, supported):
    """Heights z' (n,) (length unit L) that put every free vertex into vertical equilibrium
    with the given force densities, plan positions and supports unchanged:
    sum_j w_ij (z'_j - z'_i) = -P_i at free vertices, z'_i = z_i at supported ones.

    V (n, 3), edges (k, 2), force_density (k,) N/L, loads (n,) N, supported (n,) bool.
    Returns None if some free vertex has no path of edges with w > 0 to a support: then no
    heights balance it (the system is singular); also where CHOLMOD finds the system
    numerically singular (force densities so small that rounding leaves some free vertex
    unheld)."""
    loaded = edges[force_density > 0]
    w = force_density[force_density > 0]
    n = len(V)
    graph = sp.csr_matrix((np.ones(len(loaded)), (loaded[:, 0], loaded[:, 1])), shape=(n, n))
    _, component = connected_components(graph, directed=False)
    if not np.isin(component[~supported], component[supported]).all():
        return None

    free = ~supported
    # Weighted Laplacian: diagonal sum_j w_ij, off-diagonal -w_ij, split into free and
    # supported columns; the supported heights move to the right-hand side.
    i, j = loaded[:, 0], loaded[:, 1]
    laplacian = sp.csr_matrix((np.concatenate([-w, -w, w, w]),
                               (np.concatenate([i, j, i, j]), np.concatenate([j, i, i, j]))),
                              shape=(n, n))
    free_block = sp.tril(laplacian[free][:, free], format="csc")
    rhs = loads[free] - laplacian[free][:, supported] @ V[supported, 2]
    from .._native import helper

    try:
        solve = helper.SparseCholesky(free_block.shape[0], free_block.indptr,
                                      free_block.indices, free_block.data).solve
    except RuntimeError:
        return None
    heights = V[:, 2].copy()
    heights[free] = solve(rhs)
    return heights
