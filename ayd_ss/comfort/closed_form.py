"""When the closed-form exact-delay variance may answer: the acceptance policy, in one place.

The kernel (:mod:`ayd_ss.comfort.kernel`) computes the closed form for stacks of plants at
many speeds; whether a (plant, speed) result is accepted is decided here, for every
caller, by :func:`vehicle_ok`, :func:`track_ok` and :func:`error_estimate` with the
thresholds of one :class:`~ayd_ss.options.Policy`: an ill-conditioned eigenvector matrix,
a vehicle pole on a weighting pole, a track-filter pole on a path pole, the two track poles
on each other or an error estimate above ``policy.accuracy_limit`` send the configuration
to the robust Gramian + ``expm`` route (:mod:`ayd_ss.comfort.robust`), where
:func:`accuracy_verdict` decides again on that route's own estimate.
"""

from __future__ import annotations

import warnings
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager

import numpy as np

from .._validation import NumericalAccuracyWarning
from ..excitation.track import TrackSpectrum
from ..options import Policy

__all__ = ["error_estimate", "plant_verdict", "accuracy_verdict", "warn_accuracy",
           "counted_accuracy_warnings", "vehicle_ok", "track_ok",
           "track_filter", "closed_form_applies", "ore_coefficients", "track_coefficients",
           "run_blocks"]


_EPS = float(np.finfo(float).eps)


def vehicle_ok(lam: np.ndarray, cond: np.ndarray, mus, policy: Policy,
               scales=None) -> np.ndarray:
    """Per configuration: stable, well-conditioned, no pole on a weighting pole.

    Parameters
    ----------
    lam : ndarray (b, n)
        Eigenvalues (any subset that contains each distinct pole, e.g. one per conjugate
        pair).
    cond : ndarray (b,)
        1-norm condition number of the eigenvector matrix (NaN refuses).
    mus : sequence of ndarray
        Poles of each weighting filter.
    policy : Policy
    scales : sequence of ndarray, optional
        ``max(|mu|, 1)`` of each, if the caller holds them.

    Returns
    -------
    ndarray of bool (b,)
    """
    if scales is None:
        scales = [np.maximum(np.abs(mu), 1.0) for mu in mus]
    ok = (lam.real.max(axis=1) < 0) & (cond <= policy.cond_limit)  # also refuses nan
    for mu, scale in zip(mus, scales):
        ok &= (np.abs(lam[:, :, None] - mu) / scale).min(axis=(1, 2)) >= policy.pole_sep
    return ok


def error_estimate(lam: np.ndarray, cond, gramian: bool = False):
    """Upper bound, with a margin, of the relative rounding error of an exact-method variance.

    Parameters
    ----------
    lam : ndarray (n,) or (b, n)
        The vehicle's eigenvalues (a stack of ``b`` vehicles).
    cond : float or ndarray (b,)
        1-norm condition number of its eigenvector matrix (inf if singular).
    gramian : bool
        For the Gramian + ``expm`` route rather than the closed form.

    Returns
    -------
    float or ndarray (b,)
        With the spread of time scales ``r = |lambda|_max / max(|lambda|_min, 1 rad/s)``:
        closed form ``eps cond r``; Gramian route ``max(10 eps min(cond, r) r^2, 1e-11)``.

    Notes
    -----
    The residues of the pole-residue sum carry the eigenvector error ``eps cond``, and the
    sum cancels terms as large as ``r`` times the result. The Gramian route's Lyapunov
    equation and ``expm`` lose accuracy faster with the spread (measured up to ``0.6 eps
    r^3`` on a very stiff, light carbody bending mode, where ``cond > r``) and have a
    floor near 1e-12. Poles slower than 1 rad/s (a weak spring in series with a damper)
    count as 1 rad/s: they lie below the comfort band and cost no accuracy. Against
    frequency integration on a grid that resolves every pole
    (benchmarks/error_estimate_check.py: parameters at the edges of their ranges, stiff
    damper laws), the bound exceeds the actual difference wherever that difference is
    measurable; on the Gramian route it is conservative (it refuses some accurate
    stiff-law and stiff-carbody results).

    Examples
    --------
    >>> import numpy as np
    >>> f"{error_estimate(np.array([-1.0, -1e4]), 100.0):.1e}"
    '2.2e-10'
    """
    mag = np.abs(lam)
    spread = mag.max(axis=-1) / np.maximum(mag.min(axis=-1), 1.0)
    if gramian:
        est = np.maximum(10 * _EPS * np.minimum(cond, spread) * spread ** 2, 1e-11)
    else:
        est = _EPS * cond * spread
    return est if isinstance(est, np.ndarray) and est.ndim else float(est)


def plant_verdict(lam: np.ndarray, cond: np.ndarray, mus, policy: Policy, scales):
    """:func:`vehicle_ok`, the closed form's :func:`error_estimate` and whether both allow
    the closed form (accepted, and the estimate within ``policy.accuracy_limit``) of a
    stack, in one pass.

    Parameters
    ----------
    lam : ndarray (b, n)
        Eigenvalues (each distinct pole at least once).
    cond : ndarray (b,)
    mus, scales : sequence of ndarray
        Poles of each weighting filter and their ``max(|mu|, 1)``.
    policy : Policy

    Returns
    -------
    accepted : ndarray of bool (b,)
    error : ndarray (b,)
    usable : ndarray of bool (b,)
    """
    if lam.shape[0] == 1 and lam.shape[1]:  # one plant (once per call of nmv): the same
        # operations on plain floats, where they are fewer calls
        mag = np.abs(lam[0]).tolist()  # (numpy's abs: Python's may differ in the last bit)
        re = lam[0].real.tolist()
        total = sum(mag) + sum(re)
        if total == total:  # (a NaN takes the array path, which refuses it)
            c = float(cond[0])
            ok = max(re) < 0 and c <= policy.cond_limit
            for mu, scale in zip(mus, scales):
                ok = ok and float((np.abs(lam[0][:, None] - mu) / scale).min()) >= policy.pole_sep
            est = _EPS * c * (max(mag) / max(min(mag), 1.0))
            return np.array([ok]), np.array([est]), np.array([ok and est <= policy.accuracy_limit])
    ok, est = vehicle_ok(lam, cond, mus, policy, scales), error_estimate(lam, cond)
    return ok, est, ok & (est <= policy.accuracy_limit)


def accuracy_verdict(estimate, policy: Policy):
    """What the error estimate of a result allows under ``policy``: 0 return it, 1 return it
    with a :class:`~ayd_ss.NumericalAccuracyWarning` (above a tenth of
    ``policy.accuracy_limit``), 2 refuse it (:class:`~ayd_ss.NumericalAccuracyError`,
    above the limit). Scalar or array, as ``estimate``.

    Examples
    --------
    >>> from ayd_ss.options import Policy
    >>> accuracy_verdict(5e-4, Policy()), accuracy_verdict(1e-12, Policy())
    (1, 0)
    """
    limit = policy.accuracy_limit
    if isinstance(estimate, float):  # the per-call case: no arrays
        return int(estimate * 10 > limit) + int(estimate > limit)
    est = np.asarray(estimate, dtype=float)
    out = (est * 10 > limit).astype(int) + (est > limit)
    return int(out) if out.ndim == 0 else out


def warn_accuracy(n: int, total: int, policy: Policy, stacklevel: int = 4) -> None:
    """One :class:`~ayd_ss.NumericalAccuracyWarning` for the ``n`` of ``total``
    configurations of a batch whose error estimate is within a factor 10 of
    ``policy.accuracy_limit`` (:func:`accuracy_verdict` 1); nothing if ``n`` is 0."""
    if n:
        warnings.warn(f"{n} of {total} configuration(s) have an error estimate (relative, "
                      f"of a variance) within a factor 10 of the tolerance accuracy_limit="
                      f"{policy.accuracy_limit:g}: check them with method='frequency'",
                      NumericalAccuracyWarning, stacklevel=stacklevel)


@contextmanager
def counted_accuracy_warnings():
    """Hold back the :class:`~ayd_ss.NumericalAccuracyWarning` of a block (a batch reports
    them once, :func:`warn_accuracy`) and pass every other warning on.

    Yields a list that, after the block, holds the accuracy warnings it held back. Not
    thread-safe (``warnings.catch_warnings``): for the robust per-configuration loops.
    """
    held: list = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield held
    for w in caught:
        if issubclass(w.category, NumericalAccuracyWarning):
            held.append(w)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def track_filter(a1: np.ndarray, a2: np.ndarray, policy: Policy):
    """The track filter's side of :func:`track_ok` (no path poles): ``[a1, a2]`` as
    (b, s, 2, 1), their scale ``max(a, 1)`` (b, s, 2) and whether the two poles are apart
    (b, s). Speed batches that recur (a damper sweep at fixed speeds) may keep it."""
    aa = np.stack([a1, a2], axis=-1)
    return aa[..., None], np.maximum(aa, 1.0), (
        np.abs(a1 - a2) >= policy.pole_sep * np.maximum(a1, a2))


def track_ok(poles: np.ndarray, a1: np.ndarray, a2: np.ndarray, policy: Policy,
             filt=None) -> np.ndarray:
    """Per configuration and speed: the track filter's poles ``-a1, -a2`` are far enough
    from the paths' poles and from each other.

    Parameters
    ----------
    poles : ndarray (b, n) or (1, n)
        The paths' poles: the vehicle's and the weighting filters' (conjugates may be
        left out: they are at the same distance).
    a1, a2 : ndarray (b, s) or (1, s)
        Track filter coefficients (> 0) per configuration (or shared) and speed.
    policy : Policy
    filt : tuple, optional
        :func:`track_filter` of ``a1, a2, policy``, if the caller holds it.

    Returns
    -------
    ndarray of bool (b, s)
    """
    aa, scale, apart = track_filter(a1, a2, policy) if filt is None else filt
    if poles.shape[0] == 1 and apart.shape == (1, 1):  # one plant at one speed (nmv): the
        # same operations without the broadcast over (plant, speed), a third of the time
        sep = (np.abs(poles[0] + aa[0, 0]).min(axis=1) / scale[0, 0]).min()
        return apart & (sep >= policy.track_pole_sep)
    sep = (np.abs(poles[:, None, None, :] + aa).min(axis=3) / scale).min(axis=2)
    return (sep >= policy.track_pole_sep) & apart


def closed_form_applies(spec) -> bool:
    """The spectrum has the second-order shaping filter of the closed form (ORE B176)."""
    return hasattr(spec, "shaping_coefficients") and not hasattr(spec, "rate_shaping_matrices")


def ore_coefficients(A: float, omega_c: float, omega_r: float, speed_ms):
    """``(gain, a1, a2)`` of the ORE B176 track filter at the speeds ``speed_ms`` (m/s, an
    array): ``gain = sqrt(A Omc^2 V^3)``, ``a1 = V Omc``, ``a2 = V Omr``."""
    v = speed_ms
    return np.sqrt(A * omega_c ** 2 * v ** 3), v * omega_c, v * omega_r


def track_coefficients(spec, speed_ms):
    """``(gain, a1, a2)`` arrays of the track filter at each speed (m/s); vectorised for
    :class:`~ayd_ss.excitation.track.TrackSpectrum`."""
    if type(spec) is TrackSpectrum:
        return ore_coefficients(spec.A, spec.omega_c, spec.omega_r, speed_ms)
    arr = np.array([spec.shaping_coefficients(float(v))
                    for v in np.ravel(speed_ms)]).reshape(-1, 3)
    return arr[:, 0], arr[:, 1], arr[:, 2]


def run_blocks(run, starts: range, workers: int) -> None:
    """``run(lo)`` for every block start, on ``workers`` threads when there are several
    blocks (numpy releases the GIL in its kernels)."""
    if workers > 1 and len(starts) > 1:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(run, starts))
    else:
        for lo in starts:
            run(lo)
