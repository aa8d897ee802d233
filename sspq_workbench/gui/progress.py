"""FreeCAD's progress bar as an sspq_workbench.progress.Progress.

FreeCAD.Base.ProgressIndicator shows a bar in the status bar (start(text, steps), next(),
stop()). While it runs, FreeCAD lets the user abort (Esc, then confirm); its next() then
raises, which this class turns into sspq_workbench.errors.Cancelled at the next check.
"""

import FreeCAD

from sspq_workbench.progress import Progress

STEPS = 100  # the bar's resolution


class FreeCADProgress(Progress):
    """Shows `title: stage` and the overall fraction on FreeCAD's progress bar."""

    def __init__(self, title):
        super().__init__()
        self.title = title
        self._bar = None
        self._shown_steps = 0
        self._abort_requested = False

    def start(self, stages):
        super().start(stages)
        self._stop_bar()
        self._bar = FreeCAD.Base.ProgressIndicator()
        self._bar.start(f"{self.title}: {', '.join(self.stages)}", STEPS)
        self._shown_steps = 0
        self._abort_requested = False

    def finish(self):
        super().finish()
        self._stop_bar()

    def _show(self, stage, fraction):
        if stage is not None:
            FreeCAD.Console.PrintLog(f"{self.title}: {stage} ({100 * fraction:.0f}%)\n")
        if self._bar is None:
            return
        target = int(round(fraction * STEPS))
        try:
            while self._shown_steps < target:
                self._bar.next()
                self._shown_steps += 1
        except Exception:   # FreeCAD aborts the sequencer when the user cancels
            self._abort_requested = True
            self._bar = None

    def _cancel_requested(self):
        return self._abort_requested

    def _stop_bar(self):
        if self._bar is not None:
            try:
                self._bar.stop()
            except Exception:
                pass
            self._bar = None


def install():
    """Make recomputes of SSPQ's parametric objects show FreeCAD's progress bar."""
    from sspq_workbench.freecad import field_object, panel_object, remesh_object

    field_object.FieldFeature.progress_factory = lambda: FreeCADProgress("SSPQ field")
    remesh_object.RemeshFeature.progress_factory = lambda: FreeCADProgress("SSPQ remesh")
    panel_object.PanelSet.progress_factory = lambda: FreeCADProgress("SSPQ panels")
