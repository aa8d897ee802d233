"""The self-support check against the results of the solver it replaced, and its CHOLMOD
factorisations.

tests/fixtures/self_support_reference.npz holds the check's results at commit 8c5f003
(interior point on SuperLU in a Python nested-dissection order; written by
tests/fixtures/make_self_support_reference.py) on small shells: exact thrust networks
(dome, L-shape, holes), shells that cannot stand (the dome upside down, the saddle held at
its two ends), an upper bound of the force density that is active, and a glass quad mesh
on its joints and as plates.

What is compared, and why to these tolerances. The fit minimises f(w) = 1/2 |A w - b|^2
(A w - b: the residual forces at the free vertices, b the loads) over the box
0 <= w (<= w_max). Neither solver returns the exact minimiser: both stop at a duality gap
below g = GAP_TOLERANCE 1/2 |b|^2 + GAP_RELATIVE f (thrust_fit), and the polish only
lowers f. Hence:
- f of either lies within g above the optimum f*: the two differ by at most g;
- the residual forces r = A w - b are unique at the optimum even where the force
  densities are not (f is strictly convex in A w, and f(w) - f* >= 1/2 |r - r*|^2 for
  every w in the box), so the two residual vectors differ by at most 2 sqrt(2 g), and the
  largest relative residual by at most that over the smallest free load;
- the force densities are unique only where A has full column rank (here: the quad mesh
  on its joints, more equations than bars); there they differ by at most
  2 sqrt(2 g) / sigma_min(A). On a triangle mesh (more bars than equations) w is one point
  of a whole family of optimal networks and is not compared;
- the verdict (self-supporting or not) is the same.
A relative 1e-9 on every number (the issue's wording) is not a property of either solver:
the force densities of a degenerate fit are not determined at all, and f only to the
stopping tolerance, which is what the bounds above follow from. (Measured when the
CHOLMOD path replaced SuperLU: the same interior-point steps on every case, residual
vectors equal to 1e-13 of the loads, unique force densities to 4e-12 relative; far inside
the bounds, which hold for any solver that meets the stopping rule.)
"""

import types
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from sspq_workbench.self_support import check_self_supporting
from sspq_workbench import _native as native
from sspq_workbench.self_support.thrust_fit import GAP_RELATIVE, GAP_TOLERANCE, NormalMatrix

REFERENCE = np.load(Path(__file__).resolve().parents[1] / "fixtures" / "self_support_reference.npz")
CASES = [str(name) for name in REFERENCE["cases"]]


def reference(name):
    return {key.split("/", 1)[1]: REFERENCE[key] for key in REFERENCE.files
            if key.startswith(name + "/")}


def check_like_reference(ref):
    start, index = ref["face_start"], ref["face_index"]
    faces = [index[a:b] for a, b in zip(start[:-1], start[1:])]
    bound = float(ref["max_force_density"])
    return check_self_supporting(ref["V"], faces, supports=ref["supported"],
                                 material=str(ref["material"]),
                                 panel_diagonals=bool(ref["panel_diagonals"]),
                                 max_force_density=None if np.isnan(bound) else bound)


@pytest.mark.parametrize("name", CASES)
def test_check_reproduces_the_reference(name):
    ref = reference(name)
    result = check_like_reference(ref)
    free = ~ref["supported"]
    loads = ref["free_loads"]
    np.testing.assert_allclose(result.loads[free], loads, rtol=1e-12)  # the same problem
    assert result.converged and bool(ref["converged"])

    r_ref, r_new = ref["residual"], result.residual[free]
    f_ref, f_new = 0.5 * np.sum(r_ref ** 2), 0.5 * np.sum(r_new ** 2)
    gap = GAP_TOLERANCE * 0.5 * np.sum(loads ** 2) + GAP_RELATIVE * max(f_ref, f_new)
    assert abs(f_new - f_ref) <= gap
    residual_bound = 2.0 * np.sqrt(2.0 * gap)
    assert np.linalg.norm(r_new - r_ref) <= residual_bound
    assert abs(result.max_rel_residual - float(ref["max_rel_residual"])) <= \
        residual_bound / loads.min()
    assert result.self_supporting == bool(ref["self_supporting"])

    sigma_min = float(ref["smallest_singular_value"])
    if not np.isnan(sigma_min):
        assert np.linalg.norm(result.force_density - ref["force_density"]) <= \
            residual_bound / sigma_min


def test_the_reference_covers_both_verdicts_and_a_unique_fit():
    verdicts = {bool(reference(name)["self_supporting"]) for name in CASES}
    unique = [name for name in CASES
              if not np.isnan(float(reference(name)["smallest_singular_value"]))]
    assert verdicts == {True, False} and unique


class CountingCholesky:
    """The helper's SparseCholesky, counting analyses (constructions) and refactorisations."""
    real = native.helper.SparseCholesky
    analyses = refactors = 0

    def __init__(self, *arrays):
        CountingCholesky.analyses += 1
        self._factor = CountingCholesky.real(*arrays)

    def refactor(self, *arrays):
        CountingCholesky.refactors += 1
        self._factor.refactor(*arrays)

    def solve(self, b):
        return self._factor.solve(b)


def test_one_symbolic_analysis_per_fit(monkeypatch):
    monkeypatch.setattr(native, "helper", types.SimpleNamespace(
        SparseCholesky=CountingCholesky, MAX_FACTOR_ENTRIES=native.helper.MAX_FACTOR_ENTRIES,
        MAX_FACTOR_FLOPS=native.helper.MAX_FACTOR_FLOPS))
    CountingCholesky.analyses = CountingCholesky.refactors = 0
    result = check_like_reference(reference("dome_bounded"))
    # The fit: one analysis, then a refactorisation per Newton step and polish round;
    # the equilibrium heights: one more matrix (a Laplacian over the vertices).
    assert result.theta is not None and CountingCholesky.analyses == 2
    assert CountingCholesky.refactors >= result.iterations


def random_normal_matrix(seed=3, rows=40, columns=25):
    rng = np.random.default_rng(seed)
    A = sp.random(rows, columns, density=0.15, random_state=rng, format="csr")
    A = A + sp.csr_matrix((rng.normal(size=columns), (rng.integers(0, rows, columns),
                                                      np.arange(columns))), shape=A.shape)
    return A.tocsr()


def test_normal_matrix_solves_and_restricts_on_one_pattern():
    A = random_normal_matrix()
    dense = (A.T @ A).toarray()
    d = np.linspace(0.1, 2.0, A.shape[1])
    normal = NormalMatrix(A, shift=1e-3)
    y = np.arange(A.shape[1], dtype=float) - 7.0
    np.testing.assert_allclose(normal.factor(d)(y), np.linalg.solve(dense + np.diag(d), y),
                               rtol=1e-10)
    keep = np.arange(A.shape[1]) % 3 != 0
    y[~keep] = 0.0
    x = normal.factor(d, keep=keep)(y)
    restricted = dense[np.ix_(keep, keep)] + np.diag(d[keep])
    np.testing.assert_allclose(x[keep], np.linalg.solve(restricted, y[keep]), rtol=1e-10)
    assert np.all(x[~keep] == 0.0)


def test_normal_matrix_shifts_a_singular_matrix():
    # A zero column (a bar of zero length) and no diagonal: the pivot of that column is
    # exactly 0, CHOLMOD refuses the matrix, and the retry factorises it with the shift.
    A = random_normal_matrix().tolil()
    A[:, 4] = 0.0
    A = A.tocsr()
    normal = NormalMatrix(A, shift=1e-3)
    y = np.ones(A.shape[1])
    x = normal.factor(0.0)(y)
    shifted = (A.T @ A).toarray() + 1e-3 * np.eye(A.shape[1])
    np.testing.assert_allclose(x, np.linalg.solve(shifted, y), rtol=1e-10)
