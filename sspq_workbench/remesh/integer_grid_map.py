"""Seamless integer-grid map (s, t) of a triangle mesh following a direction field (u, v):
the parameterisation stage of the remesher (paper Sec. 3.6, algorithm notes Sec. 5).

Formulation (MIQ, Bommes et al. 2009, linear, with the direction weighted apart from the
spacing): with (a, b) the dual frame of (u, v) in each face plane (a.u = 1, a.v = 0, b.u = 0,
b.v = 1), unit u^, v^ and the target panel size h (model units), minimise

    sum_f w_f A_f [ (grad s.u^ - a.u^/h)^2 + W (grad s.v^)^2
                  + (grad t.v^ - b.v^/h)^2 + W (grad t.u^)^2 ]

over piecewise-linear (s, t) on the cut mesh (cut_graph), w_f = 1 except on repaired faces.
With W = 1 this is plain MIQ, |grad s - a/h|^2 + |grad t - b/h|^2 (up to the metric of the
frame). W = DIRECTION_WEIGHT > 1 (falling to 1 within one panel of the interior singular
vertices, where the field turns too fast to be followed) makes the iso-lines follow (u, v)
and lets the spacing vary instead: a panel edge that leaves the field's direction by delta
twists the panel by about h k delta (k the curvature), while a spacing error only changes
the panel's size. The relaxed solution is scaled so that the mean spacing along the field is
h (it is linear in the target), then rounded. Linear, so one sparse factorisation per solve;
the paper's Eq. 7 normalises the gradients, which is non-linear and has no panel size.

Seamlessness is built into the variables (as Directional does): across a cut edge from face
f to face g with combed matching p, (s, t)_g = R^p (s, t)_f + T_e, R = [[0, 1], [-1, 0]],
T_e an integer pair. Per original vertex the copies (sectors) are expressed through one root
copy and the T's; where the copies close a loop around a vertex the loop gives a linear
relation (among T's; around a singular vertex also (I - R^K) x_root), which eliminates one
T with a rotation coefficient, so integers stay integers. Variables: root values (2 per cut
mesh vertex class) and the remaining T's. Integer variables: the remaining T's and the
values of interior singular vertices; one vertex per component is pinned at (0, 0).

Creases (the groins of a cross vault, sspq_workbench.mesh.crease_edges): given crease edges,
each gets a heavy row that keeps the parameter the field runs along it constant (_crease_rows),
and one vertex per crease set is an integer variable, so that the crease is an integer
iso-line: panels end at it instead of straddling it (a panel across a groin cannot be flat).

Mixed-integer solve: the continuous variables are eliminated once with one sparse Cholesky
factorisation (CHOLMOD, supernodal, in the helper) and k back-substitutions for the k integer
variables, giving the dense k x k Schur complement; greedy rounding (closest to an integer
first, in batches: every variable within 0.1 of an integer plus at least the best one) is
then done on that small dense system, exactly, and one last back-substitution gives the
continuous part. The dense part's size is estimated before the Schur complement is formed
and refused beyond MAX_SCHUR_BYTES and MAX_SCHUR_FLOPS (schur_size). Flips: faces with
non-positive (s, t) area are stiffened (weight x 10 on them and their edge neighbours, up to
MAX_STIFFENING) and the whole mixed-integer solve repeated (refactored on the first round's
ordering and symbolic analysis), up to `flip_rounds` times; if more than `acceptable_flips`
remain, up to `flip_rounds` more rounds in which a face that folds again although stiffened
also gets direction weight 1 (the field turns too fast there to be followed). The map with
the fewest flips is kept and that count reported. Deterministic.
Factorisation times and flip counts on the samples: docs/benchmarks/remesh.md, Discussion.
Units: h and V in model units; (s, t) in panels (dimensionless).
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph

from .cut_graph import CutGraph
from ..errors import ParameterisationError, ResourceLimitError
from ..progress import as_progress

ROTATIONS = [np.linalg.matrix_power(np.array([[0, 1], [-1, 0]], dtype=np.int64), p)
             for p in range(4)]
SNAP = 1e-6  # (s, t) closer than this to an integer are made that integer
# Weight of the direction rows against the spacing rows: 1 is plain MIQ; 100 makes the
# panels about 3 to 5 times flatter on the samples, 1e4 lets the spacing collapse, and more
# weight means more folds next to the cones for the repair (docs/benchmarks/remesh.md).
DIRECTION_WEIGHT = 100.0
# The flip repair's stiffening (x 10 per round) stops at this weight: a face 1e6 times stiffer
# than its neighbours is rigid to the map already, and more only ruins the conditioning of the
# solve (the Schur complement's condition grows with the largest weight: at 1e15 and up after
# 15 to 20 rounds it was numerically singular, rcond 1e-17, and the rounds' results noise).
MAX_STIFFENING = 1e6
# The dense part of each mixed-integer solve, for n integer variables: the Schur complement's
# n^2 doubles, formed by n back-substitutions of the continuous part's factor (4 operations
# per entry of the factor each), and the greedy rounding's dense solves of it: at most n
# batches, one factorisation of the free variables' block (k^3 / 3 for k free) each, so at
# most n^2 (n + 1)^2 / 12 operations (measured: 21 to 79 batches for 26 to 98 variables).
# Estimated (schur_size) before it is formed and refused beyond these limits (those of the
# helper's sparse factorisations: 2 GB, and 20 to 60 s of one core; about 1000 variables).
# n grows with the field's cones and the shell's holes, not with the panel count; the
# samples and the corpus have 0 to 98 (docs/robustness.md).
# Weight of a crease row (integer_grid_map's creases) against one spacing row of its face:
# 1e6 puts the cross vault's groins on their grid lines to 0.1 mm (1e4: to about 5 mm), with
# as many panels split (docs/benchmarks/corpus.md, "The cross vault's split panels").
CREASE_WEIGHT = 1e6
MAX_SCHUR_BYTES = 2e9
MAX_SCHUR_FLOPS = 1e11


@dataclass(frozen=True)
class IntegerGridMap:
    uv: np.ndarray            # (m, 3, 2) (s, t) at the corners, in each face's chart, snapped
    flipped: np.ndarray       # (m,) bool, faces with non-positive (s, t) area
    flipped_initial: int      # flipped faces before the repair rounds
    integer_variables: int    # integer unknowns (T pairs and singular vertices) x 2
    energy: float             # final alignment energy / total area (1 / length^2 h^2 units)


def _rotation_index(M):
    for p, R in enumerate(ROTATIONS):
        if np.array_equal(M, R):
            return p
    return -1


def _add(expr, key, M):
    if key in expr:
        S = expr[key] + M
        if S.any():
            expr[key] = S
        else:
            del expr[key]
    elif M.any():
        expr[key] = M.copy()


def _transform(expr, R):
    return {k: R @ M for k, M in expr.items()}


def _resolve(expr, subst):
    out = {}
    stack = [(k, M) for k, M in expr.items()]
    while stack:
        k, M = stack.pop()
        if k in subst:
            stack.extend((k2, M @ M2) for k2, M2 in subst[k].items())
        else:
            _add(out, k, M)
    return out


def _sector_expressions(F, cut: CutGraph):
    """Root and affine expression of every sector: x_s = A_s x_root(s) + sum_k B_k z_k,
    keys ('T', e) and ('X', root sector)."""
    across, twin, sector = cut.across, cut.twin, cut.sector
    half = np.argwhere(cut.cut)
    half = half[half[:, 0] < across[half[:, 0], half[:, 1]]]
    relations = {}  # vertex -> list of (sector_f, sector_g, p, edge)
    for e, (f, i) in enumerate(half.tolist()):
        g, j = int(across[f, i]), int(twin[f, i])
        p = int(cut.matching[f, i])
        for sf, sg, v in ((sector[f, i], sector[g, (j + 1) % 3], F[f, i]),
                          (sector[f, (i + 1) % 3], sector[g, j], F[f, (i + 1) % 3])):
            relations.setdefault(int(v), []).append((int(sf), int(sg), p, e))
    k = len(cut.sector_vertex)
    root = np.arange(k)
    rot = np.zeros(k, dtype=np.int64)
    offset = {}
    equations = []
    I2 = np.eye(2, dtype=np.int64)
    for v in sorted(relations):
        rels = relations[v]
        adjacency = {}
        for r, (sf, sg, p, e) in enumerate(rels):
            adjacency.setdefault(sf, []).append(r)
            adjacency.setdefault(sg, []).append(r)
        start = min(adjacency)
        A = {start: I2}
        O = {start: {}}
        used = [False] * len(rels)
        stack = [start]
        while stack:
            s = stack.pop()
            for r in adjacency[s]:
                if used[r]:
                    continue
                used[r] = True
                sf, sg, p, e = rels[r]
                R = ROTATIONS[p]
                if sf == s:   # x_g = R x_f + T_e
                    a, b, Rel, off = sf, sg, R, {("T", e): I2}
                else:         # x_f = R^T x_g - R^T T_e
                    a, b, Rel, off = sg, sf, R.T, {("T", e): -R.T}
                target = _transform(O[a], Rel)
                for key, M in off.items():
                    _add(target, key, M)
                if b not in A:
                    A[b] = Rel @ A[a]
                    O[b] = target
                    stack.append(b)
                else:   # closure: (A_b - Rel A_a) x_root + O_b - target = 0
                    eq = dict(O[b])
                    for key, M in target.items():
                        _add(eq, key, -M)
                    _add(eq, ("X", start), A[b] - Rel @ A[a])
                    if eq:
                        equations.append(eq)
        for s in A:
            root[s] = start
            rot[s] = _rotation_index(A[s])
            offset[s] = O[s]
    # subst is kept closed: no expression holds a substituted key, so that resolving is one
    # level deep (chains of substitutions, resolved recursively, grow exponentially on
    # some orders of the mesh). users: the substitutions whose expression holds each key.
    subst, users = {}, {}
    for eq in equations:
        eq = _resolve(eq, subst)
        if not eq:
            continue
        pivot = None
        for key in sorted(k for k in eq if k[0] == "T"):
            M = eq[key]
            if _rotation_index(M) >= 0:
                pivot = key
                break
        if pivot is None:
            raise ParameterisationError(
                "the seam conditions around a vertex cannot be met with integer "
                "translations (degenerate cut graph or field)")
        Minv = eq[pivot].T
        expr = {key: -Minv @ M for key, M in eq.items() if key != pivot}
        for other in users.pop(pivot, ()):
            E = subst[other]
            M = E.pop(pivot, None)
            if M is None:
                continue
            for key, N in expr.items():
                _add(E, key, M @ N)
                users.setdefault(key, set()).add(other)
        subst[pivot] = expr
        for key in expr:
            users.setdefault(key, set()).add(pivot)
    offset = {s: _resolve(O, subst) for s, O in offset.items()}
    T_keys = sorted({key for O in offset.values() for key in O if key[0] == "T"})
    return root, rot, offset, T_keys


def _face_frames(V, F, u, v, turns):
    p0, p1, p2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(p1 - p0, p2 - p0)
    area = 0.5 * np.linalg.norm(n, axis=1)
    n /= (2 * area)[:, None]
    e1 = p1 - p0
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    q = np.stack([np.stack([np.einsum("ij,ij->i", P - p0, e1),
                            np.einsum("ij,ij->i", P - p0, e2)], axis=1) for P in (p0, p1, p2)],
                 axis=1)  # (m, 3, 2)
    grad = np.empty((len(F), 3, 2))
    for k in range(3):
        d = q[:, (k + 2) % 3] - q[:, (k + 1) % 3]
        grad[:, k, 0] = -d[:, 1] / (2 * area)
        grad[:, k, 1] = d[:, 0] / (2 * area)
    # Relabel (u, v) by the combing turns: one quarter turn maps (u, v) to (v, -u).
    uu, vv = u.copy(), v.copy()
    for r in (1, 2, 3):
        sel = turns == r
        if r == 1:
            uu[sel], vv[sel] = v[sel], -u[sel]
        elif r == 2:
            uu[sel], vv[sel] = -u[sel], -v[sel]
        else:
            uu[sel], vv[sel] = -v[sel], u[sel]
    U = np.stack([np.einsum("ij,ij->i", uu, e1), np.einsum("ij,ij->i", uu, e2)], axis=1)
    W = np.stack([np.einsum("ij,ij->i", vv, e1), np.einsum("ij,ij->i", vv, e2)], axis=1)
    det = U[:, 0] * W[:, 1] - W[:, 0] * U[:, 1]
    if not np.all(det > 1e-8):
        f = int(np.flatnonzero(~(det > 1e-8))[0])
        raise ParameterisationError(f"the field is degenerate at face {f}: u and v are "
                                    "(nearly) parallel or not in the face plane")
    a = np.stack([W[:, 1], -W[:, 0]], axis=1) / det[:, None]
    b = np.stack([-U[:, 1], U[:, 0]], axis=1) / det[:, None]
    U /= np.linalg.norm(U, axis=1, keepdims=True)
    W /= np.linalg.norm(W, axis=1, keepdims=True)
    return area, grad, a, b, U, W


def _direction_weights(V, F, cones, panel_size, direction_weight):
    """Per face: direction_weight, falling linearly to 1 (plain MIQ) towards the vertices
    `cones` within one panel size: there the field turns fast and following it strictly
    squeezes the grid until it folds."""
    weight = np.full(len(F), float(direction_weight))
    if len(cones) == 0 or direction_weight <= 1:
        return weight
    from scipy.spatial import cKDTree

    distance, _ = cKDTree(V[cones]).query(V[F].mean(axis=1))
    near = np.clip(distance / panel_size, 0.0, 1.0)
    return 1.0 + (weight - 1.0) * near


def schur_size(integer_count, factor_entries):
    """(bytes, floating-point operations) of the dense part of the mixed-integer solve for
    `integer_count` integer variables and a factor of the continuous part with
    `factor_entries` entries (see MAX_SCHUR_BYTES)."""
    n = float(integer_count)
    return 8.0 * n * n, n * n * (n + 1) ** 2 / 12 + 4.0 * n * float(factor_entries)


def _check_schur_size(integer_count, factor_entries):
    """ResourceLimitError when schur_size exceeds MAX_SCHUR_BYTES or MAX_SCHUR_FLOPS."""
    size, flops = schur_size(integer_count, factor_entries)
    if size > MAX_SCHUR_BYTES or flops > MAX_SCHUR_FLOPS:
        raise ResourceLimitError(
            f"the parameterisation has {integer_count} integer variables (the seams between "
            "the direction field's cones and the shell's holes): their dense Schur "
            f"complement would take {size / 1e9:.3g} GB and up to {flops:.3g} operations, "
            f"more than the limits of {MAX_SCHUR_BYTES / 1e9:g} GB and {MAX_SCHUR_FLOPS:.3g}; "
            "give a smoother mesh (fewer cones) or split the shell at some of its holes (a "
            "larger panel size helps only on a coarse input, which is refined to it)")


def integer_grid_map(V, F, u, v, cut: CutGraph, panel_size, flip_rounds=10,
                     acceptable_flips=0, direction_weight=DIRECTION_WEIGHT, creases=None,
                     progress=None):
    """The seamless integer-grid map (see the module docstring). Returns IntegerGridMap.
    creases: (k, 2) edges of (V, F) to lie on integer iso-lines (_crease_rows; None: none).
    progress: a progress.Progress whose current stage this is; told after every solve (a few
    seconds at most at 200k faces), so cancelling raises Cancelled within one solve."""
    from .._native import helper

    m = len(F)
    area, grad, a, b, U, W = _face_frames(V, F, u, v, cut.turns)
    root, rot, offset, T_keys = _sector_expressions(F, cut)
    k = len(root)
    roots = np.unique(root)
    col_of = {("X", int(r)): c for c, r in enumerate(roots.tolist())}
    for key in T_keys:
        col_of[key] = len(col_of)
    nz = 2 * len(col_of)

    # P: sector values (2 per sector) from z.
    rows, cols, vals = [], [], []
    for p in range(4):
        sel = np.flatnonzero(rot == p)
        R = ROTATIONS[p]
        base = 2 * np.searchsorted(roots, root[sel])
        for i in range(2):
            for j in range(2):
                if R[i, j]:
                    rows.append(2 * sel + i)
                    cols.append(base + j)
                    vals.append(np.full(len(sel), float(R[i, j])))
    for s, O in offset.items():
        for key, M in O.items():
            c = 2 * col_of[key]
            for i in range(2):
                for j in range(2):
                    if M[i, j]:
                        rows.append(np.array([2 * s + i]))
                        cols.append(np.array([c + j]))
                        vals.append(np.array([float(M[i, j])]))
    P = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(2 * k, nz))

    # Pinned and integer columns.
    singular_roots = {int(root[s]) for s in range(k) if cut.singular[cut.sector_vertex[s]]}
    pinned = []
    for c in np.unique(cut.component):
        faces = np.flatnonzero(cut.component == c)
        sectors = np.unique(cut.sector[faces])
        candidates = sorted(int(root[s]) for s in sectors if int(root[s]) in singular_roots)
        pick = candidates[0] if candidates else int(root[cut.sector[faces[0], 0]])
        pinned += [2 * col_of[("X", pick)], 2 * col_of[("X", pick)] + 1]
    C_rows, C_face, anchors = _crease_rows(V, F, u, v, cut, creases, area, k)
    integer = [2 * col_of[key] + d for key in T_keys for d in (0, 1)]
    integer_roots = singular_roots | {int(root[s]) for s in anchors}
    integer += [2 * col_of[("X", r)] + d for r in sorted(integer_roots) for d in (0, 1)]
    integer = sorted(set(integer) - set(pinned))
    continuous = sorted(set(range(nz)) - set(integer) - set(pinned))
    integer, continuous = np.array(integer, dtype=np.int64), np.array(continuous, dtype=np.int64)

    # Gradient rows: 4 per face (s: x, y; t: x, y) over the sector columns (2 per sector).
    fr = np.repeat(np.arange(m), 12)
    comp = np.tile(np.repeat([0, 1], 6), m)          # s or t
    dim = np.tile(np.tile(np.repeat([0, 1], 3), 2), m)  # x or y
    corner = np.tile(np.tile([0, 1, 2], 4), m)
    # Residual rows per face: 4f + 0: s along u (spacing), 4f + 1: s along v (direction),
    # 4f + 2: t along v (spacing), 4f + 3: t along u (direction). The direction rows have
    # target 0 (a.v = b.u = 0) and the direction weight of their face.
    direction = _direction_weights(V, F, np.flatnonzero(cut.singular), panel_size,
                                   direction_weight)
    along = np.stack([U, W, W, U], axis=1)  # (m, 4, 2)
    D_rows = np.concatenate([4 * fr + 2 * comp, 4 * fr + 2 * comp + 1])
    D_cols = np.tile(2 * cut.sector[fr, corner] + comp, 2)
    D_grad = np.concatenate([along[fr, 2 * comp, dim] * grad[fr, corner, dim],
                             along[fr, 2 * comp + 1, dim] * grad[fr, corner, dim]])
    # The weights scale whole rows (row 4f + i by sqrt(weight_f area_f), the direction rows
    # also by sqrt(direction_f)), so the rounds rescale the rows of M0 = D P, formed once and
    # split into its continuous and integer columns, instead of forming D P again.
    D = sp.vstack([sp.csr_matrix((D_grad, (D_rows, D_cols)), shape=(4 * m, 2 * k)), C_rows])
    M0 = (D.tocsr() @ P).tocsc()
    M0y, M0q = M0[:, continuous].tocsr(), M0[:, integer].tocsr()
    n_rows = 4 * m + C_rows.shape[0]
    row_y = np.repeat(np.arange(n_rows), np.diff(M0y.indptr))
    row_q = np.repeat(np.arange(n_rows), np.diff(M0q.indptr))
    size_rows = np.concatenate([4 * np.arange(m), 4 * np.arange(m) + 2])
    target = np.zeros((m, 4))
    target[:, 0] = np.einsum("ij,ij->i", U, a) / panel_size
    target[:, 2] = np.einsum("ij,ij->i", W, b) / panel_size
    target = np.concatenate([target.reshape(-1), np.zeros(C_rows.shape[0])])

    factor, pattern = None, None

    def factorisation(Ayy):
        """CHOLMOD's factorisation of Ayy: the repair rounds change the face weights, not the
        pattern, so the ordering and symbolic analysis of the first round are reused."""
        nonlocal factor, pattern
        if pattern is not None and all(np.array_equal(a, b) for a, b in
                                       zip(pattern, (Ayy.indptr, Ayy.indices))):
            factor.refactor(Ayy.shape[0], Ayy.indptr, Ayy.indices, Ayy.data)
        else:
            factor = helper.SparseCholesky(Ayy.shape[0], Ayy.indptr, Ayy.indices, Ayy.data)
            pattern = (Ayy.indptr.copy(), Ayy.indices.copy())
            _check_schur_size(len(integer), factor.factor_entries)
        return factor

    def solve(weight, direction):
        sw = np.sqrt(weight * area)
        row_scale = np.ones(n_rows)
        row_scale[:4 * m] = np.repeat(sw, 4)
        row_scale[4 * m:] = np.sqrt(weight[C_face])   # a stiffened face keeps its crease
        row_scale[1:4 * m:2] *= np.repeat(np.sqrt(direction), 2)
        rhs = target * row_scale
        My, Mq = M0y.copy(), M0q.copy()
        My.data *= row_scale[row_y]
        Mq.data *= row_scale[row_q]
        Ayy = (My.T @ My).tocsc()
        Ayy.sort_indices()
        Ayq = (My.T @ Mq).tocsc()
        try:
            factor = factorisation(Ayy)
        except RuntimeError as exc:
            raise ParameterisationError(f"the parameterisation system is singular: {exc}") from None
        by = My.T @ rhs
        # One solve per column per round: y0 = Ayy^-1 by, and Ayy^-1 Ayq 32 columns at a
        # time, each block used at once for the Schur complement S = Aqq - Ayq^T Ayy^-1 Ayq
        # and not kept (no dense block of the continuous part's size); the continuous part
        # of the map for any q and scaling is then y0 - Ayy^-1 (Ayq q), one solve.
        y0 = factor.solve(by)
        if len(integer):
            S = (Mq.T @ Mq).toarray()
            for c0 in range(0, len(integer), 32):
                block = Ayq[:, c0:c0 + 32].toarray()
                S[:, c0:c0 + 32] -= Ayq.T @ factor.solve(block).reshape(block.shape)
            r = Mq.T @ rhs - Ayq.T @ y0
            try:
                q = scipy.linalg.solve(S, r, assume_a="sym")
            except (scipy.linalg.LinAlgError, ValueError):
                raise ParameterisationError("the integer subproblem is singular") from None
        else:
            S, r, q = None, None, np.zeros(0)
        # The relaxed map is linear in the target: scale it so that the mean spacing along
        # the field is the panel size (a strong direction weight lets the spacing drift).
        z = np.zeros(nz)
        z[continuous], z[integer] = y0 - factor.solve(Ayq @ q), q
        spacing = (My @ z[continuous] + Mq @ q)[size_rows].sum() / rhs[size_rows].sum()
        if not (np.isfinite(spacing) and spacing > 0):
            raise ParameterisationError("the parameterisation collapses: the field has no "
                                        "consistent spacing on this mesh")
        rhs = rhs / spacing
        if len(integer):
            q = _greedy_rounding(S, r / spacing)
        z[continuous], z[integer] = y0 / spacing - factor.solve(Ayq @ q), q
        energy = float(np.sum((My @ z[continuous] + Mq @ q - rhs) ** 2) / area.sum())
        return z, energy

    def corner_values(z):
        values = (P @ z).reshape(k, 2)
        uv = values[cut.sector]  # (m, 3, 2)
        near = np.abs(uv - np.round(uv)) < SNAP
        return np.where(near, np.round(uv), uv)

    def flipped_faces(uv):
        d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
        return d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] <= 0

    progress = as_progress(progress)
    weight = np.ones(m)
    z, energy = solve(weight, direction)
    progress.update(1.0 / (2 * flip_rounds + 1))
    uv = corner_values(z)
    flipped = flipped_faces(uv)
    initial = int(flipped.sum())
    best = (uv, flipped, energy)
    for done in range(2 * flip_rounds):
        if not flipped.any() or (done >= flip_rounds and best[1].sum() <= acceptable_flips):
            break
        stiff = flipped.copy()
        nb = cut.across[flipped]
        stiff[nb[nb >= 0]] = True
        if done >= flip_rounds:
            # Stiffening alone left too many folds: a face that folds again although
            # stiffened is where the field turns too fast to be followed, so there the map
            # may leave its direction (plain MIQ's weight 1).
            direction[stiff & (weight > 1.0)] = 1.0
        weight[stiff] = np.minimum(10.0 * weight[stiff], MAX_STIFFENING)
        z, energy = solve(weight, direction)
        progress.update((done + 2.0) / (2 * flip_rounds + 1))
        uv = corner_values(z)
        flipped = flipped_faces(uv)
        if flipped.sum() < best[1].sum():
            best = (uv, flipped, energy)
    uv, flipped, energy = best
    if not np.all(np.isfinite(uv)):
        raise ParameterisationError("the parameterisation solve gave non-finite values")
    return IntegerGridMap(uv=uv, flipped=flipped, flipped_initial=initial,
                          integer_variables=len(integer), energy=energy)


def _crease_rows(V, F, u, v, cut, creases, area, k):
    """Rows that put each crease edge on an iso-line, and the sectors whose values are made
    integers so that those iso-lines are integer ones. Per crease edge (i, j) and a face f
    beside it, in f's chart: the parameter that the field keeps constant along the edge (s
    where the edge runs closer to the combed v, t where closer to the combed u) takes the
    same value at both ends; the row is that difference times sqrt(CREASE_WEIGHT A_f) / |e|,
    a gradient row as heavy as CREASE_WEIGHT spacing rows. Faces at a cone get no crease row
    (the field turns there; the cone is an integer point already). One vertex per connected
    set of crease edges (its vertex with the most crease edges, then the lowest index) is an
    integer variable, like a cone: with the crease rows its iso-line values are integers
    along the whole set. Returns ((c, 2 k) sparse rows over the sector columns, the face of
    each row, the anchor sectors); the rows are scaled by the square root of their face's
    repair weight, as the face's own rows are."""
    none = np.empty(0, dtype=np.int64)
    if creases is None or len(creases) == 0:
        return sp.csr_matrix((0, 2 * k)), none, none
    creases = np.sort(np.asarray(creases, dtype=np.int64), axis=1)
    base = len(V) + 1
    F = np.asarray(F, dtype=np.int64)
    face = np.repeat(np.arange(len(F)), 3)
    corner = np.tile([0, 1, 2], len(F))
    a, b = F[face, corner], F[face, (corner + 1) % 3]
    key = np.minimum(a, b) * base + np.maximum(a, b)
    at_cone = cut.singular[F].any(axis=1)[face]
    usable = np.isin(key, creases[:, 0] * base + creases[:, 1]) & ~at_cone
    _, first = np.unique(key[usable], return_index=True)     # one face per edge
    half = np.flatnonzero(usable)[np.sort(first)]
    if len(half) == 0:
        return sp.csr_matrix((0, 2 * k)), none, none
    f, c, a, b = face[half], corner[half], a[half], b[half]
    e = V[b] - V[a]
    length = np.linalg.norm(e, axis=1)
    # s is constant along the combed v (u and v trade places on odd turns)
    along_v = np.abs(np.einsum("ij,ij->i", e, v[f])) >= np.abs(np.einsum("ij,ij->i", e, u[f]))
    comp = (along_v.astype(np.int64) ^ (cut.turns[f] % 2) ^ 1).astype(np.int64)
    weight = np.sqrt(CREASE_WEIGHT * area[f]) / length
    start, end = cut.sector[f, c], cut.sector[f, (c + 1) % 3]
    r = np.arange(len(half))
    C = sp.csr_matrix((np.concatenate([weight, -weight]),
                       (np.concatenate([r, r]),
                        np.concatenate([2 * end + comp, 2 * start + comp]))),
                      shape=(len(half), 2 * k))
    n = len(V)
    graph = sp.coo_matrix((np.ones(len(half)), (a, b)), shape=(n, n))
    _, label = csgraph.connected_components(graph, directed=False)
    degree = np.bincount(np.concatenate([a, b]), minlength=n)
    sector_of = dict(zip(np.concatenate([a, b]).tolist(), np.concatenate([start, end]).tolist()))
    anchors = []
    for group in np.unique(label[a]):
        members = np.unique(np.concatenate([a, b])[np.concatenate([label[a], label[b]]) == group])
        anchors.append(sector_of[int(members[np.lexsort((members, -degree[members]))[0]])])
    return C, f, np.array(anchors, dtype=np.int64)


def _greedy_rounding(S, r):
    """Minimise q^T S q / 2 - r^T q with q integer, greedily: solve relaxed, fix the
    variables closest to an integer (batch), re-solve the rest, repeat."""
    kq = len(r)
    fixed = np.zeros(kq, dtype=bool)
    q = np.zeros(kq)
    while not fixed.all():
        free = np.flatnonzero(~fixed)
        rhs = r[free] - S[np.ix_(free, np.flatnonzero(fixed))] @ q[fixed]
        try:
            q[free] = scipy.linalg.solve(S[np.ix_(free, free)], rhs, assume_a="sym")
        except (scipy.linalg.LinAlgError, ValueError):
            raise ParameterisationError("the integer subproblem is singular") from None
        error = np.abs(q[free] - np.round(q[free]))
        order = np.lexsort((free, error))
        batch = free[order[error[order] < 0.1]]
        if len(batch) == 0:
            batch = free[order[:1]]
        q[batch] = np.round(q[batch])
        fixed[batch] = True
    return q
