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
import scipy.linalg as sla

from ...options import DEFAULT_POLICY, Policy
from .. import closed_form as _cf
from ..h2 import shaped_delayed_variances, shaped_paths
from ..robust import WeightedChain

if TYPE_CHECKING:  # pragma: no cover
    from ..model import ComfortModel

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


def _inverse(V: np.ndarray) -> np.ndarray | None:
    """``V^-1`` by LAPACK ``getrf``/``getri`` (half the overhead of ``np.linalg.inv`` at this
    size), or None if ``V`` is exactly singular."""
    getrf, getri = sla.lapack.get_lapack_funcs(("getrf", "getri"), (V,))
    lu, piv, info = getrf(V)
    if info != 0:
        return None
    Vi, info = getri(lu, piv)
    return Vi if info == 0 else None


def modal_form(plant, lam, V, wab_modal, policy: Policy):
    """Paths ``F_pj(s) = [Wab(s)] (V_z,pj(s) + s V_zd,pj(s))`` as ShapedPaths, or None.

    Parameters
    ----------
    plant : Plant
    lam, V : ndarray
        Eigenvalues and eigenvectors of ``plant.A``.
    wab_modal : (mu, rw) or None
        Poles and residues of the weighting filter.
    policy : Policy
        The acceptance thresholds (:func:`ayd_ss.comfort.closed_form.vehicle_ok`).

    Returns
    -------
    dict or None
        ``{"paths": ShapedPaths, "npt": npoints, "poles", "policy"}``; None when the
        closed form would be inaccurate: an ill-conditioned (nearly defective)
        eigenvector matrix, a vehicle pole on a ``Wab`` pole, or a direct feed-through
        of the rate inputs (``s V_zd`` would be improper).
    """
    if wab_modal is None:
        return None
    mu, rw = wab_modal
    nw = plant.nw
    Ca, Da, B = plant.Ca, plant.Da, plant.B
    if Da[:, nw:].any():
        return None
    Vi = _inverse(V)
    if Vi is None:
        return None
    cond = np.abs(V).sum(axis=0).max() * np.abs(Vi).sum(axis=0).max()  # 1-norm
    if not _cf.vehicle_ok(lam[None, :], np.array([cond]), (mu,), policy)[0]:
        return None
    ct_ = Ca @ V  # (npt, n)
    bt = Vi @ B  # (n, 2nw)
    # vehicle residues rho[p, j, k] and direct terms d[p, j] of V_z + s V_zd
    rho = ct_[:, None, :] * (bt[:, :nw] + lam[:, None] * bt[:, nw:]).T
    d = (Ca @ B[:, nw:]) + Da[:, :nw]
    poles = np.concatenate([lam, mu])
    mirrored = -poles
    # V_j and Wab at the poles and at the mirrored poles, in one evaluation each
    # (matmul: these products are small and of fixed size, below BLAS threading)
    at = np.concatenate([mu, mirrored])
    v_at = d[:, :, None] + rho @ (1.0 / (at - lam[:, None]))
    w_at = rw @ (1.0 / (np.concatenate([lam, mirrored]) - mu[:, None]))
    n, nm = len(lam), len(mu)
    v_mu, v_mirror = v_at[:, :, :nm], v_at[:, :, nm:]
    w_lam, w_mirror = w_at[:n], w_at[n:]
    # rows 0..npt-1: weighted Wab (V_z + s V_zd); then unweighted (no residue at mu)
    npt = d.shape[0]
    res = np.zeros((2 * npt, nw, n + nm), dtype=complex)
    res[:npt, :, :n] = rho * w_lam
    res[:npt, :, n:] = v_mu * rw
    res[npt:, :, :n] = rho
    direct = np.zeros((2 * npt, nw))
    direct[npt:] = d
    paths = shaped_paths(poles, res, direct, np.concatenate([v_mirror * w_mirror, v_mirror]))
    return {"paths": paths, "npt": npt, "poles": poles[None, :], "policy": policy}


def _modal_ok(modal, a1, a2) -> np.ndarray:
    """Per speed: the track-filter poles are far enough from the paths' poles and from
    each other (:func:`ayd_ss.comfort.closed_form.track_ok`, the model's policy)."""
    a1 = np.asarray(a1, dtype=float).reshape(1, -1)
    a2 = np.asarray(a2, dtype=float).reshape(1, -1)
    return _cf.track_ok(modal["poles"], a1, a2, modal["policy"])[0]


def closed_form_ok(model: ComfortModel, a1, a2) -> np.ndarray:
    """Per speed, whether the closed form accepts the track-filter poles ``-a1, -a2``
    (all False when the model has no modal form)."""
    a1, a2 = np.atleast_1d(a1), np.atleast_1d(a2)
    if model._modal is None:
        return np.zeros(a1.shape, bool)
    return _modal_ok(model._modal, a1, a2)


def _closed_batch(modal, g, a1, a2, taus):
    v = shaped_delayed_variances(modal["paths"], g, a1, a2, taus)
    npt = modal["npt"]
    return v[:, :npt], v[:, npt:]


def _closed_form_usable(spectrum) -> bool:
    return (hasattr(spectrum, "shaping_coefficients")
            and not hasattr(spectrum, "rate_shaping_matrices"))


def closed_form_variances(model: ComfortModel, speed: float, spectrum, taus):
    """The closed form at one speed and any delays, or None where it would be inaccurate.

    Parameters
    ----------
    model : ComfortModel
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
    modal = model._modal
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


def gramian_variances(model: ComfortModel, speed: float, spectrum, taus, *,
                      form: str = "auto"):
    """The robust exact route: per point, Lyapunov + ``expm`` on the delay-free chain.

    Parameters
    ----------
    model : ComfortModel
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
    plant = model.plant
    form, Ws, Wb_, Wc = _shaping(spectrum, speed, form)
    if form == "rate":
        r = plant.rate_form()
        Av, Bin, Ca, Din = r.A, r.B, r.C, r.D
    else:
        Av, Bin, Ca, Din = plant.A, plant.B, plant.Ca, plant.Da
    Aw, Bw, Cw, _ = model.wab
    ch = WeightedChain(Av, Bin, Ca, Din, (Ws, Wb_, Wc), (Aw, Bw, Cw), taus)
    points = range(Ca.shape[0])
    return (np.array([ch.weighted(p) for p in points]),
            np.array([ch.unweighted(p) for p in points]))


def exact_variances(model: ComfortModel, speeds: np.ndarray, spectrum, *, pade=None):
    """Exact-delay variances for a batch of speeds (the registered ``"exact"`` method).

    Parameters
    ----------
    model : ComfortModel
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
    plant = model.plant
    sp = speeds
    taus = plant.distances[None, :] / sp[:, None]
    modal = model._modal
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
            vw[i], vu[i] = gramian_variances(model, float(sp[i]), spectrum, taus[i])
    return vw, vu
