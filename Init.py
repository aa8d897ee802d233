# SSPQ: FreeCAD runs this file at start-up in every mode, with or without the GUI.
# The workbench registers nothing here: its commands need the GUI (InitGui.py), and
# console scripts import the sspq_workbench package directly.
