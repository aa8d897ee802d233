"""Does it still stand? The self-supporting check of a triangle or polygon mesh.

`check_self_supporting` loads every vertex with the self-weight of the area around it,
fits compression-only force densities to the mesh's edges (thrust_fit), and measures how
far the best such thrust network is from equilibrium: residual force per vertex, its
maximum and mean relative to the vertex load, sigma_S, sigma_D and theta (algorithm
notes Sec. 7; formulas in docs/self_support.md). The network's bars are the polygon
sides (the panel joints: Vouga et al. 2012's reading of a PQ mesh), and with
`panel_diagonals` also every diagonal of every face (each panel a rigid plate that carries
in-plane shear).
"""

import time
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidMeshError
from ..json_output import json_safe
from .polygon_geometry import (as_polygon_mesh, boundary_vertices, face_vector_areas,
                               network_members, vertex_normals)
from .thrust_fit import equilibrium_heights, fit_force_densities

GRAVITY = 9.80665                      # m/s^2, standard gravity
METRES_PER_UNIT = {"mm": 1e-3, "m": 1.0}


@dataclass(frozen=True)
class Material:
    """Self-weight of a shell or its panels: density (kg/m^3) and thickness (m)."""
    description: str
    density: float
    thickness_m: float


MATERIALS = {
    # A thin concrete shell or a stone/brick vault of about 10 m span.
    "shell": Material("concrete or masonry shell, 2400 kg/m^3, 100 mm", 2400.0, 0.100),
    # Soda-lime float glass (EN 572-1: 2500 kg/m^3), 10 mm panes.
    "glass": Material("float glass panels, 2500 kg/m^3, 10 mm", 2500.0, 0.010),
}

# A mesh is reported self-supporting when no vertex keeps more than this share of its own
# load unbalanced: 5% is about the uncertainty of the self-weight itself (float glass
# thickness tolerance +-0.3 mm on 10 mm per EN 572-2, and a few per cent on the density
# and thickness of concrete or masonry), so a smaller residual cannot be told apart from
# exact equilibrium.
DEFAULT_TOLERANCE = 0.05
# The Earth weighs 6e25 N: a larger self-weight is a unit error, and its squares in the fit
# would overflow double precision.
MAX_TOTAL_LOAD = 1e30
DEGENERATE_AREA = 1e-14   # face area, relative to the squared bounding-box diagonal


@dataclass(frozen=True)
class SelfSupportResult:
    """What check_self_supporting found. Length unit L is the mesh's (`length_unit`).

    Per edge (k bars, `edges` (k, 2) int64 with edges[:, 0] < edges[:, 1]: the polygon
    sides, and with panel_diagonals the face diagonals too):
      force_density (k,) N/L, w_e >= 0 (compression); edge_force (k,) N, w_e times the
      edge length (0 on edges between two supported vertices: not part of the fit);
      is_diagonal (k,) bool, the bars that are a face diagonal (all False without
      panel_diagonals).
    Per vertex (n): loads (n,) N downwards; supported (n,) bool; residual (n, 3) N, the
      force left unbalanced at each free vertex, sum_j w_ij (v_i - v_j) - P_i e_z (zero at
      supported vertices); relative_residual (n,) |residual_i| / P_i (0 at supports);
      height_correction (n,) L, the change of z that brings every free vertex into vertical
      equilibrium with these w (NaN where theta is undefined).
    Per face (m): face_differential_stress (m,) |l1 - l2| / (l1 + l2) of the face's stress
      tensor (NaN where no edge of the face carries force).
    Summary: max_rel_residual, mean_rel_residual (over free vertices, fractions);
      sigma_S, sigma_D (percent); theta (per mille; None when some free vertex has no path
      of loaded edges to a support, so that no change of heights can balance it);
      self_supporting: max_rel_residual <= tolerance. Settings: length_unit, material,
      density (kg/m^3), thickness (L), max_force_density (N/L or None), panel_diagonals
      (bool). Solver:
      iterations, converged, seconds (wall time of the whole check).
    """
    edges: np.ndarray
    force_density: np.ndarray
    edge_force: np.ndarray
    is_diagonal: np.ndarray
    loads: np.ndarray
    supported: np.ndarray
    residual: np.ndarray
    relative_residual: np.ndarray
    height_correction: np.ndarray
    face_differential_stress: np.ndarray
    max_rel_residual: float
    mean_rel_residual: float
    sigma_S: float
    sigma_D: float
    theta: object
    self_supporting: bool
    tolerance: float
    length_unit: str
    material: str
    density: float
    thickness: float
    max_force_density: object
    panel_diagonals: bool
    iterations: int
    converged: bool
    seconds: float

    def to_dict(self):
        """The summary as a strict-JSON dict (numbers, strings, booleans, None): a NaN
        measure (theta where no change of heights helps) is None with its reason beside it
        (json_output.json_safe)."""
        free = ~self.supported
        return json_safe({
            "vertices": int(len(self.loads)),
            "faces": int(len(self.face_differential_stress)),
            "edges": int(len(self.edges)),
            "diagonal_edges": int(self.is_diagonal.sum()),
            "panel_diagonals": bool(self.panel_diagonals),
            "supported_vertices": int(self.supported.sum()),
            "free_vertices": int(free.sum()),
            "length_unit": self.length_unit,
            "material": self.material,
            "density_kg_per_m3": float(self.density),
            "thickness": float(self.thickness),
            "max_force_density": None if self.max_force_density is None else float(self.max_force_density),
            "total_load_N": float(self.loads.sum()),
            "free_load_N": float(self.loads[free].sum()),
            "max_rel_residual": float(self.max_rel_residual),
            "mean_rel_residual": float(self.mean_rel_residual),
            "sigma_S": float(self.sigma_S),
            "sigma_D": None if np.isnan(self.sigma_D) else float(self.sigma_D),
            "theta": None if self.theta is None else float(self.theta),
            "self_supporting": bool(self.self_supporting),
            "tolerance": float(self.tolerance),
            "units": {"max_rel_residual": "fraction of the vertex load",
                      "mean_rel_residual": "fraction of the vertex load",
                      "sigma_S": "%", "sigma_D": "%", "theta": "per mille of the bounding-box "
                      "diagonal", "thickness": self.length_unit,
                      "max_force_density": f"N/{self.length_unit}"},
            "solver": {"method": "interior point (Mehrotra) + proximal polish",
                       "iterations": int(self.iterations), "converged": bool(self.converged)},
            "seconds": float(self.seconds),
        })

    def report_line(self):
        """One line for a terminal or FreeCAD's Report view."""
        theta = "undefined" if self.theta is None else f"{self.theta:.3g} per mille"
        verdict = "self-supporting" if self.self_supporting else "NOT self-supporting"
        if self.panel_diagonals:
            verdict += " as plates (panel diagonals as bars)"
        return (f"{verdict} (max relative residual {self.max_rel_residual:.3g} against "
                f"{self.tolerance:g}); mean {self.mean_rel_residual:.3g}, sigma_S "
                f"{self.sigma_S:.3g}%, sigma_D {self.sigma_D:.3g}%, theta {theta}; "
                f"{int(self.supported.sum())} supported of {len(self.loads)} vertices, load "
                f"{self.loads.sum():.4g} N, {self.seconds:.2f} s")


def vertices_below(V, height):
    """Boolean (n,) mask of the vertices with z <= height (mesh length unit), for
    `supports`."""
    return np.asarray(V, dtype=np.float64)[:, 2] <= height


def check_self_supporting(V, faces, supports="boundary", thickness=None, density=None,
                          material="shell", length_unit="mm", max_force_density=None,
                          tolerance=DEFAULT_TOLERANCE, panel_diagonals=False):
    """Check whether the mesh (V, faces) can stand as a compression-only thrust network
    under its self-weight.

    V (n, 3) vertex positions in `length_unit` ("mm" or "m"); faces an (m, k) int array or
    a list of index lists (polygons). supports: "boundary" (the vertices on boundary edges),
    an index array, or a boolean (n,) mask (e.g. vertices_below(V, z)). Self-weight:
    `thickness` (length_unit) and `density` (kg/m^3), by default those of MATERIALS[material]
    ("shell": 2400 kg/m^3, 100 mm; "glass": 2500 kg/m^3, 10 mm). max_force_density: None or
    an upper bound of every w (N per length_unit). tolerance: the largest relative residual
    at any vertex for the mesh to count as self-supporting. panel_diagonals: also give
    every face a bar along each of its diagonals (none for triangles), the reading of a
    panel as a rigid plate that carries in-plane shear; by default the bars are the polygon
    sides only (the joints between panels), the reading in which a PQ mesh stands only if
    it is also conjugate to the Airy stress surface (docs/self_support.md).
    Returns a SelfSupportResult. Raises InvalidMeshError for a bad mesh, a face of zero area
    or bad supports; ValueError for a bad parameter."""
    start = time.perf_counter()
    V, corners, starts = as_polygon_mesh(V, faces)
    density, thickness = _self_weight_parameters(material, density, thickness, length_unit)
    check_positive(tolerance=tolerance)
    if max_force_density is not None:
        check_positive(max_force_density=max_force_density)

    edges, member_face, member_edge, is_diagonal = network_members(corners, starts,
                                                                   panel_diagonals)
    supported = _support_mask(supports, corners, starts, len(V))
    vector_areas = face_vector_areas(V, corners, starts)
    _check_face_areas(V, vector_areas)
    loads = self_weight_loads(corners, starts, vector_areas, thickness, density, length_unit)
    if not loads.sum() <= MAX_TOTAL_LOAD:
        raise ValueError(f"the self-weight is {loads.sum():.3g} N (thickness {thickness:g} "
                         f"{length_unit}, density {density:g} kg/m^3), more than "
                         f"{MAX_TOTAL_LOAD:g} N: check the units of the mesh, thickness and "
                         "density")
    free = ~supported

    try:
        fit = fit_force_densities(V, edges, loads, supported, max_force_density)
    except RuntimeError as exc:  # a sparse factorisation that is singular in floating point
        raise InvalidMeshError(
            "the force-density fit cannot be solved for this mesh: its equations are singular "
            f"in double precision ({exc}); the coordinates, thickness or density are probably "
            "far outside the range of a real shell (check the length unit)") from None
    w = fit.force_density
    residual = unbalanced_forces(V, edges, w, loads, supported)
    relative = np.linalg.norm(residual, axis=1) / np.where(free, loads, 1.0)
    relative[supported] = 0.0
    heights = equilibrium_heights(V, edges, w, loads, supported)
    face_stress = face_differential_stress(V, edges, member_face, member_edge, w, vector_areas)
    max_rel = float(relative[free].max())
    return SelfSupportResult(
        edges=edges, force_density=w,
        edge_force=w * np.linalg.norm(V[edges[:, 1]] - V[edges[:, 0]], axis=1),
        is_diagonal=is_diagonal,
        loads=loads, supported=supported, residual=residual, relative_residual=relative,
        height_correction=np.full(len(V), np.nan) if heights is None else heights - V[:, 2],
        face_differential_stress=face_stress,
        max_rel_residual=max_rel, mean_rel_residual=float(relative[free].mean()),
        sigma_S=sigma_s(residual, loads, supported), sigma_D=sigma_d(face_stress),
        theta=None if heights is None else theta(V, corners, starts, vector_areas, heights,
                                                  supported),
        self_supporting=max_rel <= tolerance, tolerance=float(tolerance),
        length_unit=length_unit, material=material, density=density, thickness=thickness,
        max_force_density=max_force_density, panel_diagonals=bool(panel_diagonals),
        iterations=fit.iterations,
        converged=fit.converged, seconds=time.perf_counter() - start)


def self_weight_loads(corners, starts, vector_areas, thickness, density, length_unit):
    """(n,) float64 vertical loads in newtons: each face's area (|vector area|, converted
    to m^2 from length_unit) times thickness (length_unit) times density (kg/m^3) times
    GRAVITY, shared equally by its corners (a third of each triangle)."""
    metres = METRES_PER_UNIT[length_unit]
    face_weight = (np.linalg.norm(vector_areas, axis=1) * metres ** 2
                   * thickness * metres * density * GRAVITY)
    sizes = np.diff(starts)
    return np.bincount(corners, weights=np.repeat(face_weight / sizes, sizes))


def unbalanced_forces(V, edges, force_density, loads, supported):
    """(n, 3) float64 newtons: at each free vertex, sum_j w_ij (v_i - v_j) - P_i e_z, the
    net force of the edges (compression pushes i away from j) and the load; zero at the
    supported vertices. V (n, 3) in L, force_density (k,) N/L, loads (n,) N."""
    force = force_density[:, None] * (V[edges[:, 0]] - V[edges[:, 1]])
    net = np.zeros_like(V)
    np.add.at(net, edges[:, 0], force)
    np.add.at(net, edges[:, 1], -force)
    net[:, 2] -= loads
    net[supported] = 0.0
    return net


def face_differential_stress(V, edges, member_face, member_edge, force_density, vector_areas):
    """(m,) float64 in [0, 1]: per face, |l1 - l2| / (l1 + l2) of the eigenvalues of its
    in-plane stress tensor sum_e (w_e / c_e) p_e p_e^T / A_f over its bars (network_members:
    member_face, member_edge sorted by face; c_e faces have bar e, p_e the bar's vector
    projected onto the face plane, A_f the face area): 0 for equal stress in every
    direction, 1 for stress along one direction only. NaN for faces none of whose bars
    carries force. (A_f cancels in the ratio.)"""
    unit_normal = vector_areas / np.linalg.norm(vector_areas, axis=1, keepdims=True)
    normal = unit_normal[member_face]
    p = V[edges[member_edge, 1]] - V[edges[member_edge, 0]]
    p -= np.sum(p * normal, axis=1, keepdims=True) * normal
    share = force_density[member_edge] / np.bincount(member_edge)[member_edge]
    first_member = np.flatnonzero(np.diff(member_face, prepend=-1))
    tensor = np.add.reduceat(share[:, None, None] * p[:, :, None] * p[:, None, :], first_member,
                             axis=0)
    trace = np.trace(tensor, axis1=1, axis2=2)
    difference = np.sqrt(np.maximum(2.0 * np.sum(tensor ** 2, axis=(1, 2)) - trace ** 2, 0.0))
    return np.divide(difference, trace, out=np.full(len(trace), np.nan), where=trace > 0)


def sigma_s(residual, loads, supported):
    """sigma_S, percent: sum over free vertices of |residual_i| over the sum of their loads
    (the load-weighted mean relative residual)."""
    free = ~supported
    return float(100.0 * np.linalg.norm(residual[free], axis=1).sum() / loads[free].sum())


def sigma_d(face_stress):
    """sigma_D, percent: the mean face differential stress over the faces that carry force
    (NaN if none does)."""
    stressed = face_stress[~np.isnan(face_stress)]
    return float(100.0 * stressed.mean()) if len(stressed) else float("nan")


def theta(V, corners, starts, vector_areas, heights, supported):
    """theta, per mille: the mean over free vertices of |n_i . (0, 0, z'_i - z_i)|, the
    normal component of the height change to the equilibrium heights z' (n,), over the
    bounding-box diagonal of V. n_i: area-weighted vertex normals."""
    free = ~supported
    normals = vertex_normals(V, corners, starts, vector_areas)
    normal_move = np.abs(normals[free, 2] * (heights[free] - V[free, 2]))
    diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    return float(1000.0 * normal_move.mean() / diagonal)


def _self_weight_parameters(material, density, thickness, length_unit):
    """(density kg/m^3, thickness in length_unit) from the material's defaults and the
    overrides; ValueError for an unknown material or unit or a non-positive value."""
    if length_unit not in METRES_PER_UNIT:
        raise ValueError(f"length_unit must be one of {', '.join(METRES_PER_UNIT)}, got "
                         f"{length_unit!r}")
    if material not in MATERIALS:
        raise ValueError(f"material must be one of {', '.join(MATERIALS)}, got {material!r}")
    preset = MATERIALS[material]
    density = preset.density if density is None else density
    thickness = preset.thickness_m / METRES_PER_UNIT[length_unit] if thickness is None else thickness
    check_positive(density=density, thickness=thickness)
    return float(density), float(thickness)


def check_positive(**values):
    """ValueError naming the first value that is not a finite positive number."""
    for name, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) \
                or not np.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a positive number, got {value!r}")


def _check_face_areas(V, vector_areas):
    """InvalidMeshError naming the first face whose area is below DEGENERATE_AREA times the
    squared bounding-box diagonal: it would carry no load and has no plane."""
    diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    degenerate = np.flatnonzero(np.linalg.norm(vector_areas, axis=1) <= DEGENERATE_AREA * diagonal ** 2)
    if len(degenerate):
        raise InvalidMeshError(f"face {int(degenerate[0])} has zero area ({len(degenerate)} such faces)")


def _support_mask(supports, corners, starts, n):
    """Boolean (n,) support mask from "boundary", an index array or a boolean mask;
    InvalidMeshError if it is malformed, out of range, empty or covers every vertex."""
    if isinstance(supports, str):
        if supports != "boundary":
            raise ValueError(f"supports must be 'boundary', indices or a mask, got {supports!r}")
        mask = boundary_vertices(corners, starts, n)
        if not mask.any():
            raise InvalidMeshError("the mesh has no boundary: give the supported vertices")
    else:
        given = np.asarray(supports)
        if given.dtype == bool:
            if given.shape != (n,):
                raise InvalidMeshError(f"a support mask needs one entry per vertex ({n}), got shape "
                               f"{given.shape}")
            mask = given.copy()
        else:
            if given.ndim == 1 and len(given) == 0:
                raise InvalidMeshError("no vertex is supported (supports is empty): a shell "
                                       "needs supports")
            if given.ndim != 1 or given.dtype.kind not in "iu":
                raise InvalidMeshError(f"supports must be vertex indices (1-D integers), got "
                               f"{given.dtype} of shape {given.shape}")
            bad = given[(given < 0) | (given >= n)]
            if len(bad):
                raise InvalidMeshError(f"support vertex {int(bad[0])} does not exist (valid indices "
                               f"0..{n - 1})")
            mask = np.zeros(n, dtype=bool)
            mask[given] = True
        if not mask.any():
            raise InvalidMeshError("no vertex is supported: a shell needs supports")
    if mask.all():
        raise InvalidMeshError("every vertex is supported: nothing is left to check")
    return mask
