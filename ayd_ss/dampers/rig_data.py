"""Damper rig data: the measured dynamic stiffness of a damper, and synthetic data.

Test rigs report the dynamic stiffness ``Z(j omega) = K' + j K''`` of a damper against
frequency: storage ``K'`` and loss ``K''`` stiffness, or magnitude ``|Z|`` and loss angle
``atan2(K'', K')``. :class:`DamperData` holds either form, checked;
:func:`synthetic_damper_data` makes data from a known model. Rig-data files are read and
written by :mod:`ayd_ss.io.damper_files`; models are fitted by :mod:`ayd_ss.dampers.fitting`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._base import DamperModel

__all__ = ["DamperData", "synthetic_damper_data"]


@dataclass(frozen=True, eq=False)
class DamperData:
    """Measured dynamic stiffness of a damper.

    Parameters
    ----------
    frequency_hz : array
        Test frequencies, Hz, finite and > 0.
    storage, loss : array
        Storage ``Re Z`` and loss ``Im Z`` stiffness, N/m, finite.
    source : str
        Where the data came from (a file name), for messages.
    """

    frequency_hz: np.ndarray
    storage: np.ndarray
    loss: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        arrs = {}
        for name in ("frequency_hz", "storage", "loss"):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.ndim != 1:
                raise ValueError(f"{name} has shape {a.shape}: expected a 1-D array")
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise ValueError(f"{name}[{bad[0]}]={a[bad[0]]!r} is not allowed: expected "
                                 "finite values")
            arrs[name] = a
        if not (arrs["frequency_hz"].size == arrs["storage"].size == arrs["loss"].size):
            raise ValueError("frequency_hz, storage and loss have different lengths: expected "
                             "one value of each per test frequency")
        if arrs["frequency_hz"].size == 0:
            raise ValueError("damper data has no rows: expected at least one test frequency")
        bad = np.flatnonzero(arrs["frequency_hz"] <= 0)
        if bad.size:
            raise ValueError(f"frequency_hz[{bad[0]}]={arrs['frequency_hz'][bad[0]]:g} is not "
                             "allowed: expected a finite value > 0 Hz")
        for name, a in arrs.items():
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @classmethod
    def from_magnitude_angle(cls, frequency_hz, magnitude, loss_angle_deg, source: str = ""):
        """Build from ``|Z|`` (N/m) and loss angle (degrees)."""
        mag = np.asarray(magnitude, dtype=float)
        phi = np.radians(np.asarray(loss_angle_deg, dtype=float))
        return cls(frequency_hz, mag * np.cos(phi), mag * np.sin(phi), source)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.frequency_hz

    @property
    def z(self) -> np.ndarray:
        """Complex dynamic stiffness ``storage + j loss`` (N/m)."""
        return self.storage + 1j * self.loss

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.z)

    @property
    def loss_angle_deg(self) -> np.ndarray:
        return np.degrees(np.arctan2(self.loss, self.storage))

    def __len__(self) -> int:
        return self.frequency_hz.size


def synthetic_damper_data(model: DamperModel, frequency_hz, *, noise: float = 0.02,
                          seed: int = 0) -> DamperData:
    """Rig data from a known model with relative complex Gaussian noise.

    ``Z_meas = Z(j omega) (1 + noise (n1 + j n2))``, ``n1, n2 ~ N(0, 1)`` independent.
    """
    f = np.asarray(frequency_hz, dtype=float)
    z = model.dynamic_stiffness(2 * np.pi * f)
    rng = np.random.default_rng(seed)
    z = z * (1 + noise * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)))
    return DamperData(f, z.real, z.imag, source=f"synthetic {model!r}")
