"""Helpers shared by the comfort tests."""

from __future__ import annotations

import numpy as np


def rel(a, b) -> float:
    """Largest elementwise relative difference ``max |a - b| / |b|`` (``b`` the reference)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.abs(b)))
