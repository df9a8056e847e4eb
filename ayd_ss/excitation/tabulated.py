"""The user's own track spectrum: a PSD table fitted by a stable, minimum-phase shaping filter.

Table convention (ORE B176, docs/model.md#model-track): wavenumber ``omega_rad_per_m`` (rad/m)
and PSD
``psd_m2_per_rad_per_m`` with ``var = (1/pi) int_0^inf S dOmega``. A one-sided table in
cycles/m (``var = int P df``) converts as ``Omega = 2 pi f``, ``S = P / 2``
(:mod:`ayd_ss.excitation.measured` does this for Welch estimates).

Model. ``S`` is fitted on the table's wavenumber range by

    S_fit(Omega) = g^2 prod_i (Omega^2 + z_i^2) / prod_k (Omega^2 + p_k^2)
                   * prod_j R_j(Omega),
    R_j(Omega) = ((wz_j^2 - Omega^2)^2 + (2 zz_j wz_j Omega)^2)
                 / ((wp_j^2 - Omega^2)^2 + (2 zp_j wp_j Omega)^2),

``n`` real poles ``p_k > 0``, ``n - 2`` real zeros ``z_i > 0`` and ``m`` resonances (a
complex pair of zeros and one of poles, ``wz, wp > 0``, damping ratios ``zz, zp > 0``; a
bump where ``zz > zp``, a dip where ``zz < zp``). The spectral factor
``H(sigma) = g prod (sigma + z_i) / prod (sigma + p_k) * prod (sigma^2 + 2 zz wz sigma +
wz^2) / (sigma^2 + 2 zp wp sigma + wp^2)`` is then stable and minimum-phase by construction,
and falls as ``Omega^-2`` (``S ~ Omega^-4``) beyond the table, so that both ``eta`` and
``eta'`` are stationary with finite variance. The parameters (logarithms of ``g^2`` and of
every corner and damping ratio) minimise ``ln S_fit - ln S`` at the table points, weighted by
their share of ``ln Omega`` (scipy's ``least_squares``).

Judging the fit. What matters is not the worst dB but the variance a vehicle sees. The fit is
judged at a speed ``V`` by a weighted variance over the band that matters there: the
comfort-weighted vertical acceleration of a point that follows the track,

    I(V) = int S(Omega) |Wab(Omega V)|^2 (Omega V)^4 dOmega   over 0.4 <= f <= 80 Hz,

with ``Wab`` the EN 12299 ``Wb`` weighting with its band limitation and
``f = Omega V / (2 pi)`` (:data:`COMFORT_BAND_HZ`), for ``S_fit`` and for the table
(:class:`TablePSD`, interpolated in log-log). The error is ``sum_b |I_fit,b - I_table,b| /
I_table`` over the octave bands ``b`` of ``f``: a vehicle weights the octaves differently from
the proxy, so errors of opposite sign in different octaves must not cancel (judged by the
whole-band integral alone, a fit 0.6 % off the peaked table of the tests was 1.2 % off a
carbody's variance); inside an octave they may (the noise of a measured table averages out).
The proxy is vehicle-independent, so one fit serves every vehicle, and it is cheap (a fit is
judged at 19 speeds; the frequency method on the table itself takes about 10 s a vehicle and
speed). It gives the short wavelengths more weight than a suspended carbody does, so a fit
that passes it reproduces what a carbody feels at least as well.

The model. The real order ``n`` (2 to 8) is the smallest whose RMS log error is within 10 % of
the best one (or within 0.02 dB); while the worst error over the judged speeds (every speed up
to 600 km/h where the table covers the band, below) exceeds ``tolerance`` (1 %), resonances
are added one at a time where the log residual is largest (up to ``max_order`` poles in all);
if none passes, the model with the smallest error is kept.

At run time (:meth:`TabulatedSpectrum.shaping_matrices`,
:meth:`~TabulatedSpectrum.temporal_psd`) the error at the actual speed is checked again (above
``tolerance``: refused), with the share of ``I(V)`` from wavenumbers outside the table (the
table extrapolated by its end slopes). That share and the uncovered wavelengths are always
reported (:meth:`TabulatedSpectrum.fit_error_at`); above :data:`COVERAGE_LIMIT` (half) the
result would rest mostly on extrapolation and the run is refused; a table that covers no
speed's band is refused when it is read. The coverage limit is wider than the fit tolerance
on purpose: the proxy's ``Omega^4`` overstates the short wavelengths a carbody feels (with
the reference vehicle, wavelengths below 0.63 m carry 60 % of ``I`` at 30 km/h but 1e-3 of
the weighted carbody variance), and a table ending at 0.63 m must stay usable at ordinary
speeds.

At speed ``V`` the time-domain filter is ``W(s) = H(s/V)/sqrt(V)``, realised as a cascade of
first- and second-order sections (``x' = V A x + sqrt(V) B w``, outputs ``eta`` and
``eta'``): ``|W(j omega)|^2 = S_fit(omega/V)/V``, the protocol of :class:`ayd_ss.TrackSpectrum`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.optimize import least_squares

from .._validation import positive
from ..io.track_files import PSD_COLUMNS, read_psd_csv  # the file format lives in ayd_ss.io

__all__ = [
    "BandFitError",
    "FitError",
    "TabulatedSpectrum",
    "TablePSD",
    "fit_track_psd",
    "read_psd_csv",
    "PSD_COLUMNS",
    "FIT_TOLERANCE",
    "COVERAGE_LIMIT",
]

FIT_TOLERANCE = 0.01
"""Largest relative error of the weighted variance accepted."""

COVERAGE_LIMIT = 0.5
"""Largest share of the weighted variance from wavenumbers outside the table accepted."""

COMFORT_BAND_HZ = (0.4, 80.0)
"""Temporal frequencies (Hz) whose wavenumbers a table must cover (named in messages)."""

_F_GRID = np.geomspace(*COMFORT_BAND_HZ, 1200)  # Hz
_SPEEDS = np.geomspace(10.0, 600.0, 19) / 3.6  # m/s: the speeds a fit is judged at

Matrices = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _proxy_weight() -> np.ndarray:
    from ..weighting.filters import weighting_response

    w = 2 * math.pi * _F_GRID
    return np.abs(weighting_response(_F_GRID, "wab", "en12299")) ** 2 * w**4 * _F_GRID


def _integral(values: np.ndarray) -> float:
    return float(np.trapezoid(values, np.log(_F_GRID)))


@dataclass(frozen=True)
class FitError:
    """How well the rational spectrum fits the table (module docstring, "Judging the fit").

    Attributes
    ----------
    rms_db, max_db : float
        RMS and largest ``|10 log10(S_fit / S)|`` (dB) at the table points, weighted by share
        of ``ln Omega``.
    variance_ratio : float
        ``int S_fit / int S`` over the table's range (trapezoid in ``Omega``).
    order : int
        Number of poles (real ones plus two per resonance).
    variance_error : float
        Largest relative error of the weighted variance ``I(V)`` over the judged speeds
        (``nan`` if the table covers no speed's band).
    speeds_kmh : tuple of float
        The lowest and highest judged speed (km/h); empty if none.
    """

    rms_db: float
    max_db: float
    variance_ratio: float
    order: int
    variance_error: float = math.nan
    speeds_kmh: tuple = ()


@dataclass(frozen=True)
class BandFitError:
    """The fit judged at one speed (:meth:`TabulatedSpectrum.fit_error_at`).

    Attributes
    ----------
    speed_kmh : float
    variance_error : float
        ``|I_fit(V) / I_table(V) - 1|`` over the wavenumbers the table covers.
    uncovered_share : float
        Share of ``I_table(V)`` from wavenumbers outside the table (end slopes extrapolated).
    band_rad_per_m : tuple of float
        Wavenumbers of the comfort band :data:`COMFORT_BAND_HZ` at this speed.
    uncovered_wavelengths_m : tuple of tuple
        Wavelength ranges (m) of that band outside the table.
    order : int
    tolerance : float
    """

    speed_kmh: float
    variance_error: float
    uncovered_share: float
    band_rad_per_m: tuple
    uncovered_wavelengths_m: tuple
    order: int
    tolerance: float

    @property
    def ok(self) -> bool:
        """Both errors within the tolerance."""
        return (self.variance_error <= self.tolerance
                and self.uncovered_share <= COVERAGE_LIMIT)

    def to_dict(self) -> dict:
        """Plain values (for JSON)."""
        return {"speed_kmh": self.speed_kmh, "variance_error": self.variance_error,
                "uncovered_share": self.uncovered_share, "order": self.order,
                "tolerance": self.tolerance,
                "uncovered_wavelengths_m": [list(r) for r in self.uncovered_wavelengths_m]}

    def summary(self) -> str:
        """One line for the command line."""
        text = (f"fit error {100 * self.variance_error:.2g} % of the weighted variance at "
                f"{self.speed_kmh:g} km/h (order {self.order}, tolerance "
                f"{100 * self.tolerance:g} %)")
        if self.uncovered_wavelengths_m:
            text += (f"; wavelengths {_ranges(self.uncovered_wavelengths_m)} not in the table "
                     f"carry {100 * self.uncovered_share:.2g} %")
        return text


def _ranges(ranges) -> str:
    return ", ".join(f"{a:.3g}-{b:.3g} m" for a, b in ranges)


@dataclass(frozen=True)
class TablePSD:
    """A PSD table used as it is, for the frequency method (it has no shaping filter).

    Inside the table: a monotone cubic (PCHIP) in ``ln S`` over ``ln Omega``, which passes
    through every point and has a continuous slope; outside: straight lines in log-log with
    the end slopes. The smoothness matters: the frequency method refines Gauss-Legendre
    panels until two grids agree to 1e-10, which a kinked (piecewise linear) or truncated
    spectrum does not reach. This is the check of a fit against its own data.

    Parameters
    ----------
    omega, psd : tuple of float
        Wavenumbers (rad/m, increasing) and PSD (m^2/(rad/m), ORE convention).
    name : str
    """

    omega: tuple
    psd: tuple
    name: str = ""

    def spatial_psd(self, Omega: np.ndarray | float) -> np.ndarray:
        """Interpolated ``S(Omega)`` (m^2/(rad/m)), extended by the end slopes."""
        from scipy.interpolate import PchipInterpolator

        x = np.log(np.asarray(self.omega, dtype=float))
        y = np.log(np.asarray(self.psd, dtype=float))
        f = PchipInterpolator(x, y, extrapolate=False)
        d = f.derivative()
        xi = np.log(np.asarray(Omega, dtype=float))
        lo = y[0] + float(d(x[0])) * (xi - x[0])
        hi = y[-1] + float(d(x[-1])) * (xi - x[-1])
        inside = np.clip(xi, x[0], x[-1])
        out = np.where(xi < x[0], lo, np.where(xi > x[-1], hi, f(inside)))
        return np.exp(out)

    def temporal_psd(self, omega: np.ndarray | float, speed: float) -> np.ndarray:
        """``G(omega) = S(omega/V)/V``."""
        V = positive("speed", speed, "m/s")
        return self.spatial_psd(np.asarray(omega, dtype=float) / V) / V


def _uncovered(om0: float, om1: float, V: float) -> tuple[tuple, tuple]:
    """The comfort band's wavenumbers at ``V`` and its wavelength ranges outside the table."""
    lo, hi = (2 * math.pi * f / V for f in COMFORT_BAND_HZ)
    out = []
    if lo < om0:
        out.append((2 * math.pi / min(hi, om0), 2 * math.pi / lo))
    if hi > om1:
        out.append((2 * math.pi / hi, 2 * math.pi / max(lo, om1)))
    return (lo, hi), tuple(sorted(out))


def _band_errors(model_psd, table: TablePSD, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weighted-variance error inside the table and uncovered share, per speed.

    The error is ``sum_b |I_fit,b - I_table,b| / I_table`` over octave bands ``b`` of the
    comfort band: errors of opposite sign in different octaves do not cancel (a vehicle
    weights the octaves differently from the proxy), inside an octave they do (noise of a
    measured table averages out).
    """
    om0, om1 = table.omega[0], table.omega[-1]
    weight = _proxy_weight()
    err = np.empty(len(speeds))
    share = np.empty(len(speeds))
    dlog = np.diff(np.log(_F_GRID))
    octave = np.floor(np.log2(_F_GRID / _F_GRID[0]) * (1 - 1e-12)).astype(int)
    mid = octave[:-1]  # the octave of each trapezoid interval (by its left end)
    for k, V in enumerate(speeds):
        Om = 2 * math.pi * _F_GRID / V
        inside = (Om >= om0) & (Om <= om1)
        st = table.spatial_psd(Om) * weight
        sf = np.where(inside, model_psd(Om) * weight, 0.0)
        sc = np.where(inside, st, 0.0)
        total = _integral(st)
        covered = _integral(sc)
        d = 0.5 * (sf - sc)[1:] * dlog + 0.5 * (sf - sc)[:-1] * dlog
        per_octave = np.bincount(mid, weights=d)
        share[k] = 1.0 - covered / total
        err[k] = float(np.sum(np.abs(per_octave))) / covered if covered > 0 else math.inf
    return err, share


@dataclass(frozen=True)
class TabulatedSpectrum:
    """A track spectrum fitted to a table (:func:`fit_track_psd`, :func:`read_psd_csv`).

    Parameters
    ----------
    gain : float
        ``g`` of the spectral factor ``H(sigma)`` (module docstring).
    poles, zeros : tuple of float
        ``p_k > 0`` (``n`` of them) and ``z_i > 0`` (``n - 2``), rad/m.
    omega, psd : tuple of float
        The table (rad/m; m^2/(rad/m), ORE convention).
    fit_error : FitError
    name : str
    resonances : tuple of tuple
        ``(wz, zz, wp, zp)`` of each resonance (rad/m and damping ratios).
    tolerance : float
        Largest weighted-variance error and uncovered share accepted at a speed.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss import track_spectrum
    >>> om = np.geomspace(0.005, 10.0, 60)
    >>> spec = fit_track_psd(om, track_spectrum("low").spatial_psd(om))
    >>> spec.fit_error.order, spec.fit_error.rms_db < 1e-6
    (2, True)
    >>> spec.fit_error_at(300 / 3.6).ok
    True
    """

    gain: float
    poles: tuple
    zeros: tuple
    omega: tuple
    psd: tuple
    fit_error: FitError
    name: str = ""
    resonances: tuple = ()
    tolerance: float = FIT_TOLERANCE

    def spatial_psd(self, Omega: np.ndarray | float) -> np.ndarray:
        """The fitted ``S_fit(Omega)`` (m^2/(rad/m)), consistent with the shaping filter."""
        return _psd(self.gain, self.poles, self.zeros, self.resonances,
                    np.asarray(Omega, dtype=float))

    def fit_error_at(self, speed: float) -> BandFitError:
        """The fit judged at speed ``V`` (m/s): weighted-variance error and table coverage."""
        V = positive("speed", speed, "m/s")
        err, share = _band_errors(self.spatial_psd, self.table_spectrum(), np.array([V]))
        band, unc = _uncovered(self.omega[0], self.omega[-1], V)
        return BandFitError(3.6 * V, float(err[0]), max(float(share[0]), 0.0), band,
                            unc if share[0] > 1e-6 else (), self.fit_error.order,
                            self.tolerance)

    def check_speed(self, speed: float) -> BandFitError:
        """:meth:`fit_error_at`, refusing (``ValueError``) a speed where it is not ``ok``."""
        e = self.fit_error_at(speed)
        if e.ok:
            return e
        what = f"PSD table {self.name}" if self.name else "the PSD table"
        lo, hi = e.band_rad_per_m
        if e.uncovered_share > COVERAGE_LIMIT:
            raise ValueError(
                f"{what} covers {self.omega[0]:.4g}-{self.omega[-1]:.4g} rad/m (wavelengths "
                f"{2 * math.pi / self.omega[-1]:.3g}-{2 * math.pi / self.omega[0]:.3g} m), "
                f"but at {e.speed_kmh:g} km/h the comfort band {COMFORT_BAND_HZ[0]:g}-"
                f"{COMFORT_BAND_HZ[1]:g} Hz needs {lo:.3g}-{hi:.3g} rad/m: the wavelengths "
                f"{_ranges(e.uncovered_wavelengths_m)} it does not cover carry "
                f"{100 * e.uncovered_share:.3g} % of the weighted variance (allowed "
                f"{100 * COVERAGE_LIMIT:g} %); extend the table")
        raise ValueError(
            f"{what}: the fitted spectrum (order {e.order}) is off by "
            f"{100 * e.variance_error:.3g} % in the weighted variance at {e.speed_kmh:g} km/h "
            f"(allowed {100 * self.tolerance:g} %); use the table itself with "
            "method='frequency' (TabulatedSpectrum.table_spectrum()) or smooth the table")

    def temporal_psd(self, omega: np.ndarray | float, speed: float) -> np.ndarray:
        """``G(omega) = S_fit(omega/V)/V`` (m^2/(rad/s)); refuses a speed the fit does not
        serve (:meth:`check_speed`)."""
        V = positive("speed", speed, "m/s")
        self.check_speed(V)
        return self.spatial_psd(np.asarray(omega, dtype=float) / V) / V

    def table_spectrum(self) -> TablePSD:
        """The table itself (interpolated), for running the frequency method on the data."""
        return TablePSD(self.omega, self.psd, name=f"{self.name} (table)")

    def spatial_matrices(self) -> Matrices:
        """``(A, B, C, D)`` of ``H(sigma)`` over distance: outputs ``eta``, ``d eta/dx``."""
        return _realise(self.gain, self.poles, self.zeros, self.resonances)

    def shaping_matrices(self, speed: float) -> Matrices:
        """``(A, B, C, D)`` from unit-intensity white noise to ``[eta, eta_dot]`` at speed V.

        Parameters
        ----------
        speed : float
            Vehicle speed ``V`` (m/s), > 0; refused where the fit does not serve it
            (:meth:`check_speed`).

        Returns
        -------
        tuple of numpy.ndarray
            ``A`` (n x n, stable), ``B`` (n x 1), ``C`` (2 x n), ``D`` (2 x 1, zero).
        """
        V = positive("speed", speed, "m/s")
        self.check_speed(V)
        A, B, C, D = self.spatial_matrices()
        C = C.copy()
        C[1] *= V  # d eta/dt = V d eta/dx
        return V * A, math.sqrt(V) * B, C, D

    def variance(self, speed: float | None = None) -> float:
        """Variance of ``eta`` (m^2) of the fitted spectrum (speed-independent), by Lyapunov."""
        A, B, C, _ = self.spatial_matrices()
        P = sla.solve_continuous_lyapunov(A, -B @ B.T)
        return float(C[0] @ P @ C[0])


def _psd(gain, poles, zeros, resonances, Omega: np.ndarray) -> np.ndarray:
    O2 = Omega**2
    out = np.full(O2.shape, gain**2)
    for z in zeros:
        out = out * (O2 + z**2)
    for p in poles:
        out = out / (O2 + p**2)
    for wz, zz, wp, zp in resonances:
        out = out * ((wz**2 - O2) ** 2 + 4 * zz**2 * wz**2 * O2) / (
            (wp**2 - O2) ** 2 + 4 * zp**2 * wp**2 * O2)
    return out


def _series(blocks: list[Matrices]) -> Matrices:
    A, B, C, D = blocks[0]
    for A2, B2, C2, D2 in blocks[1:]:
        n1, n2 = A.shape[0], A2.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [B2 @ C, A2]])
        B = np.vstack([B, B2 @ D])
        C = np.hstack([D2 @ C, C2])
        D = D2 @ D
    return A, B, C, D


def _realise(gain, poles, zeros, resonances) -> Matrices:
    """Cascade: lead-lags ``(s + z)/(s + p)``, resonances, then two lags ``1/(s + p)``."""
    def m(*rows):
        return np.array(rows, dtype=float)

    n = len(poles)
    blocks = [(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), m([gain]))]
    for z, p in zip(zeros, poles[: n - 2]):
        blocks.append((m([-p]), m([1.0]), m([z - p]), m([1.0])))
    for wz, zz, wp, zp in resonances:
        # x1 = wp^2/den u, x2 = wp s/den u: states of similar size whatever wp is
        A = m([0.0, wp], [-wp, -2 * zp * wp])
        B = m([0.0], [wp])
        C = m([(wz**2 - wp**2) / wp**2, (2 * zz * wz - 2 * zp * wp) / wp])
        blocks.append((A, B, C, m([1.0])))
    for p in poles[n - 2:]:
        blocks.append((m([-p]), m([1.0]), m([1.0]), m([0.0])))
    A, B, C, _ = _series(blocks)
    # eta' = C A x (C B = 0: the last two sections are strictly proper)
    return A, B, np.vstack([C, C @ A]), np.zeros((2, 1))


def _check_table(omega, psd) -> tuple[np.ndarray, np.ndarray]:
    om = np.asarray(omega, dtype=float)
    ps = np.asarray(psd, dtype=float)
    if om.ndim != 1 or ps.shape != om.shape:
        raise ValueError(f"omega/psd of shapes {om.shape}/{ps.shape} are not allowed: expected "
                         "two 1-D arrays of the same length")
    # name the offending rows first: a short table with bad rows has two faults
    for k, (o, s) in enumerate(zip(om.tolist(), ps.tolist()), start=1):
        if not (math.isfinite(o) and o > 0):
            raise ValueError(f"row {k}: omega={o!r} is not allowed: expected a finite "
                             "wavenumber > 0 rad/m")
        if not (math.isfinite(s) and s > 0):
            raise ValueError(f"row {k}: psd={s!r} is not allowed: expected a finite PSD "
                             "value > 0")
    for k in range(1, om.size):
        if not om[k] > om[k - 1]:
            raise ValueError(f"row {k + 1}: omega={float(om[k])!r} is not allowed: expected "
                             f"wavenumbers strictly increasing (row {k} has "
                             f"{float(om[k - 1])!r})")
    if om.size < 5:
        raise ValueError(f"a table of {om.size} rows is not allowed: expected at least 5")
    return om, ps


def _log_model(theta, O2, n, m):
    """``ln S_fit``; ``theta = [ln g^2, ln p (n), ln z (n-2), (ln wz, ln zz, ln wp, ln zp) m]``."""
    v = np.exp(theta[1:])
    out = theta[0] + np.zeros_like(O2)
    for p in v[:n]:
        out = out - np.log(O2 + p**2)
    for z in v[n: 2 * n - 2]:
        out = out + np.log(O2 + z**2)
    for j in range(m):
        wz, zz, wp, zp = v[2 * n - 2 + 4 * j: 2 * n + 2 + 4 * j]
        out = out + np.log((wz**2 - O2) ** 2 + 4 * zz**2 * wz**2 * O2) - np.log(
            (wp**2 - O2) ** 2 + 4 * zp**2 * wp**2 * O2)
    return out


def _log_jac(theta, O2, n, m):
    J = np.empty((O2.size, theta.size))
    J[:, 0] = 1.0
    v = np.exp(theta[1:])
    for k in range(2 * n - 2):
        J[:, 1 + k] = (-2.0 if k < n else 2.0) * v[k] ** 2 / (O2 + v[k] ** 2)
    for j in range(m):
        i = 2 * n - 2 + 4 * j
        for sign, w, z, col in ((1.0, v[i], v[i + 1], 1 + i), (-1.0, v[i + 2], v[i + 3], 3 + i)):
            w2, z2 = w * w, z * z
            D = (w2 - O2) ** 2 + 4 * z2 * w2 * O2
            J[:, col] = sign * (4 * w2 * (w2 - O2) + 8 * z2 * w2 * O2) / D
            J[:, col + 1] = sign * 8 * z2 * w2 * O2 / D
    return J


def _unpack(theta, n, m) -> tuple[float, tuple, tuple, tuple]:
    v = [float(x) for x in np.exp(theta[1:])]
    res = tuple(tuple(v[2 * n - 2 + 4 * j: 2 * n + 2 + 4 * j]) for j in range(m))
    return float(math.exp(theta[0] / 2)), tuple(v[:n]), tuple(v[n: 2 * n - 2]), res


def _solve(om, ps, theta0, n, m):
    x, y, O2 = np.log(om), np.log(ps), om**2
    w = np.gradient(x)
    w = np.sqrt(w / w.sum())
    corner = (x[0] - 5.0, x[-1] + 5.0)
    damping = (math.log(1e-3), math.log(30.0))
    lo = [-np.inf] + [corner[0]] * (2 * n - 2)
    hi = [np.inf] + [corner[1]] * (2 * n - 2)
    for _ in range(m):
        lo += [corner[0], damping[0], corner[0], damping[0]]
        hi += [corner[1], damping[1], corner[1], damping[1]]
    lo, hi = np.array(lo), np.array(hi)
    theta0 = np.clip(theta0, lo + 1e-9, hi - 1e-9)
    theta0[0] = np.mean(y - _log_model(theta0, O2, n, m))
    res = least_squares(lambda t: w * (_log_model(t, O2, n, m) - y), theta0, bounds=(lo, hi),
                        jac=lambda t: w[:, None] * _log_jac(t, O2, n, m),
                        x_scale="jac", xtol=1e-10, ftol=1e-10, gtol=1e-10,
                        max_nfev=50 * (len(theta0) + 1))
    r = _log_model(res.x, O2, n, m) - y
    rms_db = float(10 / math.log(10) * math.sqrt(np.sum((w * r) ** 2)))
    max_db = float(10 / math.log(10) * np.max(np.abs(r)))
    return res.x, r, rms_db, max_db


def _real_start(om, n) -> np.ndarray:
    """Poles and zeros interleaved over the table's range: p z p z ... p p."""
    x = np.log(om)
    pts = np.linspace(x[0], x[-1], 2 * n)[1:-1] if n > 2 else np.linspace(x[0], x[-1], 4)[1:-1]
    kinds = (["p", "z"] * n)[: 2 * n - 2]
    if n > 2:
        kinds[-1] = "p"
    p0 = [v for v, k in zip(pts, kinds) if k == "p"]
    z0 = [v for v, k in zip(pts, kinds) if k == "z"]
    p0 = (p0 + [pts[-1]] * n)[:n]
    return np.concatenate([[0.0], p0, z0[: n - 2]])


def _with_resonance(theta, r, om) -> np.ndarray:
    """A new resonance where the smoothed log residual ``ln S - ln S_fit`` is largest."""
    d = -np.convolve(r, np.ones(3) / 3, mode="same")
    i = int(np.argmax(np.abs(d)))
    zp = 0.3
    zz = zp * math.exp(d[i] / 2)  # R(w0) = (zz/zp)^2 = e^d
    c = math.log(om[i])
    return np.concatenate([theta, [c, math.log(zz), c, math.log(zp)]])


def fit_track_psd(omega, psd, *, order: int | None = None, name: str = "",
                  max_order: int = 12, tolerance: float = FIT_TOLERANCE) -> TabulatedSpectrum:
    """Fit a stable, minimum-phase rational spectrum to a PSD table (module docstring).

    Parameters
    ----------
    omega : array_like
        Wavenumbers (rad/m), > 0, strictly increasing, at least 5.
    psd : array_like
        ``S(Omega)`` (m^2/(rad/m), ORE convention ``var = (1/pi) int_0^inf S``), > 0.
    order : int, optional
        Number of real poles ``n`` (2 to 8, no resonances); by default chosen as in the module
        docstring, and resonances added until the weighted-variance error is below
        ``tolerance`` at every judged speed.
    name : str
        Label.
    max_order : int
        Most poles of the automatic choice, two per resonance (default 12).
    tolerance : float
        Largest relative weighted-variance error (default :data:`FIT_TOLERANCE`, 1 %),
        checked again at every speed the spectrum is used at.

    Returns
    -------
    TabulatedSpectrum
        With :attr:`~TabulatedSpectrum.fit_error`.

    Raises
    ------
    ValueError
        For a bad table, and for a table that covers the comfort band at no speed up to
        600 km/h (its uncovered wavelengths named).
    """
    om, ps = _check_table(omega, psd)
    if order is not None and (isinstance(order, bool) or order not in range(2, 9)):
        raise ValueError(f"order={order!r} is not allowed: expected an integer 2 ... 8")
    if isinstance(max_order, bool) or not isinstance(max_order, int) or max_order < 2:
        raise ValueError(f"max_order={max_order!r} is not allowed: expected an integer >= 2")
    if not (isinstance(tolerance, (int, float)) and 1e-6 <= tolerance <= 0.5):
        raise ValueError(f"tolerance={tolerance!r} is not allowed: expected 1e-6 ... 0.5")
    table = TablePSD(tuple(om.tolist()), tuple(ps.tolist()), name)
    _, share = _band_errors(table.spatial_psd, table, _SPEEDS)
    judged = _SPEEDS[share <= COVERAGE_LIMIT]
    if judged.size == 0:
        # the speed whose band is nearest the table (in log wavenumber) among the least bad
        centre = math.sqrt(om[0] * om[-1]) / (2 * math.pi * math.sqrt(
            COMFORT_BAND_HZ[0] * COMFORT_BAND_HZ[1]))
        near = np.abs(np.log(_SPEEDS * centre))
        V = _SPEEDS[int(np.lexsort((near, np.round(share, 9)))[0])]
        _, unc = _uncovered(om[0], om[-1], V)
        raise ValueError(
            f"PSD table {name + ' ' if name else ''}covers {om[0]:.4g}-{om[-1]:.4g} rad/m "
            f"(wavelengths {2 * math.pi / om[-1]:.3g}-{2 * math.pi / om[0]:.3g} m): at no "
            f"speed up to 600 km/h does it cover the comfort band {COMFORT_BAND_HZ[0]:g}-"
            f"{COMFORT_BAND_HZ[1]:g} Hz; at best ({3.6 * V:.0f} km/h) the wavelengths "
            f"{_ranges(unc)} are missing, {100 * min(share):.3g} % of the weighted variance "
            f"(allowed {100 * COVERAGE_LIMIT:g} %)")

    def judge(theta, n, m):
        g, p, z, res = _unpack(theta, n, m)
        err, _ = _band_errors(lambda O: _psd(g, p, z, res, O), table, judged)
        return float(err.max())

    candidates = []  # (error, theta, n, m, rms_db, max_db)
    if order is not None:
        th, _, rms, mx = _solve(om, ps, _real_start(om, order), order, 0)
        candidates.append((judge(th, order, 0), th, order, 0, rms, mx))
    else:
        fits = {}
        for n in range(2, min(8, max_order) + 1):
            fits[n] = _solve(om, ps, _real_start(om, n), n, 0)
            if fits[n][2] < 1e-3:  # 0.001 dB: as good as the table's own digits
                break
            # two orders in a row without a 10 % gain: higher ones would fit noise
            if n >= 4 and min(fits[n][2], fits[n - 1][2]) > 0.9 * fits[n - 2][2]:
                break
        best_db = min(f[2] for f in fits.values())
        # the smallest real order within 10 % (or 0.02 dB) of the best: no poles on noise
        n = min(k for k, f in fits.items() if f[2] <= max(1.1 * best_db, best_db + 0.02))
        th, _, rms, mx = fits[n]
        candidates.append((judge(th, n, 0), th, n, 0, rms, mx))
        m = 0
        # then resonances, one at a time where the residual is largest, until it passes
        while candidates[-1][0] > tolerance and n + 2 * (m + 1) <= max_order:
            r = _log_model(th, om**2, n, m) - np.log(ps)
            th, _, rms, mx = _solve(om, ps, _with_resonance(th, r, om), n, m + 1)
            m += 1
            candidates.append((judge(th, n, m), th, n, m, rms, mx))
    # the first (simplest) model within the tolerance, else the best one
    good = [c for c in candidates if c[0] <= tolerance]
    err, theta, n, m, rms_db, max_db = good[0] if good else min(candidates, key=lambda c: c[0])
    gain, poles, zeros, res = _unpack(theta, n, m)
    ratio = float(np.trapezoid(_psd(gain, poles, zeros, res, om), om) / np.trapezoid(ps, om))
    fe = FitError(rms_db, max_db, ratio, n + 2 * m, err,
                  (float(3.6 * judged[0]), float(3.6 * judged[-1])))
    return TabulatedSpectrum(gain=gain, poles=poles, zeros=zeros, omega=table.omega,
                             psd=table.psd, fit_error=fe, name=name, resonances=res,
                             tolerance=float(tolerance))
