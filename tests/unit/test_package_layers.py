"""The package's layers (issue 12): the pipeline stages know nothing of FreeCAD's document,
and nothing outside sspq_workbench.gui imports the GUI package. Every import statement of
every module is read (also those inside functions), and every module is imported."""

import ast
import importlib
import pathlib
import subprocess
import sys

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "sspq_workbench"


def module_name(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(name):
    """'gui', 'freecad' or 'pipeline' (everything else in the package)."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in ("gui", "freecad") else "pipeline"


def imported_modules(path):
    """The absolute names of the sspq_workbench modules that `path` imports."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            found.add(target)
            # `from package import module` imports the module
            found |= {f"{target}.{alias.name}" for alias in node.names}
    return {m for m in found if m.split(".")[0] == "sspq_workbench"}


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}


def test_every_package_is_in_a_layer():
    layers = {layer(name) for name in MODULES}
    assert layers == {"pipeline", "freecad", "gui"}


def test_nothing_outside_gui_imports_gui_and_the_pipeline_does_not_import_freecad():
    forbidden = {"pipeline": {"gui", "freecad"}, "freecad": {"gui"}, "gui": set()}
    offenders = []
    for name, path in sorted(MODULES.items()):
        for target in sorted(imported_modules(path)):
            if layer(target) in forbidden[layer(name)] and target != "sspq_workbench":
                offenders.append(f"{name} imports {target}")
    assert offenders == []


def test_every_module_outside_gui_imports_and_loads_no_gui_module():
    """Imported for real in a fresh interpreter: no module outside gui/ pulls in gui/, and
    the pipeline modules pull in nothing of freecad/."""
    pipeline = sorted(n for n in MODULES if layer(n) == "pipeline" and n.split(".")[-1] not in
                      ("__main__", "_native"))
    freecad = sorted(n for n in MODULES if layer(n) == "freecad")
    code = (f"import importlib, sys\n"
            f"for name in {pipeline!r}: importlib.import_module(name)\n"
            f"bad = [m for m in sys.modules if m.startswith(('sspq_workbench.gui', 'sspq_workbench.freecad'))]\n"
            f"assert not bad, bad\n"
            f"for name in {freecad!r}: importlib.import_module(name)\n"
            f"bad = [m for m in sys.modules if m.startswith('sspq_workbench.gui')]\n"
            f"assert not bad, bad\n")
    result = subprocess.run([sys.executable, "-c", code], cwd=PACKAGE.parent,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_old_module_paths_are_the_moved_modules():
    """Documents saved before the stage folders name the old paths of their proxies."""
    from sspq_workbench._moved_modules import MOVED

    for old, new in MOVED.items():
        assert old not in MODULES and new in MODULES, (old, new)
        assert importlib.import_module(old) is importlib.import_module(new)
    # Importing an old path sets the package's attribute of its last name: none of them
    # may hide a function of the console API.
    import sspq_workbench

    assert not set(old.rsplit(".", 1)[1] for old in MOVED) & set(sspq_workbench.__all__)
    assert callable(sspq_workbench.conjugate_field) and callable(sspq_workbench.planarize)
    old = importlib.import_module("sspq_workbench.field_object")
    assert old.__spec__.name == "sspq_workbench.freecad.field_object"
    assert old.FieldFeature.__module__ == "sspq_workbench.freecad.field_object"
