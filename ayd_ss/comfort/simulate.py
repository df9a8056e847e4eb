"""Time-domain ride comfort: the vehicle run over a synthesised track, EN 12299 standard method.

1. A profile is drawn from the track PSD (:func:`ayd_ss.excitation.profiles.track_profile`) on the
   spatial grid ``dx = V / fs``, so sample ``n`` of wheelset 1 is at ``x = n dx``.
2. Wheelset ``j`` gets ``eta(x - d_j)`` and ``V eta'(x - d_j)``, with ``d_j`` its distance
   behind the leading wheelset from the vehicle's description (``0, 2ab, 2ac, 2ac + 2ab``
   for the reference vehicle; any number of wheelsets): shifted in the Fourier domain,
   which is **exact** for any ``d_j`` (the profile is a trigonometric polynomial); no Pade,
   no interpolation.
3. The delay-free vehicle (its :class:`~ayd_ss.comfort.plant.Plant`) in series with the
   analog ``Wab`` at each output point is integrated exactly for an input that is linear
   between samples (first-order hold, matrix exponential;
   :func:`ayd_ss.weighting.en12299.discretise`). The weighting is simulated as the analog
   system, so the hold of the track input is the only approximation, and it is removed
   to first order: a held sampled component at ``f`` has gain ``sinc^2(f/fs')``
   (``-3.3 %`` at 10 Hz, ``-19 %`` at 25 Hz for ``fs' = 100`` Hz), so each Fourier term
   of the profile is divided by that gain (:func:`_held_input_profile`); and below
   :data:`HOLD_RATE_HZ` the chain is integrated at ``fs' = L fs >= HOLD_RATE_HZ`` (the same
   profile evaluated exactly on the finer grid, the output kept every ``L`` samples) so
   the hold's images at ``m fs' +- f`` stay far above the band. A sinusoidal track is then
   reproduced to within 0.5 % of ``|H(j omega) Wab(j omega)|`` up to ``0.3 fs`` at
   ``fs = 100``-1000 Hz (``tests/comfort/test_simulate.py``).
4. The state starts at rest; a warm-up of ``12 / min|Re(lambda)|`` (the transient decays by
   ``e^-12``, about 10 s here) is simulated and discarded.
5. The ``duration_s`` that remains goes to the standard method
   (:func:`ayd_ss.weighting.en12299.comfort_from_weighted`).
6. ``index="wz"`` or ``"iso2631"`` (:data:`ayd_ss.comfort.indices.RIDE_INDICES`): the
   index's own weighting replaces ``Wab`` in step 3 and the index is its formula of the
   weighted RMS over the record (Sperling ``W_z`` from the ``B_s``-weighted RMS, ISO 2631-1
   ``a_wz`` with its comfort reaction); the NMV fields are then NaN.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .._units import kmh_to_ms
from .._validation import check_stable, one_of, positive
from ..excitation.profiles import TrackProfile, track_profile
from ..excitation.track import track_spectrum
from ..model.elements import VehicleDescription
from ..model.vehicle import Vehicle
from ..weighting.en12299 import (
    BLOCK_S,
    N_BLOCKS,
    ContinuousComfort,
    _run_discrete,
    comfort_from_weighted,
    discretise,
)
from .model import nmv_from_rms
from .plant import REFERENCE_LABELS as _LABEL
from .plant import REFERENCE_POINTS, Plant, PointMap, as_plant
from .prepared import refuse_nonlinear

__all__ = ["HOLD_RATE_HZ", "PointSimulation", "SimulationResult", "simulate_comfort",
           "MonteCarloPoint", "DashpotStatistics", "NonlinearSimulation", "simulate_nonlinear"]

_WARMUP_DECAY = 12.0

HOLD_RATE_HZ = 400.0
"""Lowest rate (Hz) the held track input is integrated at; records at a lower ``fs`` are
integrated at an integer multiple of ``fs`` and decimated (see :func:`simulate_comfort`)."""


@dataclass(frozen=True, eq=False)
class PointSimulation:
    """Time-domain comfort at one carbody point.

    Attributes
    ----------
    rms : float
        RMS of the weighted acceleration ``a_w`` over the evaluated record (m/s^2).
    nmv_standard : float
        ``NMV_z`` by the EN 12299 standard method (95th percentile of 60 x 5-s RMS).
    nmv_gaussian : float
        The paper's shortcut ``6 Phi^-1(0.95) rms`` from the same record.
    rms_unweighted : float
        RMS of the unweighted acceleration (m/s^2).
    block_rms : numpy.ndarray
        The 60 consecutive 5-s RMS values (m/s^2).
    cc : ContinuousComfort
        ``Cc_z(t)``.
    weighted : numpy.ndarray
        ``a_w(t)`` after the warm-up (m/s^2).
    index_value : float
        The ride index of the result (``SimulationResult.index``) from ``rms``: the
        Gaussian NMV, Sperling ``W_z`` or ISO 2631-1 ``a_wz``.
    comfort : str
        Meaning of ``index_value`` on the index's scale.
    """

    rms: float
    nmv_standard: float
    nmv_gaussian: float
    rms_unweighted: float
    block_rms: np.ndarray = field(repr=False)
    cc: ContinuousComfort = field(repr=False)
    weighted: np.ndarray = field(repr=False)
    index_value: float = math.nan
    comfort: str = ""


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Result of :func:`simulate_comfort`: one :class:`PointSimulation` per output point.

    ``points`` is keyed by the description's point names (``"center"``, ``"front"``,
    ``"rear"`` also find C, B1, B2); ``.center``, ``.front``, ``.rear`` stay for the
    reference points. ``res["B1"]`` indexes ``points``.
    """

    points: PointMap
    speed_kmh: float
    duration_s: float
    warmup_s: float
    fs: float
    seed: int | None
    track_A: float | None
    info: dict = field(default_factory=dict)
    index: str = "nmv"

    def __getitem__(self, name: str) -> PointSimulation:
        return self.points[name]

    def _ref(self, alias: str) -> PointSimulation:
        if alias not in self.points:
            raise AttributeError(f"this vehicle has no point {REFERENCE_POINTS[alias]!r} "
                                 f"({alias}); its points are {list(self.points)}")
        return self.points[alias]

    center = property(lambda self: self._ref("center"))
    front = property(lambda self: self._ref("front"))
    rear = property(lambda self: self._ref("rear"))

    def to_dict(self) -> dict:
        """JSON-ready summary (no time series)."""
        if self.index != "nmv":
            return {
                "speed_kmh": self.speed_kmh, "duration_s": self.duration_s,
                "warmup_s": self.warmup_s, "fs_hz": self.fs, "seed": self.seed,
                "track_A": self.track_A, "index": self.index,
                "weighting": self.info.get("weighting"),
                **{_LABEL.get(n, n): {"rms": p.rms, "value": p.index_value,
                                      "comfort": p.comfort, "rms_unweighted": p.rms_unweighted}
                   for n, p in self.points.items()},
            }
        return {
            "speed_kmh": self.speed_kmh, "duration_s": self.duration_s,
            "warmup_s": self.warmup_s, "fs_hz": self.fs, "seed": self.seed,
            "track_A": self.track_A,
            **{_LABEL.get(n, n): {"rms": p.rms, "nmv_standard": p.nmv_standard,
                   "nmv_gaussian": p.nmv_gaussian, "rms_unweighted": p.rms_unweighted,
                   "cc_max": float(np.max(p.cc.cc))}
               for n, p in self.points.items()},
        }

    def table(self) -> str:
        if self.index != "nmv":
            from .indices import RIDE_INDICES

            sym = RIDE_INDICES[self.index].symbol
            lines = [f"{'point':<8}{'a_w (m/s2)':>12}{sym:>10}  comfort"]
            for n, p in self.points.items():
                lines.append(f"{_LABEL.get(n, n):<8}{p.rms:>12.4f}{p.index_value:>10.4g}  "
                             f"{p.comfort}")
            return "\n".join(lines)
        lines = [f"{'point':<8}{'a_w (m/s2)':>12}{'NMV std':>10}{'NMV gauss':>11}{'ratio':>8}"]
        for n, p in self.points.items():
            lines.append(f"{_LABEL.get(n, n):<8}{p.rms:>12.4f}{p.nmv_standard:>10.3f}"
                         f"{p.nmv_gaussian:>11.3f}{p.nmv_standard / p.nmv_gaussian:>8.3f}")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><td>{_LABEL.get(n, n)}</td><td>{p.rms:.4f}</td><td>{p.nmv_standard:.3f}</td>"
            f"<td>{p.nmv_gaussian:.3f}</td><td>{p.rms_unweighted:.4f}</td></tr>"
            for n, p in self.points.items())
        track = "" if self.track_A is None else f", track A={self.track_A:.4g} rad m"
        return (f"<p>Time-domain comfort at {self.speed_kmh:g} km/h, {self.duration_s:g} s "
                f"(+{self.warmup_s:.3g} s warm-up) at {self.fs:g} Hz, seed {self.seed}"
                f"{track}</p>"
                "<table><tr><th>point</th><th>a<sub>w</sub> (m/s²)</th>"
                "<th>NMV<sub>z</sub> standard</th><th>NMV<sub>z</sub> Gaussian</th>"
                f"<th>a<sub>rms</sub> (m/s²)</th></tr>{rows}</table>")


def _augmented(Av, Bv, crow, drow, Aw, Bw, Cw, Dw):
    """Vehicle in series with Wab on the output row ``crow x + drow u``: (A, B, C, D).

    Outputs: ``a_w`` then the unweighted acceleration.
    """
    n, m = Av.shape[0], Bv.shape[1]
    nw = Aw.shape[0]
    A = np.zeros((n + nw, n + nw))
    A[:n, :n] = Av
    A[n:, :n] = Bw @ crow[None, :]
    A[n:, n:] = Aw
    B = np.vstack([Bv, Bw @ drow[None, :]])
    C = np.zeros((2, n + nw))
    C[0, :n] = Dw[0, 0] * crow
    C[0, n:] = Cw[0]
    C[1, :n] = crow
    D = np.vstack([Dw[0, 0] * drow, drow]).reshape(2, m)
    return A, B, C, D


def _held_input_profile(prof: TrackProfile, factor: int) -> TrackProfile:
    """The profile on the grid ``dx / factor``, each term divided by the hold's gain.

    The same trigonometric polynomial (same realisation, band-limited to the coarse grid's
    Nyquist), evaluated exactly on the finer grid by zero-padding its ``rfft``
    coefficients. Linear interpolation between samples (the first-order hold) is the
    zero-phase triangle kernel: it passes a sampled component at ``f`` with gain
    ``sinc^2(f/fs')`` (``f/fs' = k/n'`` on the fine grid of ``n'`` points), plus images at
    ``m fs' +- f``. Dividing each coefficient by that gain gives the held input the
    profile's own component at every ``f``; the images remain, attenuated by the vehicle
    and the weighting and, at the fine rate, far above the band.
    """
    n = prof.n * factor
    c = np.zeros(n // 2 + 1, dtype=complex)
    c[:prof.coefficients.size] = prof.coefficients * factor
    if prof.n % 2 == 0 and factor > 1:
        c[prof.n // 2] *= 0.5  # the coarse Nyquist term is counted once by irfft, here twice
    k = np.arange(c.size)
    return replace(prof, dx=prof.dx / factor, n=n, coefficients=c / np.sinc(k / n) ** 2)


def simulate_comfort(
    speed_kmh: float,
    *,
    duration_s: float = 300.0,
    seed: int | None = 0,
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    anti_yaw: bool = True,
    vehicle: Vehicle | VehicleDescription | Plant | None = None,
    track: object = "low",
    fs: float = 500.0,
    warmup_s: float | None = None,
    weighting: str = "en12299",
    standard: str | None = None,
    index: str = "nmv",
) -> SimulationResult:
    """Simulate the vehicle over a seeded track realisation; EN 12299 standard-method NMV.

    Parameters
    ----------
    speed_kmh : float
        Running speed (km/h), in (0, 600].
    duration_s : float
        Evaluated duration after the warm-up (s), at least 300 (60 x 5 s).
    seed : int or None
        Seed of the track realisation.
    k, c, alpha_deg, anti_yaw
        Anti-yaw dampers, as :meth:`ayd_ss.Vehicle.from_paper` (when ``vehicle`` is None).
    vehicle : Vehicle, VehicleDescription or Plant, optional
        Any vehicle (any wheelsets and points); replaces ``k, c, alpha_deg, anti_yaw``.
    track : {"low", "high"}, float, TrackSpectrum or object with ``spatial_psd``
        Track spectrum (see :func:`ayd_ss.excitation.track.track_spectrum`), e.g. an
        FRA class or a tabulated PSD (:func:`ayd_ss.parse_track`).
    fs : float
        Sample rate of the record (Hz), >= 100; the record is accurate up to about
        ``0.3 fs`` (the profile holds no wavelengths shorter than ``2 V / fs``). Rates
        below :data:`HOLD_RATE_HZ` are integrated at an integer multiple of ``fs``.
    warmup_s : float, optional
        Discarded start (s); default ``12 / min|Re(lambda)|`` of vehicle and ``Wab``.
    weighting : str
        ``Wb`` parameter set, a name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    standard : str, optional
        Former name of ``weighting`` (still accepted).
    index : {"nmv", "wz", "iso2631"}
        Ride index (:data:`ayd_ss.comfort.indices.RIDE_INDICES`). ``"nmv"`` (default):
        ``weighting`` and the EN 12299 standard method. Another index fixes the weighting
        (a different ``weighting`` is refused) and gives ``index_value``, the index formula
        of the weighted RMS over the record; ``nmv_standard`` and ``nmv_gaussian`` are then
        NaN.

    Returns
    -------
    SimulationResult
        ``points`` (and ``center``, ``front``, ``rear``): each with ``rms``,
        ``nmv_standard``, ``nmv_gaussian``.

    Examples
    --------
    >>> from ayd_ss.comfort.simulate import simulate_comfort
    >>> res = simulate_comfort(300.0, duration_s=300.0, seed=1, fs=200.0)  # doctest: +SKIP
    >>> res.center.nmv_standard < res.center.nmv_gaussian  # doctest: +SKIP
    True
    """
    from ..weighting.filters import WEIGHTINGS, wab_matrices

    V = kmh_to_ms(speed_kmh)
    speed_kmh = float(speed_kmh)
    duration_s = positive("duration_s", duration_s, "s")
    if duration_s < BLOCK_S * N_BLOCKS:
        raise ValueError(
            f"duration_s={duration_s:g} s is not allowed: the standard method needs at least "
            f"{N_BLOCKS} x {BLOCK_S:g} s = {N_BLOCKS * BLOCK_S:g} s"
        )
    fs = positive("fs", fs, "Hz")
    if fs < 100.0:
        raise ValueError(f"fs={fs:g} Hz is not allowed: expected a sample rate >= 100 Hz")
    if standard is not None:
        weighting = standard
    weighting = one_of("weighting", weighting, WEIGHTINGS)
    from .indices import RIDE_INDICES

    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    if ix.name != "nmv":
        if weighting not in ("en12299", ix.weighting):
            raise ValueError(f"weighting={weighting!r} is not allowed with index={index!r}: "
                             f"the index fixes the weighting ({ix.weighting!r})")
        weighting = ix.weighting
    # FRA and tabulated spectra: track_profile draws from any spatial_psd
    spec = track if hasattr(track, "spatial_psd") else track_spectrum(track)
    if vehicle is None:
        vehicle = Vehicle.from_paper(k, c, alpha_deg, anti_yaw=anti_yaw)
    # a nonlinear damper would be simulated as its small-amplitude tangent
    refuse_nonlinear(vehicle, "simulate_comfort", "simulate_nonlinear(vehicle, speed_kmh)")
    plant = as_plant(vehicle)
    Aw, Bw, Cw, Dw = (np.asarray(x, dtype=float) for x in wab_matrices(weighting))
    lam = np.concatenate([np.linalg.eigvals(plant.A), np.linalg.eigvals(Aw)])
    check_stable(plant.A, "the vehicle")
    if warmup_s is None:
        warmup_s = _WARMUP_DECAY / float(np.min(-lam.real))
    else:
        warmup_s = float(warmup_s)
        if not (math.isfinite(warmup_s) and warmup_s >= 0.0):
            raise ValueError(f"warmup_s={warmup_s!r} is not allowed: expected a finite value >= 0")

    shifts = plant.distances.tolist()  # d_j (m) behind the leading wheelset, exact
    n_eval = int(round(duration_s * fs))
    n_warm = int(math.ceil(warmup_s * fs))
    N = n_warm + n_eval + 1
    dx = V / fs
    prof = track_profile(spec, length_m=N * dx + max(shifts) + 10.0, dx=dx, seed=seed)
    L = max(1, math.ceil(HOLD_RATE_HZ / fs))  # integrate at L fs >= HOLD_RATE_HZ
    held = _held_input_profile(prof, L)
    nf = (N - 1) * L + 1
    nw = plant.nw  # inputs: z_w1..z_wN then zdot_w1..zdot_wN
    U = np.zeros((2 * nw, nf))
    for j, d in enumerate(shifts):
        U[j] = held.elevation(d)[:nf]
        U[nw + j] = V * held.slope(d)[:nf]

    out = PointMap()
    for r, name in enumerate(plant.points):
        sysd = discretise(*_augmented(plant.A, plant.B, plant.Ca[r], plant.Da[r],
                                      Aw, Bw, Cw, Dw), 1.0 / (L * fs))
        y = _run_discrete(*sysd, U)[:, ::L][:, n_warm + 1:]
        if not np.all(np.isfinite(y)):
            raise ArithmeticError(f"the simulation at {name} produced non-finite values")
        res = comfort_from_weighted(y[0], fs)
        aw = y[0]
        rms = float(np.sqrt(np.mean(aw**2)))
        is_nmv = ix.name == "nmv"  # the NMV of another weighting is no NMV
        value = ix.value(rms)
        out[name] = PointSimulation(
            rms=rms, nmv_standard=res.nmv if is_nmv else math.nan,
            nmv_gaussian=nmv_from_rms(rms) if is_nmv else math.nan,
            rms_unweighted=float(np.sqrt(np.mean(y[1] ** 2))), block_rms=res.block_rms,
            cc=res.cc, weighted=aw, index_value=value, comfort=ix.scale.classify(value),
        )
    A = getattr(spec, "A", None)
    return SimulationResult(
        out, speed_kmh=speed_kmh, duration_s=n_eval / fs, warmup_s=n_warm / fs, fs=fs,
        seed=seed, track_A=None if A is None else float(A),
        info={"shifts_m": shifts, "profile_length_m": prof.length, "dx_m": dx,
              "hold": f"first-order at {L * fs:g} Hz, compensated", "weighting": weighting},
        index=ix.name,
    )


# --- nonlinear dampers ---------------------------------------------------------------

@dataclass(frozen=True)
class MonteCarloPoint:
    """Monte Carlo statistics at one carbody point (:func:`simulate_nonlinear`).

    Attributes
    ----------
    rms, rms_se : float
        Weighted RMS ``a_w`` (m/s^2), ``sqrt`` of the mean over the realisations of each
        record's mean square, and its standard error (delta method).
    nmv, nmv_se : float
        The Gaussian form ``6 Phi^-1(0.95) a_w`` and its standard error.
    nmv_standard, nmv_standard_se : float
        Mean of the realisations' EN 12299 standard-method NMV and its standard error
        (NaN for records shorter than 300 s).
    rms_unweighted : float
        Unweighted RMS (m/s^2).
    per_realisation : tuple of float
        Each realisation's weighted RMS.
    """

    rms: float
    rms_se: float
    nmv: float
    nmv_se: float
    nmv_standard: float
    nmv_standard_se: float
    rms_unweighted: float
    per_realisation: tuple = field(repr=False, default=())


@dataclass(frozen=True)
class DashpotStatistics:
    """The dashpot velocity of one damper over all realisations.

    Attributes
    ----------
    rms : float
        RMS dashpot velocity (m/s).
    kurtosis : float
        ``E[v^4] / E[v^2]^2`` (3 for a Gaussian velocity).
    ratio : float
        ``rms / v0`` (first knee of the law).
    """

    rms: float
    kurtosis: float
    ratio: float


@dataclass(frozen=True, eq=False)
class NonlinearSimulation:
    """Result of :func:`simulate_nonlinear`.

    Attributes
    ----------
    points : PointMap
        :class:`MonteCarloPoint` per point name (``"center"`` etc. find C, B1, B2).
    dampers : dict
        :class:`DashpotStatistics` per nonlinear element.
    speed_kmh, duration_s, warmup_s, fs : float
    realisations : int
    seeds : tuple of int
    info : dict
    """

    points: PointMap
    dampers: dict
    speed_kmh: float
    duration_s: float
    warmup_s: float
    fs: float
    realisations: int
    seeds: tuple
    info: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> MonteCarloPoint:
        return self.points[name]

    def to_dict(self) -> dict:
        return {
            "model": "nonlinear time-domain simulation (Monte Carlo over track realisations)",
            "speed_kmh": self.speed_kmh, "duration_s": self.duration_s,
            "warmup_s": self.warmup_s, "fs_hz": self.fs, "realisations": self.realisations,
            "seeds": list(self.seeds),
            "points": {n: {"rms": p.rms, "rms_se": p.rms_se, "nmv": p.nmv, "nmv_se": p.nmv_se,
                           "nmv_standard": p.nmv_standard,
                           "nmv_standard_se": p.nmv_standard_se,
                           "rms_unweighted": p.rms_unweighted}
                       for n, p in self.points.items()},
            "dampers": {n: {"rms": d.rms, "kurtosis": d.kurtosis, "sigma_v_over_v0": d.ratio}
                        for n, d in self.dampers.items()},
        }


def simulate_nonlinear(
    vehicle: Vehicle | VehicleDescription,
    speed_kmh: float,
    *,
    realisations: int = 4,
    seed: int = 0,
    duration_s: float = 300.0,
    track: object = "low",
    fs: float = 1000.0,
    warmup_s: float | None = None,
    weighting: str = "en12299",
    batch: int = 4,
) -> NonlinearSimulation:
    """Simulate a vehicle with nonlinear dampers over seeded track realisations.

    The track, its exact wheelset shifts and its compensated first-order hold are those
    of :func:`simulate_comfort` (realisation ``seed + i`` is :func:`simulate_comfort`'s
    ``seed``). The vehicle is the linear one with each nonlinear damper at its
    small-amplitude law, plus the dashpot's departure from it, integrated by
    :class:`~ayd_ss.dampers.nonlinear_dynamics.PiecewiseLinearStepper` (exact linear
    part, implicit piecewise-linear dashpot; A-stable in a fast dashpot state). ``Wab``
    is integrated with the vehicle, as in :func:`simulate_comfort`.

    Parameters
    ----------
    vehicle : Vehicle or VehicleDescription
        Any element may carry a :class:`~ayd_ss.dampers.blow_off.NonlinearDamper`.
    speed_kmh : float
        km/h, in (0, 600].
    realisations : int
        Independent track realisations (at least 2, for a standard error).
    seed : int
        Seed of the first realisation; realisation ``i`` uses ``seed + i``.
    duration_s : float
        Evaluated record per realisation (s), at least 10; the standard-method NMV
        needs 300.
    track : str, float or TrackSpectrum
    fs : float
        Integration and record rate (Hz), at least 400.
    warmup_s : float, optional
        Discarded start (s); default ``12 / min|Re(lambda)|`` of the small-amplitude
        vehicle and ``Wab``.
    weighting : str
    batch : int
        Realisations integrated together (memory: about ``8 batch fs duration_s`` floats
        of input).

    Returns
    -------
    NonlinearSimulation
        Weighted RMS, Gaussian and standard-method NMV with their Monte Carlo standard
        errors at every point, RMS and kurtosis of every dashpot velocity.
    """
    from ..dampers.nonlinear_dynamics import (
        PiecewiseLinearStepper,
        damper_channels,
        nonlinear_elements,
        with_laws,
    )
    from ..model.assembly import assemble
    from ..weighting.filters import WEIGHTINGS, wab_matrices

    V = kmh_to_ms(speed_kmh)
    if isinstance(realisations, bool) or not isinstance(realisations, (int, np.integer)) \
            or realisations < 2:
        raise ValueError(f"realisations={realisations!r} is not allowed: expected an integer "
                         ">= 2 (a standard error needs two)")
    duration_s = positive("duration_s", duration_s, "s")
    if duration_s < 10.0:
        raise ValueError(f"duration_s={duration_s:g} s is not allowed: expected >= 10 s")
    fs = positive("fs", fs, "Hz")
    if fs < HOLD_RATE_HZ:
        raise ValueError(f"fs={fs:g} Hz is not allowed: expected >= {HOLD_RATE_HZ:g} Hz")
    weighting = one_of("weighting", weighting, WEIGHTINGS)
    if isinstance(vehicle, Vehicle):
        desc = vehicle.description
    elif isinstance(vehicle, VehicleDescription):
        desc = vehicle
    else:
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss.Vehicle or "
                         "a VehicleDescription")
    spec = track_spectrum(track)
    laws = nonlinear_elements(desc)
    names = list(laws)
    law_list = [laws[n] for n in names]
    c0 = [law.small_amplitude_damping for law in law_list]
    lin = with_laws(desc, {n: law.equivalent(c) for n, law, c in zip(names, law_list, c0)})
    m = assemble(lin)
    plant = Plant.from_matrices(m, lin)
    chans = damper_channels(lin, m.states, m.A, dict(zip(names, c0)))
    Aw, Bw, Cw, Dw = (np.asarray(x, dtype=float) for x in wab_matrices(weighting))
    check_stable(plant.A, "the vehicle")
    # vehicle and one Wab per point, driven by that point's acceleration
    n, nu = plant.A.shape[0], plant.B.shape[1]
    npt, nwab = len(plant.points), Aw.shape[0]
    N = n + npt * nwab
    A = np.zeros((N, N))
    B = np.zeros((N, nu))
    A[:n, :n], B[:n] = plant.A, plant.B
    Cout = np.zeros((2 * npt, N))
    Dout = np.zeros((2 * npt, nu))
    for k in range(npt):
        o = n + k * nwab
        A[o:o + nwab, :n] = Bw @ plant.Ca[k:k + 1]
        A[o:o + nwab, o:o + nwab] = Aw
        B[o:o + nwab] = Bw @ plant.Da[k:k + 1]
        Cout[k, o:o + nwab] = Cw[0]
        Cout[k, :n] += Dw[0, 0] * plant.Ca[k]
        Dout[k] = Dw[0, 0] * plant.Da[k]
        Cout[npt + k, :n] = plant.Ca[k]
        Dout[npt + k] = plant.Da[k]
    lam = np.concatenate([np.linalg.eigvals(plant.A), np.linalg.eigvals(Aw)])
    if warmup_s is None:
        warmup_s = _WARMUP_DECAY / float(np.min(-lam.real))
    warmup_s = float(warmup_s)
    if not (math.isfinite(warmup_s) and warmup_s >= 0.0):
        raise ValueError(f"warmup_s={warmup_s!r} is not allowed: expected a finite value >= 0")
    stepper = PiecewiseLinearStepper(A, B, chans, law_list, 1.0 / fs)

    shifts = plant.distances.tolist()
    n_eval = int(round(duration_s * fs))
    n_warm = int(math.ceil(warmup_s * fs))
    nsteps = n_warm + n_eval
    dx = V / fs
    seeds = tuple(int(seed) + i for i in range(int(realisations)))
    ms_w = np.empty((len(seeds), npt))
    ms_u = np.empty((len(seeds), npt))
    nmv_std = np.full((len(seeds), npt), math.nan)
    v2 = np.zeros(len(chans))
    v4 = np.zeros(len(chans))
    nb = max(1, int(batch))
    for b0 in range(0, len(seeds), nb):
        group = seeds[b0:b0 + nb]
        R = len(group)
        U = np.empty((nu, R, nsteps + 1))
        nw = plant.nw
        for r, sd in enumerate(group):
            prof = track_profile(spec, length_m=(nsteps + 1) * dx + max(shifts) + 10.0, dx=dx,
                                 seed=sd)
            held = _held_input_profile(prof, 1)
            for j, d in enumerate(shifts):
                U[j, r] = held.elevation(d)[:nsteps + 1]
                U[nw + j, r] = V * held.slope(d)[:nsteps + 1]
        _, Y, vel = stepper.run(np.zeros((N, R)), nsteps, U=lambda i0, i1, U=U: U[:, :, i0:i1 + 1],
                                outputs=Cout)
        Y += np.einsum("pj,jrk->prk", Dout, U)
        Y = Y[:, :, n_warm + 1:]
        vel = vel[:, :, n_warm + 1:]
        if not (np.all(np.isfinite(Y)) and np.all(np.isfinite(vel))):
            raise ArithmeticError("the nonlinear simulation produced non-finite values")
        ms_w[b0:b0 + R] = np.mean(Y[:npt] ** 2, axis=2).T
        ms_u[b0:b0 + R] = np.mean(Y[npt:] ** 2, axis=2).T
        v2 += np.sum(vel ** 2, axis=(1, 2))
        v4 += np.sum(vel ** 4, axis=(1, 2))
        if n_eval / fs >= BLOCK_S * N_BLOCKS:
            for r in range(R):
                for k in range(npt):
                    nmv_std[b0 + r, k] = comfort_from_weighted(Y[k, r], fs).nmv
    nr = len(seeds)
    out = PointMap()
    for k, name in enumerate(plant.points):
        msm = float(np.mean(ms_w[:, k]))
        rms = math.sqrt(msm)
        se = float(np.std(ms_w[:, k], ddof=1) / math.sqrt(nr)) / (2.0 * rms)
        std = nmv_std[:, k]
        out[name] = MonteCarloPoint(
            rms, se, nmv_from_rms(rms), nmv_from_rms(se), float(np.mean(std)),
            float(np.std(std, ddof=1) / math.sqrt(nr)),
            math.sqrt(float(np.mean(ms_u[:, k]))),
            tuple(float(x) for x in np.sqrt(ms_w[:, k])))
    count = nr * n_eval
    dampers = {}
    for i, (nm, law) in enumerate(zip(names, law_list)):
        m2, m4 = v2[i] / count, v4[i] / count
        rms = math.sqrt(m2)
        dampers[nm] = DashpotStatistics(rms, m4 / m2 ** 2 if m2 > 0 else math.nan,
                                        rms / law.knots[0] if law.knots else 0.0)
    A_ = getattr(spec, "A", None)
    return NonlinearSimulation(
        out, dampers, float(speed_kmh), n_eval / fs, n_warm / fs, fs, nr, seeds,
        info={"track_A": None if A_ is None else float(A_), "weighting": weighting,
              "scheme": "exact first-order hold for the linear part, implicit piecewise-"
                        "linear dashpot", "shifts_m": shifts})
