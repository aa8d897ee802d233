"""Factories that put SSPQ meshes and analyses into a FreeCAD document.

The workbench's commands call these, and so can console scripts and macros:

    import FreeCAD, sspq_workbench.freecad.document as sspq_doc
    doc = FreeCAD.newDocument()
    shell = sspq_doc.make_sample_shell(doc, "dome", faces=4000)
    print(sspq_doc.color_by_curvature(shell, "mean").report_line())

None of this imports FreeCAD's GUI. The callers open and commit the undo transaction.
"""

import os
from typing import NamedTuple

import numpy as np

from ..curvature.curvature import DEFAULT_METHOD as DEFAULT_CURVATURE_METHOD
from ..curvature.curvature import curvature
from ..mesh.freecad_mesh import add_mesh_object, mesh_to_arrays, set_face_colors
from ..mesh.mesh_io import read_mesh
from ..samples import sample

# What color_by_curvature can show, with the colour map used for each: mean curvature is
# signed (a diverging map, white at zero); anisotropy |k2 - k1| is not (a sequential map).
CURVATURE_QUANTITIES = {
    "mean": ("mean curvature (k1 + k2) / 2", "coolwarm"),
    "anisotropy": ("anisotropy |k2 - k1|", "viridis"),
}

# Share of faces whose values lie inside the colour scale; the rest are clipped to its
# ends. Boundary faces often have outlying estimates that would otherwise flatten the map.
_COLOR_SCALE_QUANTILE = 0.98


# The sample shell that SSPQ_SampleShell offers first: a dome of about 4000 faces.
DEFAULT_SAMPLE = "dome"
DEFAULT_SAMPLE_FACES = 4000


def make_sample_shell(doc, name=DEFAULT_SAMPLE, faces=DEFAULT_SAMPLE_FACES):
    """Add the bundled sample shell `name` (one of sspq_workbench.sample_names()) with about
    `faces` triangles to `doc`, as a Mesh::Feature labelled with the sample's name."""
    V, F = sample(name, faces=faces)
    return add_mesh_object(doc, V, F, name=name, label=name)


def make_imported_mesh(doc, path):
    """Read the mesh file `path` (OBJ, PLY, OFF or STL) and add it to `doc` as a
    Mesh::Feature labelled with the file's name without its extension."""
    V, F = read_mesh(path)
    stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    return add_mesh_object(doc, V, F, name=stem, label=stem)


class CurvatureSummary(NamedTuple):
    """What color_by_curvature computed and showed, for the Report view."""

    label: str
    faces: int
    k1: np.ndarray
    k2: np.ndarray
    quantity: str
    scale: tuple  # the values at the two ends of the colour map, 1/mm

    def report_line(self):
        """One line: face count, min/median/max of k1 and k2 in 1/mm, and the colour scale."""
        def stats(k):
            return "/".join(f"{v:.3g}" for v in (k.min(), np.median(k), k.max()))
        title, cmap = CURVATURE_QUANTITIES[self.quantity]
        return (f"{self.label}: {self.faces} faces; min/median/max k1 {stats(self.k1)}, "
                f"k2 {stats(self.k2)} 1/mm; colours: {title}, {cmap} "
                f"from {self.scale[0]:.3g} to {self.scale[1]:.3g} 1/mm")


def curvature_face_colors(k1, k2, quantity="mean"):
    """Colour per face for the principal curvatures k1, k2 (arrays of length m).
    Returns (rgb (m, 3) in [0, 1], (low, high)): the values mapped to the ends of the map.
    Mean curvature uses a range symmetric about zero."""
    import matplotlib

    if quantity not in CURVATURE_QUANTITIES:
        raise ValueError(f"unknown curvature quantity {quantity!r}: use one of "
                         f"{', '.join(CURVATURE_QUANTITIES)}")
    k1 = np.asarray(k1, dtype=np.float64)
    k2 = np.asarray(k2, dtype=np.float64)
    if quantity == "mean":
        values = 0.5 * (k1 + k2)
        high = float(np.quantile(np.abs(values), _COLOR_SCALE_QUANTILE))
        low = -high
    else:
        values = np.abs(k2 - k1)
        low, high = 0.0, float(np.quantile(values, _COLOR_SCALE_QUANTILE))
    # A constant quantity (a plane, a sphere's anisotropy) maps to the middle of the scale.
    span = high - low
    t = np.full(values.shape, 0.5) if span <= 0 else np.clip((values - low) / span, 0.0, 1.0)
    rgb = matplotlib.colormaps[CURVATURE_QUANTITIES[quantity][1]](t)[:, :3]
    return rgb, (low, high)


def color_by_curvature(obj, quantity="mean", method=DEFAULT_CURVATURE_METHOD):
    """Estimate the principal curvatures of the Mesh::Feature `obj` per face (method: one of
    sspq_workbench.CURVATURE_METHODS), colour its faces by `quantity` (a key of
    CURVATURE_QUANTITIES), and return a CurvatureSummary."""
    V, F = mesh_to_arrays(obj)
    k1, k2, _d1, _d2 = curvature(V, F, method=method)
    rgb, scale = curvature_face_colors(k1, k2, quantity)
    set_face_colors(obj, rgb)
    return CurvatureSummary(obj.Label, len(F), k1, k2, quantity, scale)
