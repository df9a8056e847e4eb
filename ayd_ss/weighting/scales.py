"""Verbal comfort scales of the ride indices: value bands and their meaning.

One class, :class:`ComfortScale`, for every index: bands ``[lower, upper)`` with a label.
Bands may overlap (ISO 2631-1 Annex C gives overlapping ranges on purpose); a value in
several bands gets all their labels, joined by ``" / "``.

The UIC 513 / EN 12299 mean-comfort scale is written once, :data:`NMV_SCALE`;
:func:`comfort_class` and :data:`COMFORT_SCALE` are read from it. The module imports
nothing from the package, so the weightings, the standard method and the comfort model
all import it downward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ComfortScale", "NMV_SCALE", "COMFORT_SCALE", "comfort_class"]


@dataclass(frozen=True)
class ComfortScale:
    """Bands ``[lower, upper)`` of an index and what each means.

    Parameters
    ----------
    bands : tuple of (float, float, str)
        ``(lower, upper, label)``, ``lower < upper``; ``upper`` may be ``math.inf``. Every
        value ``>= 0`` must fall in at least one band.
    name : str
        Which index and source (e.g. ``"Sperling W_z (ride comfort)"``).

    Examples
    --------
    >>> s = ComfortScale(((0.0, 1.0, "low"), (0.8, math.inf, "high")), name="demo")
    >>> s.classify(0.5), s.classify(0.9)
    ('low', 'low / high')
    """

    bands: tuple
    name: str = ""

    def __post_init__(self) -> None:
        bands = tuple((float(lo), float(hi), str(lab)) for lo, hi, lab in self.bands)
        if not bands:
            raise ValueError("bands=() is not allowed: expected at least one band")
        for lo, hi, lab in bands:
            if not (math.isfinite(lo) and lo < hi):
                raise ValueError(f"band {lab!r} [{lo}, {hi}) is not allowed: expected a finite "
                                 "lower bound below the upper bound")
        object.__setattr__(self, "bands", bands)

    def labels(self, value: float) -> tuple[str, ...]:
        """Labels of every band that contains ``value``."""
        v = float(value)
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"value={value!r} is not allowed: expected a finite index >= 0")
        found = tuple(lab for lo, hi, lab in self.bands if lo <= v < hi)
        if not found:
            raise ValueError(f"value={value!r} is not allowed: outside every band of the "
                             f"{self.name or 'comfort'} scale")
        return found

    def classify(self, value: float) -> str:
        """The meaning of ``value`` (labels of overlapping bands joined by ``" / "``)."""
        return " / ".join(self.labels(value))


NMV_SCALE = ComfortScale(
    ((0.0, 1.0, "very comfortable"), (1.0, 2.0, "comfortable"), (2.0, 4.0, "medium"),
     (4.0, 5.0, "uncomfortable"), (5.0, math.inf, "very uncomfortable")),
    name="NMV (UIC 513 / EN 12299)",
)
"""UIC 513 / EN 12299 mean-comfort scale: ``NMV < 1`` very comfortable ... ``>= 5`` very
uncomfortable."""

COMFORT_SCALE = tuple((upper, label) for _, upper, label in NMV_SCALE.bands)
""":data:`NMV_SCALE` as ``(upper bound of NMV, meaning)`` pairs, in increasing order."""


def comfort_class(value: float) -> str:
    """The UIC 513 / EN 12299 class of an NMV value (:data:`NMV_SCALE`).

    Parameters
    ----------
    value : float
        ``NMV`` (dimensionless), finite and ``>= 0``.

    Returns
    -------
    str
        ``"very comfortable"`` (``< 1``), ``"comfortable"`` (``1-2``), ``"medium"``
        (``2-4``), ``"uncomfortable"`` (``4-5``) or ``"very uncomfortable"`` (``>= 5``).

    Examples
    --------
    >>> comfort_class(0.99), comfort_class(1.0), comfort_class(7.0)
    ('very comfortable', 'comfortable', 'very uncomfortable')
    """
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"nmv={value!r} is not allowed: expected a finite value >= 0")
    return NMV_SCALE.classify(value)
