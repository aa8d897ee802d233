"""Putting a remeshed panel mesh (sspq_workbench.remesh.remesh) into a FreeCAD document.

    import FreeCAD, sspq_workbench as sspq
    from sspq_workbench.freecad.remesh_document import add_pq_mesh
    doc = FreeCAD.newDocument()
    V, F = sspq.sample("dome", faces=20000)
    obj = add_pq_mesh(doc, sspq.remesh(V, F, panel_size=400.0).quads, "PQMesh")

A Part::Feature whose shape is a shell of one planar face per panel (pq_shell, which the
parametric remesh object of sspq_workbench.freecad.remesh_object uses too). Part.Face needs a planar
wire, so each panel's corners are first projected onto its best-fit plane (polygon_planes);
the largest projection distance is kept on the object (MaxProjection, model units), so the
user sees how far the unplanarised panels are from flat. No GUI is imported; the caller
opens and commits the undo transaction.
"""

import numpy as np


def pq_shell(quads):
    """(Part.Shell of one planar face per panel of the PolygonMesh `quads`, in face order;
    the largest distance a corner was moved onto its panel's best-fit plane)."""
    import FreeCAD
    import Part

    from .._native import helper

    centroid, normal, deviation = helper.polygon_planes(quads.V, quads.start, quads.index)
    faces = []
    for f in range(quads.face_count):
        P = quads.V[quads.index[quads.start[f]:quads.start[f + 1]]]
        P = P - np.outer((P - centroid[f]) @ normal[f], normal[f])
        points = [FreeCAD.Vector(*map(float, p)) for p in P]
        faces.append(Part.Face(Part.makePolygon(points + [points[0]])))
    return Part.makeShell(faces), float(deviation.max()) if len(deviation) else 0.0


def add_pq_mesh(doc, quads, name="PQMesh"):
    """Add the PolygonMesh `quads` to `doc` as a Part::Feature called `name`; returns it."""
    shell, max_projection = pq_shell(quads)
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shell
    obj.addProperty("App::PropertyFloat", "MaxProjection", "SSPQ",
                    "largest distance a panel corner was moved onto its best-fit plane")
    obj.MaxProjection = max_projection
    obj.addProperty("App::PropertyInteger", "Panels", "SSPQ", "number of panels")
    obj.Panels = int(quads.face_count)
    return obj
