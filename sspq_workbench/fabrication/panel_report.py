"""Per-panel records and the summary of a glass panelling, and the report files (CSV, JSON,
self-contained HTML). Numpy and matplotlib only; FreeCAD's spreadsheet and colours are in
panels.py.

    table = panel_table(before, after, planes, outlines, vertex_distance, tolerance, thickness)
    summary = fabrication_summary(table, before, after, vertex_distance, planarization, ...)
    write_report_csv("report.csv", table)
    write_report_json("report.json", summary, table)
    write_report_html("report.html", summary, table, after)

Per panel (PanelTable): id (face index in the PQ mesh) and name (panel_geometry.panel_names),
corner count, glass area (m^2, of the outline as cut, so after the joint gap), longest
diagonal (mm: the largest distance between two corners that are not neighbours; a triangle's
longest edge), planarity deviation before and after planarisation (mm: the largest distance
of a corner from the panel's least-squares plane) and as a ratio to the longest diagonal,
distance to the reference surface (mm: the largest over the panel's corners), and whether the
deviation after is within the tolerance.

Summary: counts, the largest deviations, the largest distance of a boundary vertex (one
that started on the input's boundary) from that boundary (mm), gamma (paper Eq. 9: mean over the quads of
V / A^(3/2), V the volume of the tetrahedron of the four corners, A the quad's area) and phi
(Eq. 8, radians, over the regular vertices: interior vertices of valence 4, where each edge
is continued by the edge two steps further round the vertex), before and after; the
vertices' distance to the reference surface (max_distance_mm, mean_distance_mm) and to the
input's facets (max_facet_distance_mm, mean_facet_distance_mm) and how far they moved (mm);
the panels split into
triangles because no planar panel could keep its corners within split_distance_mm of the
surface, or within the tolerance at all (split_panels: the name of each split panel -> the
names of its triangles, the first keeping the panel's name; split_reasons: why, "distance",
"stalled", "folding" or "crossing"; planarize); the panels that came within the tolerance
and end less flat than they came by more than a tenth of it, with why ("boundary" or
"closeness": less_flat_panels; planarize); glass area (m^2)
and mass (kg, area x thickness x density); a histogram of the deviations after, in tenths
of the tolerance with one bin for everything above it.
"""

import base64
import csv
import html
import io
from dataclasses import dataclass

import numpy as np

from ..json_output import write_json
from .panel_geometry import edge_lengths, panel_names, polygon_area
from .planarize import STOP_REASONS

GLASS_DENSITY = 2500.0  # kg/m^3, soda-lime float glass
# Colours by deviation: green (0) through yellow to red (the tolerance); above it, magenta.
DEVIATION_COLORMAP = "RdYlGn_r"
ABOVE_TOLERANCE_COLOR = (1.0, 0.0, 1.0)
HISTOGRAM_BINS = 10  # between 0 and the tolerance

CSV_COLUMNS = ("id", "name", "corners", "area_m2", "longest_diagonal_mm",
               "deviation_before_mm", "deviation_after_mm", "deviation_ratio_before",
               "deviation_ratio_after", "distance_mm", "within_tolerance")


@dataclass(frozen=True)
class PanelTable:
    """One entry per panel (arrays of length m); see the module docstring."""

    ids: np.ndarray
    names: list
    corners: np.ndarray
    area_m2: np.ndarray
    longest_diagonal_mm: np.ndarray
    deviation_before_mm: np.ndarray
    deviation_after_mm: np.ndarray
    distance_mm: np.ndarray
    within_tolerance: np.ndarray

    @property
    def deviation_ratio_before(self):
        return self.deviation_before_mm / self.longest_diagonal_mm

    @property
    def deviation_ratio_after(self):
        return self.deviation_after_mm / self.longest_diagonal_mm

    def records(self):
        """The panels as a list of dicts with the keys CSV_COLUMNS (plain Python numbers)."""
        columns = {name: getattr(self, _ATTRIBUTE.get(name, name)) for name in CSV_COLUMNS}
        return [{name: _plain(columns[name][f]) for name in CSV_COLUMNS}
                for f in range(len(self.ids))]


_ATTRIBUTE = {"id": "ids", "name": "names"}


def _plain(value):
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value)
    return value


def longest_diagonals(mesh):
    """(m,) largest distance between two non-neighbouring corners of each face (a
    triangle's longest edge), in the mesh's unit."""
    out = np.empty(mesh.face_count)
    for f, (a, b) in enumerate(zip(mesh.start[:-1], mesh.start[1:])):
        P = mesh.V[mesh.index[a:b]]
        k = len(P)
        if k == 3:
            out[f] = edge_lengths(P).max()
            continue
        d = np.linalg.norm(P[:, None] - P[None], axis=2)
        i, j = np.triu_indices(k, 2)
        keep = (j - i) != k - 1  # corners 0 and k - 1 are neighbours
        out[f] = d[i[keep], j[keep]].max()
    return out


def panel_table(before, after, planes, outlines, vertex_distance, tolerance):
    """The PanelTable of a panelling: before and after planarisation (PolygonMeshes with the
    same faces, mm), the PanelPlanes of `after`, the glass outlines (panel_outlines, mm),
    the distance of each vertex of `after` to the input surface (mm), the tolerance (mm)."""
    from .._native import helper
    _, _, deviation_before = helper.polygon_planes(before.V, before.start, before.index)
    m = after.face_count
    corner_distance = vertex_distance[after.index]
    distance = np.maximum.reduceat(corner_distance, after.start[:-1])
    return PanelTable(
        ids=np.arange(m), names=panel_names(m), corners=after.corner_counts(),
        area_m2=np.array([polygon_area(o) for o in outlines]) * 1e-6,
        longest_diagonal_mm=longest_diagonals(after),
        deviation_before_mm=deviation_before, deviation_after_mm=planes.deviation,
        distance_mm=distance, within_tolerance=planes.deviation <= tolerance)


def deviation_histogram(deviation, tolerance):
    """Counts of deviations in HISTOGRAM_BINS equal bins from 0 to the tolerance and one bin
    above it: (edges_mm (bins + 1,), counts (bins + 1,)); the last bin is (tolerance, inf)."""
    edges = np.linspace(0.0, tolerance, HISTOGRAM_BINS + 1)
    counts, _ = np.histogram(np.minimum(deviation, tolerance), bins=edges)
    above = int(np.count_nonzero(deviation > tolerance))
    counts[-1] -= above
    return edges, np.r_[counts, above]


def fabrication_summary(table, before, after, vertex_distance, boundary_distance,
                        facet_distance, planarization, tolerance, thickness, gap,
                        density=GLASS_DENSITY):
    """The summary of a panelling as a JSON-safe dict (see the module docstring); lengths in
    mm, areas in m^2, masses in kg, phi in radians. vertex_distance, boundary_distance,
    facet_distance: per vertex of `after`, its distance to the reference surface, to the
    reference's boundary and to the input's facets."""
    from .._native import helper
    measures_before = helper.quad_mesh_measures(before.V, before.start, before.index)
    measures_after = helper.quad_mesh_measures(after.V, after.start, after.index)
    edges, counts = deviation_histogram(table.deviation_after_mm, tolerance)
    area = float(table.area_m2.sum())
    moved = np.linalg.norm(after.V - before.V, axis=1)
    held = planarization.held_boundary

    def finite(x):
        return None if not np.isfinite(x) else float(x)

    return {
        "panels": int(after.face_count),
        "within_tolerance": int(np.count_nonzero(table.within_tolerance)),
        "tolerance_mm": float(tolerance),
        "max_deviation_mm": float(table.deviation_after_mm.max()),
        "max_deviation_before_mm": float(table.deviation_before_mm.max()),
        "max_deviation_ratio": float(table.deviation_ratio_after.max()),
        "gamma": finite(measures_after["gamma"]),
        "gamma_before": finite(measures_before["gamma"]),
        "phi": finite(measures_after["phi"]),
        "phi_before": finite(measures_before["phi"]),
        "quads": int(measures_after["quad_count"]),
        "regular_vertices": int(measures_after["regular_vertex_count"]),
        "max_distance_mm": float(vertex_distance.max()),
        "mean_distance_mm": float(vertex_distance.mean()),
        "max_facet_distance_mm": float(facet_distance.max()),
        "mean_facet_distance_mm": float(facet_distance.mean()),
        "split_distance_mm": float(planarization.split_distance_mm),
        "split_panels": {table.names[f]: [table.names[g] for g in
                                          np.flatnonzero(planarization.split_from == f)]
                         for f in planarization.split_faces},
        "split_reasons": {table.names[f]: planarization.split_reasons[int(f)]
                          for f in planarization.split_faces},
        "less_flat_panels": {table.names[f]: reason
                             for f, reason in sorted(planarization.less_flat.items())},
        "boundary_vertices": int(np.count_nonzero(held)),
        "max_boundary_distance_mm": float(boundary_distance[held].max()) if held.any() else 0.0,
        "max_displacement_mm": float(moved.max()),
        "mean_displacement_mm": float(moved.mean()),
        "glass_area_m2": area,
        "glass_mass_kg": area * thickness * 1e-3 * density,
        "thickness_mm": float(thickness),
        "gap_mm": float(gap),
        "density_kg_m3": float(density),
        "histogram": {"edges_mm": edges.tolist(), "counts": counts.tolist(),
                      "note": "deviation after planarisation; the last bin is above the "
                              "tolerance"},
        "planarization": {
            "iterations": int(planarization.iterations),
            "stop_reason": planarization.stop_reason,
            "max_deviation_mm": planarization.max_deviation_mm.tolist(),
            "mean_distance_mm": planarization.mean_distance_mm.tolist(),
            "planarity_weight": planarization.planarity_weight.tolist(),
        },
    }


def deviation_colors(deviation, tolerance):
    """(m, 3) RGB in [0, 1] per panel: DEVIATION_COLORMAP from 0 to the tolerance,
    ABOVE_TOLERANCE_COLOR above it."""
    import matplotlib

    deviation = np.asarray(deviation, dtype=np.float64)
    rgb = matplotlib.colormaps[DEVIATION_COLORMAP](np.clip(deviation / tolerance, 0, 1))[:, :3]
    rgb[deviation > tolerance] = ABOVE_TOLERANCE_COLOR
    return rgb


def write_report_csv(path, table):
    """One row per panel, columns CSV_COLUMNS."""
    with open(path, "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        for record in table.records():
            writer.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v)
                             for k, v in record.items()})


def write_report_json(path, summary, table, joints=None, nodes=None):
    """The summary with the per-panel records under "panel_records" and, if given, the
    joint_table's records under "joint_records" and "node_records", as strict JSON (NaN and
    infinities null, with their reason: json_output)."""
    report = dict(summary, panel_records=table.records())
    if joints is not None:
        report["joint_records"] = joints.records()
    if nodes is not None:
        report["node_records"] = nodes.records()
    write_json(path, report, indent=1)


def report_figures(summary, table, mesh):
    """The report's images as PNG bytes: (plan view of the panels coloured by deviation,
    histogram of the deviations[, histogram of the bevels if the summary has "joints"])."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    tolerance = summary["tolerance_mm"]
    heat = Figure(figsize=(7, 6), dpi=110, layout="constrained")
    ax = heat.add_subplot()
    polygons = [mesh.V[mesh.index[a:b], :2] / 1000.0
                for a, b in zip(mesh.start[:-1], mesh.start[1:])]
    ax.add_collection(PolyCollection(polygons, facecolors=deviation_colors(
        table.deviation_after_mm, tolerance), edgecolors="0.3", linewidths=0.2))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("deviation per panel, plan view (magenta: above the tolerance)", fontsize=10)
    heat.colorbar(ScalarMappable(Normalize(0, tolerance), DEVIATION_COLORMAP), ax=ax,
                  label="deviation (mm)")

    hist = Figure(figsize=(7, 3.5), dpi=110, layout="constrained")
    ax = hist.add_subplot()
    edges = np.array(summary["histogram"]["edges_mm"])
    counts = summary["histogram"]["counts"]
    width = edges[1] - edges[0]
    ax.bar(edges[:-1], counts[:-1], width=width, align="edge", color="tab:green",
           edgecolor="black")
    ax.bar([edges[-1]], [counts[-1]], width=width, align="edge", color="magenta",
           edgecolor="black", label="above the tolerance")
    ax.set_xlabel("deviation from the best-fit plane (mm)")
    ax.set_ylabel("panels")
    ax.legend()
    figures = [heat, hist]
    if "joints" in summary:
        bevel = Figure(figsize=(7, 3.5), dpi=110, layout="constrained")
        ax = bevel.add_subplot()
        h = summary["joints"]["bevel_histogram"]
        edges = np.array(h["edges_deg"])
        ax.bar(edges[:-1], h["counts"], width=np.diff(edges), align="edge",
               color="tab:blue", edgecolor="black")
        ax.set_xlabel("bevel of the cut faces: angle to the panel normal (degrees)")
        ax.set_ylabel("panel edges")
        figures.append(bevel)
    images = []
    for figure in figures:
        buffer = io.BytesIO()
        FigureCanvasAgg(figure).print_png(buffer)
        images.append(buffer.getvalue())
    return tuple(images)


def write_report_html(path, summary, table, mesh):
    """A self-contained page: the summary, the heat map and histogram (embedded PNG), and
    the per-panel table."""
    heat, hist, *bevel = report_figures(summary, table, mesh)

    def image(png, alt):
        return (f'<img alt="{alt}" src="data:image/png;base64,'
                f'{base64.b64encode(png).decode("ascii")}">')

    rows = [("panels", summary["panels"]),
            ("within the tolerance", f'{summary["within_tolerance"]} '
                                     f'({100 * summary["within_tolerance"] / summary["panels"]:.1f}%)'),
            ("tolerance", f'{summary["tolerance_mm"]:g} mm'),
            ("largest deviation before / after",
             f'{summary["max_deviation_before_mm"]:.4g} / {summary["max_deviation_mm"]:.4g} mm'),
            ("gamma before / after (Eq. 9)", f'{_fmt(summary["gamma_before"])} / {_fmt(summary["gamma"])}'),
            ("phi before / after (Eq. 8, rad)", f'{_fmt(summary["phi_before"])} / {_fmt(summary["phi"])}'),
            ("distance to the reference surface, mean / max",
             f'{summary["mean_distance_mm"]:.4g} / {summary["max_distance_mm"]:.4g} mm'),
            ("distance to the input's facets, mean / max",
             f'{summary["mean_facet_distance_mm"]:.4g} / {summary["max_facet_distance_mm"]:.4g} mm'),
            ("panels split into triangles (no planar panel there within the tolerance and "
             f'{summary["split_distance_mm"]:.4g} mm of the surface)',
             ", ".join(f"{k} into {' '.join(v)} ({summary['split_reasons'][k]})"
                       for k, v in summary["split_panels"].items()) or "none"),
            ("panels less flat than they came, by more than a tenth of the tolerance",
             ", ".join(f"{k} ({reason})" for k, reason in summary["less_flat_panels"].items())
             or "none"),
            ("boundary vertices: largest distance from the input's boundary",
             f'{summary["max_boundary_distance_mm"]:.4g} mm ({summary["boundary_vertices"]} '
             'vertices)'),
            ("vertex movement, mean / max",
             f'{summary["mean_displacement_mm"]:.4g} / {summary["max_displacement_mm"]:.4g} mm'),
            ("glass", f'{summary["glass_area_m2"]:.2f} m<sup>2</sup>, '
                      f'{summary["glass_mass_kg"]:.0f} kg ({summary["thickness_mm"]:g} mm, '
                      f'{summary["density_kg_m3"]:g} kg/m<sup>3</sup>, joint gap '
                      f'{summary["gap_mm"]:g} mm)'),
            ("planarisation", f'{summary["planarization"]["iterations"]} iterations, '
                              f'{STOP_REASONS[summary["planarization"]["stop_reason"]]}')]
    if "cut_sheets" in summary:
        c = summary["cut_sheets"]
        rows.append(("cut sheets", f'{c["sheets"]} sheets of {c["sheet_size_mm"][0]:g} x '
                                   f'{c["sheet_size_mm"][1]:g} mm ({c["margin_mm"]:g} mm margins, '
                                   f'{c["kerf_mm"]:g} mm kerf), {100 * c["utilisation"]:.1f}% '
                                   "glass use"))
        rows.append(("panels larger than a sheet in every orientation (on no sheet)",
                     f'<span class="oversize">{len(c["oversize_panels"])}: '
                     f'{html.escape(" ".join(c["oversize_panels"]))}</span>'
                     if c["oversize_panels"] else "none"))
    if "joints" in summary:
        j = summary["joints"]
        rows.append(("joints", f'{j["joints"]} between panels, {j["boundary_edges"]} boundary '
                               f'edges; joint gap {j["gap_mm"]:g} mm; length '
                               f'{_span(j["length_mm"], "mm")}; bevel {_span(j["bevel_deg"], "deg")}'
                               f'; dihedral angle {_span(j["dihedral_deg"], "deg")}; node torsion '
                               f'max {j["max_node_torsion_deg"]:.3g} deg; corners clipped at '
                               f'their nodes {j["clipped_corners"]} (deepest '
                               f'{j["largest_clip_mm"]:.3g} mm; joints.csv, nodes.csv)'))
    if "timings_s" in summary:
        rows.append(("time", ", ".join(f"{k} {v:.2f} s" for k, v in summary["timings_s"].items())))
    summary_html = "\n".join(f"<tr><th>{html.escape(str(k))}</th><td>{v}</td></tr>"
                             for k, v in rows)
    header = "".join(f"<th>{html.escape(c)}</th>" for c in CSV_COLUMNS)
    body = "\n".join(
        "<tr" + ("" if r["within_tolerance"] else ' class="over"') + ">" +
        "".join(f"<td>{_fmt(r[c])}</td>" for c in CSV_COLUMNS) + "</tr>"
        for r in table.records())
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>SSPQ glass panels</title>
<style>body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse}}
th,td{{border:1px solid #bbb;padding:2px 6px;text-align:right}} th{{background:#eee}}
tr.over td{{background:#fcd}} img{{max-width:100%}} .oversize{{color:#d00;font-weight:bold}}</style></head><body>
<h1>Glass panels: planarity report</h1>
<table>{summary_html}</table>
<h2>Deviation per panel</h2>{image(heat, "heat map")}
<h2>Histogram</h2>{image(hist, "histogram")}
{"".join(f'<h2>Bevels of the panel edges</h2>{image(png, "bevel histogram")}' for png in bevel)}
<h2>Panels</h2><p>Deviation: largest distance of a corner from the panel's least-squares
plane; ratio: deviation / longest diagonal; distance: largest distance of a corner from the
input surface. Lengths in mm, areas in m<sup>2</sup>.</p>
<table><tr>{header}</tr>
{body}
</table></body></html>
"""
    with open(path, "w") as out:
        out.write(page)


def _span(pair, unit):
    return "n/a" if pair is None else f"{pair[0]:.4g} to {pair[1]:.4g} {unit}"


def _fmt(value):
    if value is None:
        return "n/a"
    if isinstance(value, float):
        return f"{value:.4g}"
    return html.escape(str(value))
