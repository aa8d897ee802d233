"""The same shell in forms that must not change a result: another order of its vertices and
faces, and its coordinates moved by one ulp (the invariance tests and bench/stability.py).

    from sspq_workbench.samples.perturb import jittered, reordered
    rng = np.random.default_rng(1)
    W, G = reordered(V, F, rng)     # same mesh, vertices and faces permuted, faces rotated
    W = jittered(V, rng)            # every coordinate its neighbouring double, or itself
"""

import numpy as np


def reordered(V, F, rng):
    """(V', F'): the mesh with its vertices and faces permuted by rng and every face rotated
    (orientation kept)."""
    perm = rng.permutation(len(V))
    inverse = np.empty_like(perm)
    inverse[perm] = np.arange(len(V))
    G = inverse[np.asarray(F)][rng.permutation(len(F))]
    shift = rng.integers(0, 3, len(G))
    return V[perm], np.take_along_axis(G, (shift[:, None] + np.arange(3)) % 3, axis=1)


def jittered(V, rng):
    """V with every coordinate moved to its neighbouring double up or down, or left, at
    random (1 ulp at most)."""
    step = rng.integers(-1, 2, V.shape)
    out = np.array(V, dtype=np.float64)
    out[step > 0] = np.nextafter(out[step > 0], np.inf)
    out[step < 0] = np.nextafter(out[step < 0], -np.inf)
    return out
