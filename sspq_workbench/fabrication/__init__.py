"""Stage 4: from the panel mesh to glass: planarisation to a tolerance, panel planes and
outlines, splitting of panels that stay bent, the panel report, STEP export and cut sheets,
and the fabricate driver that chains them."""
