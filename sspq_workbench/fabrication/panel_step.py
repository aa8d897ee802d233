"""The panels' STEP file, written from their boundaries (panel_solids.panel_boundaries): one
named product per panel, no FreeCAD needed.

    write_panels_step("panels.step", planes, cuts, names)   # product i: panel i, names[i]

The file is what FreeCAD's Import.export writes for one Part::Feature per panel (panel_export.
export_step; OCCT's STEPCAFControl writer, AP214), in the same structure: a root product
ASSEMBLY_NAME whose shape holds one placement per panel; per panel a product named after it,
an ADVANCED_BREP_SHAPE_REPRESENTATION of one MANIFOLD_SOLID_BREP (a CLOSED_SHELL of planar
ADVANCED_FACEs bounded by LINE edges, every edge and vertex shared by its faces, no pcurves),
and the NEXT_ASSEMBLY_USAGE_OCCURRENCE that places it in the root at the identity. Lengths in
mm, coordinates written to the last bit (repr). Writing it directly takes a tenth of OCCT's
time: the writer's transfer to STEP entities and its model, not the file, took nearly all of
it (docs/benchmarks/convert.md, "Fifth round").
"""

import os
import time

import numpy as np

from .panel_export import ASSEMBLY_NAME
from .panel_solids import TOLERANCE, check_thickness, panel_boundaries

_CONTEXT = ("( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{u})) "
            "GLOBAL_UNIT_ASSIGNED_CONTEXT((#{l},#{a},#{s})) REPRESENTATION_CONTEXT("
            "'Context #1','3D Context with UNIT and UNCERTAINTY') )")


def write_panels_step(path, planes, cuts, names):
    """Write the panel solids of PanelPlanes `planes` and PanelCuts `cuts` (thickness > 0) to
    the STEP file `path`, panel i as the product names[i]."""
    check_thickness(cuts.thickness)
    if len(cuts.bottom) != len(names):
        raise ValueError(f"{len(cuts.bottom)} panels but {len(names)} names")
    with open(path, "w", encoding="ascii", newline="\n") as stream:
        stream.write(panels_step(planes, cuts, names, os.path.basename(str(path))))


def panels_step(planes, cuts, names, file_name="panels.step"):
    """The text of write_panels_step's file (str)."""
    m = len(names)
    lines = ["ISO-10303-21;", "HEADER;", "FILE_DESCRIPTION(('SSPQ glass panels'),'2;1');",
             f"FILE_NAME({_string(file_name)},'{time.strftime('%Y-%m-%dT%H:%M:%S')}',"
             "(''),(''),'SSPQ','SSPQ','');",
             "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));", "ENDSEC;",
             "DATA;"]
    ids = _Numbering(21)
    # 1-20: the contexts, the root product and its shape (10: one placement per panel, 11 the
    # identity), the units and the uncertainty.
    placement = ids.take(m)
    lines += [
        "#1 = APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',"
        "2000,#2);",
        "#2 = APPLICATION_CONTEXT('core data for automotive mechanical design processes');",
        "#3 = SHAPE_DEFINITION_REPRESENTATION(#4,#10);",
        "#4 = PRODUCT_DEFINITION_SHAPE('','',#5);",
        "#5 = PRODUCT_DEFINITION('design','',#6,#9);",
        "#6 = PRODUCT_DEFINITION_FORMATION('','',#7);",
        f"#7 = PRODUCT({_string(ASSEMBLY_NAME)},{_string(ASSEMBLY_NAME)},'',(#8));",
        "#8 = PRODUCT_CONTEXT('',#2,'mechanical');",
        "#9 = PRODUCT_DEFINITION_CONTEXT('part definition',#2,'design');",
        f"#10 = SHAPE_REPRESENTATION('',({_refs(np.r_[11, placement])}),#15);",
        "#11 = AXIS2_PLACEMENT_3D('',#12,#13,#14);",
        "#12 = CARTESIAN_POINT('',(0.,0.,0.));",
        "#13 = DIRECTION('',(0.,0.,1.));",
        "#14 = DIRECTION('',(1.,0.,0.));",
        "#15 = " + _CONTEXT.format(u=19, l=16, a=17, s=18) + ";",
        "#16 = ( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) );",
        "#17 = ( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) );",
        "#18 = ( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() );",
        f"#19 = UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({_reals([TOLERANCE])[0]}),#16,"
        "'distance_accuracy_value','confusion accuracy');",
        "#20 = PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#7));"]
    lines += [f"#{p} = AXIS2_PLACEMENT_3D('',#12,#13,#14);" for p in placement.tolist()]
    if m:
        lines += _solids(panel_boundaries(planes, cuts), m, ids, names, placement)
    lines += ["ENDSEC;", "END-ISO-10303-21;", ""]
    return "\n".join(lines)


def _solids(b, m, ids, names, placement):
    """The entities of the m panels' solids and products (list of str)."""
    n = len(b.low)
    lines = []

    def entities(kind, numbers, arguments):
        lines.extend(f"#{i} = {kind}({a});" for i, a in zip(numbers.tolist(), arguments))

    point = ids.take(2 * n)                   # low corners, then high ones
    entities("CARTESIAN_POINT", point, [f"'',{p}" for p in _triples(np.r_[b.low, b.high])])
    vertex = ids.take(2 * n)
    entities("VERTEX_POINT", vertex, [f"'',#{p}" for p in point.tolist()])
    corner = np.arange(n)
    # Curve i (panel_boundaries): from vertex tail[i] to head[i].
    tail = np.r_[corner, n + corner, corner]
    head = np.r_[b.nxt, n + b.nxt, n + corner]
    direction, vector, line, edge = (ids.take(3 * n) for _ in range(4))
    entities("DIRECTION", direction,
             [f"'',{d}" for d in _triples((b.end - b.start) / b.length[:, None])])
    entities("VECTOR", vector, [f"'',#{d},1." for d in direction.tolist()])
    entities("LINE", line, [f"'',#{p},#{v}" for p, v in zip(point[tail].tolist(),
                                                            vector.tolist())])
    entities("EDGE_CURVE", edge, [f"'',#{s},#{e},#{c},.T." for s, e, c in zip(
        vertex[tail].tolist(), vertex[head].tolist(), line.tolist())])
    # Surface j (panel_boundaries): a plane through origin_point[j].
    s = 2 * m + n
    origin_point = np.r_[point[b.first[:-1]], point[n + b.first[:-1]], point[:n]]
    normal, reference, frame, plane = (ids.take(s) for _ in range(4))
    entities("DIRECTION", normal, [f"'',{d}" for d in _triples(b.axis)])
    entities("DIRECTION", reference, [f"'',{d}" for d in _triples(b.x_axis)])
    entities("AXIS2_PLACEMENT_3D", frame, [f"'',#{o},#{z},#{x}" for o, z, x in zip(
        origin_point.tolist(), normal.tolist(), reference.tolist())])
    entities("PLANE", plane, [f"'',#{a}" for a in frame.tolist()])
    # Loops: a bottom runs along its outline (reversed in its face, whose normal is -n), a top
    # the same way, the side on edge c low[c] -> low[nxt c] -> high[nxt c] -> high[c]
    # (panel_solids.panels_brep: every edge runs one way in one face, the other in the other).
    e_low, e_high, e_up = edge[:n], edge[n:2 * n], edge[2 * n:]
    side_edges = np.stack([e_low, e_up[b.nxt], e_high, e_up], axis=1).ravel()
    side_sense = np.tile([".T.", ".T.", ".F.", ".F."], n)
    oriented = ids.take(6 * n)
    entities("ORIENTED_EDGE", oriented,
             [f"'',*,*,#{e},.T." for e in np.r_[e_low, e_high].tolist()] +
             [f"'',*,*,#{e},{t}" for e, t in zip(side_edges.tolist(), side_sense.tolist())])
    refs = [f"#{o}" for o in oriented.tolist()]
    loop_items = [",".join(refs[p:q]) for p, q in zip(b.first[:-1], b.first[1:])]
    loop_items += [",".join(refs[n + p:n + q]) for p, q in zip(b.first[:-1], b.first[1:])]
    loop_items += [",".join(refs[2 * n + 4 * c:2 * n + 4 * c + 4]) for c in range(n)]
    loop, bound, face = (ids.take(s) for _ in range(3))
    entities("EDGE_LOOP", loop, [f"'',({items})" for items in loop_items])
    sense = [".F."] * m + [".T."] * (m + n)
    entities("FACE_BOUND", bound, [f"'',#{w},{t}" for w, t in zip(loop.tolist(), sense)])
    entities("ADVANCED_FACE", face, [f"'',(#{w}),#{p},.T." for w, p in zip(
        bound.tolist(), plane.tolist())])
    shell_faces = [np.r_[face[f], face[m + f], face[2 * m + p:2 * m + q]]
                   for f, (p, q) in enumerate(zip(b.first[:-1], b.first[1:]))]
    shell, solid, representation = (ids.take(m) for _ in range(3))
    entities("CLOSED_SHELL", shell, [f"'',({_refs(faces)})" for faces in shell_faces])
    entities("MANIFOLD_SOLID_BREP", solid, [f"'',#{c}" for c in shell.tolist()])
    entities("ADVANCED_BREP_SHAPE_REPRESENTATION", representation,
             [f"'',(#11,#{r}),#15" for r in solid.tolist()])
    # Per panel: its product, and its occurrence in the root product at placement[f].
    for f, name in enumerate(names):
        i = ids.take(11)
        label = _string(name)
        lines += [
            f"#{i[0]} = SHAPE_DEFINITION_REPRESENTATION(#{i[1]},#{representation[f]});",
            f"#{i[1]} = PRODUCT_DEFINITION_SHAPE('','',#{i[2]});",
            f"#{i[2]} = PRODUCT_DEFINITION('design','',#{i[3]},#9);",
            f"#{i[3]} = PRODUCT_DEFINITION_FORMATION('','',#{i[4]});",
            f"#{i[4]} = PRODUCT({label},{label},'',(#8));",
            f"#{i[5]} = PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{i[4]}));",
            f"#{i[6]} = CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#{i[7]},#{i[9]});",
            f"#{i[7]} = ( REPRESENTATION_RELATIONSHIP('','',#{representation[f]},#10) "
            f"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#{i[8]}) "
            "SHAPE_REPRESENTATION_RELATIONSHIP() );",
            f"#{i[8]} = ITEM_DEFINED_TRANSFORMATION('','',#11,#{placement[f]});",
            f"#{i[9]} = PRODUCT_DEFINITION_SHAPE('Placement','Placement of an item',"
            f"#{i[10]});",
            f"#{i[10]} = NEXT_ASSEMBLY_USAGE_OCCURRENCE('{f + 1}',{label},'',#5,#{i[2]},$);"]
    return lines


class _Numbering:
    """Entity numbers handed out in blocks, in the order the entities are written."""

    def __init__(self, start):
        self.next = start

    def take(self, count):
        numbers = np.arange(self.next, self.next + count)
        self.next += count
        return numbers


def _refs(numbers):
    return ",".join(f"#{i}" for i in np.asarray(numbers).tolist())


def _reals(values):
    """STEP REAL literals of the floats `values`, to the last bit (repr: shortest round trip;
    STEP needs the decimal point and a capital E)."""
    out = []
    for text in map(repr, np.asarray(values, float).ravel().tolist()):
        text = text.upper()
        if "." not in text:
            text = text.replace("E", ".E") if "E" in text else text + "."
        out.append(text)
    return out


def _triples(points):
    """"(x,y,z)" per row of the (k, 3) `points`."""
    r = _reals(points)
    return [f"({r[i]},{r[i + 1]},{r[i + 2]})" for i in range(0, len(r), 3)]


def _string(text):
    """A STEP string literal of `text`: quotes and backslashes doubled, other than printable
    ASCII as ISO 10303-21's \\X2\\ hex (UTF-16 code units)."""
    out = []
    for ch in str(text):
        if ch == "'":
            out.append("''")
        elif ch == "\\":
            out.append("\\\\")
        elif " " <= ch <= "~":
            out.append(ch)
        else:
            units = ch.encode("utf-16-be")
            out.append("\\X2\\" + units.hex().upper() + "\\X0\\")
    return "'" + "".join(out) + "'"
