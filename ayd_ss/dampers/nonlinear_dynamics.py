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
        k_s = e.law.k
        out.append(DamperChannel(name, i, float(k_s * sv), float(-A[i, i]), float(c_ref)))
    return out


class PiecewiseLinearStepper:
    """Integrate ``x' = A x + B u + E psi(S x)`` for ``R`` runs at once.

    ``S x`` are the damper forces (one row per channel), ``psi_i(F) = F / c_ref_i -
    f_i^-1(F)`` the departure of damper ``i``'s dashpot from the linear one the model
    was assembled with (zero while it stays on its first segment when ``c_ref = f'(0)``).

    Parameters
    ----------
    A, B : ndarray
        The linear model (``B`` may have zero columns for a free response).
    channels : list of DamperChannel
    laws : list of NonlinearDamper
        The law of each channel.
    dt : float
        Step (s).
    """

    def __init__(self, A, B, channels, laws, dt: float) -> None:
        from ..weighting.en12299 import discretise

        self.n = A.shape[0]
        self.dt = float(dt)
        nc = len(channels)
        S = np.zeros((nc, self.n))
        for k, ch in enumerate(channels):
            S[k, ch.index] = ch.force_scale
        # r = sv x, F = k_s r = force_scale x; psi acts on r', hence on x' as psi / sv
        sv = np.array([ch.force_scale / law.k_s for ch, law in zip(channels, laws)])
        E = np.zeros((self.n, nc))
        for k, ch in enumerate(channels):
            E[ch.index, k] = 1.0 / sv[k]
        Bfull = np.hstack([B, E]) if B.size else E
        Ad, B0, B1, _, _ = discretise(A, Bfull, np.zeros((1, self.n)),
                                      np.zeros((1, Bfull.shape[1])), self.dt)
        m = B.shape[1] if B.size else 0
        self.Ad = Ad
        self.B0u, self.B1u = B0[:, :m], B1[:, :m]
        self.G0, self.G1 = B0[:, m:], B1[:, m:]
        self.S = S
        self.K = S @ self.G1  # new forces depend on new psi through K
        self.c_ref = np.array([ch.c_ref for ch in channels])
        # per law: knot forces and the slopes of 1/f^-1 on each segment (inverse law)
        self._segments = []
        for law, c in zip(laws, self.c_ref):
            s = np.array(law.slopes)
            fk = law._knot_forces()  # forces at 0, v_1, v_2, ...
            inv = 1.0 / s  # dv/dF on each segment
            # v = f^-1(F) = sign(F) (vk + (|F| - fk) / s_k) on segment k
            vk = np.concatenate([[0.0], np.array(law.knots)])
            self._segments.append((fk, inv, vk, 1.0 / c))

    def psi(self, F: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``psi(F)``, its slope and the dashpot velocity ``f^-1(F)``, per channel row."""
        out = np.empty_like(F)
        slope = np.empty_like(F)
        vel = np.empty_like(F)
        for k, (fk, inv, vk, cinv) in enumerate(self._segments):
            a = np.abs(F[k])
            seg = np.searchsorted(fk, a, side="right") - 1
            v = vk[seg] + (a - fk[seg]) * inv[seg]
            vel[k] = np.sign(F[k]) * v
            out[k] = F[k] * cinv - vel[k]
            slope[k] = cinv - inv[seg]
        return out, slope, vel

    def run(self, x0: np.ndarray, U: np.ndarray | None, nsteps: int, *, record=None,
            every: int = 1):
        """Step ``nsteps`` times from ``x0`` (n, R).

        Parameters
        ----------
        x0 : ndarray (n, R)
        U : ndarray (m, R, nsteps + 1) or None
            Inputs at the step times (linear between them).
        nsteps : int
        record : callable, optional
            ``record(step, x, vel)`` called after each ``every``-th step with the state
            (n, R) and the dashpot velocities (nc, R).
        every : int

        Returns
        -------
        ndarray (n, R)
            The final state.

        Raises
        ------
        ConvergenceError
            If the implicit step's segments do not settle (a state the law cannot reach).
        """
        x = np.array(x0, dtype=float)
        nc = self.S.shape[0]
        eye = np.eye(nc)
        F = self.S @ x
        p, sl, vel = self.psi(F)
        if record is not None:
            record(0, x, vel)
        for i in range(nsteps):
            xl = self.Ad @ x + self.G0 @ p
            if U is not None:
                xl += self.B0u @ U[:, :, i] + self.B1u @ U[:, :, i + 1]
            b = self.S @ xl  # forces without the new psi
            Fn = b + self.K @ p  # predictor: the segments of the last step
            for _ in range(20):
                pn, sl, vel = self.psi(Fn)
                res = Fn - b - self.K @ pn
                if np.max(np.abs(res)) <= 1e-10 * (np.max(np.abs(Fn)) + np.max(np.abs(b))):
                    break
                # Newton: (I - K diag(sl)) dF = -res, per run
                J = eye[None] - self.K[None] * sl.T[:, None, :]
                Fn = Fn - np.linalg.solve(J, res.T[:, :, None])[:, :, 0].T
            else:
                raise ConvergenceError(f"the implicit damper step did not converge at step {i} "
                                       f"(t = {i * self.dt:g} s): residual "
                                       f"{float(np.max(np.abs(res))):.3g} N")
            p = pn
            x = xl + self.G1 @ p
            if record is not None and (i + 1) % every == 0:
                record(i + 1, x, vel)
        return x
