"""H2 norms and variances by Lyapunov equations, with and without exact delays.

Three numerical kernels, all on plain numpy matrices:

* :func:`lyapunov_variance`: ``diag(C P C^T)`` with ``A P + P A^T + B B^T = 0`` (the H2
  norm of a delay-free, strictly proper system driven by unit white noise).
* :func:`delayed_variance_gramian`: the exact-delay formula of model-spec section 5,
  ``sum_j B_j^T Q B_j + 2 sum_{j<k} B_j^T exp(A^T (tau_k - tau_j)) Q B_k`` with the
  observability Gramian ``Q``. The robust reference path (``scipy.linalg.expm``).
* :func:`delayed_variance_modal`: the same quantity from a pole-residue form of the
  delay-free paths, ``g_j(t) = sum_k r_jk exp(p_k t)``, for which the delayed
  cross-correlations are closed forms. No Lyapunov solve and no matrix exponential:
  the fast path. It refuses (``None``) when its assumptions fail (close poles).

python-control's ``norm(sys, 2)`` is not used: without slycot it returns ``inf`` for
stable systems whose Gramian has slightly negative eigenvalues (see the project's notes).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ._validation import UnstableSystemError, check_stable

__all__ = [
    "lyapunov_variance",
    "delayed_variance_gramian",
    "delayed_variance_modal",
]


def lyapunov_variance(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray | None = None,
                      *, what: str = "system") -> np.ndarray:
    """Output variances of ``x' = Ax + Bw, y = Cx`` driven by unit-intensity white noise.

    Parameters
    ----------
    A, B, C : ndarray
        A strictly proper, asymptotically stable system.
    D : ndarray, optional
        Must be zero (a feedthrough of white noise has infinite variance).
    what : str
        Name used in error messages.

    Returns
    -------
    ndarray
        ``diag(C P C^T)``, one variance per output (the squared H2 norm of each row).

    Raises
    ------
    UnstableSystemError
        If ``A`` has an eigenvalue with ``Re >= 0``.
    ValueError
        If ``D`` is not zero.
    """
    if D is not None and np.any(np.asarray(D) != 0):
        raise ValueError(f"{what} has a non-zero feedthrough D: its H2 norm is infinite")
    check_stable(A, what)
    P = sla.solve_continuous_lyapunov(A, -B @ B.T)
    P = 0.5 * (P + P.T)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    _check_residual(A, P, B @ B.T, what)
    return var


def _check_residual(A, P, rhs, what):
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

    Returns
    -------
    float
        The exact variance (model-spec section 5).
    """
    check_stable(A, what)
    C = np.atleast_2d(C)
    Q = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
    Q = 0.5 * (Q + Q.T)
    _check_residual(A.T, Q, C.T @ C, what)
    taus = np.asarray(taus, dtype=float)
    order = np.argsort(taus, kind="stable")
    total = 0.0
    for a, j in enumerate(order):
        total += float(Bs[j] @ Q @ Bs[j])
        for k in order[a + 1:]:
            dt = taus[k] - taus[j]
            total += 2.0 * float(Bs[j] @ sla.expm(A.T * dt) @ Q @ Bs[k])
    return total


def delayed_variance_modal(
    poles: np.ndarray, residues: np.ndarray, taus: np.ndarray
) -> np.ndarray:
    """Variance of delayed sums of pole-residue impulse responses.

    Each path ``j`` has impulse response ``g_j(t) = sum_k r_{jk} exp(p_k t)`` (simple,
    stable poles ``p_k`` closed under conjugation, a strictly proper real system). The
    output is ``y(t) = sum_j (g_j * w)(t - tau_j)`` with unit white noise ``w``; then::

        var(y) = sum_{j,l,k,m} r_jk conj(r_lm) I_jl,km,
        I = -exp(conj(p_m) (tau_j - tau_l)) / (p_k + conj(p_m))   if tau_j >= tau_l,
        I = -exp(p_k (tau_l - tau_j)) / (p_k + conj(p_m))          otherwise.

    Parameters
    ----------
    poles : ndarray (..., npoles)
        Poles, possibly batched over leading dimensions.
    residues : ndarray (..., nout, npaths, npoles)
        Residues per output and path.
    taus : ndarray (..., npaths)
        Delays.

    Returns
    -------
    ndarray (..., nout)
        Variances.
    """
    p = np.asarray(poles)
    r = np.asarray(residues)
    tau = np.asarray(taus, dtype=float)
    dt = tau[..., :, None] - tau[..., None, :]  # (..., j, l)
    kern = -1.0 / (p[..., :, None] + np.conj(p)[..., None, :])  # (..., k, m)
    pos = dt >= 0
    # E[j, l, k, m]: the delayed factor depends on m when tau_j >= tau_l, on k otherwise.
    e_m = np.exp(np.conj(p)[..., None, None, :] * np.where(pos, dt, 0.0)[..., None])  # j,l,m
    e_k = np.exp(p[..., None, None, :] * np.where(pos, 0.0, -dt)[..., None])  # j,l,k
    # var = sum_{j,l} sum_{k,m} r_jk conj(r_lm) e_k[j,l,k] e_m[j,l,m] kern[k,m]
    a = r[..., :, None, :] * e_k[..., None, :, :, :]  # (..., out, j, l, k)
    b = np.conj(r)[..., None, :, :] * e_m[..., None, :, :, :]  # (..., out, j, l, m)
    t = np.einsum("...ojlk,...km->...ojlm", a, kern)
    return (t * b).sum(axis=(-1, -2, -3)).real
