"""Power spectral density of the carbody vertical acceleration (paper Figs 3-9)."""

from __future__ import annotations

import numpy as np

from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle
from .model import ComfortModel
from .operating_point import OperatingPoint
from .plant import Plant, PointMap

__all__ = ["acceleration_psd"]


def acceleration_psd(
    vehicle: Vehicle | VehicleDescription | Plant | ComfortModel,
    speed_kmh: float,
    f_hz: np.ndarray,
    *,
    track="low",
    weighted: bool = False,
    weighting: str = "en12299",
) -> PointMap:
    """One-sided acceleration PSD ``G_a(f)`` at every output point, (m/s^2)^2/Hz.

    With exact wheelset delays. ``int_0^inf G_a df`` equals the variance given by
    :func:`ayd_ss.nmv` (squared RMS).

    Parameters
    ----------
    vehicle : Vehicle, VehicleDescription, Plant or ComfortModel
    speed_kmh : float
        km/h, in (0, 600].
    f_hz : array_like
        Frequencies (Hz).
    track : str, float or spectrum
    weighted : bool
        Apply ``Wab`` of ``weighting``.
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (ignored for a ComfortModel,
        which has its own).

    Returns
    -------
    PointMap
        ``{point name: G_a}``; ``"center"``, ``"front"``, ``"rear"`` also find C, B1, B2.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss import Vehicle, acceleration_psd
    >>> G = acceleration_psd(Vehicle(), 300.0, np.linspace(0.1, 20, 200))
    >>> list(G), G["center"].shape
    (['C', 'B1', 'B2'], (200,))
    """
    model = vehicle if isinstance(vehicle, ComfortModel) else ComfortModel(
        vehicle, weighting=weighting)
    point = OperatingPoint.from_kmh(speed_kmh, track, model.weighting, one=True)
    G = model.psd(f_hz, point, weighted=weighted)
    return PointMap((name, G[:, i]) for i, name in enumerate(model.point_names))
