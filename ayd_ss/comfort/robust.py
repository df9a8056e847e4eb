"""The robust exact-delay route: the weighted chain and its Gramian + ``expm`` variance.

The chain of one output point (docs/model.md#model-variance) is the delay-free system
``x' = A x + sum_j b_j w(t - tau_j)`` with states ``[track copies (nw), plant, weighting]``:
copy ``j`` of the track shaping filter, driven by unit white noise delayed by ``tau_j``,
feeds wheelset ``j``'s inputs, the plant's output point drives the weighting filter. Its
variance is ``sum_j b_j^T Q b_j + 2 sum_{tau_j < tau_k} b_j^T exp(A^T (tau_k - tau_j)) Q b_k``
with the observability Gramian ``Q`` (:func:`delayed_variance_gramian`).

This is the fallback of every closed-form caller (:func:`ayd_ss.nmv`,
:func:`ayd_ss.nmv_many`, the design grid), the chain of the analytic gradients
(:mod:`ayd_ss.comfort.gradients`) and of lateral comfort (:mod:`ayd_ss.lateral.comfort`),
for any number of wheelsets and input components.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .._validation import UnstableSystemError, check_stable

__all__ = ["WeightedChain", "delayed_variance_gramian", "lyapunov_residual"]


def lyapunov_residual(A, P, rhs, what):
    """Refuse a Lyapunov solution ``A P + P A^T + rhs = 0`` of relative residual > 1e-8."""
    res = A @ P + P @ A.T + rhs
    scale = 2 * np.linalg.norm(A) * np.linalg.norm(P) + np.linalg.norm(rhs)
    if np.linalg.norm(res) > 1e-8 * scale:
        raise UnstableSystemError(
            f"Lyapunov solve for {what} is inaccurate (relative residual "
            f"{np.linalg.norm(res) / scale:.2e}): the system is ill-conditioned")


def delayed_variance_gramian(
    A: np.ndarray, Bs: list[np.ndarray], C: np.ndarray, taus: np.ndarray, *, what: str = "system"
) -> float:
    """Variance of ``y = sum_j G_j(s) e^{-s tau_j} w`` by the observability Gramian.

    Parameters
    ----------
    A : ndarray (n, n)
        Shared state matrix of the delay-free paths (stable).
    Bs : list of ndarray (n,)
        Input vector of each path ``j``.
    C : ndarray (n,)
        Output row (one scalar output).
    taus : array_like
        Delay of each path (s), any order.
    what : str
        Name used in error messages.

    Returns
    -------
    float
        The exact variance (docs/model.md#model-variance).

    Raises
    ------
    UnstableSystemError
        If ``A`` is not stable or the Lyapunov solve is inaccurate.

    Examples
    --------
    One path ``1/(s+1)`` and no delay: the variance is ``1/2``.

    >>> import numpy as np
    >>> delayed_variance_gramian(np.array([[-1.0]]), [np.array([1.0])], np.array([1.0]), [0.0])
    0.5
    """
    check_stable(A, what)
    C = np.atleast_2d(C)
    Q = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
    Q = 0.5 * (Q + Q.T)
    lyapunov_residual(A.T, Q, C.T @ C, what)
    taus = np.asarray(taus, dtype=float)
    order = np.argsort(taus, kind="stable")
    total = 0.0
    for a, j in enumerate(order):
        total += float(Bs[j] @ Q @ Bs[j])
        for k in order[a + 1:]:
            dt = taus[k] - taus[j]
            total += 2.0 * float(Bs[j] @ sla.expm(A.T * dt) @ Q @ Bs[k])
    return total


class WeightedChain:
    """The chain track copies -> plant -> weighting of one plant, point by point.

    Parameters
    ----------
    A, B, C, D : ndarray
        The plant: ``B`` (n, k nw) with input column ``c nw + j`` carrying shaping output
        ``c`` under wheelset ``j``; ``C``, ``D`` with (at least) one row per point.
    shaping : (As, Bs, Cs)
        The track shaping filter: one white-noise input, ``k`` outputs (``Cs`` (k, nt)).
    weighting : (Aw, Bw, Cw)
        The weighting filter (one input, one output).
    taus : array_like (nw,)
        Wheelset delays (s).

    Attributes
    ----------
    Bs : list of ndarray
        Input vector of each delayed path (white noise into copy ``j``).
    c : ndarray
        The weighted output row (the weighting's output).
    taus : ndarray (nw,)

    Examples
    --------
    The chain of the reference vehicle at 80 m/s gives the variances of
    ``ComfortModel.variances``:

    >>> import numpy as np
    >>> from ayd_ss import Vehicle
    >>> from ayd_ss.comfort.model import ComfortModel, as_spectrum
    >>> from ayd_ss.weighting.filters import wab_matrices
    >>> v = Vehicle()
    >>> m, spec = v.matrices, as_spectrum("low")
    >>> ch = WeightedChain(m.A, m.B, m.C, m.D, spec.shaping_matrices(80.0)[:3],
    ...                    wab_matrices("en12299")[:3], ComfortModel(v).plant.delays(80.0))
    >>> ref, _ = ComfortModel(v).variances(80.0)
    >>> bool(abs(ch.weighted(0) / ref[0] - 1) < 1e-9)
    True
    """

    def __init__(self, A, B, C, D, shaping, weighting, taus):
        Ws, Wb, Wc = (np.atleast_2d(np.asarray(x, dtype=float)) for x in shaping)
        Aw, Bw, Cw = (np.atleast_2d(np.asarray(x, dtype=float)) for x in weighting)
        nt, n, nwab = Ws.shape[0], A.shape[0], Aw.shape[0]
        k = Wc.shape[0]
        nw = B.shape[1] // k
        # copy j feeds wheelset j's inputs (input column c*nw + j carries shaping output c)
        Cz = np.zeros((k * nw, nw * nt))
        for j in range(nw):
            for cc in range(k):
                Cz[cc * nw + j, j * nt:(j + 1) * nt] = Wc[cc]
        N = nw * nt + n + nwab
        self.tr = slice(0, nw * nt)
        self.sv = slice(nw * nt, nw * nt + n)
        self.sw = slice(nw * nt + n, N)
        self.Cz, self.bw, self.C, self.D = Cz, Bw[:, 0], C, D
        self.Bs = [np.concatenate([np.kron(np.eye(nw)[j], Wb[:, 0]), np.zeros(n + nwab)])
                   for j in range(nw)]
        self.c = np.zeros(N)
        self.c[self.sw] = Cw[0]
        self.taus = np.asarray(taus, dtype=float)
        base = np.zeros((N, N))
        base[self.tr, self.tr] = np.kron(np.eye(nw), Ws)
        base[self.sv, self.tr] = B @ Cz
        base[self.sv, self.sv] = A
        base[self.sw, self.sw] = Aw
        self._base = base
        self._keep = np.r_[0:nw * nt + n]

    def matrix(self, p: int) -> np.ndarray:
        """The chain matrix of point ``p`` (its output drives the weighting)."""
        A = self._base.copy()
        A[self.sw, self.tr] = np.outer(self.bw, self.D[p] @ self.Cz)
        A[self.sw, self.sv] = np.outer(self.bw, self.C[p])
        return A

    def derivative(self, p, dA, dB, dC, dD) -> np.ndarray:
        """``d matrix(p)`` for plant derivatives ``dA, dB, dC, dD`` (0.0 for none)."""
        d = np.zeros_like(self._base)
        if np.ndim(dB):
            d[self.sv, self.tr] = dB @ self.Cz
        d[self.sv, self.sv] = dA
        if np.ndim(dD):
            d[self.sw, self.tr] = np.outer(self.bw, dD[p] @ self.Cz)
        d[self.sw, self.sv] = np.outer(self.bw, dC[p])
        return d

    def weighted(self, p: int) -> float:
        """Weighted variance of point ``p`` (:func:`delayed_variance_gramian`)."""
        return delayed_variance_gramian(self.matrix(p), self.Bs, self.c, self.taus,
                                        what="the comfort chain")

    def unweighted(self, p: int) -> float:
        """Unweighted variance of point ``p``: the chain without the weighting's states."""
        keep = self._keep
        cu = np.zeros(self._base.shape[0])
        cu[self.tr] = self.D[p] @ self.Cz
        cu[self.sv] = self.C[p]
        A = self.matrix(p)
        return delayed_variance_gramian(A[np.ix_(keep, keep)], [b[keep] for b in self.Bs],
                                        cu[keep], self.taus, what="the vehicle chain")
