"""Checks of the parameters of every sample, raising ValueError with the valid range."""

import numbers

import numpy as np

MIN_FACES = 200
MAX_FACES = 5_000_000


def check_faces(faces):
    """Raise ValueError unless `faces` is an integer in [MIN_FACES, MAX_FACES]."""
    is_integer = isinstance(faces, numbers.Integral) and not isinstance(faces, bool)
    if not (is_integer and MIN_FACES <= faces <= MAX_FACES):
        raise ValueError(f"faces must be an integer from {MIN_FACES} to {MAX_FACES}, got {faces!r}")


def check_positive(**values):
    """Raise ValueError naming the first value that is not a finite positive number."""
    for name, value in values.items():
        is_number = isinstance(value, numbers.Real) and not isinstance(value, bool)
        if not (is_number and np.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, got {value!r}")
