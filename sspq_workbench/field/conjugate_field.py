"""The conjugate direction field (paper Secs. 3.3 to 3.5): from the per-face curvature to a
mixed principal/conjugate cross field that the parameterisation follows.

    import sspq_workbench as sspq
    V, F = sspq.sample("dome", faces=20000)
    field = sspq.conjugate_field(V, F)              # or conjugate_field(mesh_feature)
    field.u, field.v          # (m, 3) unit field directions per face, in the face planes
    field.free                # (m,) bool: free (nearly umbilic) faces
    field.singular_vertices, field.singular_indices, field.raw_singularity_count
    print(field.measures, field.timings)

Stages (all per face, in the compiled helper):
1. curvature: sspq_workbench.curvature.curvature (or the `curvature` given).
2. smoothing: a cross field (c1, c2 = n x c1) as z = exp(4 i theta) per face, minimising
   sum_e w_e |z_b - exp(4 i rho_e) z_a|^2 + sum_f A_f omega_f |z_f - q_f|^2 (Levi-Civita
   transport rho_e across each interior edge, finite-volume weights w_e, q_f the principal
   cross), then normalised; omega_f = alignment * a_f^2 * min(1, a_f / a_eps)^2 / L^2 with the
   relative anisotropy a_f = |k2 - k1| / (|k1| + |k2| + 1 / L), L the bounding-box diagonal,
   a_eps the anisotropy at the free threshold. Then the singularity moves: pairs of opposite
   index closer than cancel_distance * L are re-solved locally without alignment and kept
   when they cancel. The field is combed so that c1 follows d1.
3. conjugate: free faces, k1 k2 > 0 and max|k| / min|k| < eps (the paper's threshold as
   corrected in the algorithm notes, Sec. 3); there (u, v) = (S c1, S c2) normalised, with
   S = sum_i d_i d_i^T / sqrt|k_i| + n n^T (paper Eq. 6), which makes u^T C v = 0; on fixed
   faces (u, v) = (c1, c2). Mode "principal" keeps (c1, c2) everywhere (the input of plain
   MIQ in the paper's Table 2).

Matchings: matching[f, i] (edge from F[f, i] to F[f, (i + 1) % 3]) is the p in 0..3 such that
the neighbour's u is the transport of u_f turned by p quarter turns counter-clockwise about
the normal; -1 on the boundary. The stretch keeps the labelling, so the cross's matchings are
those of (u, v).
Singularities: vertices whose index (a multiple of 1/4) is not zero. Interior index: the
field's turn around the vertex relative to transport plus the angle defect, over 2 pi.
Boundary vertices count the boundary's turning (geodesic curvature) and the field's angle to
the boundary edges reduced to [-45, 45) degrees, so that the indices of all vertices sum to
the Euler characteristic (Poincare-Hopf); a field aligned with a square's sides has +1/4 at
each corner.
Units: lengths in the mesh's unit (FreeCAD: mm), curvatures in 1 / that unit; energies and
errors are dimensionless; angles in degrees; timings in seconds.
"""

import math
import time
from dataclasses import dataclass, field as dataclass_field

import numpy as np

from ..curvature.curvature import DEFAULT_METHOD as DEFAULT_CURVATURE_METHOD
from ..curvature.curvature import PrincipalCurvature, curvature as estimate_curvature
from ..errors import InvalidMeshError
from ..mesh.mesh_arrays import as_triangle_mesh
from ..progress import reporting

MODES = ("conjugate", "principal")
DEFAULT_MODE = "conjugate"
DEFAULT_EPS = math.sqrt(3.0)
# Healing length about L / sqrt(alignment) on a fully anisotropic face: with 1e4 the fixed
# faces of the sample shells follow their principal directions to 0.5 to 0.8 degrees on
# average (docs/benchmarks/field.md), 100 times weaker turns them by 7 to 15 degrees.
DEFAULT_ALIGNMENT = 1e4
DEFAULT_CANCEL_DISTANCE = 0.05  # of the bounding-box diagonal


@dataclass(frozen=True)
class ConjugateField:
    """The field per face and what was measured on it (see the module docstring)."""

    u: np.ndarray                      # (m, 3) unit vectors
    v: np.ndarray                      # (m, 3) unit vectors
    free: np.ndarray                   # (m,) bool
    matching: np.ndarray               # (m, 3) int8, -1 on the boundary
    singular_vertices: np.ndarray      # (k,) int
    singular_indices: np.ndarray       # (k,) float, multiples of 1/4
    singular_on_boundary: np.ndarray   # (k,) bool
    raw_singular_vertices: np.ndarray  # of the principal field d1, d2
    raw_singular_indices: np.ndarray
    raw_singular_on_boundary: np.ndarray
    c1: np.ndarray                     # (m, 3) the smoothed cross, c2 = n x c1
    c2: np.ndarray
    curvature: PrincipalCurvature
    mode: str
    eps: float
    alignment: float
    measures: dict = dataclass_field(default_factory=dict)
    timings: dict = dataclass_field(default_factory=dict)

    @property
    def singularity_count(self):
        return int(len(self.singular_vertices))

    @property
    def raw_singularity_count(self):
        return int(len(self.raw_singular_vertices))

    def save(self, path):
        """Write every array, the measures and the timings to the .npz file `path`."""
        import json

        np.savez(path, u=self.u, v=self.v, free=self.free, matching=self.matching,
                 singular_vertices=self.singular_vertices,
                 singular_indices=self.singular_indices,
                 singular_on_boundary=self.singular_on_boundary,
                 raw_singular_vertices=self.raw_singular_vertices,
                 raw_singular_indices=self.raw_singular_indices,
                 raw_singular_on_boundary=self.raw_singular_on_boundary,
                 c1=self.c1, c2=self.c2, k1=self.curvature.k1, k2=self.curvature.k2,
                 d1=self.curvature.d1, d2=self.curvature.d2, mode=self.mode, eps=self.eps,
                 alignment=self.alignment, measures=json.dumps(self.measures),
                 timings=json.dumps(self.timings))


def _check_parameters(eps, mode, alignment, cancel_distance):
    if mode not in MODES:
        raise ValueError(f"unknown field mode {mode!r}: use one of {', '.join(MODES)}")
    for name, value, low in (("eps", eps, 1.0), ("alignment", alignment, 0.0),
                             ("cancel_distance", cancel_distance, 0.0)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name} must be a number, got {value!r}")
        if not math.isfinite(value) or value < low:
            raise ValueError(f"{name} must be a finite number >= {low:g}, got {value!r}")


def _curvature_in_face_planes(curvature, V, F):
    """The given curvature with d1 projected into each face plane and d2 = n x d1, as the
    helper expects (exact curvature is usually given at points off the faces)."""
    k1, k2, d1, d2 = (np.asarray(a, dtype=np.float64) for a in curvature)
    m = len(F)
    if k1.shape != (m,) or k2.shape != (m,) or d1.shape != (m, 3) or d2.shape != (m, 3):
        raise InvalidMeshError(
            f"curvature must hold k1, k2 of shape ({m},) and d1, d2 of shape ({m}, 3), one "
            f"per face; got {k1.shape}, {k2.shape}, {d1.shape}, {d2.shape}")
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d1 = d1 - np.einsum("ij,ij->i", d1, n)[:, None] * n
    length = np.linalg.norm(d1, axis=1, keepdims=True)
    if not np.all(length > 1e-9):
        f = int(np.flatnonzero(~(length[:, 0] > 1e-9))[0])
        raise InvalidMeshError(f"curvature direction d1 of face {f} is (nearly) normal to it")
    d1 = d1 / length
    return PrincipalCurvature(k1, k2, d1, np.cross(n, d1))


def _angle_to_cross(a, d1, d2):
    """Angle in degrees, in [0, 45], between the crosses of the unit tangent vectors a and
    d1 (d2 = n x d1), per row."""
    angle = np.arctan2(np.einsum("ij,ij->i", a, d2), np.einsum("ij,ij->i", a, d1))
    return np.degrees(np.abs((angle + np.pi / 4) % (np.pi / 2) - np.pi / 4))


def field_measures(curvature, u, v, free, c1):
    """Conjugacy error |u^T C v| / (|C| |u| |v|) (C = k1 d1 d1^T + k2 d2 d2^T, Frobenius
    norm; 0 where C = 0) over all, free and fixed faces, and the alignment error in degrees
    of the cross c1 to the principal cross on fixed faces."""
    C = curvature.tensor()
    norm = np.linalg.norm(C, axis=(1, 2))
    uCv = np.abs(np.einsum("ij,ijk,ik->i", u, C, v))
    error = np.divide(uCv, norm * np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1),
                      out=np.zeros(len(u)), where=norm > 0)
    measures = {
        "conjugacy_error_mean": float(error.mean()),
        "conjugacy_error_max": float(error.max()),
        "conjugacy_error_max_free": float(error[free].max()) if free.any() else 0.0,
        "conjugacy_error_mean_fixed": float(error[~free].mean()) if (~free).any() else 0.0,
    }
    fixed = ~free
    if fixed.any():
        align = _angle_to_cross(c1[fixed], curvature.d1[fixed], curvature.d2[fixed])
        measures.update({
            "alignment_error_fixed_mean_deg": float(align.mean()),
            "alignment_error_fixed_p95_deg": float(np.quantile(align, 0.95)),
            "alignment_error_fixed_max_deg": float(align.max()),
        })
    else:
        measures.update({"alignment_error_fixed_mean_deg": 0.0,
                         "alignment_error_fixed_p95_deg": 0.0,
                         "alignment_error_fixed_max_deg": 0.0})
    return measures


def conjugate_field(V, F=None, eps=DEFAULT_EPS, mode=DEFAULT_MODE, alignment=DEFAULT_ALIGNMENT,
                    cancel_distance=DEFAULT_CANCEL_DISTANCE,
                    curvature_method=DEFAULT_CURVATURE_METHOD, curvature=None, progress=None):
    """The conjugate direction field of a triangle mesh (see the module docstring).

    V, F: vertex positions (n, 3) and triangles (m, 3); or, with F omitted, a FreeCAD
    Mesh.Mesh or Mesh::Feature.
    eps: largest max|k| / min|k| of a free face (>= 1; 1 makes every face fixed).
    mode: "conjugate" (stretched crosses on free faces) or "principal" (the smoothed
    principal crosses everywhere).
    alignment: strength of the pull towards the principal directions (>= 0, dimensionless).
    cancel_distance: pairs of opposite singularities closer than this fraction of the
    bounding-box diagonal are cancelled when the field allows it (0: no pair moves).
    curvature_method: estimator (sspq_workbench.CURVATURE_METHODS) when `curvature` is None.
    curvature: optional precomputed per-face (k1, k2, d1, d2), e.g. exact ones.
    progress: an optional sspq_workbench.progress.Progress; the smoothing (most of the time)
    reports the share of it done as the fraction of the current stage, and a cancel stops it
    within a twentieth of a second or so.
    Returns a ConjugateField. Raises InvalidMeshError for a mesh or curvature that cannot be
    used, ValueError for a bad parameter, Cancelled when progress was cancelled (or what its
    reporter raised); nothing is returned then.
    """
    _check_parameters(eps, mode, alignment, cancel_distance)
    if F is None:
        from ..mesh.freecad_mesh import mesh_to_arrays
        V, F = mesh_to_arrays(V)
    V, F = as_triangle_mesh(V, F)
    from .._native import helper

    timings = {}
    start = time.perf_counter()
    if curvature is None:
        curvature = estimate_curvature(V, F, method=curvature_method)
    else:
        curvature = _curvature_in_face_planes(curvature, V, F)
    timings["curvature"] = time.perf_counter() - start

    start = time.perf_counter()
    k1, k2, d1, d2 = curvature
    with reporting(progress) as report:
        cross = helper.cross_field(V, F, k1, k2, d1, float(alignment), float(eps),
                                   float(cancel_distance), progress=report)
    timings["smoothing"] = time.perf_counter() - start

    start = time.perf_counter()
    u, v, free = helper.conjugate_directions(k1, k2, d1, d2, cross["c1"], cross["c2"],
                                             float(eps), mode == "conjugate")
    timings["conjugate"] = time.perf_counter() - start

    raw, smoothed = cross["raw"], cross["smoothed"]
    measures = {
        "faces": int(len(F)),
        "free_faces": int(free.sum()),
        "free_share": float(free.mean()),
        "raw_singularities": int(len(raw["vertices"])),
        "raw_interior_singularities": int((~raw["on_boundary"]).sum()),
        "solved_singularities": int(cross["solved_singularity_count"]),
        "cancelled_pairs": int(cross["cancelled_pairs"]),
        "singularities": int(len(smoothed["vertices"])),
        "interior_singularities": int((~smoothed["on_boundary"]).sum()),
        "index_sum": float(smoothed["quarter_turns"].sum() / 4.0),
        "raw_index_sum": float(raw["quarter_turns"].sum() / 4.0),
        "euler_characteristic": int(cross["euler_characteristic"]),
        "raw_smoothness_energy": float(cross["raw_energy"]),
        "smoothness_energy": float(cross["smoothed_energy"]),
    }
    measures.update(field_measures(curvature, u, v, free, cross["c1"]))
    timings["field"] = timings["smoothing"] + timings["conjugate"]
    timings["total"] = timings["curvature"] + timings["field"]
    return ConjugateField(
        u=u, v=v, free=free, matching=cross["matching"].astype(np.int8),
        singular_vertices=smoothed["vertices"].astype(np.int64),
        singular_indices=smoothed["quarter_turns"] / 4.0,
        singular_on_boundary=smoothed["on_boundary"],
        raw_singular_vertices=raw["vertices"].astype(np.int64),
        raw_singular_indices=raw["quarter_turns"] / 4.0,
        raw_singular_on_boundary=raw["on_boundary"],
        c1=cross["c1"], c2=cross["c2"], curvature=curvature, mode=mode, eps=float(eps),
        alignment=float(alignment), measures=measures, timings=timings)
