"""Undo transactions and one-line error reports, shared by the commands and task panels.

Errors that SSPQ anticipates (SSPQError: invalid meshes, unreadable files, a missing helper,
a parameterisation that fails, Cancelled; ValueError: a bad parameter; OSError: a folder
that cannot be written) are reported as one
line in the Report view (a cancellation as a warning) and undo the partial changes; any
other exception is a bug and goes on with its traceback.
"""

import FreeCAD

from sspq_workbench.errors import Cancelled, SSPQError

ANTICIPATED = (SSPQError, ValueError, OSError)


def report_error(title, exc):
    """Print `title: message` in the Report view, on one line whatever line breaks the
    message carries (e.g. from a file reader); returns that line."""
    line = f"{title}: {' '.join(str(exc).split())}"
    report = FreeCAD.Console.PrintWarning if isinstance(exc, Cancelled) else \
        FreeCAD.Console.PrintError
    report(line + "\n")
    return line


def abort(doc):
    """Undo the open transaction of `doc` and recompute what it touched."""
    doc.abortTransaction()
    doc.recompute()


def run_in_transaction(doc, title, action):
    """Run action() inside the undo transaction `title` of `doc`, then recompute. An
    anticipated error is reported as one line and its partial changes are undone. Returns
    action()'s result, or None after such an error."""
    doc.openTransaction(title)
    try:
        result = action()
        doc.recompute()
    except ANTICIPATED as exc:
        abort(doc)
        report_error(title, exc)
        return None
    except BaseException:
        doc.abortTransaction()
        raise
    doc.commitTransaction()
    return result
