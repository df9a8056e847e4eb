"""Nonlinear dampers inside a linear vehicle: their state channels and a stiff-safe step.

A :class:`~ayd_ss.dampers.blow_off.NonlinearDamper` element enters the assembled model
as the Maxwell element ``(k_s, c_ref)`` with one state, the series spring's elongation
``r`` (rate-driven: ``r' = delta_dot - (k_s / c_ref) r``, ``F = k_s r``). The dashpot
velocity is ``v = F / c_ref`` in that linear model; in the nonlinear one it is
``v = f^-1(F)``, so the nonlinear vehicle is the linear one plus, on each damper state,

    r' = delta_dot - f^-1(k_s r) = (linear row) + psi(F),   psi(F) = F / c_ref - f^-1(F).

:func:`damper_channels` finds each damper's state in the assembled matrices (with the
assembly's power-of-two state scaling) and :class:`PiecewiseLinearStepper` integrates
``x' = A x + B u + E psi(S x)`` for a batch of independent runs: the linear part is exact
for an input linear between samples (first-order hold), and ``psi``, piecewise linear, is
taken linear between steps too and solved implicitly at the new step (Newton on its
segments, exact once they are known). The scheme is second order, and A-stable in the
dashpot: a dashpot state far faster than the step is damped, not amplified.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .._validation import ConvergenceError
from .blow_off import NonlinearDamper

__all__ = ["DamperChannel", "damper_channels", "with_laws", "PiecewiseLinearStepper",
           "nonlinear_elements"]


def nonlinear_elements(desc) -> dict[str, NonlinearDamper]:
    """``{element name: law}`` of the description's elements with a nonlinear law."""
    return {e.name: e.law for e in desc.elements if isinstance(e.law, NonlinearDamper)}


def with_laws(desc, laws: dict):
    """A copy of a :class:`~ayd_ss.model.elements.VehicleDescription` in which the named
    elements carry the given laws (the others are shared with ``desc``)."""
    unknown = set(laws) - {e.name for e in desc.elements}
    if unknown:
        raise ValueError(f"laws for {sorted(unknown)} are not allowed: the description has no "
                         "such elements")
    elements = tuple(replace(e, law=laws[e.name]) if e.name in laws else e
                     for e in desc.elements)
    return type(desc)._valid(desc.coordinates, elements, desc.wheelsets, desc.points,
                             desc.wheelset_positions)


@dataclass(frozen=True)
class DamperChannel:
    """One damper state in an assembled model.

    Attributes
    ----------
    name : str
        Element name.
    index : int
        Index of its state in the model's state vector.
    force_scale : float
        ``F = force_scale * x[index]`` (N): ``k_s`` times the assembly's state scaling.
    rate : float
        ``k_s / c_ref`` (1/s) of the linear element the model was assembled with.
    c_ref : float
        Damping (N s/m) of that linear element.
    """

    name: str
    index: int
    force_scale: float
    rate: float
    c_ref: float


def damper_channels(desc, states, A: np.ndarray, laws: dict[str, float]) -> list[DamperChannel]:
    """The state of each named Maxwell-like element in an assembled model.

    Parameters
    ----------
    desc : VehicleDescription
        The description the model was assembled from (its kinematic rows).
    states : sequence of str
        The model's state names.
    A : ndarray
        The model's state matrix.
    laws : dict
        ``{element name: c_ref}``: the damping each named element was assembled with, with
        stiffness ``k_s`` in series (the element's law is a Maxwell ``(k_s, c_ref)``).

    Returns
    -------
    list of DamperChannel

    Raises
    ------
    ValueError
        If an element has no state (its ``k_s / c_ref`` is so fast that the assembly
        residualised it).
    """
    names = [c.name for c in desc.coordinates]
    n = len(names)
    index = {s: i for i, s in enumerate(states)}
    by_name = {e.name: e for e in desc.elements}
    out = []
    for name, c_ref in laws.items():
        e = by_name[name]
        i = index.get(f"{name}_r")
        if i is None:
            raise ValueError(f"element {name!r} has no state in the model: its series spring "
                             "and dashpot relax faster than the assembly keeps (k_s/c too "
                             "large); give a softer k_s")
        # r' = delta_dot - rate r with delta_dot = G q_dot; the state is r / sv
        j = max(e.G, key=lambda k: abs(e.G[k]))
        sv = e.G[j] / A[i, n + names.index(j)]
        k_s = e.law.k_s if isinstance(e.law, NonlinearDamper) else e.law.k
        out.append(DamperChannel(name, i, float(k_s * sv), float(-A[i, i]), float(c_ref)))
    return out


class PiecewiseLinearStepper:
    """Integrate ``x' = A x + B u + E psi(S x)`` for ``R`` runs at once.

    ``S x`` are the damper forces (one row per channel), ``psi_i(F) = F / c_ref_i -
    f_i^-1(F)`` the departure of damper ``i``'s dashpot from the linear one the model
    was assembled with (zero on the first segment when ``c_ref = f'(0)``). Over a step
    ``u`` and ``psi`` are taken linear in time (first-order hold, exact matrix
    exponential for the linear part); the new ``psi`` is implicit. On a segment ``psi``
    is affine, ``psi = alpha F + beta``, so the implicit equation
    ``F = b + K psi(F)`` is linear once the segments are known: the segments of the last
    step are tried first and corrected until they agree (Newton on a piecewise-linear
    function, exact when it stops).

    Parameters
    ----------
    A, B : ndarray
        The linear model (``B`` with zero columns for a free response).
    channels : list of DamperChannel
    laws : list of NonlinearDamper
        The law of each channel.
    dt : float
        Step (s).
    """

    MAX_NEWTON = 30

    def __init__(self, A, B, channels, laws, dt: float) -> None:
        from ..weighting.en12299 import discretise

        self.n = A.shape[0]
        self.dt = float(dt)
        nc = len(channels)
        self.nc = nc
        S = np.zeros((nc, self.n))
        E = np.zeros((self.n, nc))
        for k, (ch, law) in enumerate(zip(channels, laws)):
            S[k, ch.index] = ch.force_scale
            # the state is r / sv with F = k_s r = force_scale x: psi acts on x' as psi / sv
            E[ch.index, k] = law.k_s / ch.force_scale
        m = B.shape[1]
        Bfull = np.hstack([B, E])
        Ad, B0, B1, _, _ = discretise(A, Bfull, np.zeros((1, self.n)),
                                      np.zeros((1, Bfull.shape[1])), self.dt)
        self.Ad = Ad
        self.B0u, self.B1u = B0[:, :m], B1[:, :m]
        self.G0, self.G1 = B0[:, m:], B1[:, m:]
        self.S = S
        self.K = S @ self.G1  # the new forces depend on the new psi through K
        # segments of the inverse laws, padded to a common count (extra knots at inf)
        nk = max(len(law.slopes) for law in laws) if laws else 1
        self.fk = np.full((nc, nk), np.inf)  # knot forces 0, f(v_1), ...
        self.vk = np.zeros((nc, nk))  # knot velocities 0, v_1, ...
        self.inv = np.ones((nc, nk))  # 1 / slope on each segment
        cinv = np.array([1.0 / ch.c_ref for ch in channels])
        for k, law in enumerate(laws):
            q = len(law.slopes)
            self.fk[k, :q] = law._knot_forces()
            self.vk[k, :q] = (0.0,) + tuple(law.knots)
            self.inv[k, :q] = 1.0 / np.array(law.slopes)
        # psi = alpha F + beta sign(F) on a segment
        self.alpha = cinv[:, None] - self.inv
        self.beta = -(self.vk - self.fk * self.inv)
        self.beta[~np.isfinite(self.beta)] = 0.0
        self._rows = np.arange(nc)[:, None]
        # per channel and segment: alpha, beta, vk, fk, 1/slope in one table (one gather)
        fk = np.where(np.isfinite(self.fk), self.fk, 0.0)
        self._table = np.stack([self.alpha, self.beta, self.vk, fk, self.inv], axis=2)
        # (I - K diag(alpha))^-1 for every combination of segments (code = mixed radix)
        self._radix = nk ** np.arange(nc)
        codes = np.arange(nk ** nc) if nc else np.zeros(0, int)
        segs = (codes[:, None] // self._radix[None, :]) % nk  # (ncodes, nc)
        a = self.alpha[np.arange(nc)[None, :], segs]  # (ncodes, nc)
        with np.errstate(all="ignore"):
            J = np.eye(nc)[None] - self.K[None] * a[:, None, :]
            self._Jinv = np.linalg.inv(J) if nc else J

    def segments(self, F: np.ndarray) -> np.ndarray:
        """Segment index of each force (nc, R)."""
        return (np.abs(F)[:, :, None] >= self.fk[:, None, 1:]).sum(axis=2)

    def velocity(self, F: np.ndarray, seg: np.ndarray | None = None) -> np.ndarray:
        """Dashpot velocities ``f^-1(F)`` (nc, R)."""
        seg = self.segments(F) if seg is None else seg
        r = self._rows
        return np.sign(F) * (self.vk[r, seg] + (np.abs(F) - self.fk[r, seg]) * self.inv[r, seg])

    def _psi(self, F, seg):
        r = self._rows
        return self.alpha[r, seg] * F + self.beta[r, seg] * np.sign(F)

    def run(self, x0: np.ndarray, nsteps: int, *, U=None, outputs: np.ndarray | None = None,
            chunk: int = 4096):
        """Step ``nsteps`` times from ``x0`` (n, R).

        Parameters
        ----------
        x0 : ndarray (n, R)
        nsteps : int
        U : callable or None
            ``U(i0, i1)`` returns the inputs at steps ``i0 .. i1`` (inclusive) as an
            array (m, R, i1 - i0 + 1); None for a free response.
        outputs : ndarray (p, n), optional
            Output rows recorded at every step.
        chunk : int
            Steps whose input drive is formed at once.

        Returns
        -------
        x : ndarray (n, R)
            The final state.
        Y : ndarray (p, R, nsteps + 1)
            ``outputs @ x`` at every step (from step 0).
        vel : ndarray (nc, R, nsteps + 1)
            Every damper's dashpot velocity.

        Raises
        ------
        ConvergenceError
            If the implicit step's segments do not settle.
        """
        x = np.array(x0, dtype=float)
        R = x.shape[1]
        nc, n = self.nc, self.n
        C = np.zeros((0, n)) if outputs is None else np.asarray(outputs, dtype=float)
        p_out = C.shape[0]
        Y = np.empty((p_out, R, nsteps + 1))
        vel = np.empty((nc, R, nsteps + 1))
        F = self.S @ x
        seg = self.segments(F)
        p = self._psi(F, seg)
        Y[:, :, 0] = C @ x
        vel[:, :, 0] = self.velocity(F, seg)
        K, G1, S = self.K, self.G1, self.S
        r = self._rows
        # one product per step gives the linear prediction, its forces and its outputs
        L = np.vstack([self.Ad, S @ self.Ad, C @ self.Ad])
        Lp = np.vstack([self.G0, S @ self.G0, C @ self.G0])
        CG1 = C @ G1
        Bu0 = np.vstack([self.B0u, S @ self.B0u, C @ self.B0u])
        Bu1 = np.vstack([self.B1u, S @ self.B1u, C @ self.B1u])
        M = np.hstack([L, Lp])
        f1 = float(np.min(self.fk[:, 1])) if self.fk.shape[1] > 1 else np.inf
        lin0 = not (self.alpha[:, 0].any() or self.beta[:, 0].any())  # psi = 0 on segment 0
        inv0 = self.inv[:, :1]
        z = np.empty((n + nc, R))
        for i0 in range(0, nsteps, chunk):
            i1 = min(i0 + chunk, nsteps)
            drive = None
            if U is not None:
                u = U(i0, i1)
                drive = (np.einsum("ij,jrk->irk", Bu0, u[:, :, :-1])
                         + np.einsum("ij,jrk->irk", Bu1, u[:, :, 1:]))
            for i in range(i0, i1):
                z[:n] = x
                z[n:] = p
                w = M @ z
                if drive is not None:
                    w += drive[:, :, i - i0]
                xl, b, cx = w[:n], w[n:n + nc], w[n + nc:]
                if lin0 and np.abs(b).max() < f1:  # every dashpot on its first segment
                    p = np.zeros((nc, R))
                    x = xl
                    Y[:, :, i + 1] = cx
                    vel[:, :, i + 1] = b * inv0
                    continue
                Fe = b + K @ p  # predictor: the last step's psi
                for _ in range(self.MAX_NEWTON):
                    seg = self.segments(Fe)
                    t = self._table[r, seg]  # (nc, R, 5)
                    sg = np.sign(Fe)
                    rhs = b + K @ (t[:, :, 1] * sg)
                    Jinv = self._Jinv[self._radix @ seg]  # (R, nc, nc)
                    Fn = np.einsum("rij,jr->ir", Jinv, rhs)
                    if np.array_equal(self.segments(Fn), seg) and np.array_equal(
                            np.sign(Fn) * (seg > 0), sg * (seg > 0)):
                        break
                    Fe = Fn
                else:
                    raise ConvergenceError(
                        f"the implicit damper step did not settle at step {i} "
                        f"(t = {i * self.dt:g} s)")
                sg = np.sign(Fn)
                p = t[:, :, 0] * Fn + t[:, :, 1] * sg
                x = xl + G1 @ p
                Y[:, :, i + 1] = cx + CG1 @ p
                vel[:, :, i + 1] = sg * (t[:, :, 2] + (np.abs(Fn) - t[:, :, 3]) * t[:, :, 4])
        return x, Y, vel


class Anderson:
    """Anderson acceleration of a fixed point ``x = g(x)`` (type II, small memory).

    Call :meth:`step` with the current iterate ``x`` and ``g(x)``; it returns the next
    iterate, the least-squares combination of the last ``memory`` secant steps (plain
    iteration on the first call).
    """

    def __init__(self, memory: int = 3) -> None:
        self.memory = int(memory)
        self._x: list[np.ndarray] = []
        self._f: list[np.ndarray] = []

    def step(self, x: np.ndarray, gx: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        f = np.asarray(gx, dtype=float) - x
        self._x = (self._x + [x])[-(self.memory + 1):]
        self._f = (self._f + [f])[-(self.memory + 1):]
        if len(self._f) < 2:
            return x + f
        dF = np.array([b - a for a, b in zip(self._f, self._f[1:])]).T
        dX = np.array([b - a for a, b in zip(self._x, self._x[1:])]).T
        gram = dF.T @ dF  # least squares min |f - dF gamma| by its normal equations
        gamma = np.linalg.solve(gram + 1e-14 * np.trace(gram) * np.eye(len(gram)), dF.T @ f)
        return x + f - (dX + dF) @ gamma
