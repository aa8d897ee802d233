"""Strict JSON for everything SSPQ writes (report.json, the CLI's --json and --report files,
the measures stored in a field's .npz).

JSON has no NaN or Infinity; Python's json module writes them anyway, and strict parsers
(browsers, jq, json.loads with parse_constant raising) refuse such files. `json_safe` turns
every non-finite number into null and says why next to it: in a dict, the key `k` whose value
became null gets a sibling `k_null_reason` ("NaN: undefined for this result", "infinite"); a
list with such entries gets `k_null_reason` counting them. numpy scalars and arrays become
plain numbers and lists.
"""

import json
import math

import numpy as np

NAN_REASON = "NaN: undefined for this result"


def _reason(x):
    return NAN_REASON if math.isnan(x) else ("+infinite" if x > 0 else "-infinite")


def _plain(value):
    """numpy scalars and arrays as Python numbers and lists; anything else unchanged."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _safe(value):
    """(JSON-safe value, reason or None): reason says why value (or entries of it) became
    null."""
    value = _plain(value)
    if isinstance(value, float) and not math.isfinite(value):
        return None, _reason(value)
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            out[key], reason = _safe(item)
            if reason is not None and f"{key}_null_reason" not in value:
                out[f"{key}_null_reason"] = reason
        return out, None
    if isinstance(value, (list, tuple)):
        items = [_safe(item) for item in value]
        nulls = sum(1 for _, reason in items if reason is not None)
        reason = None if not nulls else (f"{nulls} entries were NaN or infinite "
                                         "(undefined for this result) and are null")
        return [item for item, _ in items], reason
    return value, None


def json_safe(value):
    """`value` (dicts, lists, numbers, strings, booleans, None, numpy values) with every NaN
    and infinity replaced by None and its reason beside it (module docstring)."""
    return _safe(value)[0]


def dumps_json(value, **options):
    """json.dumps of json_safe(value); never writes NaN or Infinity."""
    return json.dumps(json_safe(value), allow_nan=False, **options)


def write_json(path, value, indent=1):
    """Write json_safe(value) to path as strict JSON."""
    text = dumps_json(value, indent=indent)
    with open(path, "w") as out:
        out.write(text)
