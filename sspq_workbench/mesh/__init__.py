"""Meshes as arrays: triangle meshes (V, F) checked and normalised, polygon meshes
(PolygonMesh), reading and writing them, their conversion to and from FreeCAD meshes, and
the smooth reference surface of a coarse triangle mesh (reference_surface) and the crease
edges it keeps sharp (crease_edges). Every stage takes and returns these."""
