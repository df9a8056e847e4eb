"""EN 12299 in the time domain: the digital realisation of a frequency weighting.

:func:`weight_acceleration` passes a sampled vertical acceleration through the analog
weighting ``Wab`` (docs/model.md#model-filters), or any weighting of
:data:`ayd_ss.weighting.filters.WEIGHTINGS`. **Realisation:** the samples are
interpolated by a factor :data:`OVERSAMPLE` with a linear-phase (zero-delay) Kaiser
low-pass, and the weighting is discretised exactly at that rate for a piecewise-linear
input (first-order hold, matrix exponential); the output is taken at the original sample
times. Interpolation and filtering are folded into one recursion at the original rate
(one first-order complex filter per mode of ``Wab``), so the cost and memory do not grow
with the oversampling. **Error:** the plain first-order hold at ``fs`` multiplies a
component at ``f`` by about ``sinc^2(f/fs)`` and adds the aliased images of the hold; at
``fs = 100`` Hz that is ``-3.3 %`` at 10 Hz and ``-20 %`` at 25 Hz. The interpolated
realisation is within :data:`WAB_TOLERANCE` (0.5 %) of the complex ``Wab(j 2 pi f)`` for
every ``f <= fs/4`` (in fact up to ``0.35 fs``), at every accepted rate; every call checks
this on a grid and raises :class:`ArithmeticError` otherwise (:func:`digital_wab_response`
gives the realised response). Above ``0.35 fs`` the interpolator rolls off (half amplitude
at ``fs/2``): what a logger recorded there is at best half-resolved anyway. Sample rates
below :data:`MIN_FS_HZ` are refused.

The standard method and the indices of a weighted record (``standard_nmv``,
``continuous_comfort``, ``comfort_from_acceleration``, ``index_from_acceleration``...)
are in :mod:`ayd_ss.comfort.standard_method`; their names are still found here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg

from .._lazy import scipy_signal as signal
from .._validation import one_of, positive

__all__ = [
    "MIN_FS_HZ",
    "OVERSAMPLE",
    "WAB_TOLERANCE",
    "digital_wab_response",
    "discretise",
    "weight_acceleration",
]

# The standard method that lived here, now in ayd_ss.comfort.standard_method (above the
# weightings); looked up on first use so that the old import paths keep working.
_MOVED = frozenset({
    "BLOCK_S", "N_BLOCKS", "ContinuousComfort", "RecordIndex", "StandardComfort",
    "ZoneComfort", "check_record_length", "comfort_from_acceleration",
    "comfort_from_weighted", "continuous_comfort", "index_from_acceleration",
    "standard_nmv",
})

MIN_FS_HZ = 100.0
"""Lowest accepted sample rate, Hz (the weighting matters up to tens of Hz)."""
OVERSAMPLE = 16
"""Interpolation factor of the realisation of ``Wab`` (hold error ``~(pi/64)^2/3`` at fs/4)."""
WAB_TOLERANCE = 5e-3
"""Largest relative error ``|H - Wab| / |Wab|`` of the realisation for ``f <= fs/4``."""
_PASS, _STOP, _ATTEN_DB = 0.35, 0.65, 80.0  # interpolator pass/stop edges (x fs), stopband dB
_CHUNK = 1 << 16  # samples per chunk of the streaming filter


def _signal(name: str, x: object) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name} with shape {a.shape} is not allowed: expected a 1-D array")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise ValueError(
            f"{name}[{bad[0]}]={float(a[bad[0]])!r} is not allowed: expected finite samples "
            f"({bad.size} non-finite in all)"
        )
    return a


def _fs(fs: object) -> float:
    out = positive("fs", fs, "Hz")
    if out < MIN_FS_HZ:
        raise ValueError(
            f"fs={out:g} Hz is not allowed: expected a sample rate >= {MIN_FS_HZ:g} Hz "
            "(the weighting matters up to tens of Hz)"
        )
    return out


def _weighting(weighting: object) -> str:
    from .filters import WEIGHTINGS

    return one_of("weighting", weighting, tuple(WEIGHTINGS))


def discretise(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray, dt: float, method: str = "foh"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact discretisation of ``x' = A x + B u, y = C x + D u`` for a held input.

    ``x[n+1] = Ad x[n] + B0 u[n] + B1 u[n+1]``, ``y[n] = C x[n] + D u[n]``; exact when
    ``u`` is piecewise linear between samples (``"foh"``) or piecewise constant
    (``"zoh"``, then ``B1 = 0``).

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        Continuous-time matrices.
    dt : float
        Sample interval (s).
    method : {"foh", "zoh"}

    Returns
    -------
    tuple of numpy.ndarray
        ``Ad, B0, B1, C, D``.
    """
    method = one_of("method", method, ("foh", "zoh"))
    dt = positive("dt", dt, "s")
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = B.shape
    # expm([[A, B, 0], [0, 0, I/dt], [0, 0, 0]] dt) = [[Ad, G1, G2], [0, I, I], [0, 0, I]]
    # with G1 = int_0^dt e^{As} ds B and G2 = (1/dt) int_0^dt e^{A(dt-s)} B s ds.
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n] = A * dt
    M[:n, n:n + m] = B * dt
    M[n:n + m, n + m:] = np.eye(m)
    E = linalg.expm(M)
    Ad, G1, G2 = E[:n, :n], E[:n, n:n + m], E[:n, n + m:]
    if method == "zoh":
        return Ad, G1, np.zeros_like(G1), np.asarray(C, float), np.asarray(D, float)
    return Ad, G1 - G2, G2, np.asarray(C, float), np.asarray(D, float)


def _run_discrete(Ad, B0, B1, C, D, u: np.ndarray) -> np.ndarray:
    """Run the held-input recursion from rest; ``u`` is (N,) or (m, N); returns ``y`` (p, N)."""
    u = np.asarray(u, dtype=float)
    U = u[None, :] if u.ndim == 1 else u
    v = B0 @ U[:, :-1] + B1 @ U[:, 1:]  # drive of x[n+1]
    lam, V = np.linalg.eig(Ad)
    if np.linalg.cond(V) < 1e8:
        # modal recursion: one first-order complex filter per mode, in C (lfilter)
        w = np.linalg.solve(V, v)
        xi = np.zeros((lam.size, U.shape[1]), dtype=complex)
        for k, lk in enumerate(lam):
            xi[k, 1:] = signal.lfilter([1.0], [1.0, -lk], w[k])
        y = (C @ V @ xi).real
    else:  # defective or ill-conditioned modes: plain loop
        x = np.zeros(Ad.shape[0])
        y = np.empty((C.shape[0], U.shape[1]))
        y[:, 0] = 0.0
        for i in range(U.shape[1] - 1):
            x = Ad @ x + v[:, i]
            y[:, i + 1] = C @ x
    return y + D @ U


@dataclass(frozen=True, eq=False)
class _Realisation:
    """``Wab`` at the original rate: ``y = Re sum_k lfilter(b_k, [1, -mu_k], x_lead) + d * x_lead``.

    ``x_lead[n] = x[n + lead]``: the interpolator is zero-phase, so it looks ``lead``
    samples ahead.
    """

    mu: np.ndarray  # (modes,) poles at the original rate, exp(lambda_k T)
    b: np.ndarray  # (modes, taps) complex numerators, output weights folded in
    d: np.ndarray  # (taps,) real FIR of the direct term
    lead: int


def _interpolator(L: int) -> tuple[np.ndarray, int]:
    """Kaiser low-pass at ``L fs``, gain ``L``, ``2 K L + 1`` taps centred on ``K L``."""
    width = (_STOP - _PASS) * 2.0 / L  # transition, in units of the high-rate Nyquist
    ntaps, beta = signal.kaiserord(_ATTEN_DB, width)
    K = int(np.ceil((ntaps - 1) / (2 * L)))
    h = signal.firwin(2 * K * L + 1, 1.0 / L, window=("kaiser", beta)) * L
    return h, K


def _realise(weighting: str, fs: float, method: str) -> _Realisation:
    from .filters import wab_matrices

    L = OVERSAMPLE
    h, K = _interpolator(L)
    D0 = K * L
    Ad, B0, B1, C, D = discretise(*wab_matrices(weighting), 1.0 / (L * fs), method)
    lam, V = np.linalg.eig(Ad)
    if np.linalg.cond(V) > 1e8:
        raise ArithmeticError("the modes of the discretised weighting are ill-conditioned")
    beta0 = np.linalg.solve(V, B0[:, 0])
    beta1 = np.linalg.solve(V, B1[:, 0])
    cv = (np.asarray(C, float) @ V)[0]
    # decimated state s[n] = xi[nL + D0]: s[n+1] = lam^L s[n] + sum_i q[i] v[nL + D0 + i]
    i = np.arange(L + 1)
    pw = lam[:, None] ** (L - 1 - i[None, :]).clip(min=0)
    q = np.where(i < L, beta0[:, None] * pw, 0.0) + np.where(
        i >= 1, beta1[:, None] * lam[:, None] ** (L - i[None, :]), 0.0)
    # v[m] = sum_p x[p] h[m - pL]  ->  drive d[n] = sum_r g[r] x[n - r], r = -K-1 .. K
    r = np.arange(-K - 1, K + 1)
    idx = r[:, None] * L + D0 + i[None, :]
    hv = np.where((idx >= 0) & (idx < h.size), h[idx.clip(0, h.size - 1)], 0.0)
    g = q @ hv.T  # (modes, 2K + 2)
    # s[n] = sum_j mu^j d[n-1-j]: one sample of delay, then lead K: numerator taps 0..2K+1
    b = cv[:, None] * g
    d = float(np.asarray(D)[0, 0]) * h[np.arange(2 * K + 1) * L]
    return _Realisation(mu=lam**L, b=b, d=d, lead=K)


def _response(real: _Realisation, f_hz: np.ndarray, fs: float) -> np.ndarray:
    zinv = np.exp(-2j * np.pi * np.asarray(f_hz, float) / fs)
    taps = zinv[:, None] ** np.arange(real.b.shape[1])[None, :]
    num = taps @ real.b.T  # (f, modes)
    H = np.sum(num / (1.0 - real.mu[None, :] * zinv[:, None]), axis=1)
    H = H + taps[:, :real.d.size] @ real.d
    return H * zinv ** (-real.lead)


def _analog_wab(weighting: str, f_hz: np.ndarray) -> np.ndarray:
    from .filters import wab_matrices

    A, B, C, D = (np.asarray(m, float) for m in wab_matrices(weighting))
    s = 2j * np.pi * np.asarray(f_hz, float)
    eye = np.eye(A.shape[0])
    return np.array([(C @ np.linalg.solve(sk * eye - A, B))[0, 0] for sk in s]) + D[0, 0]


def _verified(weighting: str, fs: float, method: str) -> _Realisation:
    real = _realise(weighting, fs, method)
    f = np.linspace(0.01, 0.25, 241) * fs
    err = np.abs(_response(real, f, fs) / _analog_wab(weighting, f) - 1.0)
    if not np.all(np.isfinite(err)) or err.max() > WAB_TOLERANCE:
        raise ArithmeticError(
            f"the digital Wab at fs={fs:g} Hz deviates by {err.max():.3g} from the analog "
            f"one (allowed {WAB_TOLERANCE:g}) below fs/4"
        )
    return real


def digital_wab_response(
    f_hz: object, fs: float, *, weighting: str = "en12299", method: str = "foh"
) -> np.ndarray:
    """Frequency response of the digital ``Wab`` that :func:`weight_acceleration` applies.

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz), ``0 <= f <= fs/2``.
    fs : float
        Sample rate (Hz), >= :data:`MIN_FS_HZ`.
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS`.
    method : {"foh", "zoh"}
        Hold at the oversampled rate.

    Returns
    -------
    numpy.ndarray
        Complex ``H(e^{j 2 pi f / fs})``; compare with ``Wab(j 2 pi f)``.

    Examples
    --------
    >>> import numpy as np
    >>> from ayd_ss.weighting.filters import wab
    >>> H = digital_wab_response([10.0, 25.0], 100.0)
    >>> Wab = wab()(2j * np.pi * np.array([10.0, 25.0]))
    >>> bool(np.all(np.abs(H / Wab - 1) < 0.005))
    True
    """
    fs = _fs(fs)
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    if np.any(~np.isfinite(f)) or np.any(f < 0) or np.any(f > fs / 2):
        raise ValueError(f"f_hz={f_hz!r} is not allowed: expected frequencies in [0, fs/2]")
    return _response(_realise(_weighting(weighting), fs, one_of("method", method,
                                                                  ("foh", "zoh"))), f, fs)


def weight_acceleration(
    accel: object,
    fs: float,
    *,
    weighting: str = "en12299",
    method: str = "foh",
    remove_mean: bool = True,
) -> np.ndarray:
    """Weight a sampled vertical acceleration with ``Wab`` (EN 12299 or ISO 8041 set).

    Accurate to :data:`WAB_TOLERANCE` (0.5 %) of the complex ``Wab(j omega)`` for every
    sinusoid up to ``fs/4`` at every accepted rate (see the module docstring; the check
    runs on every call).

    Parameters
    ----------
    accel : array_like
        Vertical acceleration samples, m/s^2, uniformly sampled at ``fs``.
    fs : float
        Sample rate (Hz), >= :data:`MIN_FS_HZ`.
    weighting : str
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (``"en12299"``,
        ``"iso8041"``, ``"iso2631"``, ``"sperling"``); the realisation is checked against
        that weighting's analog response.
    method : {"foh", "zoh"}
        Hold assumed between the oversampled points.
    remove_mean : bool
        Subtract the mean first. ``Wab`` has zero gain at DC, so this only removes the
        start-up transient a constant (gravity, offset) would cause.

    Returns
    -------
    numpy.ndarray
        Weighted acceleration ``a_w`` (m/s^2), same length, filter started at rest.

    Raises
    ------
    ArithmeticError
        If the realised response is not within 0.5 % of ``Wab`` below ``fs/4``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 20, 1 / 500)
    >>> aw = weight_acceleration(np.sin(2 * np.pi * 4.0 * t), 500.0)
    >>> aw.shape
    (10000,)
    """
    a = _signal("accel", accel)
    fs = _fs(fs)
    weighting = _weighting(weighting)
    method = one_of("method", method, ("foh", "zoh"))
    if a.size < 2:
        raise ValueError(f"len(accel)={a.size} is not allowed: expected at least 2 samples")
    real = _verified(weighting, fs, method)
    mean = float(a.mean()) if remove_mean else 0.0
    n, lead = a.size, real.lead
    out = np.empty(n)
    zi = np.zeros((real.mu.size, real.b.shape[1] - 1), dtype=complex)
    zd = np.zeros(real.d.size - 1)
    # stream x[n + lead] (zeros past the end) through the filters, chunk by chunk
    for start in range(0, n, _CHUNK):
        stop = min(start + _CHUNK, n)
        seg = np.zeros(stop - start)
        hi = min(stop + lead, n)
        if start + lead < hi:
            seg[: hi - start - lead] = a[start + lead:hi] - mean
        y, zd = signal.lfilter(real.d, [1.0], seg, zi=zd)
        for k in range(real.mu.size):
            yk, zi[k] = signal.lfilter(real.b[k], [1.0, -real.mu[k]], seg, zi=zi[k])
            y += yk.real
        out[start:stop] = y
    return out


def __getattr__(name: str):
    if name in _MOVED:
        from ..comfort import standard_method

        return getattr(standard_method, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _MOVED)
