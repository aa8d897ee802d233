"""The conjugate direction field in a FreeCAD document, to look at before remeshing (the
paper's Figs. 4, 5 and 7).

    import FreeCAD, sspq_workbench as sspq
    from sspq_workbench.field.conjugate_field import conjugate_field
    from sspq_workbench.freecad.field_display import add_field_objects
    doc = FreeCAD.newDocument()
    V, F = sspq.sample("dome", faces=5000)
    shown = add_field_objects(doc, V, F, conjugate_field(V, F))
    doc.recompute()

No GUI is needed; colours go through the ViewObject only when FreeCAD.GuiUp (the face
colours of the shell are stored on the object either way, see freecad_mesh.set_face_colors).
The callers open and commit the undo transaction.
"""

from typing import NamedTuple

import numpy as np

from ..mesh.freecad_mesh import add_mesh_object, set_face_colors
from ..mesh.mesh_arrays import as_triangle_mesh

U_COLOR = (0.85, 0.40, 0.00)       # orange: the field's first direction u
V_COLOR = (0.00, 0.35, 0.80)       # blue: the second direction v
FREE_COLOR = (0.45, 0.75, 0.40)    # green, as the paper's Fig. 5
FIXED_COLOR = (0.70, 0.55, 0.40)   # brown, as the paper's Fig. 5
# Singularity markers by index, as the paper's Fig. 4 (+1/4 red, -1/4 blue).
INDEX_COLORS = {0.25: (0.90, 0.10, 0.10), -0.25: (0.10, 0.20, 0.95),
                0.5: (0.85, 0.10, 0.85), -0.5: (0.10, 0.80, 0.85)}
OTHER_INDEX_COLOR = (0.95, 0.85, 0.10)
DEFAULT_MAX_SEGMENT_FACES = 20000  # above this, the segments show an even random sample


class FieldObjects(NamedTuple):
    """What add_field_objects added: the group and its members (document objects)."""

    group: object
    u_lines: object
    v_lines: object
    faces: object
    singularities: object  # None when the field has no singularity


def _line_compound(centres, directions, half_length, offset):
    """A Part compound of one segment per row: centre + offset -+ half_length * direction."""
    import FreeCAD
    import Part

    a = centres + offset - half_length * directions
    b = centres + offset + half_length * directions
    edges = [Part.LineSegment(FreeCAD.Vector(*p), FreeCAD.Vector(*q)).toShape()
             for p, q in zip(a.tolist(), b.tolist())]
    return Part.makeCompound(edges)


def _index_color(index):
    return INDEX_COLORS.get(float(index), OTHER_INDEX_COLOR)


def add_field_objects(doc, V, F, field, name="Field", segment_length=None,
                      marker_radius=None, max_segment_faces=DEFAULT_MAX_SEGMENT_FACES, seed=0):
    """Add the field `field` (a ConjugateField of the mesh V, F) to the document `doc`.

    Adds a group `name` holding: "<name>U" and "<name>V", one short segment per face along
    u and along v, centred at the face's centroid and lifted off the surface by a tenth of
    a segment along the normal (Part compounds, orange and blue); "<name>Faces", a copy of
    the shell with the free faces green and the fixed ones brown; "<name>Singularities",
    a small sphere at each singular vertex, coloured by index (+1/4 red, -1/4 blue, +1/2
    magenta, -1/2 cyan, others yellow). segment_length defaults to 0.7 times the mean edge
    length; marker_radius to 0.8 of the bounding-box diagonal / 100. A mesh with more than
    max_segment_faces faces shows the segments of an even random sample of that many faces
    (seeded), since tens of thousands of edges slow the 3D view down.
    Returns a FieldObjects. Raises InvalidMeshError when the field does not fit the mesh.
    """
    import FreeCAD
    import Part

    from ..errors import InvalidMeshError

    V, F = as_triangle_mesh(V, F)
    m = len(F)
    if np.shape(field.u) != (m, 3) or np.shape(field.v) != (m, 3) or np.shape(field.free) != (m,):
        raise InvalidMeshError(
            f"the field has {len(field.u)} faces, the mesh {m}: compute it on this mesh")
    corners = V[F]
    centres = corners.mean(axis=1)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    edge_lengths = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    if segment_length is None:
        segment_length = 0.7 * float(edge_lengths.mean())
    if marker_radius is None:
        marker_radius = 0.008 * float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))

    shown = np.arange(m)
    if m > max_segment_faces:
        shown = np.sort(np.random.default_rng(seed).choice(m, max_segment_faces, replace=False))
    offset = 0.1 * segment_length * normals[shown]

    group = doc.addObject("App::DocumentObjectGroup", name)
    lines = []
    for suffix, directions, color in (("U", field.u, U_COLOR), ("V", field.v, V_COLOR)):
        obj = doc.addObject("Part::Feature", name + suffix)
        obj.Label = f"{name} {suffix.lower()}"
        obj.Shape = _line_compound(centres[shown], np.asarray(directions)[shown],
                                   0.5 * segment_length, offset)
        group.addObject(obj)
        lines.append((obj, color))

    faces = add_mesh_object(doc, V, F, name=name + "Faces", label=f"{name} free/fixed faces")
    set_face_colors(faces, np.where(np.asarray(field.free)[:, None], FREE_COLOR, FIXED_COLOR))
    group.addObject(faces)

    markers = None
    if len(field.singular_vertices):
        spheres = [Part.makeSphere(marker_radius, FreeCAD.Vector(*V[v]))
                   for v in np.asarray(field.singular_vertices).tolist()]
        markers = doc.addObject("Part::Feature", name + "Singularities")
        markers.Label = f"{name} singularities"
        markers.Shape = Part.makeCompound(spheres)
        group.addObject(markers)

    if FreeCAD.GuiUp:
        for obj, color in lines:
            obj.ViewObject.LineColor = color
            obj.ViewObject.LineWidth = 2.5
        if markers is not None:
            # One sphere per singularity, one face per sphere: a colour per face.
            markers.ViewObject.DiffuseColor = [_index_color(i) for i in field.singular_indices]
    return FieldObjects(group, lines[0][0], lines[1][0], faces, markers)
