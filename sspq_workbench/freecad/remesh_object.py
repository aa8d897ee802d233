"""The remesh stage as a parametric FreeCAD object (no GUI needed).

    import FreeCAD
    from sspq_workbench.freecad.document import make_sample_shell
    from sspq_workbench.freecad.remesh_object import make_remesh
    doc = FreeCAD.newDocument()
    shell = make_sample_shell(doc, "dome", faces=2000)
    quads = make_remesh(doc, shell, panel_size=800)     # mm
    print(quads.Status)
    quads.PanelSize = 1000; doc.recompute()             # remeshes again

make_remesh adds "Remesh", a Part::FeaturePython (proxy RemeshFeature). Inputs: Source (link
to the shell, a Mesh::Feature), PanelSize (target panel edge length h), Field ("conjugate" or
"principal"), Eps (free-face threshold of the conjugate field), Alignment (the field's
smoothing strength: its pull towards the principal directions, conjugate_field's
`alignment`; smaller is smoother), Surface (the reference surface: "smooth", the
interpolating Loop surface through the shell's vertices, or "facets", its triangles; see
sspq_workbench.remesh). Its Shape is a shell of one planar face per panel
(remesh_document.pq_shell: each panel's corners projected onto its best-fit plane). Outputs
(read-only): the panel mesh as a PolygonMesh in CSR form
(Vertices, FaceStart, FaceCorners; remesh_quads(obj) reads it back), Gamma (paper Eq. 9),
GammaInterior (the same over the quads with no corner on the boundary), Phi (Eq. 8, rad), Quads, OtherFaces, Singularities, MaxDistance (mm, of the vertices from
the reference surface), MaxFacetDistance (mm, from the shell's facets), MaxProjection (mm, the largest corner move onto a panel's plane) and Status (one
line). Changing an input, or the shell's mesh, recomputes it, and with it the panel objects
made from it (panel_object.make_panels).

The proxy keeps no state (proxy_state.StatelessProxy), so documents load on FreeCAD 0.20
(__getstate__/__setstate__) and 0.21+ (dumps/loads).

Progress: the stages of sspq_workbench.remesh.remesh.STAGES (the shape is built after them);
recomputes started by FreeCAD use the Progress made by RemeshFeature.progress_factory
(feature_proxy; the GUI sets one that drives FreeCAD's progress bar).
"""

import math

import numpy as np

from ..field.conjugate_field import DEFAULT_ALIGNMENT, DEFAULT_EPS, MODES
from ..errors import SSPQError
from . import view_providers
from .feature_proxy import RESULT, RecomputedFeature, add_property
from ..mesh.freecad_mesh import mesh_to_arrays
from ..mesh.polygon_mesh import PolygonMesh
from ..mesh.reference_surface import SURFACES
from ..progress import as_progress
from ..remesh.remesh import remesh
from .remesh_document import pq_shell

REMESH_TYPE = "SSPQ::Remesh"
DEFAULT_FIELD = "conjugate"
# Without a panel size, make_remesh picks the one that gives about this many panels.
DEFAULT_PANEL_COUNT = 200
PANEL_SIZE_STEP = 10.0  # mm: the default panel size is rounded to this



def shell_area(mesh_obj):
    """Area of the Mesh::Feature `mesh_obj` (mm^2)."""
    return float(mesh_obj.Mesh.Area)


def estimated_panel_count(area, panel_size):
    """Panels of edge `panel_size` that cover `area`: area / h^2 (the remesh lands within a
    few per cent of it on the sample shells)."""
    return area / panel_size ** 2


def default_panel_size(area, panels=DEFAULT_PANEL_COUNT):
    """The panel size (mm, a multiple of PANEL_SIZE_STEP) that gives about `panels` panels
    on a shell of `area` mm^2."""
    return max(PANEL_SIZE_STEP, PANEL_SIZE_STEP * round(math.sqrt(area / panels)
                                                        / PANEL_SIZE_STEP))


# The properties holding a PolygonMesh (vertices, CSR face offsets, corners) on an object.
MESH_PROPERTIES = ("Vertices", "FaceStart", "FaceCorners")


def store_polygon_mesh(obj, mesh, properties=MESH_PROPERTIES):
    """Store the PolygonMesh `mesh` on `obj` in `properties`: an App::PropertyVectorList of
    its vertices and two App::PropertyIntegerLists of its faces (CSR offsets, corners)."""
    import FreeCAD

    vertices, start, corners = properties
    setattr(obj, vertices, [FreeCAD.Vector(*p) for p in mesh.V.tolist()])
    setattr(obj, start, mesh.start.tolist())
    setattr(obj, corners, mesh.index.tolist())


def stored_polygon_mesh(obj, properties=MESH_PROPERTIES):
    """The PolygonMesh stored on `obj` by store_polygon_mesh."""
    vertices, start, corners = properties
    V = np.array([(p.x, p.y, p.z) for p in getattr(obj, vertices)],
                 dtype=np.float64).reshape(-1, 3)
    return PolygonMesh(V, getattr(obj, start), getattr(obj, corners))


class RemeshFeature(RecomputedFeature):
    """Proxy of the Remesh object (a Part::FeaturePython); see the module docstring."""

    Type = REMESH_TYPE
    kept = "the previous panel mesh"

    @staticmethod
    def add_properties(obj):
        add_property(obj, "App::PropertyLink", "Source", "Remesh",
                     "The shell (a triangle mesh) to remesh")
        add_property(obj, "App::PropertyLength", "PanelSize", "Remesh",
                     "Target panel edge length h (the shell gets about area / h^2 panels)")
        add_property(obj, "App::PropertyEnumeration", "Field", "Remesh",
                     "conjugate: the paper's conjugate field (planar quads); principal: the "
                     "smoothed principal directions", value=list(MODES),
                     default=DEFAULT_FIELD)
        add_property(obj, "App::PropertyFloat", "Eps", "Remesh",
                     "Largest max|k| / min|k| of a free face of the conjugate field (>= 1)",
                     value=DEFAULT_EPS)
        add_property(obj, "App::PropertyFloat", "Alignment", "Remesh",
                     "Smoothing strength: pull of the field towards the principal directions "
                     "(>= 0; smaller is smoother)", value=DEFAULT_ALIGNMENT)
        add_property(obj, "App::PropertyEnumeration", "Surface", "Remesh",
                     "smooth: the interpolating Loop surface through the shell's vertices; "
                     "facets: the shell's triangles themselves (a faceted gridshell)",
                     value=list(SURFACES), default=SURFACES[0])
        add_property(obj, "App::PropertyVectorList", "Vertices", "Result",
                     "Vertices of the panel mesh", RESULT)
        add_property(obj, "App::PropertyIntegerList", "FaceStart", "Result",
                     "Offset of each panel's first corner in FaceCorners (panels + 1 entries)",
                     RESULT)
        add_property(obj, "App::PropertyIntegerList", "FaceCorners", "Result",
                     "Vertex index of every panel corner, panel after panel", RESULT)
        add_property(obj, "App::PropertyFloat", "Gamma", "Result",
                     "Mean planarity measure of the quads (paper Eq. 9; 0 is planar)", RESULT)
        add_property(obj, "App::PropertyFloat", "GammaInterior", "Result",
                     "Gamma of the quads with no corner on the boundary", RESULT)
        add_property(obj, "App::PropertyFloat", "Phi", "Result",
                     "Mean deviation from straight grid lines at regular vertices (paper Eq. 8, "
                     "rad)", RESULT)
        add_property(obj, "App::PropertyInteger", "Quads", "Result", "Number of quad panels",
                     RESULT)
        add_property(obj, "App::PropertyInteger", "OtherFaces", "Result",
                     "Number of other panels (trimmed along the boundary, around singularities)",
                     RESULT)
        add_property(obj, "App::PropertyInteger", "Singularities", "Result",
                     "Singularities of the direction field", RESULT)
        add_property(obj, "App::PropertyLength", "MaxDistance", "Result",
                     "Largest distance of a panel-mesh vertex from the reference surface",
                     RESULT)
        add_property(obj, "App::PropertyLength", "MaxFacetDistance", "Result",
                     "Largest distance of a panel-mesh vertex from the shell's facets", RESULT)
        add_property(obj, "App::PropertyLength", "MaxProjection", "Result",
                     "Largest distance a panel corner was moved onto its best-fit plane for the "
                     "shape", RESULT)
        add_property(obj, "App::PropertyString", "Status", "Result",
                     "What the last recompute found", RESULT)

    def update(self, obj, progress):
        update_remesh(obj, progress)


def update_remesh(obj, progress=None):
    """Remesh the Source of the Remesh object `obj` with its parameters and store the shape
    and outputs; returns the RemeshResult. Raises SSPQError (Cancelled and
    ParameterisationError among them) or ValueError, leaving obj as it was."""
    progress = as_progress(progress)
    source = obj.Source
    if source is None:
        raise SSPQError("no shell: set the Source property to a mesh object")
    V, F = mesh_to_arrays(source)
    result = remesh(V, F, panel_size=float(obj.PanelSize.Value), field=str(obj.Field),
                    eps=float(obj.Eps), alignment=float(obj.Alignment),
                    surface=str(obj.Surface), progress=progress)
    shell, max_projection = pq_shell(result.quads)
    progress.check()
    measures = result.measures
    obj.Shape = shell
    store_polygon_mesh(obj, result.quads)
    obj.Gamma = measures["gamma"]
    obj.GammaInterior = measures["gamma_interior"]
    obj.Phi = measures["phi"]
    obj.Quads = measures["quads"]
    obj.OtherFaces = measures["other_faces"]
    obj.Singularities = int(measures["singularities"])
    obj.MaxDistance = measures["max_distance"]
    obj.MaxFacetDistance = measures["max_facet_distance"]
    obj.MaxProjection = max_projection
    obj.Status = summary_line(source.Label, result)
    return result


def summary_line(label, result):
    """One line for the Report view: panels, planarity, distance, time."""
    m = result.measures
    return (f"{label}: {m['quads']} quads and {m['other_faces']} other panels at "
            f"{m['panel_size']:g} mm ({m['field']} field, eps {m['eps']:.3g}, alignment "
            f"{m['alignment']:g}, {m['singularities']} singularities), gamma {m['gamma']:.3g}, phi "
            f"{m['phi']:.3g} rad, max distance to the {m['surface']} surface "
            f"{m['max_distance']:.3g} mm (to the facets {m['max_facet_distance']:.3g} mm), "
            f"{result.timings['total']:.2f} s")


def is_remesh(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == REMESH_TYPE


def remesh_quads(obj):
    """The panel mesh of the Remesh object `obj` as a PolygonMesh (mm). Raises SSPQError
    when it has none (its first recompute failed)."""
    if len(obj.FaceStart) < 2:
        raise SSPQError(f"{obj.Label} has no panel mesh ({obj.Status or 'not computed'})")
    return stored_polygon_mesh(obj)


def make_remesh(doc, mesh_obj, panel_size=None, field=DEFAULT_FIELD, eps=DEFAULT_EPS,
                alignment=DEFAULT_ALIGNMENT, surface=SURFACES[0], name="Remesh",
                progress=None):
    """Add the panel mesh of the Mesh::Feature `mesh_obj` to `doc` as a Remesh object (see
    the module docstring), compute it and return it. panel_size: target panel edge length
    in mm; None picks default_panel_size of the shell's area; surface: "smooth" or
    "facets" (the reference surface). Raises SSPQError (Cancelled
    when `progress` was cancelled, ParameterisationError when the shell cannot hold panels
    of that size) or ValueError for bad parameters, after removing what it added; the
    caller opens and commits the undo transaction."""
    if field not in MODES:
        raise ValueError(f"unknown field {field!r}: use one of {', '.join(MODES)}")
    if surface not in SURFACES:
        raise ValueError(f"surface must be one of {', '.join(SURFACES)}, got {surface!r}")
    if not (hasattr(mesh_obj, "isDerivedFrom") and mesh_obj.isDerivedFrom("Mesh::Feature")):
        raise SSPQError(f"the remesh needs a mesh object, got "
                        f"{getattr(mesh_obj, 'TypeId', type(mesh_obj).__name__)}")
    if panel_size is None:
        panel_size = default_panel_size(shell_area(mesh_obj))
    if not (isinstance(panel_size, (int, float)) and math.isfinite(panel_size)
            and panel_size > 0):
        raise ValueError(f"the panel size must be a length in mm > 0, got {panel_size!r}")
    obj = doc.addObject("Part::FeaturePython", name)
    RemeshFeature(obj)
    try:
        obj.Label = f"{mesh_obj.Label} PQ mesh"
        obj.Source = mesh_obj
        obj.PanelSize = float(panel_size)
        obj.Field = field
        obj.Eps = float(eps)
        obj.Alignment = float(alignment)
        obj.Surface = surface
        view_providers.attach(obj, REMESH_TYPE)
        update_remesh(obj, progress)
        obj.purgeTouched()   # computed: a recompute now would only repeat it
    except BaseException:
        doc.removeObject(obj.Name)
        raise
    return obj
