"""H2 norms and variances by Lyapunov equations, with and without exact delays.

The numerical kernels, all on plain numpy matrices:

* :func:`lyapunov_variance`: ``diag(C P C^T)`` with ``A P + P A^T + B B^T = 0`` (the H2
  norm of a delay-free, strictly proper system driven by unit white noise).
* :func:`delayed_variance_gramian` (defined in :mod:`ayd_ss.comfort.robust`): the
  exact-delay formula of docs/model.md#model-variance,
  ``sum_j B_j^T Q B_j + 2 sum_{j<k} B_j^T exp(A^T (tau_k - tau_j)) Q B_k`` with the
  observability Gramian ``Q``. The robust reference path (``scipy.linalg.expm``).
* :func:`shaped_paths` and :func:`shaped_delayed_variances`: the same closed form
  reorganised for a fixed set of delay-free paths behind a varying second-order shaping
  filter (the track), batched over speeds. Everything that does not depend on the filter
  (the paths' values at their mirrored poles) is computed once; per batch item only
  ``O(npaths^2 npoles)`` exponentials and one small matrix product remain.

python-control's ``norm(sys, 2)`` is not used: without slycot it returns ``inf`` for
stable systems whose Gramian has slightly negative eigenvalues (see the project's notes).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import scipy.linalg as sla

from .._validation import check_stable
from .robust import delayed_variance_gramian
from .robust import lyapunov_residual as _check_residual

__all__ = [
    "lyapunov_variance",
    "delayed_variance_gramian",
    "ShapedPaths",
    "shaped_paths",
    "shaped_delayed_variances",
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


@dataclass(frozen=True, eq=False)
class ShapedPaths:
    """Speed-independent data of delay-free paths ``F_j(s)`` for :func:`shaped_delayed_variances`.

    Build with :func:`shaped_paths`. Arrays are read-only.

    Attributes
    ----------
    poles : ndarray (npoles,)
        Simple stable poles ``p_m`` of the paths, closed under conjugation.
    residues : ndarray (nout, npaths, npoles)
        ``F_j(s) = d_j + sum_m R_jm / (s - p_m)`` per output.
    direct : ndarray (nout, npaths)
        Feed-through ``d_j``.
    later, earlier : ndarray (nterms,)
        Path indices of the cross-correlation terms: every pair ``(a, b)``, ``a < b``,
        in both orders, then the diagonal ``(j, j)``.
    q_terms : ndarray (nout, nterms, npoles)
        ``Q_jlm = F_j(-p_m) R_lm`` for ``j = later``, ``l = earlier``: the weight of pole
        ``m`` of path ``l`` in its correlation with path ``j`` (the shaping filter enters
        only as a factor per pole).
    """

    poles: np.ndarray
    residues: np.ndarray
    direct: np.ndarray
    later: np.ndarray
    earlier: np.ndarray
    q_terms: np.ndarray


def shaped_paths(
    poles: np.ndarray, residues: np.ndarray, direct: np.ndarray,
    mirror: np.ndarray | None = None,
) -> ShapedPaths:
    """Precompute the filter-independent part of :func:`shaped_delayed_variances`.

    Parameters
    ----------
    poles : ndarray (npoles,)
        Simple, stable poles of the delay-free paths.
    residues : ndarray (nout, npaths, npoles)
        Residues ``R_jm`` per output (zero where a path lacks a pole).
    direct : ndarray (nout, npaths)
        Feed-through ``d_j`` of each path (zero for a strictly proper path).
    mirror : ndarray (nout, npaths, npoles), optional
        ``F_j(-p_m)``, if the caller can evaluate it more accurately than the residue
        sum (e.g. as a product of cascade factors); by default from the residues.

    Returns
    -------
    ShapedPaths
    """
    p = np.asarray(poles, dtype=complex)
    r = np.asarray(residues, dtype=complex)
    d = np.asarray(direct, dtype=float)
    if mirror is None:
        mirror = d[..., None] + np.einsum("ojk,km->ojm", r, 1.0 / (-p[None, :] - p[:, None]))
    m = np.asarray(mirror, dtype=complex)
    later, earlier = _terms(r.shape[1])
    q = m.take(later, axis=1) * r.take(earlier, axis=1)
    for x in (p, r, d, q):
        x.flags.writeable = False
    return ShapedPaths(p, r, d, later, earlier, q)


@lru_cache(maxsize=16)
def _terms(nj: int) -> tuple[np.ndarray, np.ndarray]:
    iu, ju = np.triu_indices(nj, 1)
    jj = np.arange(nj)
    later = np.concatenate([iu, ju, jj])
    earlier = np.concatenate([ju, iu, jj])
    later.flags.writeable = False
    earlier.flags.writeable = False
    return later, earlier


def shaped_delayed_variances(
    paths: ShapedPaths, gain: np.ndarray, a1: np.ndarray, a2: np.ndarray, taus: np.ndarray
) -> np.ndarray:
    """Variances of ``y = sum_j e^{-s tau_j} W(s) F_j(s) w`` for a batch of filters and delays.

    ``W(s) = gain / ((s + a1)(s + a2))`` with ``a1 != a2``, both > 0, and unit white noise
    ``w``. With ``h_j`` the impulse response of ``W F_j`` and ``Phi_jl(D) = int h_j(t)
    h_l(t + D) dt = sum_m r_lm e^{p_m D} H_j(-p_m)`` (``p_m`` the poles of ``h_l``,
    ``D >= 0``), ``var = sum_j Phi_jj(0) + 2 sum_{tau_j > tau_l} Phi_jl(tau_j - tau_l)``.
    At the paths' own poles ``r_lm H_j(-p_m) = Q_jlm W(p_m) W(-p_m)``, and
    ``W(p) W(-p) = gain^2 / ((a1^2 - p^2)(a2^2 - p^2))``; the two filter poles are
    handled through ``F_j(+-a1)``, ``F_j(+-a2)``.

    Parameters
    ----------
    paths : ShapedPaths
    gain, a1, a2 : ndarray (nbatch,)
        Filter coefficients per batch item. The caller keeps ``-a1, -a2`` away from the
        paths' poles (the residue form loses accuracy as they meet).
    taus : ndarray (nbatch, npaths)
        Delays (s), any order.

    Returns
    -------
    ndarray (nbatch, nout)
        Variances.

    Examples
    --------
    One first-order path ``F = 1/(s+1)`` and no delay: the variance of
    ``g / ((s+1)(s+2)(s+3))`` is ``g^2/120``.

    >>> import numpy as np
    >>> P = shaped_paths(np.array([-1.0]), np.ones((1, 1, 1)), np.zeros((1, 1)))
    >>> v = shaped_delayed_variances(P, [1.0], [2.0], [3.0], np.zeros((1, 1)))
    >>> round(float(v[0, 0]) * 120, 12)
    1.0
    """
    p, R, d, Q = paths.poles, paths.residues, paths.direct, paths.q_terms
    later, earlier = paths.later, paths.earlier
    nj = R.shape[1]
    g = _vector(gain)
    a1 = _vector(a1)
    a2 = _vector(a2)
    taus = np.asarray(taus, dtype=float).reshape(len(g), nj)
    nb, nout = len(g), Q.shape[0]
    ft = _filter_terms_of(g, a1, a2, taus, later, earlier)
    # -- the paths' own poles: E[b, pair, m] = exp(p_m |dt|) ------------------------------
    p2 = p * p
    c = ft.gg / ((ft.aa1 - p2) * (ft.aa2 - p2))  # (b, m)
    ex = np.exp(ft.adt * p)  # (b, pair, m); the diagonal terms (dt = 0) have exp = 1
    E = np.concatenate([ex, ex, np.ones((nb, nj, len(p)), dtype=complex)], axis=1)
    E *= ft.w
    E *= c[:, None, :]
    total = _dot(E.reshape(nb, -1), Q.reshape(nout, -1).T).real
    # -- the filter's poles -a1, -a2: F_l(-a) of the earlier path, F_j(+a) of the later --
    F = _dot((1.0 / (ft.s - p)).reshape(4 * nb, -1),
             R.reshape(-1, R.shape[2]).T).real.reshape(nb, 4, *d.shape) + d
    prod = F[:, 2:].take(later, axis=-1) * F[:, :2].take(earlier, axis=-1)  # (b, 2, o, term)
    # per batch item a (nout, 2 term) @ (2 term,) product (a loop of small BLAS calls)
    total += (prod.transpose(0, 2, 1, 3).reshape(nb, nout, -1) @ ft.e)[..., 0]
    return total


def _vector(x) -> np.ndarray:
    if type(x) is np.ndarray and x.dtype == np.float64 and x.ndim == 1:
        return x
    return np.asarray(x, dtype=float).reshape(-1)


class _FilterTerms(NamedTuple):
    """What :func:`shaped_delayed_variances` needs from the filters and delays alone (not
    from the paths): the same for every vehicle of a sweep at given speeds (read-only)."""

    gg: np.ndarray  # (b, 1): gain^2
    aa1: np.ndarray  # (b, 1): a1^2
    aa2: np.ndarray  # (b, 1): a2^2
    w: np.ndarray  # (b, term, 1): sign(dt) + 1
    adt: np.ndarray  # (b, pair, 1): |dt| of the pairs
    s: np.ndarray  # (b, 4, 1): -a1, -a2, a1, a2
    e: np.ndarray  # (b, 2 term, 1): weights of the filter-pole terms


def _filter_terms_of(g, a1, a2, taus, later, earlier) -> _FilterTerms:
    later, earlier = np.asarray(later, dtype=np.intp), np.asarray(earlier, dtype=np.intp)
    return _filter_terms(_Batch((g, a1, a2, taus, later, earlier)))


class _Batch:
    """The arrays ``g, a1, a2, taus, later, earlier`` of a batch, hashed and compared by
    their bytes and sizes (the key of :func:`_filter_terms`); the arrays themselves are
    read only on a cache miss, then dropped."""

    __slots__ = ("key", "arrays")

    def __init__(self, arrays: tuple) -> None:
        self.arrays = arrays
        g, _, _, taus, later, _ = arrays
        self.key = (b"".join([x.tobytes() for x in arrays]), len(g), taus.shape[1], len(later))

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Batch) and self.key == other.key


@lru_cache(maxsize=64)
def _filter_terms(batch: _Batch) -> _FilterTerms:
    """:class:`_FilterTerms` of a batch (cached: a damper sweep at fixed speeds repeats
    them)."""
    g, a1, a2, taus, later, earlier = batch.arrays
    batch.arrays = None  # the key keeps the bytes only
    nb, nj, nterm = batch.key[1:]
    npair = (nterm - nj) // 2
    dt = taus.take(later, axis=1) - taus.take(earlier, axis=1)  # (b, term)
    # Phi_jl(dt) counts twice when j is the later path, never when it is the earlier
    # one; equal delays (and the diagonal, dt = 0) count once: sign(dt) + 1.
    w = np.sign(dt) + 1.0
    adt = np.abs(dt[:, :npair])
    gg = g * g
    aa = np.array([a1, a2]).T  # (b, 2)
    s = np.concatenate([-aa, aa], axis=1)  # (b, 4)
    e = np.exp(-aa[:, :, None] * np.concatenate([adt, adt, np.zeros((nb, nj))], axis=1)
               [:, None, :])  # (b, 2, term)
    # residue of W at -a times W(+a): g^2 / ((a_other - a) 2 a (a1 + a2))
    coef = gg[:, None] / ((aa[:, ::-1] - aa) * 2.0 * aa * (a1 + a2)[:, None])
    e *= w[:, None, :]
    e *= coef[:, :, None]
    out = _FilterTerms(gg[:, None], (a1 * a1)[:, None], (a2 * a2)[:, None], w[:, :, None],
                       adt[:, :, None], s[:, :, None], e.reshape(nb, -1, 1))
    for x in out:
        x.flags.writeable = False
    return out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for 2-D arrays, by BLAS only while OpenBLAS keeps it single-threaded.

    OpenBLAS threads a product from ``M N K = 65536 * 4`` multiply-adds (``interface/gemm.c``,
    default build), and a threaded call on a busy machine costs far more than the
    arithmetic; einsum never threads.
    """
    if a.shape[0] * a.shape[1] * b.shape[1] <= 200_000:
        return a @ b
    return np.einsum("ik,kj->ij", a, b)
