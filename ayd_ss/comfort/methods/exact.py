"""``method="exact"``: exact wheelset delays, no approximation.

Two routes to the same number:

* the closed form (:func:`closed_form_variances`): the pole-residue form of the delayed
  cross-correlations (:func:`ayd_ss.comfort.kernel.delayed_variances`, the one kernel of
  every closed-form caller, here a stack of one plant), batched over speeds. It needs the
  spectrum's second-order shaping filter ``gain/((s+a1)(s+a2))``
  (``shaping_coefficients(speed)``, the ORE B176 form) and a well-conditioned modal form of
  vehicle and weighting;
* the Gramian route (:func:`gramian_variances`, docs/model.md#model-variance): one Lyapunov
  equation and ``expm`` per pair of wheelsets, on any state-space shaping filter
  (``shaping_matrices(speed)``), or on the plant's rate form for a spectrum whose
  displacement is not stationary (``rate_shaping_matrices(speed)``, see
  :mod:`ayd_ss.comfort.plant`).

:func:`exact_variances` uses the closed form wherever it is accurate and the Gramian route
elsewhere.
"""

from __future__ import annotations

import struct
import warnings
from typing import TYPE_CHECKING

import numpy as np

from ..._validation import NumericalAccuracyError, NumericalAccuracyWarning
from ...excitation.track import TrackSpectrum
from ...options import DEFAULT_POLICY
from .. import closed_form as _cf
from ..caches import byte_bounded
from ..eigen import plant_eig
from ..kernel import SpeedParts, delayed_variances, plant_modal, speed_parts, weighting_poles
from ..robust import WeightedChain

if TYPE_CHECKING:  # pragma: no cover
    from ..operating_point import OperatingPoint
    from ..prepared import PreparedPlant

SPEED_PARTS_BYTES = 64 * 2 ** 20
"""Bound of the cache of the kernel's per-batch speed parts (about 1.5 kB per speed with
the reference vehicle's four wheelsets)."""

__all__ = ["closed_form_ok", "closed_form_variances", "gramian_variances",
           "exact_variances", "DESCRIPTION"]

DESCRIPTION = ("exact delays: pole-residue closed form, Gramian + expm where it would be "
               "inaccurate (default)")



def __getattr__(name: str):
    # the former module constant: now a field of ayd_ss.options.Policy
    if name == "POLE_SEP":
        warnings.warn("ayd_ss.comfort.methods.exact.POLE_SEP is deprecated: use "
                      "ayd_ss.options.get_options().pole_sep", DeprecationWarning, stacklevel=2)
        return DEFAULT_POLICY.pole_sep
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _coefficients(spectrum, speeds: np.ndarray):
    """``(g, a1, a2)`` of the track filter at each speed, each (1, s)."""
    out = _cf.track_coefficients(spectrum, speeds.reshape(1, -1))
    if all(type(x) is np.ndarray and x.dtype == np.float64 and x.ndim == 2 for x in out):
        return out  # (the ORE spectrum's, already (1, s))
    return tuple(np.asarray(x, dtype=float).reshape(1, -1) for x in out)


@byte_bounded(SPEED_PARTS_BYTES)
def _speed_parts(key: bytes, ns: int, nmu: int, ore: bool, policy) -> SpeedParts:
    """:func:`~ayd_ss.comfort.kernel.speed_parts` of the speeds, the track filter, the
    weighting poles and residues and the distances concatenated in ``key`` (cached, bounded
    in bytes: a damper sweep repeats its speeds). The track filter is its coefficients
    ``g, a1, a2`` at each speed, or with ``ore`` the ORE B176 spectrum's ``A, omega_c,
    omega_r`` (the coefficients are then computed here, once per batch)."""
    x = np.frombuffer(key, float)
    sp = x[:ns].reshape(1, ns)
    if ore:
        g, a1, a2 = _cf.ore_coefficients(*(float(t) for t in x[ns:ns + 3]), sp)
        i = ns + 3
    else:
        g, a1, a2 = (x[i * ns:(i + 1) * ns].reshape(1, ns) for i in range(1, 4))
        i = 4 * ns
    w = x[i:i + 4 * nmu].view(complex)
    wab = weighting_poles(w[:nmu], w[nmu:])
    return speed_parts(sp, g, a1, a2, x[i + 4 * nmu:], (wab,), policy)


def _parts(prepared: PreparedPlant, speeds, g, a1, a2, distances) -> SpeedParts:
    """The speed parts at ``speeds`` (1, s) of the track filter ``g, a1, a2`` (1, s)."""
    w = prepared.modal.weightings[0]
    key = b"".join([speeds.tobytes(), g.tobytes(), a1.tobytes(), a2.tobytes(), w.key,
                    distances.tobytes()])  # float64 arrays, as _speed_parts reads them
    return _speed_parts(key, g.shape[1], len(w.mu), False, prepared.policy)


_ORE_KEY = struct.Struct("=3d").pack  # as float64 array bytes, as _speed_parts reads them


def _spectrum_parts(prepared: PreparedPlant, speeds, spectrum, distances) -> SpeedParts:
    """The speed parts of ``spectrum`` at ``speeds`` (1, s) behind ``distances``."""
    if type(spectrum) is TrackSpectrum:  # the usual case: no coefficient arrays per call
        w = prepared.modal.weightings[0]
        key = b"".join([speeds.tobytes(), _ORE_KEY(spectrum.A, spectrum.omega_c,
                                                   spectrum.omega_r), w.key, distances.tobytes()])
        return _speed_parts(key, speeds.shape[1], len(w.mu), True, prepared.policy)
    return _parts(prepared, speeds, *_coefficients(spectrum, speeds.ravel()), distances)


def closed_form_ok(prepared: PreparedPlant, a1, a2) -> np.ndarray:
    """Per speed, whether the closed form accepts the track-filter poles ``-a1, -a2``
    (all False when the model has no accepted modal form)."""
    a1 = np.atleast_1d(np.asarray(a1, dtype=float)).reshape(1, -1)
    a2 = np.atleast_1d(np.asarray(a2, dtype=float)).reshape(1, -1)
    modal = prepared.modal
    if modal is None or not modal.accepted[0]:
        return np.zeros(a1.shape[1], bool)
    return _cf.track_ok(modal.poles, a1, a2, prepared.policy)[0]


def _closed(prepared: PreparedPlant, parts: SpeedParts, modal=None):
    """The kernel on one plant: weighted, unweighted (s, p) and accepted (s,)."""
    w, u, ok = delayed_variances(prepared.modal if modal is None else modal, parts)
    return w[0, 0], u[0], ok[0]


def closed_form_variances(prepared: PreparedPlant, speed: float, spectrum, taus):
    """The closed form at one speed and any delays, or None where it would be inaccurate.

    Parameters
    ----------
    prepared : PreparedPlant
    speed : float
        m/s.
    spectrum : track spectrum with ``shaping_coefficients(speed)``
    taus : array_like (nw,)
        Wheelset delays (s).

    Returns
    -------
    (ndarray, ndarray) or None
        Weighted and unweighted variances per point; None if the modal form was refused,
        the spectrum has no second-order coefficients, or its poles come too close.
    """
    if not prepared.closed_form or not _cf.closed_form_applies(spectrum):
        return None
    g, a1, a2 = _coefficients(spectrum, np.array([float(speed)]))
    plant = prepared.plant
    taus = np.asarray(taus, dtype=float)
    if np.array_equal(taus, plant.delays(speed)):
        w, u, ok = _closed(prepared, _parts(prepared, np.array([[float(speed)]]), g, a1, a2,
                                            plant.distances))
    else:  # other delays: the delays as distances at unit speed, in their own modal form
        lam, V = plant_eig(plant.A)
        modal = plant_modal(plant, lam, V, prepared.modal.weightings[0], prepared.policy,
                            distances=taus)
        w, u, ok = _closed(prepared, _parts(prepared, np.ones((1, 1)), g, a1, a2, taus), modal)
    return (w[0], u[0]) if ok[0] else None


def _shaping(spectrum, speed: float, form: str):
    """(A, B, C, plant input matrices Bin, Din) of the chosen form; C has one row per
    plant input component (displacement form: eta, eta_dot; rate form: eta_dot)."""
    if form == "auto":
        form = "rate" if hasattr(spectrum, "rate_shaping_matrices") else "displacement"
    if form == "rate":
        mats = spectrum.rate_shaping_matrices(speed)
        k = 1
    elif form == "displacement":
        mats = spectrum.shaping_matrices(speed)
        k = 2
    else:
        raise ValueError(f"form={form!r} is not allowed: expected 'auto', 'displacement' or "
                         "'rate'")
    As, Bs, Cs, Ds = (np.atleast_2d(np.asarray(x, dtype=float)) for x in mats)
    if Cs.shape[0] != k or Bs.shape[1] != 1 or Ds.shape != (k, 1):
        raise ValueError(
            f"the {form} shaping matrices of {spectrum!r} have shapes B {Bs.shape}, C "
            f"{Cs.shape}, D {Ds.shape}: expected one white-noise input and {k} output(s) "
            + ("[eta, eta_dot]" if k == 2 else "[eta_dot]"))
    if np.any(Ds != 0):
        raise ValueError(f"the shaping filter of {spectrum!r} has a feed-through of white "
                         "noise (D != 0): the track rate would have infinite variance")
    return form, As, Bs, Cs


def gramian_variances(prepared: PreparedPlant, speed: float, spectrum, taus, *,
                      form: str = "auto"):
    """The robust exact route: per point, Lyapunov + ``expm`` on the delay-free chain.

    Parameters
    ----------
    prepared : PreparedPlant
    speed : float
        m/s.
    spectrum : track spectrum
        With ``shaping_matrices(speed)`` (outputs ``eta, eta_dot``) or, for a
        displacement that is not stationary, ``rate_shaping_matrices(speed)`` (output
        ``eta_dot``).
    taus : array_like (nw,)
        Wheelset delays (s).
    form : {"auto", "displacement", "rate"}
        ``"auto"``: the rate form when the spectrum has ``rate_shaping_matrices``.

    Returns
    -------
    (ndarray, ndarray)
        Weighted and unweighted variances per point.
    """
    plant = prepared.plant
    form, Ws, Wb_, Wc = _shaping(spectrum, speed, form)
    if form == "rate":
        r = plant.rate_form()
        Av, Bin, Ca, Din = r.A, r.B, r.C, r.D
    else:
        Av, Bin, Ca, Din = plant.A, plant.B, plant.Ca, plant.Da
    Aw, Bw, Cw, _ = prepared.wab
    ch = WeightedChain(Av, Bin, Ca, Din, (Ws, Wb_, Wc), (Aw, Bw, Cw), taus)
    points = range(Ca.shape[0])
    return (np.array([ch.weighted(p) for p in points]),
            np.array([ch.unweighted(p) for p in points]))


def exact_variances(prepared: PreparedPlant, point: OperatingPoint, *, pade=None):
    """Exact-delay variances for a batch of speeds (the registered ``"exact"`` method).

    Parameters
    ----------
    prepared : PreparedPlant
    point : OperatingPoint
        ``point.speeds`` (b,) in m/s and ``point.spectrum`` (see
        :mod:`ayd_ss.excitation.track`), checked by the caller.
    pade : ignored

    Returns
    -------
    (ndarray, ndarray)
        Weighted and unweighted variances, each ``(b, npoints)``; the caller
        (:meth:`ComfortModel.variances_batch`) refuses non-physical values.
    """
    plant = prepared.plant
    sp, spectrum = point.speeds, point.spectrum
    npt = plant.Ca.shape[0]
    if prepared.closed_form and _cf.closed_form_applies(spectrum):
        vw, vu, ok = _closed(prepared, _spectrum_parts(prepared, sp.reshape(1, -1), spectrum,
                                                       plant.distances))
    else:
        vw, vu = np.empty((len(sp), npt)), np.empty((len(sp), npt))
        ok = np.zeros(len(sp), bool)
    # the estimates do not depend on the speed: a route that cannot be vouched for is
    # refused before it runs
    every = bool(ok[0]) if ok.shape[0] == 1 else bool(ok.all())
    _check_accuracy(prepared, every or bool(ok.any()), not every)
    if not every:  # rare: the robust path, one speed at a time
        vw, vu = vw.copy(), vu.copy()
        taus = plant.distances[None, :] / sp[:, None]
        for i in np.flatnonzero(~ok):
            vw[i], vu[i] = gramian_variances(prepared, float(sp[i]), spectrum, taus[i])
    return vw, vu


def _check_accuracy(prepared: PreparedPlant, closed: bool, gramian: bool) -> None:
    """Refuse (above ``policy.accuracy_limit``) or flag (above a tenth of it) the
    variances by the error estimate of the routes used
    (:func:`ayd_ss.comfort.closed_form.error_estimate`)."""
    policy = prepared.policy
    est = float(prepared.modal.error[0]) if closed else 0.0
    if not gramian and not _cf.accuracy_verdict(est, policy):
        return  # the usual case: the closed form's estimate is held by the modal form
    lam, V = plant_eig(prepared.plant.A)
    if gramian:
        with np.errstate(all="ignore"):
            cond = float(np.linalg.cond(V, 1))
        est = max(est, _cf.error_estimate(lam, cond if np.isfinite(cond) else np.inf, True))
    verdict = _cf.accuracy_verdict(est, policy)
    if not verdict:
        return
    mag = np.abs(lam)
    what = (f"the exact method's error estimate {est:.1e} (relative, of a variance) "
            f"{'exceeds' if verdict == 2 else 'is within'} the tolerance "
            f"accuracy_limit={policy.accuracy_limit:g}: the vehicle's poles span "
            f"{mag.min():.2g} to {mag.max():.2g} rad/s")
    if verdict == 2:
        raise NumericalAccuracyError(
            f"{what}; use method='frequency', or bring the fastest or slowest mode closer to "
            "the others (a stiffer-than-needed or very light part, a very soft suspension)")
    warnings.warn(what, NumericalAccuracyWarning, stacklevel=5)


