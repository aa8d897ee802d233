"""Stage 1: per-face principal curvatures and directions of a triangle mesh."""
