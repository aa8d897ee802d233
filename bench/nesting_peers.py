"""The nesting peers of bench/fabrication.py --nesting: the row packer SSPQ used before
issue 15 and libnest2d through Debian's python3-pynest2d (Cura's binding).

    sheets = row_pack_sheet_count(outlines, sheet_size, margin)
    sheets, seconds = pynest2d_sheet_count(outlines, sheet_size, margin, kerf, rotations)
"""

import time

import numpy as np


def row_pack_sheet_count(outlines, sheet_size, margin):
    """Sheets the pre-issue-15 packer used: panels in id order, as they come in their frame
    (never turned), left to right in rows, `margin` between them and from the sheet's
    edges. None if a panel does not fit (it aborted the job)."""
    width, height = sheet_size
    current, x, y, row_height = 0, margin, margin, 0.0
    for outline in outlines:
        w, h = np.ptp(outline, axis=0)
        if w > width - 2 * margin or h > height - 2 * margin:
            return None
        if x + w > width - margin:
            x, y, row_height = margin, y + row_height + margin, 0.0
        if y + h > height - margin:
            current, x, y, row_height = current + 1, margin, margin, 0.0
        x += w + margin
        row_height = max(row_height, h)
    return current + 1


def pynest2d_sheet_count(outlines, sheet_size, margin, kerf, rotations=4):
    """(sheets, seconds) of libnest2d's NFP placer with `rotations` turns per panel
    (0, 90, 180, 270 degrees for 4) on bins of the usable sheet (integer mm)."""
    import pynest2d as nest2d

    items = [nest2d.Item([nest2d.Point(int(round(x)), int(round(y))) for x, y in outline])
             for outline in outlines]
    config = nest2d.NfpConfig()
    config.rotations = [2 * np.pi * k / rotations for k in range(rotations)]
    config.alignment = nest2d.NfpConfig.Alignment.DONT_ALIGN
    box = nest2d.Box(int(sheet_size[0] - 2 * margin), int(sheet_size[1] - 2 * margin))
    clock = time.perf_counter()
    sheets = nest2d.nest(items, box, int(kerf), config)
    return int(sheets), time.perf_counter() - clock
