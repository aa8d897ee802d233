"""Cut graph of a cross field: the edges along which a triangle mesh is cut open to a
topological disk per component, so that the field can be combed to matching 0 everywhere
else, and the cut mesh's vertices (sectors) and transitions.

Method (as libigl's MIQ): per connected component, a breadth-first dual spanning tree from the
face nearest the component's area centroid; the faces are combed along the tree (relabelled so
that the matching across every tree edge is 0). Every interior edge off the tree is a cut;
cut edges with a dangling end at an interior vertex that is not singular are pruned
repeatedly (boundary edges count towards the degree and are never pruned, so several boundary
loops, genus and several components all work: what remains connects the singularities, the
boundary loops and the handles). Pruned edges have matching 0 after combing, because the
matchings around a non-singular vertex sum to 0 mod 4. The cuts are neither shortened nor
smoothed: the breadth-first order decides them (they run where the fronts meet). That is
harmless for the map, which is seamless across them, but it decides where integer
translations are needed.

Singular here means the combed matchings around an interior vertex do not sum to 0 mod 4
(index not an integer); boundary vertices are never singular for the cut.
"""

from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ..errors import InvalidMeshError


@dataclass(frozen=True)
class CutGraph:
    turns: np.ndarray        # (m,) quarter turns r_f relabelling each face's (u, v)
    matching: np.ndarray     # (m, 3) combed matching, 0 off the cuts, -1 on the boundary
    twin: np.ndarray         # (m, 3) local index j in across[f, i] of the same edge, -1
    across: np.ndarray       # (m, 3) face across each edge, -1 on the boundary
    cut: np.ndarray          # (m, 3) bool, True on both half-edges of a cut edge
    singular: np.ndarray     # (n,) bool, interior vertices with sum of matchings != 0 mod 4
    sector: np.ndarray       # (m, 3) cut-mesh vertex of each corner
    sector_vertex: np.ndarray  # (k,) original vertex of each sector
    component: np.ndarray    # (m,) connected component of each face

    @property
    def cut_edge_count(self):
        return int(self.cut.sum() // 2)


def _twins(F, across):
    m = len(F)
    twin = -np.ones((m, 3), dtype=np.int64)
    f, i = np.nonzero(across >= 0)
    g = across[f, i]
    target = F[f, (i + 1) % 3]
    for j in range(3):
        hit = F[g, j] == target
        twin[f[hit], i[hit]] = j
    if np.any(twin[f, i] < 0):
        raise InvalidMeshError("edge adjacency is inconsistent with the faces")
    return twin


def cut_graph(V, F, across, matching, area):
    """Cut graph, combing and cut-mesh sectors (see the module docstring).

    V (n, 3), F (m, 3) a validated mesh, across (m, 3) its face adjacency, matching (m, 3) the
    field's matchings (-1 on the boundary), area (m,) face areas (for the start faces).
    Returns a CutGraph.
    """
    m, n = len(F), len(V)
    twin = _twins(F, across)
    f_idx, i_idx = np.nonzero(across >= 0)
    adjacency = coo_matrix((np.ones(len(f_idx)), (f_idx, across[f_idx, i_idx])), shape=(m, m))
    _, component = connected_components(adjacency, directed=False)

    # Start faces: nearest the area centroid of each component (deterministic: lowest index).
    centroid = V[F].mean(axis=1)
    weights = np.bincount(component, weights=area)
    centre = np.stack([np.bincount(component, weights=area * centroid[:, k]) for k in range(3)],
                      axis=1) / weights[:, None]
    distance = np.linalg.norm(centroid - centre[component], axis=1)
    order = np.lexsort((np.arange(m), distance))
    starts = order[np.sort(np.unique(component[order], return_index=True)[1])]

    # Spanning tree of the dual graph: breadth-first search (scipy's) from a virtual root
    # joined to the start faces in that order. Within a component it visits the faces and
    # gives each its parent exactly as a search from the component's own start would, the
    # neighbours of a face taken in the order of across's columns.
    has = across >= 0
    indptr = np.concatenate([[0], np.cumsum(np.concatenate([has.sum(axis=1), [len(starts)]]))])
    indices = np.concatenate([across[has], starts])
    graph = csr_matrix((np.ones(len(indices)), indices, indptr), shape=(m + 1, m + 1))
    visit, parent = breadth_first_order(graph, m, directed=True, return_predecessors=True)
    child = visit[1:][parent[visit[1:]] != m]          # faces in visiting order, not starts
    up = parent[child]
    side = np.argmax(across[up] == child[:, None], axis=1)   # the first edge to the parent
    in_tree = np.zeros((m, 3), dtype=bool)
    in_tree[up, side] = True
    in_tree[child, twin[up, side]] = True
    turns_list = [0] * m
    for g, f, p in zip(child.tolist(), up.tolist(), matching[up, side].tolist()):
        turns_list[g] = (turns_list[f] - p) % 4
    turns = np.asarray(turns_list, dtype=np.int64)

    combed = matching.astype(np.int64).copy()
    interior = across >= 0
    fi, ii = np.nonzero(interior)
    combed[fi, ii] = (matching[fi, ii] + turns[across[fi, ii]] - turns[fi]) % 4
    combed[~interior] = -1

    # Singular interior vertices: combed matchings over the outgoing edges of each corner.
    boundary_vertex = np.zeros(n, dtype=bool)
    boundary_vertex[F[~interior]] = True
    boundary_vertex[F[np.roll(~interior, 1, axis=1)]] = True
    total = np.bincount(F[fi, ii], weights=combed[fi, ii], minlength=n)
    singular = (np.round(total).astype(np.int64) % 4 != 0) & ~boundary_vertex

    # Prune dangling cut edges at non-singular interior vertices.
    cut = interior & ~in_tree
    half = np.argwhere(cut)
    half = half[half[:, 0] < across[half[:, 0], half[:, 1]]]  # one half-edge per cut edge
    a = F[half[:, 0], half[:, 1]]
    b = F[half[:, 0], (half[:, 1] + 1) % 3]
    degree = np.bincount(np.concatenate([a, b]), minlength=n)
    degree += np.bincount(F[~interior], minlength=n) * 2  # a boundary vertex is never dangling
    alive = np.ones(len(half), dtype=bool)
    incident = [[] for _ in range(n)]
    for e, (x, y) in enumerate(zip(a.tolist(), b.tolist())):
        incident[x].append(e)
        incident[y].append(e)
    degree_list = degree.tolist()
    singular_list = singular.tolist()
    ends = list(zip(a.tolist(), b.tolist()))
    queue = deque(v for v in range(n) if degree_list[v] == 1 and not singular_list[v])
    while queue:
        v = queue.popleft()
        if degree_list[v] != 1:
            continue
        for e in incident[v]:
            if alive[e]:
                alive[e] = False
                x, y = ends[e]
                w = y if x == v else x
                degree_list[v] -= 1
                degree_list[w] -= 1
                if degree_list[w] == 1 and not singular_list[w]:
                    queue.append(w)
                break
    cut = np.zeros((m, 3), dtype=bool)
    kept = half[alive]
    cut[kept[:, 0], kept[:, 1]] = True
    cut[across[kept[:, 0], kept[:, 1]], twin[kept[:, 0], kept[:, 1]]] = True
    if np.any(combed[interior & ~cut] != 0):
        raise InvalidMeshError("combing left a non-zero matching off the cut graph "
                               "(inconsistent field matchings)")

    # Sectors: corners joined across the uncut interior edges.
    joined = interior & ~cut
    f, i = np.nonzero(joined)
    g, j = across[f, i], twin[f, i]
    corner = lambda face, k: 3 * face + k  # noqa: E731
    rows = np.concatenate([corner(f, i), corner(f, (i + 1) % 3)])
    cols = np.concatenate([corner(g, (j + 1) % 3), corner(g, j)])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(3 * m, 3 * m))
    _, labels = connected_components(graph, directed=False)
    sector = labels.reshape(m, 3)
    sector_vertex = np.zeros(labels.max() + 1, dtype=np.int64)
    sector_vertex[labels] = F.reshape(-1)
    return CutGraph(turns=turns, matching=combed, twin=twin, across=across, cut=cut,
                    singular=singular, sector=sector, sector_vertex=sector_vertex,
                    component=component)


def frame_matching(V, F, across, u):
    """Matchings of a per-face direction field given without them (e.g. an exact field):
    matching[f, i] = the p in 0..3 such that u of the face across edge i is closest to the
    transport of u_f (unfolded about the shared edge) turned by p quarter turns
    counter-clockwise; -1 on the boundary."""
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    matching = -np.ones(F.shape, dtype=np.int64)
    f, i = np.nonzero(across >= 0)
    g = across[f, i]
    axis = V[F[f, (i + 1) % 3]] - V[F[f, i]]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    # Rotate u_f about the shared edge by the dihedral angle taking n_f to n_g.
    sin = np.einsum("ij,ij->i", np.cross(n[f], n[g]), axis)
    cos = np.einsum("ij,ij->i", n[f], n[g])
    uf = u[f]
    k_dot = np.einsum("ij,ij->i", axis, uf)[:, None]
    transported = uf * cos[:, None] + np.cross(axis, uf) * sin[:, None] + \
        axis * k_dot * (1 - cos[:, None])
    ug = u[g]
    angle = np.arctan2(np.einsum("ij,ij->i", np.cross(transported, ug), n[g]),
                       np.einsum("ij,ij->i", transported, ug))
    matching[f, i] = np.round(angle / (np.pi / 2)).astype(np.int64) % 4
    return matching
