"""Meshes as arrays: triangle meshes (V, F) checked and normalised, polygon meshes
(PolygonMesh), reading and writing them, and their conversion to and from FreeCAD meshes.
Every stage takes and returns these."""
