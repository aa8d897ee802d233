"""The SSPQ workbench's GUI: commands, task panels, dialogs, view providers and icons. Only
this subpackage imports FreeCADGui and PySide; everything it does to a document goes through
the factories that scripts can call without the GUI (sspq_workbench.freecad.document, field_object,
remesh_object, panel_object, self_support_display)."""
