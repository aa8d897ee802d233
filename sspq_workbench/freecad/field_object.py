"""The conjugate direction field as a parametric FreeCAD object (no GUI needed).

    import FreeCAD
    from sspq_workbench.freecad.document import make_sample_shell
    from sspq_workbench.freecad.field_object import make_field
    doc = FreeCAD.newDocument()
    shell = make_sample_shell(doc, "square", faces=4000)
    field = make_field(doc, shell, eps=1.5, mode="conjugate")
    print(field.Summary)
    field.Mode = "principal"; doc.recompute()     # recomputes the field and its shape

make_field adds two objects:
- "Field", a Part::FeaturePython (proxy FieldFeature). Inputs: Source (link to the mesh),
  Eps, Mode, Alignment, CurvatureMethod, MaxSegmentFaces. Its Shape is a compound of the u
  segments, then the v segments (SegmentCount each, one per face or per sampled face, as
  field_display.add_field_objects draws them), then one sphere per singularity. Outputs
  (read-only): FreeFaces (1 per free face, 0 per fixed one), FreeShare, SingularIndices
  (index of each sphere, in order), SingularityCount, Summary (one line).
- "FieldFaces", a Mesh::FeaturePython (proxy FieldFacesFeature) linked to it by Field: a
  copy of the source mesh with the free faces green and the fixed ones brown (its
  FaceColors, as freecad_mesh.set_face_colors stores them).
Changing an input, or the source mesh, recomputes both. The colours of the GUI (line
colours per segment, marker colours per index) are applied by the view providers in
sspq_workbench.gui.field_view from these stored outputs, also after reopening a document.

Proxies keep no state (their saved state is None), so documents load on FreeCAD 0.20
(__getstate__/__setstate__) and 0.21+ (dumps/loads).

Progress: compute_field reports the stages "curvature", "field" and "shape" to a
sspq_workbench.progress.Progress and can be cancelled between them (errors.Cancelled).
Recomputes started by FreeCAD use the Progress made by FieldFeature.progress_factory
(feature_proxy; the GUI sets one that drives FreeCAD's progress bar).
"""

import numpy as np

from ..field.conjugate_field import (DEFAULT_ALIGNMENT, DEFAULT_EPS, DEFAULT_MODE, MODES,
                              conjugate_field)
from ..curvature.curvature import DEFAULT_METHOD as DEFAULT_CURVATURE_METHOD
from ..curvature.curvature import METHODS as CURVATURE_METHODS
from ..curvature.curvature import curvature as estimate_curvature
from ..errors import SSPQError
from .field_display import (DEFAULT_MAX_SEGMENT_FACES, FIXED_COLOR, FREE_COLOR,
                            _line_compound)
from ..mesh.freecad_mesh import mesh_to_arrays, set_face_colors
from ..mesh.mesh_arrays import as_triangle_mesh
from ..progress import as_progress
from . import view_providers
from .feature_proxy import RESULT, RecomputedFeature, add_property
from .proxy_state import StatelessProxy

FIELD_TYPE = "SSPQ::Field"
FIELD_FACES_TYPE = "SSPQ::FieldFaces"
FIELD_STAGES = ("curvature", "field", "shape")



def compute_field(V, F, eps=DEFAULT_EPS, mode=DEFAULT_MODE, alignment=DEFAULT_ALIGNMENT,
                  curvature_method=DEFAULT_CURVATURE_METHOD, progress=None):
    """conjugate_field(V, F, ...) in two reported stages, "curvature" and "field" (the
    helper's smoothing and conjugate stages run as one call). Raises Cancelled when the
    progress was cancelled, InvalidMeshError or ValueError for bad input."""
    progress = as_progress(progress)
    V, F = as_triangle_mesh(V, F)
    progress.stage("curvature")
    k = estimate_curvature(V, F, method=curvature_method)
    progress.stage("field")
    return conjugate_field(V, F, eps=eps, mode=mode, alignment=alignment, curvature=k)


def field_shape(V, F, field, max_segment_faces=DEFAULT_MAX_SEGMENT_FACES, seed=0):
    """(compound, segment_count): the u segments, the v segments and the singularity
    spheres of `field`, drawn as field_display.add_field_objects draws them."""
    import FreeCAD
    import Part

    corners = V[F]
    centres = corners.mean(axis=1)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    segment_length = 0.7 * float(np.linalg.norm(corners - np.roll(corners, 1, axis=1),
                                                axis=2).mean())
    marker_radius = 0.008 * float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    m = len(F)
    shown = np.arange(m)
    if m > max_segment_faces:
        shown = np.sort(np.random.default_rng(seed).choice(m, max_segment_faces,
                                                          replace=False))
    offset = 0.1 * segment_length * normals[shown]
    parts = []
    for directions in (field.u, field.v):
        parts.extend(_line_compound(centres[shown], np.asarray(directions)[shown],
                                    0.5 * segment_length, offset).Edges)
    for v in np.asarray(field.singular_vertices).tolist():
        parts.append(Part.makeSphere(marker_radius, FreeCAD.Vector(*V[v])))
    return Part.makeCompound(parts), len(shown)


class FieldFeature(RecomputedFeature):
    """Proxy of the Field object (a Part::FeaturePython); see the module docstring."""

    Type = FIELD_TYPE
    status_property = "Summary"
    kept = "the previous field"

    @staticmethod
    def add_properties(obj):
        add_property(obj, "App::PropertyLink", "Source", "Field",
                     "The triangle mesh the field is on")
        add_property(obj, "App::PropertyFloat", "Eps", "Field",
                     "Largest max|k| / min|k| of a free face (>= 1; 1 makes every face fixed)",
                     value=DEFAULT_EPS)
        add_property(obj, "App::PropertyEnumeration", "Mode", "Field",
                     "conjugate: stretched crosses on free faces; principal: the smoothed "
                     "principal crosses everywhere", value=list(MODES), default=DEFAULT_MODE)
        add_property(obj, "App::PropertyFloat", "Alignment", "Field",
                     "Smoothing strength: pull of the field towards the principal directions "
                     "(>= 0; smaller is smoother)", value=DEFAULT_ALIGNMENT)
        add_property(obj, "App::PropertyEnumeration", "CurvatureMethod", "Field",
                     "Per-face curvature estimator", value=list(CURVATURE_METHODS),
                     default=DEFAULT_CURVATURE_METHOD)
        add_property(obj, "App::PropertyInteger", "MaxSegmentFaces", "Field",
                     "Above this many faces the segments show an even random sample",
                     value=DEFAULT_MAX_SEGMENT_FACES)
        add_property(obj, "App::PropertyIntegerList", "FreeFaces", "Result",
                     "1 per free face, 0 per fixed face", RESULT)
        add_property(obj, "App::PropertyFloat", "FreeShare", "Result", "Share of free faces",
                     RESULT)
        add_property(obj, "App::PropertyInteger", "SegmentCount", "Result",
                     "Number of u segments (and of v segments) in the shape", RESULT)
        add_property(obj, "App::PropertyFloatList", "SingularIndices", "Result",
                     "Index of each singularity sphere of the shape, in order", RESULT)
        add_property(obj, "App::PropertyInteger", "SingularityCount", "Result",
                     "Number of singularities", RESULT)
        add_property(obj, "App::PropertyString", "Summary", "Result",
                     "What the last recompute found", RESULT)

    def update(self, obj, progress):
        update_field(obj, progress)


def update_field(obj, progress=None):
    """Recompute the field of the Field object `obj` from its inputs and store its shape and
    outputs; returns the ConjugateField. Raises SSPQError (Cancelled among them) or
    ValueError, leaving obj as it was."""
    progress = as_progress(progress)
    source = obj.Source
    if source is None:
        raise SSPQError("no source mesh: set the Source property to a mesh object")
    with progress.run(FIELD_STAGES):
        V, F = mesh_to_arrays(source)
        field = compute_field(V, F, eps=float(obj.Eps), mode=str(obj.Mode),
                              alignment=float(obj.Alignment),
                              curvature_method=str(obj.CurvatureMethod), progress=progress)
        progress.stage("shape")
        shape, segments = field_shape(V, F, field, max_segment_faces=max(1, obj.MaxSegmentFaces))
        progress.check()
    obj.Shape = shape
    obj.SegmentCount = segments
    obj.FreeFaces = [int(b) for b in np.asarray(field.free).tolist()]
    obj.FreeShare = float(np.mean(field.free))
    obj.SingularIndices = [float(i) for i in np.asarray(field.singular_indices).tolist()]
    obj.SingularityCount = int(len(field.singular_vertices))
    obj.Summary = summary_line(source.Label, field)
    return field


def summary_line(label, field):
    """One line for the Report view: faces, free share, singularities, errors."""
    measures = field.measures
    return (f"{label}: {measures['faces']} faces, {100 * measures['free_share']:.1f}% free "
            f"(eps {field.eps:.3g}, {field.mode}), {field.singularity_count} singularities "
            f"({field.raw_singularity_count} before smoothing), conjugacy error mean "
            f"{measures['conjugacy_error_mean']:.2g}, alignment of fixed faces "
            f"{measures['alignment_error_fixed_mean_deg']:.2g} deg mean, "
            f"{field.timings['total']:.2f} s")


class FieldFacesFeature(StatelessProxy):
    """Proxy of FieldFaces (a Mesh::FeaturePython): the Field's source mesh, coloured by its
    free/fixed faces."""

    Type = FIELD_FACES_TYPE

    def __init__(self, obj):
        obj.Proxy = self
        add_property(obj, "App::PropertyLink", "Field", "Field",
                     "The Field object whose faces these are")

    def execute(self, obj):
        import FreeCAD

        field = obj.Field
        source = getattr(field, "Source", None)
        if source is None:
            return
        mesh = source.Mesh.copy()
        mesh.Placement = source.Placement
        obj.Mesh = mesh
        free = np.asarray(field.FreeFaces, dtype=bool)
        if len(free) != mesh.CountFacets:
            FreeCAD.Console.PrintWarning(
                f"{obj.Label}: the field has {len(free)} faces, the mesh "
                f"{mesh.CountFacets}: recompute {field.Label}\n")
            return
        set_face_colors(obj, np.where(free[:, None], FREE_COLOR, FIXED_COLOR))


def is_field(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == FIELD_TYPE


def faces_of(field_obj):
    """The FieldFaces objects of the Field object `field_obj`."""
    return [o for o in field_obj.InList
            if getattr(getattr(o, "Proxy", None), "Type", None) == FIELD_FACES_TYPE]


def make_field(doc, mesh_obj, eps=DEFAULT_EPS, mode=DEFAULT_MODE, alignment=DEFAULT_ALIGNMENT,
               curvature_method=DEFAULT_CURVATURE_METHOD, name="Field", progress=None):
    """Add the field of the Mesh::Feature `mesh_obj` to `doc` as a Field object and its
    FieldFaces (see the module docstring), compute it and recompute the document. Returns
    the Field object. Raises SSPQError (Cancelled when `progress` was cancelled) or
    ValueError for bad parameters, after removing what it added; the caller opens and
    commits the undo transaction."""
    if mode not in MODES:
        raise ValueError(f"unknown field mode {mode!r}: use one of {', '.join(MODES)}")
    if curvature_method not in CURVATURE_METHODS:
        raise ValueError(f"unknown curvature method {curvature_method!r}: use one of "
                         f"{', '.join(CURVATURE_METHODS)}")
    if not (hasattr(mesh_obj, "isDerivedFrom") and mesh_obj.isDerivedFrom("Mesh::Feature")):
        raise SSPQError(f"the field needs a mesh object, got "
                        f"{getattr(mesh_obj, 'TypeId', type(mesh_obj).__name__)}")
    obj = doc.addObject("Part::FeaturePython", name)
    FieldFeature(obj)
    faces = doc.addObject("Mesh::FeaturePython", name + "Faces")
    FieldFacesFeature(faces)
    try:
        obj.Label = f"{mesh_obj.Label} field"
        faces.Label = f"{mesh_obj.Label} field: free/fixed faces"
        obj.Source = mesh_obj
        obj.Eps = float(eps)
        obj.Mode = mode
        obj.Alignment = float(alignment)
        obj.CurvatureMethod = curvature_method
        faces.Field = obj
        view_providers.attach(obj, FIELD_TYPE)
        view_providers.attach(faces, FIELD_FACES_TYPE)
        update_field(obj, progress)
        obj.purgeTouched()   # computed: the recompute below only builds FieldFaces
        doc.recompute()
    except BaseException:
        doc.removeObject(faces.Name)
        doc.removeObject(obj.Name)
        raise
    return obj
