"""``method="frequency"``: the paper's route, by frequency integration.

``var = (1/pi) int_0^inf G(omega) |H(j omega)|^2 d omega`` with the temporal PSD
``G(omega) = S(omega/V)/V`` from the spectrum's ``spatial_psd`` and exact
``e^{-j omega tau_j}``, by Gauss-Legendre panels refined until two successive grids agree.
Independent of the modal decomposition and of the shaping filter (batched linear solves),
so it is the cross-check of the exact method, also for spectra with a pole at the origin
(the acceleration response vanishes like ``omega^2`` there).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..._validation import ConvergenceError

if TYPE_CHECKING:  # pragma: no cover
    from ..operating_point import OperatingPoint
    from ..prepared import PreparedPlant

__all__ = ["track_response", "integrate_variances", "frequency_variances",
           "frequency_method", "DESCRIPTION"]

DESCRIPTION = "frequency integration of G(omega)|H(j omega)|^2 with exact e^{-j omega tau}"


def track_response(prepared: PreparedPlant, omega, taus):
    """Acceleration per unit track irregularity, with exact delays.

    Parameters
    ----------
    prepared : PreparedPlant
    omega : ndarray
        rad/s.
    taus : ndarray (nw,)
        Wheelset delays (s).

    Returns
    -------
    H : ndarray (len(omega), npoints)
        ``a_p(j omega) / eta(j omega)`` (1/s^2), ``sum_j e^{-j omega tau_j}
        (H_z,pj + j omega H_zdot,pj)``, by batched linear solves.
    Hw : ndarray (len(omega),)
        The comfort weighting ``Wab(j omega)``.
    """
    plant = prepared.plant
    omega = np.asarray(omega, dtype=float)
    s = 1j * omega
    A, B = plant.A, plant.B
    n, nw = A.shape[0], plant.nw
    # vehicle: a = Ca (sI - A)^-1 B u + Da u, batched solves (no eigendecomposition)
    X = np.linalg.solve(s[:, None, None] * np.eye(n)[None] - A[None],
                        np.broadcast_to(B, (len(s),) + B.shape))
    Hv = np.einsum("pn,fnu->fpu", plant.Ca, X) + plant.Da[None]
    # per wheelset: z_j = e^{-s tau_j} eta, zdot_j = s e^{-s tau_j} eta
    delay = np.exp(-s[:, None] * np.asarray(taus, dtype=float)[None, :])  # (f, nw)
    Hsum = np.einsum("fpj,fj->fp", Hv[:, :, :nw] + s[:, None, None] * Hv[:, :, nw:], delay)
    Aw, Bw, Cw, _ = prepared.wab
    m = Aw.shape[0]
    Xw = np.linalg.solve(s[:, None, None] * np.eye(m)[None] - Aw[None],
                         np.broadcast_to(Bw, (len(s),) + Bw.shape))
    Hw = np.einsum("m,fm->f", Cw[0], Xw[:, :, 0])
    return Hsum, Hw


def temporal_psd(spectrum, omega, speed: float) -> np.ndarray:
    """``G(omega) = S(omega / V) / V`` from the protocol's ``spatial_psd`` (m^2 s/rad)."""
    return np.asarray(spectrum.spatial_psd(np.asarray(omega) / speed), dtype=float) / speed


def panel_variances(prepared: PreparedPlant, edges, speed: float, spectrum, taus):
    """Weighted then unweighted variances of each panel of ``edges`` (8-point
    Gauss-Legendre).

    Returns
    -------
    ndarray (len(edges) - 1, 2 npoints)
    """
    return _panels(prepared, edges[:-1], edges[1:], speed, spectrum, taus)


def _panels(prepared: PreparedPlant, lo, hi, speed: float, spectrum, taus):
    """Variances of the panels ``[lo_i, hi_i]``, (len(lo), 2 npoints)."""
    x, wgt = np.polynomial.legendre.leggauss(8)
    a, b = lo[:, None], hi[:, None]
    omega = ((b - a) / 2 * x[None, :] + (b + a) / 2).ravel()
    weights = ((b - a) / 2 * wgt[None, :]).ravel()
    Hsum, Hw = track_response(prepared, omega, taus)
    G = temporal_psd(spectrum, omega, speed)
    integrand_u = weights[:, None] * G[:, None] * np.abs(Hsum) ** 2 / np.pi
    integrand_w = integrand_u * (np.abs(Hw) ** 2)[:, None]
    both = np.concatenate([integrand_w, integrand_u], axis=1)
    return both.reshape(len(lo), 8, -1).sum(1)


def integrate_variances(prepared: PreparedPlant, edges, speed: float, spectrum, taus):
    """Weighted then unweighted variances by 8-point Gauss-Legendre panels on ``edges``.

    Returns
    -------
    ndarray (2 npoints,)
    """
    return panel_variances(prepared, edges, speed, spectrum, taus).sum(0)


def frequency_variances(prepared: PreparedPlant, speed: float, spectrum, taus, *,
                        rtol: float = 1e-10, max_points: int = 600_000):
    """Variances at one speed by refined frequency integration.

    Returns
    -------
    (ndarray, ndarray)
        Weighted and unweighted variances per point.

    Raises
    ------
    ConvergenceError
        If the grid needed exceeds ``max_points`` (a very lightly damped response).
    """
    taus = np.asarray(taus, dtype=float)
    lam = np.linalg.eigvals(prepared.plant.A)
    mu = np.linalg.eigvals(prepared.wab[0])
    poles = np.concatenate([lam, mu])
    # Panel width resolves the narrowest resonance and the fastest delay oscillation.
    width = max(np.min(np.abs(poles.real)), 1e-3)
    h = min(width, 1.0 / max(float(np.max(taus)), 1e-9), 2.0)
    w_uniform = 2 * np.pi * 60.0
    tail = _tail_edges(poles, w_uniform, lam)
    if (int(math.ceil(w_uniform / h)) + len(tail)) * 8 > max_points:
        # a pole so slow that one panel width everywhere is too fine: panels of the
        # other scales, refined geometrically around each slow pole only
        graded = _graded_edges(poles, min(1.0 / max(float(np.max(taus)), 1e-9), 2.0),
                               w_uniform)
    else:
        graded = np.linspace(0.0, w_uniform, int(math.ceil(w_uniform / h)) + 1)
    base = np.concatenate([graded, tail[1:]])
    # Adaptive bisection over the whole band: a panel is kept once its two halves agree
    # with it, the others are halved again; the sum of the changes bounds the error.
    lo, hi = base[:-1], base[1:]
    coarse = _panels(prepared, lo, hi, speed, spectrum, taus)
    done, kept_err = np.zeros(coarse.shape[1]), 0.0
    rel, npanels = math.inf, len(lo)
    for _ in range(60):
        mid = (lo + hi) / 2
        fine = _panels(prepared, np.concatenate([lo, mid]), np.concatenate([mid, hi]),
                       speed, spectrum, taus)
        left, right = fine[:len(lo)], fine[len(lo):]
        pair = left + right
        scale = np.maximum(np.abs(done + pair.sum(0)), 1e-300)
        err = np.max(np.abs(pair - coarse) / scale, axis=1)
        rel = kept_err + float(err.sum())
        if rel < rtol:
            total = done + pair.sum(0)
            return total[:len(total) // 2], total[len(total) // 2:]
        # keep the panels of smallest change within half the remaining budget
        order = np.argsort(err)
        within = np.cumsum(err[order]) <= (rtol - kept_err) / 2
        split = np.ones(len(lo), dtype=bool)
        split[order[within]] = False
        kept_err += float(err[~split].sum())
        done = done + pair[~split].sum(0)
        npanels += int(split.sum())
        if npanels * 8 > max_points:
            raise ConvergenceError(
                f"frequency method did not converge within {max_points} points "
                f"(relative change {rel:.2e} > {rtol:g}): the response is too lightly "
                "damped for integration on a grid; use method='exact'")
        lo = np.concatenate([lo[split], mid[split]])
        hi = np.concatenate([mid[split], hi[split]])
        coarse = np.concatenate([left[split], right[split]])
    raise ConvergenceError(
        f"frequency method did not converge (relative change {rel:.2e} > {rtol:g})")


def _graded_edges(poles: np.ndarray, h_max: float, w_end: float) -> np.ndarray:
    """Panel edges on ``[0, w_end]``: width at most ``h_max`` and at most the damping
    ``|Re p|`` of every pole resolved in the grid, refined geometrically (factor 2) toward
    the peak ``|Im p|`` of each pole slower than that (its response varies on the scale
    ``|Re p|`` near the peak only)."""
    sig = np.abs(poles.real)
    fast = sig[sig >= 1e-2]
    h = min(h_max, float(fast.min()) if fast.size else h_max)
    parts = [np.linspace(0.0, w_end, int(math.ceil(w_end / h)) + 1)]
    for p, sg in zip(poles, sig):
        if sg >= h:
            continue
        w0 = abs(float(p.imag))
        steps = sg * 2.0 ** np.arange(-2, max(1, int(math.ceil(math.log2(h / sg)))) + 1)
        ring = np.concatenate([w0 - steps[::-1], [w0], w0 + steps])
        parts.append(ring[(ring > 0.0) & (ring < w_end)])
    edges = np.unique(np.concatenate(parts))
    return edges


def _tail_edges(poles: np.ndarray, w_start: float, vehicle: np.ndarray) -> np.ndarray:
    """Panel edges from ``w_start`` to ``1e3`` times the largest ``|p|`` of the
    ``vehicle`` poles (at least ``2 pi 1e4`` rad/s; the comfort weighting is a low-pass,
    it only shortens the band), 2 % apart, with geometric rings down to ``|Re p| / 4`` around the
    peak of every lightly damped pole above ``w_start`` (a few panels per half-power
    bandwidth ``2 |Re p|``)."""
    top = max(2 * np.pi * 1e4, 1e3 * float(np.abs(vehicle).max()))
    n = int(math.ceil(math.log(top / w_start) / math.log(1.02)))
    parts = [np.geomspace(w_start, top, n + 1)]
    for p in poles:
        sg, w0 = abs(float(p.real)), abs(float(p.imag))
        if w0 <= w_start or sg >= 0.02 * w0:
            continue
        steps = sg * 2.0 ** np.arange(-2, int(math.ceil(math.log2(0.02 * w0 / sg))) + 1)
        ring = np.concatenate([w0 - steps[::-1], [w0], w0 + steps])
        parts.append(ring[(ring > w_start) & (ring < top)])
    return np.unique(np.concatenate(parts))


def _split(edges: np.ndarray, n: int) -> np.ndarray:
    """Each panel of ``edges`` cut into ``n`` equal panels."""
    if n == 1:
        return edges
    t = np.arange(n) / n
    inner = edges[:-1, None] + np.diff(edges)[:, None] * t[None, :]
    return np.concatenate([inner.ravel(), edges[-1:]])


def frequency_method(prepared: PreparedPlant, point: OperatingPoint, *, pade=None):
    """The registered ``"frequency"`` method: :func:`frequency_variances` per speed of
    ``point``."""
    spectrum = point.spectrum
    out = [frequency_variances(prepared, v, spectrum, prepared.plant.delays(v))
           for v in point.speeds.tolist()]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])
