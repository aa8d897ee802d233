"""Per-face principal curvatures and directions (paper Sec. 3.2).

Methods (all per face, computed by the helper; see cpp_helper/src/curvature_*.h):
  "ring"          the default: the paper's idea (differences of face normals, which are
                  more accurate than vertex normals) fitted over every face sharing a
                  vertex, with each face observed where its normal is exact for the local
                  quadric rather than at its circumcenter.
  "paper"         Algorithm 2 as printed: the normals and circumcenters of the faces across
                  the three edges. Boundary faces and faces whose neighbours give a
                  rank-deficient system use their vertex ring.
  "rusinkiewicz"  Rusinkiewicz (2004): vertex-normal differences along the face's own edges;
                  the paper's baseline.
Why "ring" is the default (docs/benchmarks/curvature.md, the torus study of the paper's
Fig. 8): it is the only one of the three that converges on irregular and anisotropic
meshes, and from about 2k faces on it is the most accurate of them; the printed method
swaps the principal directions on stretched meshes and keeps a 10% bias of the larger
curvature at every resolution, and Rusinkiewicz's directions stop converging on irregular
meshes. libigl's 2-ring quadric fit is more accurate still on fine meshes, but 15 times
slower. On coarse meshes (fewer than about 40 vertices around the smallest radius of
curvature) Rusinkiewicz's values are the better ones. Within two rings of an open boundary
every method is one-sided and less accurate.

Sign convention: C dr = dn (the unit normal's change along a tangent displacement). With
normals pointing out of a sphere of radius R, k1 = k2 = +1/R; a dome whose faces are
oriented upward has positive curvature. k1 <= k2. Units: 1 / (the mesh's length unit),
1/mm for FreeCAD documents.
"""

from typing import NamedTuple

import numpy as np

from ..mesh.mesh_arrays import as_triangle_mesh

METHODS = ("ring", "paper", "rusinkiewicz")
DEFAULT_METHOD = "ring"


class PrincipalCurvature(NamedTuple):
    """Per-face principal curvatures k1 <= k2 (m,) and unit directions d1, d2 (m, 3) in the
    face planes, with d1 x d2 along the face normal."""

    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    d2: np.ndarray

    def tensor(self):
        """The curvature tensors as (m, 3, 3) matrices in world coordinates,
        C = k1 d1 d1^T + k2 d2 d2^T (zero along the normal)."""
        return (self.k1[:, None, None] * self.d1[:, :, None] * self.d1[:, None, :]
                + self.k2[:, None, None] * self.d2[:, :, None] * self.d2[:, None, :])


def curvature(V, F=None, method=DEFAULT_METHOD):
    """Principal curvatures and directions per face.

    V, F: vertex positions (n, 3) and triangles (m, 3); or, with F omitted, a FreeCAD
    Mesh.Mesh or Mesh::Feature. method: one of METHODS.
    Returns PrincipalCurvature(k1, k2, d1, d2); it unpacks as a 4-tuple.
    Raises InvalidMeshError for a mesh that cannot be used, ValueError for a bad method.
    """
    if method not in METHODS:
        raise ValueError(f"unknown curvature method {method!r}: use one of {', '.join(METHODS)}")
    if F is None:
        from ..mesh.freecad_mesh import mesh_to_arrays
        V, F = mesh_to_arrays(V)
    V, F = as_triangle_mesh(V, F)
    from .._native import helper
    k1, k2, d1, d2, _support = helper.curvature(V, F, method)
    return PrincipalCurvature(k1, k2, d1, d2)
