"""Modal analysis of the vehicle: eigenvalues, frequencies, damping, carbody modes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from .._html import html_table
from .vehicle import Vehicle

__all__ = ["Mode", "ModalResult", "modal_analysis", "CARBODY_MODES", "carbody_modes"]

CARBODY_MODES = {"bounce": "zc", "pitch": "thc", "bending": "Tc"}
"""Identified carbody modes of the paper's vehicle and the coordinate each is dominated by
(see :func:`carbody_modes` for other carbody models)."""


def carbody_modes(description) -> dict[str, str]:
    """Carbody mode names and their coordinates for a vehicle description.

    ``bounce`` (``zc``) and ``pitch`` (``thc``), then one entry per bending coordinate:
    ``bending`` (``Tc``), ``bending_2`` (``Tc2``), ... A rigid carbody has only bounce and
    pitch.

    Examples
    --------
    >>> from ayd_ss import Carbody, Vehicle
    >>> from ayd_ss.model.modal import carbody_modes
    >>> carbody_modes(Vehicle(carbody=Carbody(bending_modes=2)).description)
    {'bounce': 'zc', 'pitch': 'thc', 'bending': 'Tc', 'bending_2': 'Tc2'}
    """
    names = set(description.coordinate_names)
    out = {k: v for k, v in (("bounce", "zc"), ("pitch", "thc")) if v in names}
    if "Tc" in names:
        out["bending"] = "Tc"
    n = 2
    while f"Tc{n}" in names:
        out[f"bending_{n}"] = f"Tc{n}"
        n += 1
    return out

MIN_PARTICIPATION = 0.1
"""Smallest kinetic-energy participation of its coordinate for a mode to count as that
carbody mode; below it the carbody mode has real eigenvalues (overdamped, e.g. locked by
very stiff dampers, or divergent) and only other bodies' modes remain, so none is
reported as it."""


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of the vehicle, with its frequencies and participation.

    Attributes
    ----------
    eigenvalue : complex
        rad/s.
    frequency_hz : float
        Damped frequency ``Im(lambda)/2pi``.
    natural_frequency_hz : float
        ``|lambda|/2pi``.
    damping_ratio : float
        ``-Re(lambda)/|lambda|``.
    participation : dict
        Kinetic-energy fraction of each generalised coordinate in the mode shape,
        ``m_i |v_i|^2 / sum_j m_j |v_j|^2``; sums to one.
    """

    name: str
    eigenvalue: complex
    frequency_hz: float
    natural_frequency_hz: float
    damping_ratio: float
    participation: dict[str, float]


@dataclass(frozen=True)
class ModalResult:
    """Eigenvalues of the vehicle (rigid track) and its identified carbody modes."""

    eigenvalues: np.ndarray
    modes: dict[str, Mode]
    all_modes: tuple[Mode, ...]

    def __getitem__(self, name: str) -> Mode:
        return self.modes[name]

    def to_dict(self) -> dict:
        """The JSON form used by ``ayd-ss eig --json``."""
        return {
            "modes": {n: {"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio,
                          "natural_frequency_hz": m.natural_frequency_hz}
                      for n, m in self.modes.items()},
            "eigenvalues": [[float(v.real), float(v.imag)] for v in self.eigenvalues],
        }

    def table(self) -> str:
        lines = [f"{'mode':<10}{'f_d (Hz)':>10}{'f_n (Hz)':>10}{'zeta':>9}"]
        for n, m in self.modes.items():
            lines.append(f"{n:<10}{m.frequency_hz:>10.3f}{m.natural_frequency_hz:>10.3f}"
                         f"{m.damping_ratio:>9.4f}")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        rows = [(n, f"{m.frequency_hz:.3f}", f"{m.natural_frequency_hz:.3f}",
                 f"{m.damping_ratio:.4f}", f"{m.eigenvalue.real:.4g}{m.eigenvalue.imag:+.4g}j")
                for n, m in self.modes.items()]
        table = html_table(["mode", "damped f (Hz)", "natural f (Hz)", "damping ratio",
                            "eigenvalue (rad/s)"], rows)
        return ("<p>Carbody modes (identified by kinetic-energy participation)</p>"
                f"{table}<p>{len(self.eigenvalues)} eigenvalues in all.</p>")


def modal_analysis(vehicle: Vehicle | None = None) -> ModalResult:
    """Eigen-analysis of the vehicle on a rigid track, with carbody mode identification.

    Each oscillatory eigenvalue (``Im > 0``) is given the kinetic-energy participation of
    every coordinate in its mode shape. The carbody bounce, pitch and bending modes are
    then the one-to-one assignment (Hungarian algorithm) of modes to ``zc``, ``thc`` and
    ``Tc`` that maximises the total participation; this stays well defined when the
    anti-yaw dampers mix the modes, where picking the largest participation per
    coordinate can pick one mode twice. With more bending modes the higher ones are
    ``bending_2`` (``Tc2``), ``bending_3``, ...; a rigid carbody has only ``bounce`` and
    ``pitch`` (:func:`carbody_modes`).

    Parameters
    ----------
    vehicle : Vehicle, optional
        Defaults to ``Vehicle()`` (k = 1e7 N/m, c = 5e5 N s/m, alpha_deg = 10).

    Returns
    -------
    ModalResult

    Raises
    ------
    ValueError
        If a carbody mode is not oscillatory (no mode has ``MIN_PARTICIPATION`` of its
        energy in the mode's coordinate), rather than reporting another body's mode.

    Examples
    --------
    >>> from ayd_ss import Vehicle, modal_analysis
    >>> res = modal_analysis(Vehicle(damper=None))
    >>> round(res["bounce"].frequency_hz, 2), round(res["pitch"].frequency_hz, 2)
    (1.17, 1.47)
    """
    veh = vehicle if vehicle is not None else Vehicle()
    m = veh.matrices
    desc = veh.description
    n = len(desc.coordinates)
    lam, vec = np.linalg.eig(m.A)
    order = np.lexsort((lam.real, np.abs(lam.imag)))
    lam, vec = lam[order], vec[:, order]
    mass = np.array([c.mass for c in desc.coordinates])
    names = desc.coordinate_names

    modes = []
    for i in np.flatnonzero(lam.imag > 0):
        v = vec[:n, i]
        energy = mass * np.abs(v) ** 2
        tot = energy.sum()
        part = energy / tot if tot > 0 else energy
        li = complex(lam[i])
        wn = abs(li)
        modes.append(Mode(
            name="", eigenvalue=li, frequency_hz=li.imag / (2 * math.pi),
            natural_frequency_hz=wn / (2 * math.pi), damping_ratio=-li.real / wn,
            participation=dict(zip(names, map(float, part)))))
    wanted = carbody_modes(desc)
    if len(modes) < len(wanted):
        raise RuntimeError(
            f"only {len(modes)} oscillatory modes found; cannot identify the carbody modes")
    score = np.array([[md.participation[c] for c in wanted.values()] for md in modes])
    rows, cols = linear_sum_assignment(-score)
    ident = {}
    for r, c in sorted(zip(rows, cols), key=lambda rc: rc[1]):
        name = list(wanted)[c]
        md = modes[r]
        if score[r, c] < MIN_PARTICIPATION:
            raise ValueError(
                f"the carbody {name} mode is not oscillatory: no oscillatory mode has more "
                f"than {score[r, c]:.2g} of its kinetic energy in {CARBODY_MODES[name]} "
                f"(expected >= {MIN_PARTICIPATION:g}); its eigenvalues are real (overdamped, "
                "e.g. locked by stiff dampers, or divergent)")
        ident[name] = Mode(name, md.eigenvalue, md.frequency_hz, md.natural_frequency_hz,
                           md.damping_ratio, md.participation)
    return ModalResult(eigenvalues=lam, modes=ident, all_modes=tuple(modes))
