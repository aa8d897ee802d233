"""The self-supporting check of triangle and polygon meshes (issue 6).

    from sspq_workbench.self_support import check_self_supporting, vertices_below
    result = check_self_supporting(V, F)                    # supports: the boundary
    result = check_self_supporting(V, quads, material="glass", supports=vertices_below(V, 1.0))
    result = check_self_supporting(V, quads, material="glass", panel_diagonals=True)  # plates
    print(result.report_line()); summary = result.to_dict()  # JSON-serialisable

check.py: loads, supports, measures and the result; thrust_fit.py: the force-density fit
(interior point) and the equilibrium heights; polygon_geometry.py: edges, areas and normals
of polygon meshes as flat arrays. Polygon files are read with sspq_workbench.read_polygon_mesh.
"""

from .check import (DEFAULT_TOLERANCE, GRAVITY, MATERIALS, METRES_PER_UNIT, Material,
                    SelfSupportResult, check_self_supporting, vertices_below)

__all__ = [
    "DEFAULT_TOLERANCE", "GRAVITY", "MATERIALS", "METRES_PER_UNIT", "Material",
    "SelfSupportResult", "check_self_supporting", "vertices_below",
]
