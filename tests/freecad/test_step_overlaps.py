"""The STEP file of a realistic shell read back by OCCT: every panel a valid solid, and no
two neighbouring solids overlapping (issue 15; bench/step_overlaps.py does the same on the
bundled dome and the six samples)."""

import pytest

import sspq_workbench as sspq
from sspq_workbench.convert import default_panel_size
from sspq_workbench.fabrication.fabrication import fabricate
from sspq_workbench.fabrication.panel_solids import DEFAULT_GAP
from sspq_workbench.samples import corpus_shell
from step_checks import common_volumes, neighbour_pairs


@pytest.fixture(scope="module")
def oculus_step(tmp_path_factory):
    """The oculus of the corpus (a 2916-triangle dome in metres with an opening), about 300
    panels: convert at the default joint gap, and fabricate at gap 0 on the same quads."""
    shell = corpus_shell("oculus")
    V, F = shell.V * 1000.0, shell.F
    folder = tmp_path_factory.mktemp("oculus")
    job = sspq.convert((V, F), folder / "default", panel_size=default_panel_size(V, F, 300))
    flush = fabricate(job.remeshed.quads, V, F, out_dir=folder / "gap0", gap=0.0,
                      surface=job.remeshed.reference)
    return {DEFAULT_GAP: (job.files["step"], job.fabricated), 0.0: (flush.files["step"], flush)}


@pytest.mark.parametrize("gap", [0.0, DEFAULT_GAP])
def test_step_solids_are_valid_and_neighbours_never_overlap(freecad, oculus_step, gap):
    import Part

    path, result = oculus_step[gap]
    solids = Part.read(path).Solids
    faces = result.mesh.faces()
    assert 200 < len(faces) == len(solids)
    for f, solid in enumerate(solids):
        assert solid.isValid(), f
        assert len(solid.Faces) == len(result.cuts.sides[f]) + 2, f
    edge_pairs, vertex_pairs = neighbour_pairs(faces)
    assert len(edge_pairs) > len(faces)
    assert common_volumes(solids, edge_pairs)[0] == []
    # Panels that share only a node would overlap at gap 0 where the node has torsion; their
    # corners there are clipped (node cuts). At the default gap they are apart unclipped.
    assert common_volumes(solids, vertex_pairs)[0] == []
    assert result.cuts.unclipped_corners == []
    clips = result.summary["corner_clips"]
    assert (len(clips) > 0) == (gap == 0)
    assert sum(c["corners"] for c in clips.values()) == result.summary["joints"]["clipped_corners"]
    assert max((c["largest_mm"] for c in clips.values()), default=0.0) == \
        result.summary["joints"]["largest_clip_mm"]
