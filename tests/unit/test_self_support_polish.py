"""The polish of the force-density fit (thrust_fit._polish): conjugate gradients
preconditioned with the last interior-point factorisation, and the rule that refactorises
when they do not settle."""

import numpy as np
import scipy.sparse as sp

from sspq_workbench import samples
from sspq_workbench.self_support import check_self_supporting
from sspq_workbench.self_support import thrust_fit
from sspq_workbench.self_support.thrust_fit import NormalMatrix, restricted_least_squares


def overdetermined(seed=1, rows=80, columns=30):
    """A sparse (rows, columns) matrix of full column rank."""
    rng = np.random.default_rng(seed)
    A = sp.random(rows, columns, density=0.2, random_state=rng, format="csr")
    return (A + sp.eye(rows, columns, format="csr")).tocsr(), rng


def interior_point_end(A):
    """The situation at the end of the interior point: the components inside the bounds,
    and the factorisation of A^T A + Sigma with Sigma tiny on them and huge on the others,
    which sit on a bound (0 here)."""
    inside = np.arange(A.shape[1]) % 4 != 0
    normal = NormalMatrix(A, shift=1e-12)
    return inside, normal.factor(np.where(inside, 1e-6, 1e8))


def test_preconditioned_by_an_interior_point_factorisation_it_solves_the_restricted_problem():
    # An exact fit on the inside components: b = A w with w zero off them.
    A, rng = overdetermined()
    inside, precondition = interior_point_end(A)
    w = np.where(inside, rng.uniform(0.5, 2.0, A.shape[1]), 0.0)
    b = A @ w
    x = np.where(inside, 0.3, 0.0)
    solved = restricted_least_squares(A, b, x, inside, 0.0, precondition)
    assert solved is not None
    np.testing.assert_allclose(solved, w, rtol=0, atol=1e-9)


def test_a_residual_that_settles_above_rounding_is_left_to_the_factorisation():
    # b that the inside columns cannot fit: CG settles at the least-squares residual, far
    # above rounding, where it cannot tell the optimum from slow progress.
    A, rng = overdetermined()
    inside, precondition = interior_point_end(A)
    b = rng.normal(size=A.shape[0])
    assert restricted_least_squares(A, b, np.where(inside, 0.3, 0.0), inside, 0.0,
                                    precondition) is None


def ill_conditioned_diagonal(size=24):
    """diag(s) with s^2 = 2^-i, i < size, and b = s: the least-squares solution is all ones,
    and conjugate gradients without a preconditioner lower the residual by a factor of at
    most 0.71 per iteration for the first ten (they have 24 distinct eigenvalues over seven
    orders of magnitude to resolve), so they do not settle within eight."""
    s = np.sqrt(2.0 ** -np.arange(float(size)))
    return sp.diags(s).tocsr(), s.copy()


def test_without_a_fitting_preconditioner_it_does_not_settle(monkeypatch):
    monkeypatch.setattr(thrust_fit, "POLISH_CG_ITERATIONS", 8)
    A, b = ill_conditioned_diagonal()
    inside = np.ones(A.shape[1], bool)
    assert restricted_least_squares(A, b, np.zeros(A.shape[1]), inside, 0.0,
                                    lambda y: y) is None


def test_the_polish_refactorises_when_the_preconditioner_does_not_fit(monkeypatch):
    monkeypatch.setattr(thrust_fit, "POLISH_CG_ITERATIONS", 8)
    A, b = ill_conditioned_diagonal()
    k = A.shape[1]
    normal = NormalMatrix(A, shift=1e-15)
    normal.factor(np.ones(k))  # the "last factorisation": A^T A + I, far from A^T A
    kept = []
    factor = normal.factor

    def counting_factor(diagonal, keep=None):
        kept.append(keep)
        return factor(diagonal, keep=keep)

    monkeypatch.setattr(normal, "factor", counting_factor)
    x = np.full(k, 0.5)
    bound = thrust_fit._Box(x, None, 1e-9)  # every component inside the bounds
    polished = thrust_fit._polish(A, b, x, bound, normal)
    assert len(kept) == 1 and kept[0].all()  # one refactorisation, of the restricted matrix
    np.testing.assert_allclose(polished, np.ones(k), rtol=1e-6)


def test_the_fit_polished_by_conjugate_gradients_matches_the_factorised_polish(monkeypatch):
    # The same check with every polish round refactorised (no iteration allowed) and with
    # conjugate gradients on the last interior-point factorisation: an exact network, so
    # both polish to rounding (4e-14 of the loads; 1.5e-11 unpolished), and their residual
    # forces agree far below the loads.
    V, F = samples.sample("dome", faces=2000)
    cg = check_self_supporting(V, F)
    monkeypatch.setattr(thrust_fit, "POLISH_CG_ITERATIONS", 0)
    factorised = check_self_supporting(V, F)
    load = cg.loads[~cg.supported].min()
    assert cg.iterations == factorised.iterations
    assert cg.max_rel_residual < 1e-12 and factorised.max_rel_residual < 1e-12
    assert np.abs(cg.residual - factorised.residual).max() < 1e-12 * load
