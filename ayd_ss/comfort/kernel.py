"""The closed-form exact-delay variance: one kernel for a stack of plants at many speeds.

Every exact-delay variance the closed form gives goes through the two functions of this
module: :func:`ayd_ss.nmv` (a stack of one plant at its speeds), :func:`ayd_ss.nmv_many`
(``b`` plants, one speed each), the design grid and the sweeps (``b`` plants at ``s``
speeds each).

The variance of a point (docs/model.md#model-variance) is the pole-residue sum of the
delayed cross-correlations of the paths ``W_ab(s) W_t(s) F_pj(s)`` from the white noise
behind wheelset ``j``'s track input to point ``p``, with ``F_pj = V_z,pj + s V_zd,pj`` the
vehicle's receptance and ``W_t = g / ((s + a1)(s + a2))`` the track filter (ORE B176). With
``Phi_jl(D) = int h_j(t) h_l(t + D) dt`` the correlation of the paths' impulse responses,
``var = sum_j Phi_jj(0) + 2 sum_{tau_j > tau_l} Phi_jl(tau_j - tau_l)``, a sum over the
poles of the vehicle, of the weighting and of the track filter.

It splits into what does not depend on the speed, per plant (:func:`modal_stack`: residues
and values of the receptances at the mirrored poles, for one pole of each conjugate pair,
so that real parts double them), and what depends only on the speed, per speed
(:func:`speed_parts`: the track filter's factors and the delay exponentials of the
weighting's poles); :func:`delayed_variances` combines them for every (plant, speed) pair.
A speed enters through the delays ``tau_j = x_j / V`` only, so correlation terms of equal
wheelset distance share their exponentials.

Speed arrays have a leading axis of length 1 (the same speeds for every plant of the
stack: the grid, a per-call batch of speeds) or ``b`` (each plant its own speeds:
:func:`ayd_ss.nmv_many`); the kernel chooses the order of its products by that axis, not
its formula.

Whether the closed form may answer is decided by :func:`~ayd_ss.comfort.closed_form.
vehicle_ok`, :func:`~ayd_ss.comfort.closed_form.track_ok` and the error estimate, with the
thresholds of one :class:`~ayd_ss.options.Policy`, inside :func:`delayed_variances`; the
caller sends what it refuses to the robust route (:mod:`ayd_ss.comfort.robust`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._frozen import unchecked
from .._validation import all_positive_finite
from ..options import Policy
from . import closed_form as _cf
from .eigen import inverse, stack_eig

SMALL = 64
"""Up to this many (plant, speed) pairs the kernel evaluates the delay exponentials and the
receptances at the track poles directly, in a few large operations; above it, by
products of exponentials and in real arithmetic (fewer operations per pair)."""

__all__ = ["ModalStack", "SpeedParts", "WeightingPoles", "weighting_poles",
           "modal_stack", "stack_modal", "plant_modal",
           "speed_parts", "delayed_variances", "correlation_terms"]


@dataclass(frozen=True, eq=False)
class WeightingPoles:
    """A weighting filter's pole-residue form as the kernel uses it (build with
    :func:`weighting_poles`; read-only).

    Attributes
    ----------
    mu, rw : ndarray
        Its poles and residues, ``W(s) = sum rw / (s - mu)``.
    mu_h, rw_h, om_w : ndarray (nm,)
        One pole of each conjugate pair and the real poles, their residues and weights.
    w_neg_mu : ndarray (nm,)
        ``W(-mu_h)``.
    s_mu : ndarray (2 nm,)
        ``mu_h`` and ``-mu_h``: where the receptances are needed.
    scale : ndarray (len(mu),)
        ``max(|mu|, 1)``: the scale of a vehicle pole's distance to them.
    key : bytes
        ``mu`` and ``rw`` as bytes (of floats), for caches keyed by value.
    """

    mu: np.ndarray
    rw: np.ndarray
    mu_h: np.ndarray
    rw_h: np.ndarray
    om_w: np.ndarray
    w_neg_mu: np.ndarray
    s_mu: np.ndarray
    scale: np.ndarray
    key: bytes

    def at(self, s: np.ndarray) -> np.ndarray:
        """``W`` at the points ``s`` (any shape)."""
        if s.ndim == 2 and s.shape[0] == 1:  # a matrix-vector product: fewer calls
            return (1.0 / (s[0][:, None] - self.mu)).dot(self.rw)[None]
        return (1.0 / (s[..., None] - self.mu)) @ self.rw


def weighting_poles(mu, rw) -> WeightingPoles:
    """The :class:`WeightingPoles` of poles ``mu`` and residues ``rw`` (closed under
    conjugation)."""
    mu, rw = np.asarray(mu, dtype=complex), np.asarray(rw, dtype=complex)
    if np.count_nonzero(mu.imag > 0) != np.count_nonzero(mu.imag < 0):
        raise ValueError("the weighting's poles are not closed under conjugation")
    keep = mu.imag >= 0
    mu_h, rw_h = mu[keep], rw[keep]
    out = WeightingPoles(mu, rw, mu_h, rw_h, np.where(mu_h.imag > 0, 2.0, 1.0),
                         (1.0 / (-mu_h[:, None] - mu)) @ rw, np.concatenate([mu_h, -mu_h]),
                         np.maximum(np.abs(mu), 1.0),
                         np.concatenate([mu, rw]).view(float).tobytes())
    for x in vars(out).values():
        if isinstance(x, np.ndarray):
            x.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class ModalStack:
    """Speed-independent closed-form data of ``b`` plants (build with :func:`modal_stack`).

    Attributes
    ----------
    lam : ndarray (b, n)
        Eigenvalues that reach the outputs.
    lam_h, om_v : ndarray (b, nh)
        One eigenvalue of each conjugate pair and the real ones, and their weights (2, 1;
        0 for padding).
    rho_h : ndarray (b, p, nw, nh)
        Residues of ``F_pj`` at ``lam_h``; ``d`` (b, p, nw) its feed-through.
    rho_w : ndarray (b, p nw, nh)
        ``rho_h`` times ``om_v``: the real part of its sums counts both poles of a pair.
    q_vehicle : ndarray (b, K nh, r)
        The vehicle poles' correlation weights ``F_later(-lam) R_earlier(lam)``, summed
        over the terms of each distinct distance, times ``om_v``, for the output rows: the
        points under each weighting, then (if ``unweighted``) unweighted.
    q_weighting : tuple of ndarray (b, K nm, p)
        The same at each weighting's poles.
    weightings : tuple of WeightingPoles
    unweighted : bool
    accepted : ndarray of bool (b,)
        :func:`~ayd_ss.comfort.closed_form.vehicle_ok` under ``policy``.
    error : ndarray (b,)
        The closed form's error estimate (:func:`~ayd_ss.comfort.closed_form.error_estimate`).
    terms : tuple
        :func:`correlation_terms` of the wheelset distances.
    poles : ndarray (b, P)
        The paths' poles for :func:`~ayd_ss.comfort.closed_form.track_ok`: ``lam_h`` and
        the weightings'.
    policy : Policy
    usable : ndarray of bool (b,)
        ``accepted`` and an error estimate within ``policy.accuracy_limit``.
    """

    lam: np.ndarray
    lam_h: np.ndarray
    om_v: np.ndarray
    rho_h: np.ndarray
    rho_w: np.ndarray
    d: np.ndarray
    q_vehicle: np.ndarray
    q_weighting: tuple
    weightings: tuple
    unweighted: bool
    accepted: np.ndarray
    error: np.ndarray
    terms: tuple
    poles: np.ndarray
    policy: Policy
    usable: np.ndarray

    @property
    def npoints(self) -> int:
        return self.d.shape[1]



@dataclass(frozen=True, eq=False)
class SpeedParts:
    """What :func:`delayed_variances` needs of the speeds alone (build with
    :func:`speed_parts`); leading axis 1 (shared by every plant) or ``b``."""

    g: np.ndarray  # (bs, s)
    a1: np.ndarray
    a2: np.ndarray
    squares: tuple  # g^2, a1^2, a2^2 as (s, 1) when shared, else (bs, s, 1)
    sr: np.ndarray  # (bs, s, 4): -a1, -a2, a1, a2
    ex_m: np.ndarray  # (bs, s, 2, nw, nw): the track-pole terms' weights
    tau: np.ndarray  # (bs, s, K): delays of the distinct distances
    weightings: tuple  # per weighting: X_m (bs, s, K nm)
    fs: np.ndarray  # (bs, s, nweight + 1, 2): each weighting's track-pole factors, then ones
    terms: tuple
    filt: tuple  # closed_form.track_filter of a1, a2

    @property
    def nbytes(self) -> int:
        """Bytes of its own arrays (for the caches bounded in bytes)."""
        arrays = [self.g, self.a1, self.a2, *self.squares, self.sr, self.ex_m, self.tau,
                  self.fs, *self.filt,
                  *self.weightings]
        return int(sum(a.nbytes for a in arrays))


@lru_cache(maxsize=16)
def _correlation_terms(key: bytes):
    x = np.frombuffer(key, float)
    distances = x.tolist()
    # each pair once with weight 2 when its distances differ (the later wheelset is the
    # same at every speed), both orders with weight 1 when they are equal, the diagonal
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
    later, earlier, weight = np.array(later), np.array(earlier), np.array(weight)
    D = np.abs(x[later] - x[earlier])
    u, inv = np.unique(D, return_inverse=True)
    G = np.zeros((len(u), len(later)))
    G[inv, np.arange(len(later))] = weight
    # the same grouping over every (later, earlier) pair of wheelsets, zero where no term
    P = np.zeros((nw * nw, len(u)), dtype=complex)  # (for the complex residues: no cast)
    P[later * nw + earlier, inv] = weight
    plan, clip = _exp_plan(u)
    out = (later, earlier, weight, D, u, np.ascontiguousarray(G.T), tuple(plan), clip, P)
    for a in out:
        if isinstance(a, np.ndarray):
            a.flags.writeable = False
    return out


def correlation_terms(distances) -> tuple:
    """Correlation terms grouped by their wheelset distance.

    Parameters
    ----------
    distances : array_like (nw,)
        Wheelset distances (m) behind the leading one, or delays (s) at unit speed.

    Returns
    -------
    tuple
        ``(later, earlier, weight, D, u, GT, plan, clip, P)``: the terms (each pair once
        with weight 2 when its distances differ, both orders with weight 1 when equal, the
        diagonal), each term's distance ``D``, the distinct distances ``u``, the grouping
        ``GT`` (nterms, len(u)) with ``GT[t, k] = weight_t`` where ``D_t = u_k``, the plan
        of the delay exponentials (:func:`_exp_plan`) and the grouping over all wheelset
        pairs, ``P`` (nw nw, len(u), complex) with ``P[later_t nw + earlier_t, k] =
        GT[t, k]``.
        Read-only, cached.
    """
    x = np.ascontiguousarray(distances, dtype=float).ravel()
    return _correlation_terms(x.tobytes())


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


def modal_stack(lam, Vs, Vis, cond, B, Ca, Da, wabs, distances, policy: Policy, *,
                blocks=None, unweighted: bool = True) -> ModalStack:
    """The speed-independent part of the closed form for a stack of ``b`` plants.

    Parameters
    ----------
    lam : ndarray (b, n')
        Eigenvalues of the blocks that reach the outputs, concatenated.
    Vs, Vis : list of ndarray (b, m, m)
        Eigenvectors and their inverses per block.
    cond : ndarray (b,)
        1-norm condition number of the (block-diagonal) eigenvector matrix.
    B : ndarray (n, 2 nw)
        Track inputs ``[z_j, z_j']`` (shared by the stack).
    Ca : ndarray (b, p, n)
        Output rows.
    Da : ndarray (p, 2 nw)
        Feed-through (zero on the rate inputs: the caller checks).
    wabs : sequence of WeightingPoles
    distances : ndarray (nw,)
        Wheelset distances (m) behind the leading one (or delays at unit speed).
    policy : Policy
    blocks : sequence of index arrays, optional
        State indices of each block (default: one block of every state).
    unweighted : bool
        Also the unweighted variances.

    Returns
    -------
    ModalStack
    """
    nw = B.shape[1] // 2
    nb, npt = Ca.shape[0], Ca.shape[1]
    terms = correlation_terms(distances)
    P = terms[8]
    K = P.shape[1]
    if blocks:
        ct_ = np.concatenate([Ca[:, :, blk] @ V for blk, V in zip(blocks, Vs)], axis=2)
        bt = np.concatenate([Vi @ B[blk] for blk, Vi in zip(blocks, Vis)], axis=1)
    else:
        ct_, bt = Ca @ Vs[0], Vis[0] @ B
    n = lam.shape[1]
    # residues rho[b, p, j, k] of F_pj = V_z + s V_zd at lam_k, feed-through d[b, p, j]
    # (in C order: the transposed factor would otherwise give its layout to rho, and each
    # reshape and product below would copy it)
    rho = np.multiply(ct_[:, :, None, :], (bt[:, :, :nw] + lam[:, :, None] * bt[:, :, nw:]
                                           ).transpose(0, 2, 1)[:, None], order="C")
    d = Ca @ B[:, nw:] + Da[:, :nw]
    # real systems: one pole of each conjugate pair (weight 2) and the real poles (1)
    # (ndarray methods and ufuncs, not np.where/np.stack/np.flatnonzero: for one plant this
    # runs once per call of nmv, where each Python-level numpy function costs microseconds)
    if nb == 1:
        keep = lam[0].imag >= 0
        lam_h = lam.compress(keep, axis=1)
        rho_h = rho.compress(keep, axis=3)
        om_v = np.array([[2.0 if x > 0 else 1.0 for x in lam_h[0].imag.tolist()]])
    else:
        up = np.argsort(lam.imag < 0, axis=1, kind="stable")  # Im >= 0 first
        nh = int((lam.imag >= 0).sum(axis=1).max())
        lam_h = np.take_along_axis(lam, up[:, :nh], axis=1)
        rho_h = np.take_along_axis(rho, up[:, None, None, :nh], axis=3)
        om_v = np.where(lam_h.imag > 0, 2.0, np.where(lam_h.imag == 0, 1.0, 0.0))
    nh = lam_h.shape[1]
    neg = -lam_h
    # the residues times the pole weights (2 for a pair, 0 for padding: exact), so that
    # neither the grouped terms nor the speed's factors need carry them
    rho_w = rho_h * om_v[:, None, None, :]
    # F_pj at -lam_h and at +mu_h, -mu_h of every weighting, in one product
    s_mu = [w.s_mu for w in wabs]
    if nb == 1:
        at = np.concatenate([neg[0], *s_mu])[None]
    else:
        s_mu = np.concatenate(s_mu)
        at = np.concatenate([neg, np.broadcast_to(s_mu, (nb, len(s_mu)))], axis=1)
    f_at = d[..., None] + (rho.reshape(nb, npt * nw, n) @ (1.0 / (at[:, None, :]
                           - lam[:, :, None]))).reshape(nb, npt, nw, -1)
    # mirrored values (at -pole) and residues at the vehicle's poles, then at each
    # weighting's (which enter its own rows only): (b, p, nw, nh + sum nm)
    mirrors, residues, i = [f_at[..., :nh]], [rho_w], nh
    for w in wabs:
        nm = len(w.mu_h)
        mirrors.append(f_at[..., i + nm:i + 2 * nm] * w.w_neg_mu)
        residues.append(f_at[..., i:i + nm] * w.rw_h)
        i += 2 * nm
    mirror, R = np.concatenate(mirrors, axis=3), np.concatenate(residues, axis=3)
    m = mirror.shape[3]
    # every (later, earlier) product, summed per distinct distance with the terms' weights
    Q = (mirror[:, :, :, None] * R[:, :, None]).reshape(nb, npt, nw * nw, m)
    q_all = (Q.transpose(0, 1, 3, 2) @ P).transpose(0, 3, 2, 1)  # (b, K, m, p)
    # the vehicle poles' terms under each weighting (times W(lam) W(-lam)), then unweighted
    q_unw = q_all[:, :, :nh]  # (b, K, nh, p)
    lams = np.concatenate([lam_h, neg], axis=1)
    rows = []
    for w in wabs:
        w_pm = w.at(lams)  # W(lam), W(-lam): (b, 2 nh)
        rows.append(q_unw * (w_pm[:, :nh] * w_pm[:, nh:])[:, None, :, None])
    if unweighted:
        rows.append(q_unw)
    q_vehicle = np.concatenate(rows, axis=3).reshape(nb, K * nh, -1)
    q_mu, i = [], nh
    for w in wabs:
        nm = len(w.mu_h)
        q_mu.append(q_all[:, :, i:i + nm].reshape(nb, K * nm, npt))
        i += nm
    mus = [w.mu for w in wabs]
    # one pole of each pair has the magnitudes and distances of both
    accepted, error, usable = _cf.plant_verdict(lam_h, cond, mus, policy,
                                                [w.scale for w in wabs])
    if nb == 1:
        poles = np.concatenate([lam_h[0], *mus])[None]
    else:
        poles = np.concatenate([lam_h, *(np.broadcast_to(mu, (nb, len(mu))) for mu in mus)],
                               axis=1)
    rho_w = rho_w.reshape(nb, npt * nw, nh)
    return unchecked(ModalStack, lam, lam_h, om_v, rho_h, rho_w, d, q_vehicle, tuple(q_mu),
                     tuple(wabs), unweighted, accepted, error, terms, poles, policy,
                     usable)


def stack_modal(stack, wabs, policy: Policy, *, unweighted: bool = True) -> ModalStack:
    """The :class:`ModalStack` of a :class:`~ayd_ss.comfort.template.PlantStack`.

    Parameters
    ----------
    stack : PlantStack
        ``b`` plants of one family (:meth:`~ayd_ss.comfort.template.PlantFamily.at`).
    wabs : sequence of WeightingPoles
    policy : Policy
    unweighted : bool
        Also the unweighted variances.

    Returns
    -------
    ModalStack
    """
    # inf/nan where an eigenvector matrix is singular: refused by vehicle_ok (cond = nan)
    with np.errstate(all="ignore"):
        lam, Vs, Vis, cond = stack_eig(stack.A, stack.blocks)
        return modal_stack(lam, Vs, Vis, cond, stack.B, stack.Ca, stack.Da, wabs,
                           stack.distances, policy, blocks=stack.blocks,
                           unweighted=unweighted)


def plant_modal(plant, lam, V, wab_modal, policy: Policy, distances=None
                ) -> ModalStack | None:
    """The :class:`ModalStack` of one plant (a stack of one), or None.

    Parameters
    ----------
    plant : Plant
    lam, V : ndarray
        Eigenvalues and eigenvectors of ``plant.A``.
    wab_modal : WeightingPoles or None
        The weighting filter's pole-residue form.
    policy : Policy
    distances : ndarray (nw,), optional
        Wheelset distances (default: the plant's).

    Returns
    -------
    ModalStack or None
        None when the closed form cannot apply at all: no modal form of the weighting, a
        direct feed-through of the rate inputs (``s V_zd`` would be improper) or a
        singular eigenvector matrix. A plant the policy refuses
        (:func:`~ayd_ss.comfort.closed_form.vehicle_ok`) is returned with
        ``accepted = False``, for its error estimate.
    """
    if wab_modal is None or plant.Da[:, plant.nw:].any():
        return None
    Vi = inverse(V)
    if Vi is None:
        return None
    cond = np.abs(V).sum(axis=0).max() * np.abs(Vi).sum(axis=0).max()  # 1-norm
    return modal_stack(lam[None, :], [V[None]], [Vi[None]], np.array([cond]), plant.B,
                       plant.Ca[None], plant.Da, (wab_modal,),
                       plant.distances if distances is None else distances, policy)


def speed_parts(speeds, g, a1, a2, distances, wabs, policy: Policy) -> SpeedParts:
    """The speed-dependent, plant-independent part of the closed form.

    Parameters
    ----------
    speeds : ndarray (bs, s)
        m/s (or 1 with ``distances`` as delays); ``bs`` is 1 or the stack's ``b``.
    g, a1, a2 : ndarray (bs, s)
        Track filter ``g / ((s + a1)(s + a2))`` at each speed.
    distances : ndarray (nw,)
        Wheelset distances (m).
    wabs : sequence of WeightingPoles
        As :func:`modal_stack`.
    policy : Policy

    Returns
    -------
    SpeedParts
    """
    terms = correlation_terms(distances)
    later, earlier, weight, D, u = terms[:5]
    bs, ns = speeds.shape
    nw = int(later.max()) + 1
    with np.errstate(all="ignore"):  # a1 = a2: refused by track_ok
        aa = np.stack([a1, a2], axis=-1)  # (bs, s, 2)
        sr = np.concatenate([-aa, aa], axis=-1)  # (bs, s, 4): W_t's poles, then mirrored
        gg = g * g
        # residue of W_t W_t(-s) at -a: g^2 / ((a_other - a) 2 a (a1 + a2))
        coef = gg[..., None] / ((aa[..., ::-1] - aa) * 2.0 * aa * (a1 + a2)[..., None])
        dt = D / speeds[..., None]  # (bs, s, t): delay between the term's wheelsets
        ex = np.exp(-aa[..., None] * dt[:, :, None, :]) * weight * coef[..., None]
        ex_m = np.zeros((bs, ns, 2, nw, nw))  # the same as a matrix over (later, earlier)
        ex_m[..., later, earlier] = ex
        tau = u / speeds[..., None]  # (bs, s, K)
        X_ms, wfacs = [], []
        for w in wabs:
            m2 = w.mu_h * w.mu_h
            c_m = gg[..., None] * w.om_w / ((a1 * a1)[..., None] - m2) / (
                (a2 * a2)[..., None] - m2)
            X_m = np.exp(tau[..., None] * w.mu_h) * c_m[:, :, None, :]  # (bs, s, K, nm)
            Wr = w.at(sr).real  # (bs, s, 4): W at -a1, -a2, a1, a2
            X_ms.append(X_m.reshape(bs, ns, -1))
            wfacs.append(Wr[..., :2] * Wr[..., 2:])
    squares = tuple((x * x)[0][:, None] if bs == 1 else (x * x)[..., None] for x in (g, a1, a2))
    fs = np.stack([*wfacs, np.ones_like(wfacs[0])], axis=2)
    out = SpeedParts(g, a1, a2, squares, sr, ex_m, tau, tuple(X_ms), fs, terms,
                     _cf.track_filter(a1, a2, policy))
    for x in (out.sr, out.ex_m, out.tau, out.fs, *squares, *out.filt, *X_ms):
        x.flags.writeable = False
    return out


def delayed_variances(stack: ModalStack, sp: SpeedParts):
    """Weighted and unweighted variances of every plant of a stack at every speed.

    Parameters
    ----------
    stack : ModalStack
        ``b`` plants.
    sp : SpeedParts
        ``s`` speeds, shared (leading axis 1) or per plant (leading axis ``b``); built
        with the weightings and distances of ``stack``.

    Returns
    -------
    weighted : ndarray (nweight, b, s, p)
    unweighted : ndarray (b, s, p) or None
        None unless the stack was built with ``unweighted=True``.
    ok : ndarray of bool (b, s)
        Accepted: :func:`~ayd_ss.comfort.closed_form.vehicle_ok` of the plant,
        :func:`~ayd_ss.comfort.closed_form.track_ok` of the speed, an error estimate
        within ``policy.accuracy_limit``, every value finite and > 0. The caller sends the
        rest to the robust route.

    Examples
    --------
    One first-order path ``F = 1/(s + 1)`` behind one wheelset: the unweighted variance
    of ``g / ((s + 1)(s + 2)(s + 3))`` is ``g^2 / 120``.

    >>> import numpy as np
    >>> from ayd_ss.options import Policy
    >>> pol = Policy()
    >>> wab = weighting_poles([-1e3], [1e3])  # a first-order low-pass, W(0) = 1
    >>> one = np.ones((1, 1, 1))
    >>> st = modal_stack(np.array([[-1.0 + 0j]]), [one], [one], np.array([1.0]),
    ...                  np.array([[1.0, 0.0]]), one, np.zeros((1, 2)), [wab],
    ...                  np.zeros(1), pol)
    >>> g = np.ones((1, 1))
    >>> w, u, ok = delayed_variances(st, speed_parts(g, g, 2 * g, 3 * g, np.zeros(1),
    ...                                               [wab], pol))
    >>> round(float(u[0, 0, 0]) * 120, 12), bool(ok[0, 0])
    (1.0, True)
    """
    # inf/nan where a track pole meets a path pole: refused by the mask (np.errstate is
    # thread-safe and context-local)
    with np.errstate(all="ignore"):
        return _delayed_variances(stack, sp)


def _delayed_variances(stack: ModalStack, sp: SpeedParts):
    plan, clip = sp.terms[6], sp.terms[7]
    nb, npt, nw, nh = stack.rho_h.shape
    bs, ns = sp.g.shape
    K = sp.tau.shape[2]
    shared = bs == 1
    lam_h = stack.lam_h
    # the vehicle poles' factor per speed: exp(lam tau_k) W_t(lam) W_t(-lam)
    l2s = (lam_h * lam_h)[:, None, :]
    g2, a12, a22 = sp.squares
    c_v = g2 / ((a12 - l2s) * (a22 - l2s))  # (b, s, nh); q_vehicle holds om_v
    small = nb * ns <= SMALL
    if small:  # a few plants and speeds: fewer, larger array operations (and no products
        # of exponentials, whose subnormal range the clip below avoids)
        if nb * ns == 1:  # the same values, without broadcasting two operands
            X_v = np.exp(sp.tau[0, 0][:, None] * lam_h[0])[None, None]
        else:
            X_v = np.exp(sp.tau[..., None] * lam_h[:, None, None, :])  # (b, s, K, nh)
    else:  # exp(lam u_k / V) by products where possible (fewer exponentials)
        X_v = np.empty((nb, ns, K, nh), dtype=complex)
        for kk, how in enumerate(plan):
            if how is None:
                X_v[:, :, kk] = 1.0
            elif how == ():
                arg = sp.tau[:, :, kk, None] * lam_h[:, None, :]
                e = np.exp(arg)
                # below exp(-clip) a term is 0 to any accuracy that matters (the diagonal
                # terms have factor 1); zeroing it keeps the products out of the subnormal
                # range, where the arithmetic is about 100x slower
                e[arg.real < -clip] = 0.0
                X_v[:, :, kk] = e
            else:
                np.multiply(X_v[:, :, how[0]], X_v[:, :, how[1]], out=X_v[:, :, kk])
    X_v *= c_v[:, :, None, :]
    out = (X_v.reshape(nb, ns, K * nh) @ stack.q_vehicle).real  # (b, s, r)
    # the receptances at the track poles -a and at +a (real points) at every speed: one
    # pole of each conjugate pair counts twice (real parts)
    rh = stack.rho_w  # (b, p nw, nh): the residues times om_v
    if small:
        Vr = (rh @ (1.0 / (sp.sr.reshape(bs, 1, -1) - lam_h[:, :, None]))).real
        Vr = (Vr + stack.d.reshape(nb, -1, 1)).reshape(nb, npt, nw, ns, 4)
    else:  # in real arithmetic
        x = sp.sr.reshape(bs, 1, -1) - lam_h.real[:, :, None]  # (b, nh, 4 s)
        y = lam_h.imag[:, :, None]
        den = 1.0 / (x * x + y * y)
        Vr = (stack.d.reshape(nb, -1, 1) + np.ascontiguousarray(rh.real) @ (x * den)
              - np.ascontiguousarray(rh.imag) @ (y * den)).reshape(nb, npt, nw, ns, 4)
    # S_a = sum_jl F_j(+a) ex_a[j, l] F_l(-a) per track pole a: the weightings only scale it
    wide = shared and nb > 1  # one set of speeds for many plants: products over the stack
    if wide:  # (s, 4, j, b p): one small product per speed
        F = np.ascontiguousarray(Vr.transpose(3, 4, 2, 0, 1)).reshape(ns, 4, nw, nb * npt)
        S = (F[:, 2:] * (sp.ex_m[0] @ F[:, :2])).sum(axis=2)  # (s, 2, b p)
        S = S.reshape(ns, 2, nb, npt).transpose(2, 0, 1, 3)  # (b, s, 2, p)
    else:
        F = Vr.transpose(0, 3, 4, 2, 1)  # (b, s, 4, j, p)
        S = (F[:, :, 2:] * (sp.ex_m @ F[:, :, :2])).sum(axis=3)  # (b, s, 2, p)
    nwt = len(stack.weightings)
    # (b, s, nweight + 1, p): each weighting's factors, then unweighted (elementwise: a
    # product per (plant, speed) would be thousands of tiny ones for a grid)
    FS = (sp.fs[..., None] * S[:, :, None]).sum(axis=3)
    weighted = np.empty((nwt, nb, ns, npt)) if nwt > 1 else None
    for i, (q_mu, X_m) in enumerate(zip(stack.q_weighting, sp.weightings)):
        wv = out[:, :, i * npt:(i + 1) * npt]
        if wide:  # one product for the whole stack: X_m is the same for every plant
            Qm = q_mu.reshape(nb, K * len(stack.weightings[i].mu_h), npt)
            wv += (X_m[0] @ Qm.transpose(1, 0, 2).reshape(Qm.shape[1], -1)
                   ).real.reshape(ns, nb, npt).transpose(1, 0, 2)
        else:
            wv += (X_m @ q_mu).real
        wv += FS[:, :, i]
        if weighted is None:  # one weighting: its rows of out, as they are
            weighted = wv[None]
        else:
            weighted[i] = wv
    unw = None
    if stack.unweighted:
        unw = out[:, :, nwt * npt:]
        unw += FS[:, :, nwt]
    policy = stack.policy
    ok = _cf.track_ok(stack.poles, sp.a1, sp.a2, policy, sp.filt)
    ok &= stack.usable[:, None]
    # finite and > 0 (NaN fails both comparisons): one test of every value (out holds them)
    # in the usual case
    if not all_positive_finite(out):
        for v, axes in ((weighted, (0, 3)), (unw, 2)):
            if v is not None:
                ok &= np.all(np.isfinite(v) & (v > 0), axis=axes)
    return weighted, unw, ok
