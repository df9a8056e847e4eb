"""Eigendecompositions of plants: one plant's, and a stack's by independent blocks.

The closed form (:mod:`ayd_ss.comfort.kernel`) needs each plant's eigenvalues, right
eigenvectors and their inverse. For one plant (a call of :func:`ayd_ss.nmv`) this runs once
per call, where the generic wrappers' checks cost a good part of the work at 18 states; for
a stack (:func:`ayd_ss.nmv_many`, the grid) the blocks are decomposed in one batched call.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

try:  # numpy.linalg.eig's own gufunc (see plant_eig)
    from numpy.linalg import _umath_linalg

    _EIG = _umath_linalg.eig
except (ImportError, AttributeError):  # pragma: no cover - another numpy layout
    _EIG = None

__all__ = ["plant_eig", "stack_eig", "inverse"]


def plant_eig(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``numpy.linalg.eig(A)`` of one plant's real matrix, the same arrays, faster.

    The same LAPACK routine (``dgeev``, through the gufunc that ``numpy.linalg.eig`` calls)
    without the wrapper's generic checks and error-state context, about a quarter of the
    decomposition's time at the reference vehicle's 18 states (once per call of
    :func:`ayd_ss.nmv`). A matrix with an inf or NaN, or a decomposition that does not
    converge (the gufunc signals it as an invalid operation), goes to ``numpy.linalg.eig``
    itself, which raises its ``LinAlgError``.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[0.0, 1.0], [-4.0, -0.4]])
    >>> lam, V = plant_eig(A)
    >>> all(np.array_equal(x, y) for x, y in zip((lam, V), np.linalg.eig(A)))
    True
    """
    # (a sum that is not finite: an inf or NaN, or an overflow, which numpy's eig then
    # decomposes as it would have)
    if _EIG is not None and A.dtype == np.float64 and A.ndim == 2 and math.isfinite(A.sum()):
        try:
            with np.errstate(invalid="raise"):  # no convergence: numpy's error below
                lam, V = _EIG(A, signature="d->DD")
        except FloatingPointError:
            return np.linalg.eig(A)
        if lam.imag.any():
            return lam, V
        return lam.real, V.real  # all real: real arrays, as numpy.linalg.eig
    return np.linalg.eig(A)


def stack_eig(A: np.ndarray, blocks=()):
    """Stacked eigendecompositions of the independent blocks of ``A`` (b, n, n).

    Parameters
    ----------
    A : ndarray (b, n, n)
    blocks : sequence of index arrays
        State indices of the independent diagonal blocks that reach the outputs (empty:
        one block of every state).

    Returns
    -------
    lam : ndarray (b, n')
        Eigenvalues of the blocks, concatenated.
    Vs, Vis : list of ndarray
        Eigenvectors per block and their inverses (NaN where singular).
    cond : ndarray (b,)
        1-norm condition number of the block-diagonal eigenvector matrix.
    """
    nb = A.shape[0]
    lams, Vs, Vis = [], [], []
    nv = nvi = np.zeros(nb)
    for blk in blocks or (np.arange(A.shape[1]),):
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


def _safe_inv(v):
    try:
        return np.linalg.inv(v)
    except np.linalg.LinAlgError:
        return np.full(v.shape, np.nan, dtype=v.dtype)


def inverse(V: np.ndarray) -> np.ndarray | None:
    """``V^-1`` by LAPACK ``getrf``/``getri`` (half the overhead of ``np.linalg.inv`` at this
    size), or None if ``V`` is exactly singular."""
    getrf, getri = sla.lapack.get_lapack_funcs(("getrf", "getri"), (V,))
    lu, piv, info = getrf(V)
    if info != 0:
        return None
    Vi, info = getri(lu, piv)
    return Vi if info == 0 else None
