"""Conversion between numpy triangle meshes (V, F) and FreeCAD meshes.

FreeCAD and its Mesh module are imported inside the functions, so that `import
sspq_workbench` keeps working in a Python that has no FreeCAD.

Two properties of FreeCAD's mesh kernel shape this module (checked on 0.20.2):
- Points are stored in single precision. A round trip V -> Mesh -> V is exact only for
  coordinates that are float32 numbers; others come back rounded to about 7 digits.
- `Mesh.Mesh((points, facets))` silently drops every facet on a non-manifold edge, and
  skips points that are not `FreeCAD.Vector` (plain tuples shift the indices and can crash
  FreeCAD). `arrays_to_mesh` therefore passes Vectors and adds the facets with the
  manifold check off, so the FreeCAD mesh has exactly the faces, in the order, of F.
"""

import numpy as np

from ..errors import InvalidMeshError
from .mesh_arrays import as_triangle_mesh

# Name of the per-face colour list that SSPQ puts on a Mesh::Feature. The mesh view
# provider draws the first App::PropertyColorList of its object, one colour per facet
# (or per point when the lengths match the point count), while ViewObject.Coloring is on.
FACE_COLORS_PROPERTY = "FaceColors"

# App::PropertyType flag "Output": changing the property does not mark the object for
# recompute. Without it, the next recompute rebuilds the mesh display in its plain colour.
_PROP_OUTPUT = 8


def _mesh_of(obj):
    """The Mesh.Mesh of a Mesh.Mesh or of a Mesh::Feature (or derived) document object."""
    import Mesh

    if isinstance(obj, Mesh.Mesh):
        return obj
    is_derived_from = getattr(obj, "isDerivedFrom", None)
    if is_derived_from is not None and is_derived_from("Mesh::Feature"):
        return obj.Mesh
    kind = getattr(obj, "TypeId", None) or type(obj).__name__
    label = getattr(obj, "Label", None)
    named = f" '{label}'" if label else ""
    raise InvalidMeshError(
        f"expected a Mesh.Mesh or a Mesh::Feature object, got {kind}{named}")


def mesh_to_arrays(obj):
    """Return (V, F) of a Mesh.Mesh or a Mesh::Feature object: V an (n, 3) float64 array of
    point coordinates (with the object's placement applied), F an (m, 3) int32 array of
    point indices per facet, in FreeCAD's order. Raises InvalidMeshError for any other
    object and for an empty mesh."""
    points, facets = _mesh_of(obj).Topology
    V = np.array([(p.x, p.y, p.z) for p in points], dtype=np.float64).reshape(-1, 3)
    F = np.array(facets, dtype=np.int64).reshape(-1, 3)
    return as_triangle_mesh(V, F)


def arrays_to_mesh(V, F):
    """Return a Mesh.Mesh with the points V and the facets F, in that order (see the module
    docstring for the single precision). Raises InvalidMeshError for invalid arrays."""
    import FreeCAD
    import Mesh

    V, F = as_triangle_mesh(V, F)
    points = [FreeCAD.Vector(x, y, z) for x, y, z in V.tolist()]
    facets = [tuple(f) for f in F.tolist()]
    mesh = Mesh.Mesh()
    mesh.addFacets((points, facets), False)
    return mesh


def add_mesh_object(doc, V, F, name, label=None):
    """Add a Mesh::Feature with the mesh (V, F) to the document `doc` and return it. `name`
    is the internal name (FreeCAD makes it unique), `label` the name shown in the tree
    (default: the internal name FreeCAD chose)."""
    mesh = arrays_to_mesh(V, F)
    obj = doc.addObject("Mesh::Feature", name)
    obj.Mesh = mesh
    if label is not None:
        obj.Label = label
    return obj


def set_face_colors(obj, rgb):
    """Colour the facets of the Mesh::Feature `obj`: `rgb` is an (m, 3) array of colours
    in [0, 1], one row per facet. The colours are stored on the object (property
    FACE_COLORS_PROPERTY) and, when the GUI is up, shown in the 3D view."""
    mesh = _mesh_of(obj)
    if mesh is obj:
        raise InvalidMeshError("colours can only be set on a Mesh::Feature document object")
    rgb = np.asarray(rgb, dtype=np.float64)
    if rgb.shape != (mesh.CountFacets, 3):
        raise InvalidMeshError(
            f"expected {mesh.CountFacets} colours (one per facet) of shape "
            f"({mesh.CountFacets}, 3), got shape {rgb.shape}")
    if FACE_COLORS_PROPERTY not in obj.PropertiesList:
        obj.addProperty("App::PropertyColorList", FACE_COLORS_PROPERTY, "Display",
                        "Colour of each facet, shown while the view's Coloring is on",
                        _PROP_OUTPUT)
    setattr(obj, FACE_COLORS_PROPERTY, [tuple(c) for c in np.clip(rgb, 0.0, 1.0).tolist()])
    view = getattr(obj, "ViewObject", None)
    if view is not None:
        # The view provider reads the colour list only when Coloring changes.
        view.Coloring = False
        view.Coloring = True
