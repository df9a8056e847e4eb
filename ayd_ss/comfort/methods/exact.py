"""``method="exact"``: exact wheelset delays, no approximation.

Two routes to the same number:

* the closed form (:func:`closed_form_variances`): the pole-residue form of the delayed
  cross-correlations (:func:`ayd_ss.comfort.h2.shaped_delayed_variances`), batched over
  speeds. It needs the spectrum's second-order shaping filter ``gain/((s+a1)(s+a2))``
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

import warnings
from typing import TYPE_CHECKING

import numpy as np

from ..._validation import NumericalAccuracyError, NumericalAccuracyWarning
from ...options import DEFAULT_POLICY
from .. import closed_form as _cf
from ..caches import byte_bounded
from ..closed_form import modal_form
from ..h2 import shaped_delayed_variances
from ..robust import WeightedChain

if TYPE_CHECKING:  # pragma: no cover
    from ..prepared import PreparedPlant

__all__ = ["modal_form", "closed_form_ok", "closed_form_variances", "gramian_variances",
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


def _modal_ok(modal, a1, a2) -> np.ndarray:
    """Per speed: the track-filter poles are far enough from the paths' poles and from
    each other (:func:`ayd_ss.comfort.closed_form.track_ok`, the model's policy)."""
    a1 = np.asarray(a1, dtype=float).reshape(1, -1)
    a2 = np.asarray(a2, dtype=float).reshape(1, -1)
    policy = modal["policy"]
    filt = _track_filter(a1.tobytes() + a2.tobytes(), a1.shape[1], policy)
    return _cf.track_ok(modal["poles"], a1, a2, policy, filt)[0]


@byte_bounded(8 * 2 ** 20)
def _track_filter(key: bytes, ns: int, policy):
    """:func:`~ayd_ss.comfort.closed_form.track_filter` of the speeds' coefficients
    ``a1, a2`` concatenated in ``key`` (cached: a damper sweep repeats its speeds;
    read-only)."""
    a1 = np.frombuffer(key, float, ns, 0).reshape(1, -1)
    a2 = np.frombuffer(key, float, ns, 8 * ns).reshape(1, -1)
    out = _cf.track_filter(a1, a2, policy)
    for x in out:
        x.flags.writeable = False
    return out


def closed_form_ok(prepared: PreparedPlant, a1, a2) -> np.ndarray:
    """Per speed, whether the closed form accepts the track-filter poles ``-a1, -a2``
    (all False when the model has no modal form)."""
    a1, a2 = np.atleast_1d(a1), np.atleast_1d(a2)
    if prepared.modal is None:
        return np.zeros(a1.shape, bool)
    return _modal_ok(prepared.modal, a1, a2)


def _closed_batch(modal, g, a1, a2, taus):
    v = shaped_delayed_variances(modal["paths"], g, a1, a2, taus)
    npt = modal["npt"]
    return v[:, :npt], v[:, npt:]


def _closed_form_usable(spectrum) -> bool:
    return (hasattr(spectrum, "shaping_coefficients")
            and not hasattr(spectrum, "rate_shaping_matrices"))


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
    modal = prepared.modal
    if modal is None or not _closed_form_usable(spectrum):
        return None
    g, a1, a2 = spectrum.shaping_coefficients(speed)
    g, a1, a2 = np.array([g]), np.array([a1]), np.array([a2])
    if not _modal_ok(modal, a1, a2)[0]:
        return None
    w, u = _closed_batch(modal, g, a1, a2, np.asarray(taus, dtype=float)[None, :])
    return w[0], u[0]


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


def exact_variances(prepared: PreparedPlant, speeds: np.ndarray, spectrum, *, pade=None):
    """Exact-delay variances for a batch of speeds (the registered ``"exact"`` method).

    Parameters
    ----------
    prepared : PreparedPlant
    speeds : ndarray (b,)
        m/s, checked by the caller.
    spectrum : track spectrum (see :mod:`ayd_ss.excitation.track`)
    pade : ignored

    Returns
    -------
    (ndarray, ndarray)
        Weighted and unweighted variances, each ``(b, npoints)``; the caller
        (:meth:`ComfortModel.variances_batch`) refuses non-physical values.
    """
    plant = prepared.plant
    sp = speeds
    taus = plant.distances[None, :] / sp[:, None]
    modal = prepared.modal
    if modal is not None and _closed_form_usable(spectrum):
        coef = np.array([spectrum.shaping_coefficients(v) for v in sp]).reshape(-1, 3)
        g, a1, a2 = coef[:, 0], coef[:, 1], coef[:, 2]
        ok = _modal_ok(modal, a1, a2)
    else:
        ok = np.zeros(len(sp), bool)
    if ok.all():  # the usual case: no masks, no copies
        vw, vu = _closed_batch(modal, g, a1, a2, taus)
    else:
        npt = plant.Ca.shape[0]
        vw = np.empty((len(sp), npt))
        vu = np.empty((len(sp), npt))
        if np.any(ok):
            vw[ok], vu[ok] = _closed_batch(modal, g[ok], a1[ok], a2[ok], taus[ok])
        for i in np.flatnonzero(~ok):  # rare: the robust path, one speed at a time
            vw[i], vu[i] = gramian_variances(prepared, float(sp[i]), spectrum, taus[i])
    _check_accuracy(prepared, bool(ok.any()), not ok.all())
    return vw, vu


def _check_accuracy(prepared: PreparedPlant, closed: bool, gramian: bool) -> None:
    """Refuse (above ``policy.accuracy_limit``) or flag (above a tenth of it) the
    variances by the error estimate of the routes used
    (:func:`ayd_ss.comfort.closed_form.error_estimate`)."""
    policy = prepared.policy
    est = prepared.modal["error"] if closed else 0.0
    if est * 10 <= policy.accuracy_limit and not gramian:
        return  # the usual case: the closed form's estimate is held by the modal form
    lam, V = np.linalg.eig(prepared.plant.A)
    if gramian:
        with np.errstate(all="ignore"):
            cond = float(np.linalg.cond(V, 1))
        est = max(est, _cf.error_estimate(lam, cond if np.isfinite(cond) else np.inf, True))
    if est * 10 <= policy.accuracy_limit:
        return
    mag = np.abs(lam)
    what = (f"the exact method's error estimate {est:.1e} (relative, of a variance) "
            f"{'exceeds' if est > policy.accuracy_limit else 'is within'} the tolerance "
            f"accuracy_limit={policy.accuracy_limit:g}: the vehicle's poles span "
            f"{mag.min():.2g} to {mag.max():.2g} rad/s")
    if est > policy.accuracy_limit:
        raise NumericalAccuracyError(
            f"{what}; use method='frequency', or bring the fastest or slowest mode closer to "
            "the others (a stiffer-than-needed or very light part, a very soft suspension)")
    warnings.warn(what, NumericalAccuracyWarning, stacklevel=5)

