"""SSPQ in a FreeCAD document, without its GUI: the parametric objects (Field, Remesh,
Panels) and their proxies, the make_* factories that commands and console scripts share,
and the displays of a stage's result as document objects. Imports the pipeline, never
sspq_workbench.gui: view providers are attached through view_providers.attach."""
