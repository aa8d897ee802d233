"""Per joint (mesh edge) and per node (mesh vertex) the numbers a glazier cuts and sets the
glass by, from the panels' cuts (panel_geometry.panel_cuts). Numpy only.

    joints, nodes = joint_table(mesh, cuts, gap)
    joints.records(), nodes.records()           # lists of dicts, the columns below
    write_table_csv("joints.csv", joints.records(), JOINT_COLUMNS)

Joints, one per mesh edge, in the order of their first corner in the mesh: id, the panels
on each side (panel_a: the face of that corner; panel_b empty on the boundary), the mesh vertices, length (mm, of the mesh edge), bevel_a_deg and bevel_b_deg
(each cut face's angle to its panel's normal), dihedral_deg (the angle between the two
panels on the side their normals point away from; 180 coplanar; empty on the boundary) and
gap_mm (the joint's width; on the boundary the inset of the edge).

Nodes, one per mesh vertex that a panel uses: id (vertex index), panels (how many meet
there), boundary (on a boundary edge), torsion_deg: the node axis is the mean of the
normals of the panels that meet at the node; each joint's cut plane contains its edge, and
the joint is free of torsion at the node when that plane contains the axis too; torsion is
the largest angle between the axis and the cut plane of a joint at the node (0 at the nodes
of a conical mesh, whose joints' planes meet in one line, the node axis; see Pottmann et
al., "Geometry of multi-layer freeform structures for architecture", 2007);
clipped_corners: how many panel corners at the node are clipped so that panels across the
node do not overlap (node cuts, panel_geometry) and largest_clip_mm the deepest of those
clips (from the node along the corner's bisector; 0 where none).
"""

import csv
from dataclasses import dataclass

import numpy as np

from .panel_geometry import panel_names

JOINT_COLUMNS = ("id", "panel_a", "panel_b", "vertex_a", "vertex_b", "length_mm",
                 "bevel_a_deg", "bevel_b_deg", "dihedral_deg", "gap_mm")
NODE_COLUMNS = ("id", "panels", "boundary", "torsion_deg", "clipped_corners", "largest_clip_mm")


@dataclass(frozen=True)
class JointTable:
    """Columns of JOINT_COLUMNS as arrays (panel_b, bevel_b_deg and dihedral_deg -1 / nan on
    the boundary); names: the panel names."""

    panel_a: np.ndarray
    panel_b: np.ndarray
    vertex_a: np.ndarray
    vertex_b: np.ndarray
    length_mm: np.ndarray
    bevel_a_deg: np.ndarray
    bevel_b_deg: np.ndarray
    dihedral_deg: np.ndarray
    gap_mm: float
    names: list

    def records(self):
        return [{"id": e, "panel_a": self.names[self.panel_a[e]],
                 "panel_b": self.names[self.panel_b[e]] if self.panel_b[e] >= 0 else "",
                 "vertex_a": int(self.vertex_a[e]), "vertex_b": int(self.vertex_b[e]),
                 "length_mm": float(self.length_mm[e]),
                 "bevel_a_deg": float(self.bevel_a_deg[e]),
                 "bevel_b_deg": _or_none(self.bevel_b_deg[e]),
                 "dihedral_deg": _or_none(self.dihedral_deg[e]), "gap_mm": float(self.gap_mm)}
                for e in range(len(self.panel_a))]

    def bevels(self):
        """Every cut face's bevel (deg): both sides of the joints, the boundary edges once."""
        return np.r_[self.bevel_a_deg, self.bevel_b_deg[self.panel_b >= 0]]


@dataclass(frozen=True)
class NodeTable:
    """Columns of NODE_COLUMNS as arrays."""

    ids: np.ndarray
    panels: np.ndarray
    boundary: np.ndarray
    torsion_deg: np.ndarray
    clipped_corners: np.ndarray
    largest_clip_mm: np.ndarray

    def records(self):
        return [{"id": int(v), "panels": int(k), "boundary": bool(b), "torsion_deg": float(t),
                 "clipped_corners": int(c), "largest_clip_mm": float(d)}
                for v, k, b, t, c, d in zip(self.ids, self.panels, self.boundary,
                                            self.torsion_deg, self.clipped_corners,
                                            self.largest_clip_mm)]


def _or_none(x):
    return None if not np.isfinite(x) else float(x)


def joint_table(mesh, cuts, planes, gap):
    """(JointTable, NodeTable) of the PolygonMesh `mesh` with PanelPlanes `planes`, its
    PanelCuts `cuts` and joint gap (mm)."""
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    end = mesh.index[mesh._next_corner()]
    twin = cuts.twin
    inner = twin >= 0
    corner = np.arange(len(twin))
    leads = np.flatnonzero(~inner | (corner < twin))  # one corner per edge
    paired = inner[leads]
    across = np.where(paired, twin[leads], 0)
    joints = JointTable(
        panel_a=face[leads], panel_b=np.where(paired, face[across], -1),
        vertex_a=mesh.index[leads], vertex_b=end[leads], length_mm=cuts.length[leads],
        bevel_a_deg=cuts.bevel_deg[leads],
        bevel_b_deg=np.where(paired, cuts.bevel_deg[across], np.nan),
        dihedral_deg=np.where(paired, cuts.dihedral_deg[leads], np.nan), gap_mm=float(gap),
        names=panel_names(mesh.face_count))

    used = np.unique(mesh.index)
    panels = np.bincount(mesh.index, minlength=len(mesh.V))
    axis = np.zeros((len(mesh.V), 3))
    np.add.at(axis, mesh.index, planes.normal[face])
    axis[used] /= np.linalg.norm(axis[used], axis=1)[:, None]
    # each joint's cut plane at both of its ends
    ends = np.r_[joints.vertex_a, joints.vertex_b]
    m = np.r_[cuts.cut_normal[leads], cuts.cut_normal[leads]]
    interior = np.r_[paired, paired]
    angle = np.degrees(np.arcsin(np.clip(np.abs(np.einsum("ij,ij->i", m, axis[ends])), 0, 1)))
    torsion = np.zeros(len(mesh.V))
    np.maximum.at(torsion, ends[interior], angle[interior])
    boundary = np.zeros(len(mesh.V), dtype=bool)
    boundary[ends[~interior]] = True
    clipped = np.isfinite(cuts.clip_depth)
    clips = np.bincount(mesh.index[clipped], minlength=len(mesh.V))
    deepest = np.zeros(len(mesh.V))
    np.maximum.at(deepest, mesh.index[clipped], cuts.clip_depth[clipped])
    nodes = NodeTable(used, panels[used], boundary[used], torsion[used], clips[used],
                      deepest[used])
    return joints, nodes


def corner_clip_summary(cuts, names, mesh):
    """Per clipped panel (PanelCuts `cuts` of the PolygonMesh `mesh`, panel names `names`):
    {name: {"corners": clipped corners, "largest_mm": the deepest clip}} (JSON-safe)."""
    clipped = np.isfinite(cuts.clip_depth)
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())[clipped]
    depth = cuts.clip_depth[clipped]
    return {names[f]: {"corners": int(np.count_nonzero(face == f)),
                       "largest_mm": float(depth[face == f].max())}
            for f in np.unique(face).tolist()}


def write_table_csv(path, records, columns):
    """One row per record, the given columns; floats with 9 significant digits, None empty."""
    with open(path, "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=columns)
        writer.writeheader()
        for record in records:
            writer.writerow({k: ("" if v is None else f"{v:.9g}" if isinstance(v, float) else v)
                             for k, v in record.items()})


BEVEL_HISTOGRAM_BINS = 12


def joint_summary(joints, nodes):
    """The joints' and nodes' figures for report.json (JSON-safe): counts, the ranges of
    length, bevel, dihedral angle and node torsion, the clipped corners (how many, the
    deepest clip in mm), and a histogram of the bevels (edges in
    degrees, BEVEL_HISTOGRAM_BINS bins from 0 to the largest bevel)."""
    bevels = joints.bevels()
    inner = joints.panel_b >= 0
    top = max(float(bevels.max()), 1e-9) if bevels.size else 1.0
    counts, edges = np.histogram(bevels, bins=BEVEL_HISTOGRAM_BINS, range=(0.0, top))

    def span(x):
        return [float(x.min()), float(x.max())] if x.size else None

    return {"joints": int(np.count_nonzero(inner)),
            "boundary_edges": int(np.count_nonzero(~inner)),
            "gap_mm": float(joints.gap_mm),
            "length_mm": span(joints.length_mm),
            "bevel_deg": span(bevels),
            "dihedral_deg": span(joints.dihedral_deg[inner]),
            "max_node_torsion_deg": float(nodes.torsion_deg.max()) if nodes.ids.size else 0.0,
            "max_panels_at_a_node": int(nodes.panels.max()) if nodes.ids.size else 0,
            "clipped_corners": int(nodes.clipped_corners.sum()),
            "largest_clip_mm": float(nodes.largest_clip_mm.max()) if nodes.ids.size else 0.0,
            "bevel_histogram": {"edges_deg": edges.tolist(), "counts": counts.tolist()}}
