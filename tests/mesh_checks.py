"""Independent measures of triangle meshes for the tests (numpy and scipy only, none of the
project's own code): edges, orientation, Euler characteristic, boundary loops, normals."""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def undirected_edge_counts(F):
    """Unique undirected edges (k, 2) and how many faces use each."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(E, axis=0, return_counts=True)


def assert_oriented_manifold(F, closed):
    """Every edge in one or two faces (exactly two if closed), every directed edge once
    (neighbours traverse their shared edge in opposite directions)."""
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "inconsistent orientation"
    _, counts = undirected_edge_counts(F)
    assert counts.max() <= 2, "an edge has more than two faces"
    if closed:
        assert counts.min() == 2, "a closed surface has boundary edges"


def euler_characteristic(V, F):
    """V - E + F."""
    edges, _ = undirected_edge_counts(F)
    return len(np.unique(F)) - len(edges) + len(F)


def boundary_loops(F):
    """The boundary loops (components of the boundary edge graph), each as the array of its
    vertices; a list."""
    edges, counts = undirected_edge_counts(F)
    b = edges[counts == 1]
    if len(b) == 0:
        return []
    vertices, local = np.unique(b, return_inverse=True)
    local = local.reshape(-1, 2)
    graph = coo_matrix((np.ones(len(b)), (local[:, 0], local[:, 1])), shape=(len(vertices),) * 2)
    count, label = connected_components(graph, directed=False)
    return [vertices[label == k] for k in range(count)]


def boundary_loop_count(F):
    """Number of boundary loops."""
    return len(boundary_loops(F))


def face_normals(V, F):
    """Unnormalised cross-product normals (m, 3)."""
    return np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
