"""STEP export of the panel solids: one named solid per panel.

    export_step("panels.step", solids, names)
    names = step_product_names("panels.step")      # read back: the products' names

Each solid becomes one STEP product (AP214) named after its panel, through a hidden,
temporary FreeCAD document holding one Part::Feature per panel (FreeCAD's STEP writer names
products after the objects' labels; a single compound would come out unnamed). Reading a
STEP file back with names through FreeCAD's Import.insert/open crashes FreeCAD 0.20.2
headless (ImportOCAF2), so `step_product_names` reads the names from the file's PRODUCT
entities, and Part.read gives the solids.

fabricate writes its panels.step with panel_step instead (the same structure, straight from
the panels' arrays, a tenth of the time); this writer serves solids that exist only as Part
shapes (the panel document object's).

Speed: nearly all the time is OCCT's STEP writer. By default OCCT also writes every edge as
a curve in the parameter space of each of its faces (pcurves); the panels' faces are planes
bounded by lines, which a reader rebuilds exactly, so they are left out, which halves the
time and the file (measured in docs/benchmarks/fabrication.md, "STEP").
"""

import re

from .freecad_import import freecad_modules

# OCCT's switch for the pcurves, and FreeCAD's preference that sets it at start-up (whose
# default, for a user who never set it, is 1 on FreeCAD 0.20 and 0 from 0.21 on).
SURFACE_CURVE_MODE = "write.surfacecurve.mode"
SURFACE_CURVE_PREFERENCE = ("User parameter:BaseApp/Preferences/Mod/Part/General",
                            "WriteSurfaceCurveMode")
# The root product that holds the panels: FreeCAD names it after the temporary document
# (made unique, e.g. SSPQ_panels001, if a document of that name is open).
ASSEMBLY_NAME = "SSPQ_panels"
_PRODUCT = re.compile(r"=\s*PRODUCT\s*\(\s*'((?:[^']|'')*)'")


def export_step(path, solids, names):
    """Write the Part solids to the STEP file `path`, solid i named names[i]."""
    FreeCAD, Part, Import = freecad_modules("FreeCAD", "Part", "Import")
    if len(solids) != len(names):
        raise ValueError(f"{len(solids)} solids but {len(names)} names")
    doc = FreeCAD.newDocument(ASSEMBLY_NAME, hidden=True, temp=True)
    try:
        objects = []
        for solid, name in zip(solids, names):
            obj = doc.addObject("Part::Feature", name)
            obj.Shape = solid
            obj.Label = name
            objects.append(obj)
        Part.setStaticValue(SURFACE_CURVE_MODE, 0)
        try:
            Import.export(objects, str(path))
        finally:  # OCCT's setting is global: give FreeCAD back the user's choice
            group, key = SURFACE_CURVE_PREFERENCE
            default = 1 if FreeCAD.Version()[:2] == ["0", "20"] else 0
            Part.setStaticValue(SURFACE_CURVE_MODE, FreeCAD.ParamGet(group).GetInt(key, default))
    finally:
        FreeCAD.closeDocument(doc.Name)


def step_product_names(path):
    """Names of the products in the STEP file `path`, in file order (for a file written by
    export_step: ASSEMBLY_NAME, then the panels)."""
    with open(path, errors="replace") as stream:
        return [m.group(1).replace("''", "'") for m in _PRODUCT.finditer(stream.read())]
