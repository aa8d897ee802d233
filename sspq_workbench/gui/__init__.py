"""The SSPQ workbench's GUI: commands, dialogs and icons. Only this subpackage imports
FreeCADGui and PySide; everything it does to a document goes through the factories of
sspq_workbench.document, which scripts can call without the GUI."""
