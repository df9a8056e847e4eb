"""The closed-form exact-delay variance on stacks of plants, and its acceptance policy.

A stack is ``b`` plants that share their input matrix ``B``, feed-through ``Da``, wheelset
distances and block structure (:class:`~ayd_ss.comfort.template.MaxwellBatch`: one
vehicle with ``b`` damper configurations), given by ``A`` (b, n, n) and ``Ca`` (b, p, n).
The variance of each point is the pole-residue sum of the delayed cross-correlations
(docs/model.md#model-variance), over the vehicle's poles, the weighting's and the track
filter's, vectorised over configurations (:func:`stack_variances`, one speed per
configuration) and over configurations and speeds (:func:`grid_block`).

Whether the closed form may answer is decided here, for every caller, by
:func:`vehicle_ok` and :func:`track_ok` with the thresholds of one
:class:`~ayd_ss.options.Policy`: an ill-conditioned eigenvector matrix, a vehicle pole on a
weighting pole, a track-filter pole on a path pole or the two track poles on each other
send the configuration to the robust Gramian + ``expm`` route
(:mod:`ayd_ss.comfort.robust`).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache

import numpy as np
import scipy.linalg as sla

from ..options import Policy
from .h2 import shaped_paths

__all__ = ["modal_form", "error_estimate", "vehicle_ok", "track_ok", "track_filter", "is_stiff",
           "stack_variances", "grid_block",
           "grid_terms", "grid_speed_parts", "closed_form_applies", "track_coefficients",
           "run_blocks"]


def vehicle_ok(lam: np.ndarray, cond: np.ndarray, mus, policy: Policy) -> np.ndarray:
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

    Returns
    -------
    ndarray of bool (b,)
    """
    # ufunc methods, not np.all/np.stack: these run once per call of nmv (a few microseconds)
    ok = (lam.real.max(axis=1) < 0) & (cond <= policy.cond_limit)  # also refuses nan
    for mu in mus:
        sep = (np.abs(lam[:, :, None] - mu) / np.maximum(np.abs(mu), 1.0)).min(axis=(1, 2))
        ok &= sep >= policy.pole_sep
    return ok


def error_estimate(lam: np.ndarray, cond: float, gramian: bool = False) -> float:
    """Upper bound, with a margin, of the relative rounding error of an exact-method variance.

    Parameters
    ----------
    lam : ndarray
        The vehicle's eigenvalues.
    cond : float
        1-norm condition number of its eigenvector matrix (inf if singular).
    gramian : bool
        For the Gramian + ``expm`` route rather than the closed form.

    Returns
    -------
    float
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
    mag = np.abs(np.asarray(lam))
    spread = float(mag.max() / max(float(mag.min()), 1.0))
    eps = float(np.finfo(float).eps)
    if gramian:
        return max(10 * eps * min(float(cond), spread) * spread ** 2, 1e-11)
    return eps * float(cond) * spread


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
    sep = (np.abs(poles[:, None, None, :] + aa).min(axis=3) / scale).min(axis=2)
    return (sep >= policy.track_pole_sep) & apart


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
    if not vehicle_ok(lam[None, :], np.array([cond]), (mu,), policy)[0]:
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
    return {"paths": paths, "npt": npt, "poles": poles[None, :], "policy": policy,
            "error": error_estimate(lam, cond)}


def closed_form_applies(spec) -> bool:
    """The spectrum has the second-order shaping filter of the closed form (ORE B176)."""
    return hasattr(spec, "shaping_coefficients") and not hasattr(spec, "rate_shaping_matrices")


def track_coefficients(spec, speed_ms):
    """``(gain, a1, a2)`` arrays of the track filter at each speed (m/s); vectorised for
    :class:`~ayd_ss.excitation.track.TrackSpectrum`."""
    from ..excitation.track import TrackSpectrum

    if type(spec) is TrackSpectrum:  # gain = sqrt(A Omc^2 V^3), a1 = V Omc, a2 = V Omr
        v = speed_ms
        return (np.sqrt(spec.A * spec.omega_c ** 2 * v ** 3), v * spec.omega_c,
                v * spec.omega_r)
    arr = np.array([spec.shaping_coefficients(float(v)) for v in speed_ms]).reshape(-1, 3)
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


def is_stiff(lam: np.ndarray, policy: Policy) -> np.ndarray:
    """Per configuration: an eigenvalue above ``policy.stiff_rate`` (reported as
    inaccurate, :class:`~ayd_ss.NumericalAccuracyWarning`)."""
    return np.abs(lam).max(axis=1) > policy.stiff_rate


@lru_cache(maxsize=16)
def _pair_terms(distances: tuple[float, ...]):
    """(later, earlier, weight) of the correlation terms: each pair once with weight 2
    when the delays differ (the later wheelset is the same at every speed), both orders
    with weight 1 when they are equal, and the diagonal with weight 1."""
    later, earlier, weight = [], [], []
    nw = len(distances)
    for a in range(nw):
        for b in range(a + 1, nw):
            if distances[a] == distances[b]:
                later += [a, b]
                earlier += [b, a]
                weight += [1.0, 1.0]
            else:
                j, m = (a, b) if distances[a] > distances[b] else (b, a)
                later.append(j)
                earlier.append(m)
                weight.append(2.0)
    later += list(range(nw))
    earlier += list(range(nw))
    weight += [1.0] * nw
    return np.array(later), np.array(earlier), np.array(weight)


def _modal_block(t, A):
    """Stacked eigendecompositions of the independent blocks of ``A`` (b, n, n).

    Returns
    -------
    lam : ndarray (b, n')
        Eigenvalues of the blocks that reach the outputs.
    V : list of ndarray
        Eigenvectors per block; ``Vi`` their inverses (NaN where singular).
    cond : ndarray (b,)
        1-norm condition number of the block-diagonal eigenvector matrix.
    """
    nb = A.shape[0]
    lams, Vs, Vis = [], [], []
    nv = nvi = np.zeros(nb)
    for blk in t.blocks or (np.arange(A.shape[1]),):  # independent blocks of A
        lam_b, V = np.linalg.eig(A[:, blk][:, :, blk])
        # singular V: caught by the condition test. np.errstate, not catch_warnings: the
        # blocks run in threads, and catch_warnings is not thread-safe
        with np.errstate(all="ignore"):
            try:
                Vi = np.linalg.inv(V)
            except np.linalg.LinAlgError:
                Vi = np.stack([_safe_inv(v) for v in V])
        nv = np.maximum(nv, np.abs(V).sum(axis=1).max(axis=1))
        nvi = np.maximum(nvi, np.abs(Vi).sum(axis=1).max(axis=1))
        lams.append(lam_b)
        Vs.append(V)
        Vis.append(Vi)
    return np.concatenate(lams, axis=1), Vs, Vis, nv * nvi


def _projected(t, Ca, Vs, Vis):
    """``Ca V`` (b, p, n') and ``V^-1 B`` (b, n', 2 nw) over the blocks."""
    blocks = t.blocks or (np.arange(Ca.shape[2]),)
    ct_ = np.concatenate([Ca[:, :, blk] @ V for blk, V in zip(blocks, Vs)], axis=2)
    bt = np.concatenate([Vi @ t.B[blk] for blk, Vi in zip(blocks, Vis)], axis=1)
    return ct_, bt


def stack_variances(t, A, Ca, g, a1, a2, taus, wab, policy: Policy):
    """Weighted variances of a stack of plants, one speed per plant.

    Parameters
    ----------
    t : MaxwellBatch
        The family: ``B``, ``Da``, wheelsets and distances, blocks.
    A : ndarray (b, n, n)
    Ca : ndarray (b, p, n)
    g, a1, a2 : ndarray (b,)
        Track filter ``g / ((s + a1)(s + a2))`` of each plant's speed.
    taus : ndarray (b, nw)
        Wheelset delays (s).
    wab : (mu, rw)
        Poles and residues of the weighting filter.
    policy : Policy

    Returns
    -------
    total : ndarray (b, p)
        Weighted variances.
    ok : ndarray of bool (b,)
        Accepted by :func:`vehicle_ok` and :func:`track_ok` (and finite, > 0).
    stiff : ndarray of bool (b,)
        :func:`is_stiff`.
    """
    mu, rw = wab
    nw = len(t.wheelsets)
    B = t.B
    nb = A.shape[0]
    lam, Vs, Vis, cond = _modal_block(t, A)
    ct_, bt = _projected(t, Ca, Vs, Vis)
    n = lam.shape[1]
    ok = vehicle_ok(lam, cond, (mu,), policy)
    npt = Ca.shape[1]
    # vehicle residues rho[b, p, j, k] of V_z + s V_zd at lam_k, direct terms d[b, p, j]
    rho = ct_[:, :, None, :] * (bt[:, :, :nw] + lam[:, :, None] * bt[:, :, nw:]
                                ).transpose(0, 2, 1)[:, None]
    d = Ca @ B[:, nw:] + t.Da[:, :nw]
    # Real systems: every quantity at a conjugate pole is the conjugate, so the pole sums
    # run over one pole of each pair (weight 2) and the real poles (weight 1).
    up = np.argsort(lam.imag < 0, axis=1, kind="stable")  # Im >= 0 first
    nh = int((lam.imag >= 0).sum(axis=1).max())
    lam_h = np.take_along_axis(lam, up[:, :nh], axis=1)  # (b, nh)
    om_v = np.where(lam_h.imag > 0, 2.0, np.where(lam_h.imag == 0, 1.0, 0.0))
    rho_h = np.take_along_axis(rho, up[:, None, None, :nh], axis=3)
    mu_h, rw_h, om_w = _half(mu, rw)
    nm = len(mu_h)
    poles = np.concatenate([lam_h, np.broadcast_to(mu_h, (nb, nm))], axis=1)  # (b, P)
    omega = np.concatenate([om_v, np.broadcast_to(om_w, (nb, nm))], axis=1)
    # V_pj and Wab at the weighting poles, at the mirrored poles and at -+a1, -+a2
    aa = np.stack([a1, a2], axis=1)  # (b, 2)
    s_real = np.concatenate([-aa, aa], axis=1)  # (b, 4)
    at = np.concatenate([np.broadcast_to(mu_h, (nb, nm)), -poles, s_real], axis=1)
    v_at = d[..., None] + (rho.reshape(nb, npt * nw, n)
                           @ (1.0 / (at[:, None, :] - lam[:, :, None]))
                           ).reshape(nb, npt, nw, -1)
    w_lam = (1.0 / (lam_h[:, :, None] - mu)) @ rw  # (b, nh)
    w_at = (1.0 / (at[:, nm:, None] - mu)) @ rw  # (b, P + 4)
    npole = nh + nm
    R = np.empty((nb, npt, nw, npole), dtype=complex)
    R[..., :nh] = rho_h * w_lam[:, None, None, :]
    R[..., nh:] = v_at[..., :nm] * rw_h
    mirror = v_at[..., nm:nm + npole] * w_at[:, None, None, :npole]
    F = (v_at[..., nm + npole:] * w_at[:, None, None, npole:]).real  # (b, p, j, 4)
    later, earlier, weight = _pair_terms(tuple(t.distances.tolist()))
    npair = len(later) - nw
    dt = np.abs(taus[:, later[:npair]] - taus[:, earlier[:npair]])  # (b, pair)
    c = (g * g)[:, None] * omega / ((aa[:, :1] ** 2 - poles ** 2)
                                    * (aa[:, 1:] ** 2 - poles ** 2))
    E = np.ones((nb, len(later), npole), dtype=complex)
    E[:, :npair] = np.exp(dt[:, :, None] * poles[:, None, :])
    E *= weight[:, None]
    E *= c[:, None, :]
    Q = mirror[:, :, later] * R[:, :, earlier]  # (b, p, term, P)
    total = np.einsum("bpti,bti->bp", Q, E).real
    # the track filter's poles -a1, -a2: F_later(+a) F_earlier(-a) times the residue of W
    ex = np.ones((nb, 2, len(later)))
    ex[:, :, :npair] = np.exp(-aa[:, :, None] * dt[:, None, :])
    coef = (g * g)[:, None] / ((aa[:, ::-1] - aa) * 2.0 * aa * (a1 + a2)[:, None])  # (b, 2)
    ex *= weight
    ex *= coef[:, :, None]
    prod = F[:, :, later][..., 2:] * F[:, :, earlier][..., :2]  # (b, p, term, 2)
    total += np.einsum("bpta,bat->bp", prod, ex)
    ok &= track_ok(np.concatenate([lam, np.broadcast_to(mu, (nb, len(mu)))], axis=1),
                   a1[:, None], a2[:, None], policy)[:, 0]
    ok &= np.all(np.isfinite(total) & (total > 0), axis=1)
    return total, ok, is_stiff(lam, policy)


@lru_cache(maxsize=8)
def _half_cached(key):
    mu, rw = (np.array(x) for x in key)
    keep = mu.imag >= 0
    return mu[keep], rw[keep], np.where(mu[keep].imag > 0, 2.0, 1.0)


def _half(mu, rw):
    """The weighting's poles with ``Im >= 0``, their residues and weights (2 or 1)."""
    if np.count_nonzero(mu.imag > 0) != np.count_nonzero(mu.imag < 0):  # pragma: no cover
        raise RuntimeError("the weighting's poles are not closed under conjugation")
    return _half_cached((tuple(mu.tolist()), tuple(rw.tolist())))


def _safe_inv(v):
    try:
        return np.linalg.inv(v)
    except np.linalg.LinAlgError:
        return np.full(v.shape, np.nan, dtype=v.dtype)



def grid_terms(distances: np.ndarray):
    """Correlation terms grouped by their wheelset distance.

    Returns ``(later, earlier, weight, D, u, G)``: the terms of :func:`_pair_terms`, each
    term's distance ``D`` (m, 0 on the diagonal), the distinct distances ``u`` and the
    weighted grouping matrix ``G`` (len(u), nterms) with ``G[k, t] = weight_t`` where
    ``D_t = u_k``: terms at one distance share their exponentials at every speed."""
    later, earlier, weight = _pair_terms(tuple(distances.tolist()))
    D = np.abs(distances[later] - distances[earlier])
    u, inv = np.unique(D, return_inverse=True)
    G = np.zeros((len(u), len(later)))
    G[inv, np.arange(len(later))] = weight
    return later, earlier, weight, D, u, G


def _exp_plan(u: np.ndarray) -> tuple[list, float]:
    """How to get ``exp(lam u_k / V)`` for each distinct distance ``u_k`` (ascending).

    Returns
    -------
    plan : list
        Per ``k``: None (``u_k = 0``: 1), ``()`` (its own exponential) or ``(i, j)`` with
        ``u_k = u_i + u_j`` to 1e-14 relative (the product of theirs: for the reference,
        ``2 ac = 2 ab + (2 ac - 2 ab)`` and ``2 ac + 2 ab``, two complex exponentials
        per pole and speed instead of four).
    clip : float
        Exponents below ``-clip`` are set to zero before the products, so that no product
        of the largest chain of factors leaves the normal range (``exp(-700)``).
    """
    u = u.tolist()
    plan, done, factors = [], [], {}
    for k, x in enumerate(u):
        how = () if x else None
        for i in done:
            for j in done:
                if i <= j and abs(u[i] + u[j] - x) <= 1e-14 * x:
                    how = (i, j)
        if how is not None:
            done.append(k)
            factors[k] = 1 if how == () else factors[how[0]] + factors[how[1]]
        plan.append(how)
    return plan, 700.0 / max(factors.values(), default=1)


def grid_speed_parts(sp, g, a1, a2, terms, wabs):
    """Everything of the closed form that depends on the speed but not on the vehicle."""
    later, earlier, weight, D, u, _ = terms
    ns = len(sp)
    aa = np.stack([a1, a2], axis=1)  # (s, 2)
    sr = np.concatenate([-aa, aa], axis=1)  # (s, 4): W_track's poles, then mirrored
    coef = (g * g)[:, None] / ((aa[:, ::-1] - aa) * 2.0 * aa * (a1 + a2)[:, None])
    dt = D[None, :] / sp[:, None]  # (s, t): delay between the term's wheelsets
    ex = np.exp(-aa[:, :, None] * dt[:, None, :]) * weight * coef[:, :, None]  # (s, 2, t)
    nw = int(later.max()) + 1
    ex_m = np.zeros((ns, 2, nw, nw))  # the same as a matrix over (later, earlier) wheelsets
    ex_m[:, :, later, earlier] = ex
    tau = u[None, :] / sp[:, None]  # (s, K)
    per_w = []
    for mu, rw in wabs:
        mu_h, rw_h, om_w = _half(mu, rw)
        c_m = (g * g)[:, None] * om_w / ((a1 * a1)[:, None] - mu_h ** 2) \
            / ((a2 * a2)[:, None] - mu_h ** 2)  # (s, nm)
        X_m = np.exp(tau[:, :, None] * mu_h) * c_m[:, None, :]  # (s, K, nm)
        Wr = ((1.0 / (sr[:, :, None] - mu)) @ rw).real  # (s, 4) W_ab at the real points
        W_neg_mu = (1.0 / (-mu_h[:, None] - mu)) @ rw  # (nm,)
        per_w.append((mu, rw, mu_h, rw_h, X_m.reshape(ns, -1), Wr, W_neg_mu))
    return aa, sr, ex_m, tau, per_w


def grid_block(t, A, Ca, sp, g, a1, a2, terms, parts, policy: Policy):
    """Weighted (nweight, b, s, p) and unweighted (b, s, p) variances of a stack of ``b``
    plants (as :func:`stack_variances`) at every speed of ``sp`` (s,), the accepted mask
    (b, s) and the stiff mask (b,). ``terms`` and ``parts`` are :func:`grid_terms` and
    :func:`grid_speed_parts`."""
    later, earlier, _, _, u, Gt = terms
    aa, sr, ex_m, tau, per_w = parts
    nw = len(t.wheelsets)
    nb, npt = A.shape[0], Ca.shape[1]
    ns, K = len(sp), len(u)
    lam, Vs, Vis, cond = _modal_block(t, A)
    ct_, bt = _projected(t, Ca, Vs, Vis)
    n = lam.shape[1]
    mus = [mu for mu, *_ in per_w]
    ok_v = vehicle_ok(lam, cond, mus, policy)
    # vehicle residues rho[b, p, j, k] of V_z + s V_zd at lam_k, direct terms d[b, p, j]
    rho = ct_[:, :, None, :] * (bt[:, :, :nw] + lam[:, :, None] * bt[:, :, nw:]
                                ).transpose(0, 2, 1)[:, None]
    d = Ca @ t.B[:, nw:] + t.Da[:, :nw]
    rho2 = rho.reshape(nb, npt * nw, n)

    def v_at(s):  # V_pj(s) at points s (b, m) -> (b, p, j, m)
        return d[..., None] + (rho2 @ (1.0 / (s[:, None, :] - lam[:, :, None]))
                               ).reshape(nb, npt, nw, -1)

    # one pole of each conjugate pair (weight 2) and the real poles (weight 1)
    up = np.argsort(lam.imag < 0, axis=1, kind="stable")
    nh = int((lam.imag >= 0).sum(axis=1).max())
    lam_h = np.take_along_axis(lam, up[:, :nh], axis=1)  # (b, nh)
    om_v = np.where(lam_h.imag > 0, 2.0, np.where(lam_h.imag == 0, 1.0, 0.0))
    rho_h = np.take_along_axis(rho, up[:, None, None, :nh], axis=3)
    v_neg = v_at(-lam_h)  # (b, p, j, nh)
    # the vehicle poles' factor per speed: exp(lam tau_k) W_track(lam) W_track(-lam)
    l2 = lam_h * lam_h
    c_v = (g * g)[None, :, None] * om_v[:, None, :] / (
        ((a1 * a1)[None, :, None] - l2[:, None, :]) * ((a2 * a2)[None, :, None] - l2[:, None, :]))
    X_v = np.empty((nb, ns, K, nh), dtype=complex)
    plan, clip = _exp_plan(u)
    for kk, how in enumerate(plan):  # exp(lam u_k / V), by products where possible
        if how is None:
            X_v[:, :, kk] = 1.0
        elif how == ():
            arg = tau[None, :, kk, None] * lam_h[:, None, :]
            e = np.exp(arg)
            # below exp(-clip) a term is 0 to any accuracy that matters (the diagonal
            # terms have factor 1); zeroing it keeps the products out of the subnormal
            # range, where the arithmetic is about 100x slower
            e[arg.real < -clip] = 0.0
            X_v[:, :, kk] = e
        else:
            np.multiply(X_v[:, :, how[0]], X_v[:, :, how[1]], out=X_v[:, :, kk])
    X_v *= c_v[:, :, None, :]
    X_v = X_v.reshape(nb, ns, K * nh)
    # the vehicle at the track poles -a and at +a (real points), every speed: one pole of
    # each conjugate pair counts twice (real parts), in real arithmetic
    x = sr.reshape(-1)[None, None, :] - lam_h.real[:, :, None]  # (b, nh, 4 s)
    y = np.broadcast_to(lam_h.imag[:, :, None], x.shape)
    den = om_v[:, :, None] / (x * x + y * y)
    rh = rho_h.reshape(nb, npt * nw, nh)
    Vr = (d.reshape(nb, -1, 1) + np.ascontiguousarray(rh.real) @ (x * den)
          - np.ascontiguousarray(rh.imag) @ (y * den)).reshape(nb, npt, nw, ns, 4)
    # as (s, point of the track filter, wheelset, vehicle and point): the track-pole terms
    # are then one small product per speed
    Vr = np.ascontiguousarray(Vr.transpose(3, 4, 2, 0, 1)).reshape(ns, 4, nw, nb * npt)

    def track_terms(F):  # sum_t F_later(+a) F_earlier(-a) ex_t, over both track poles
        H = ex_m @ F[:, :2]  # (s, 2, j, b p)
        return (F[:, 2:] * H).sum(axis=(1, 2)).reshape(ns, nb, npt).transpose(1, 0, 2)

    def total(mirror, R, F, X_m=None, mirror_m=None, R_m=None):
        Q = mirror[:, :, later] * R[:, :, earlier]  # (b, p, t, nh)
        Qg = np.einsum("bpti,kt->bkip", Q, Gt).reshape(nb, K * nh, npt)
        out = (X_v @ Qg).real  # (b, s, p)
        if X_m is not None:
            Qm = np.einsum("bpti,kt->kibp", mirror_m[:, :, later] * R_m[:, :, earlier], Gt)
            # one product for the whole block: X_m is the same for every vehicle
            out += (X_m @ Qm.reshape(-1, nb * npt)).real.reshape(ns, nb, npt).transpose(1, 0, 2)
        out += track_terms(F)
        return out

    unweighted = total(v_neg, rho_h, Vr)
    weighted = np.empty((len(per_w), nb, ns, npt))
    for i, (mu, rw, mu_h, rw_h, X_m, Wr, W_neg_mu) in enumerate(per_w):
        w_lam = (1.0 / (lam_h[:, :, None] - mu)) @ rw  # (b, nh)
        w_neg = (1.0 / (-lam_h[:, :, None] - mu)) @ rw
        R_m = v_at(np.broadcast_to(mu_h, (nb, len(mu_h)))) * rw_h
        mirror_m = v_at(np.broadcast_to(-mu_h, (nb, len(mu_h)))) * W_neg_mu
        weighted[i] = total(v_neg * w_neg[:, None, None, :], rho_h * w_lam[:, None, None, :],
                            Vr * Wr[:, :, None, None], X_m, mirror_m, R_m)
    poles = np.concatenate([lam_h, *(np.broadcast_to(mu, (nb, len(mu))) for mu in mus)],
                           axis=1)
    ok = ok_v[:, None] & track_ok(poles, a1[None, :], a2[None, :], policy)
    ok &= np.all(np.isfinite(unweighted) & (unweighted > 0), axis=2)
    ok &= np.all(np.isfinite(weighted) & (weighted > 0), axis=(0, 3))
    stiff = is_stiff(lam, policy)
    return weighted, unweighted, ok, stiff
