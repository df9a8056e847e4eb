"""Analytic gradients of the weighted variance and of NMV_z, with exact wheelset delays.

The exact variance at one point (model-spec section 5, :func:`~ayd_ss.comfort.h2.
delayed_variance_gramian`) on the delay-free chain ``x' = A x + sum_j b_j w(t - tau_j)``
(track copies, vehicle, ``Wab``) with output row ``c`` is::

    var = sum_j b_j^T Q b_j + 2 sum_{tau_j < tau_k} b_j^T exp(A^T D_jk) Q b_k = <Q, M>,
    A^T Q + Q A + c c^T = 0,   D_jk = tau_k - tau_j,
    M = sym(sum_j b_j b_j^T + 2 sum E_jk^T b_j b_k^T),   E_jk = exp(A^T D_jk).

Only ``A`` depends on the design parameters ``theta`` (through the vehicle's ``A, B, Ca,
Da``), so ``d var / d theta = <G, dA/dtheta>`` (Frobenius product) with one sensitivity
matrix ``G`` for all parameters:

* the Gramian part, by the adjoint Lyapunov equation ``A Y + Y A^T + M = 0``:
  ``<dQ, M> = 2 <dA, Q Y>``;
* each delayed term, by the adjoint of the Fréchet derivative of the matrix exponential,
  ``<W, L(X, H)> = <L(X^T, W), H>``: ``b_j^T dE Q b_k = D <Z^T, dA>`` with
  ``Z = L(A D, b_j (Q b_k)^T)`` (:func:`scipy.linalg.expm_frechet`).

So ``G = 2 Q Y + 2 sum_jk D_jk Z_jk^T``: two Lyapunov equations and one Fréchet derivative
per wheelset pair per point, whatever the number of parameters. The parameter derivatives
of the vehicle are exact: the Maxwell damper's from the batch template
(:meth:`ayd_ss.comfort.template.PlantFamily.derivatives`), the suspension's by the exact
difference of the assembly (it is affine in each of :data:`AFFINE_FIELDS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .._validation import UnstableSystemError, check_stable, in_range, one_of, positive
from ..dampers import Maxwell
from ..model.parameters import VehicleParameters
from ..model.vehicle import Vehicle
from .model import Z95, _wab_modal
from .operating_point import OperatingPoint, user_point
from .plant import REFERENCE_POINTS, Plant
from .prepared import BATCH_INSTEAD, refuse_nonlinear
from .robust import WeightedChain
from .robust import lyapunov_residual as _lyapunov_residual
from .template import as_layout, maxwell_batch

__all__ = ["AFFINE_FIELDS", "DAMPER_PARAMETERS", "Gradient", "nmv_gradient",
           "chain_gradient", "WeightedChain"]

DAMPER_PARAMETERS = ("k", "c", "alpha_deg")
"""Maxwell damper parameters (N/m, N s/m, degrees)."""

AFFINE_FIELDS = ("k_secondary_bogie", "c_secondary_bogie", "k_primary_bogie",
                 "c_primary_bogie", "cm")
""":class:`~ayd_ss.VehicleParameters` fields in which the vehicle's matrices are affine
(suspension stiffness and damping): their derivative is an exact difference."""


@dataclass(frozen=True)
class Gradient:
    """Values and gradients at one operating point.

    Attributes
    ----------
    points : tuple of str
        Point names of the vehicle's description (C, B1, B2 for the reference), the rows.
    wrt : tuple of str
        Parameter names, the columns (``k``, ``c``, ``alpha_deg`` or
        :data:`AFFINE_FIELDS`).
    variance : ndarray (npoints,)
        Weighted variance, m^2/s^4.
    nmv : ndarray (npoints,)
        ``6 Phi^-1(0.95) sqrt(variance)``.
    d_variance, d_nmv : ndarray (npoints, len(wrt))
        Derivatives per unit of each parameter (per N/m, per N s/m, per degree, ...).
    """

    points: tuple[str, ...]
    wrt: tuple[str, ...]
    variance: np.ndarray
    nmv: np.ndarray
    d_variance: np.ndarray
    d_nmv: np.ndarray


def chain_gradient(A: np.ndarray, Bs: list[np.ndarray], c: np.ndarray, taus: np.ndarray,
                   dAs: list[np.ndarray]) -> tuple[float, np.ndarray]:
    """Exact-delay variance of a chain and its derivatives along ``dAs`` (module docstring).

    Parameters
    ----------
    A : ndarray (N, N)
        Stable chain matrix.
    Bs : list of ndarray (N,)
        Input vector of each delayed path.
    c : ndarray (N,)
        Output row.
    taus : array_like
        Delays (s).
    dAs : list of ndarray (N, N)
        ``dA/dtheta_i``.

    Returns
    -------
    var : float
    dvar : ndarray (len(dAs),)
    """
    check_stable(A, "the comfort chain")
    Q = sla.solve_continuous_lyapunov(A.T, -np.outer(c, c))
    Q = 0.5 * (Q + Q.T)
    _residual(A.T, Q, np.outer(c, c))
    taus = np.asarray(taus, dtype=float)
    order = np.argsort(taus, kind="stable")
    M = np.zeros_like(A)
    G = np.zeros_like(A)
    for a, j in enumerate(order):
        M += np.outer(Bs[j], Bs[j])
        for k in order[a + 1:]:
            D = float(taus[k] - taus[j])
            u = Q @ Bs[k]
            # L(A D, .) for the gradient; exp(A D) = E^T again by scipy's expm, which is
            # more accurate than the by-product of expm_frechet (measured 3e-9 vs 1e-13)
            _, Z = sla.expm_frechet(A * D, np.outer(Bs[j], u))
            M += 2.0 * np.outer(sla.expm(A * D) @ Bs[j], Bs[k])
            G += 2.0 * D * Z.T
    Ms = 0.5 * (M + M.T)
    var = float(np.sum(Q * Ms))
    Y = sla.solve_continuous_lyapunov(A, -Ms)
    Y = 0.5 * (Y + Y.T)
    _residual(A, Y, Ms)
    G += 2.0 * Q @ Y
    return var, np.array([float(np.sum(G * dA)) for dA in dAs])


def _residual(A, X, rhs):
    _lyapunov_residual(A, X, rhs, "the gradient's chain")


def _vehicle(template: Vehicle, params: VehicleParameters, k, c, alpha_deg) -> Vehicle:
    """``template``'s carbody and points with ``params`` and the Maxwell ``(k, c, alpha)``
    in every anti-yaw position (its own damper and angle are replaced, as in
    :func:`ayd_ss.comfort.batched.nmv_many`)."""
    return Vehicle(params, Maxwell(k=k, c=c), alpha_deg=alpha_deg, carbody=template.carbody,
                   points=template.points)


def _plant(template, params, k, c, alpha_deg):
    return _vehicle(template, params, k, c, alpha_deg).matrices


def _derivatives(template, params, k, c, alpha_deg, wrt, npt):
    """``(dA, dB, dCa, dDa)`` of the plant per parameter name."""
    out = {}
    dmp = maxwell_batch(as_layout(_vehicle(template, params, k, c, alpha_deg))).derivatives(
        k, c, math.radians(alpha_deg))
    base = None
    for name in wrt:
        if name in ("k", "c"):
            dA, dCa = dmp[name]
            out[name] = (dA, 0.0, dCa, 0.0)
        elif name == "alpha_deg":
            dA, dCa = dmp["alpha"]
            f = math.pi / 180.0
            out[name] = (dA * f, 0.0, dCa * f, 0.0)
        else:  # affine suspension field: exact difference of the assembly
            if base is None:
                base = _plant(template, params, k, c, alpha_deg)
            theta = getattr(params, name)
            h = theta if theta > 0 else 1.0
            m2 = _plant(template, params.with_(**{name: theta + h}), k, c, alpha_deg)
            out[name] = ((m2.A - base.A) / h, (m2.B - base.B) / h,
                         (m2.C[:npt] - base.C[:npt]) / h, (m2.D[:npt] - base.D[:npt]) / h)
    return out


def point_rows(names, points, argname: str = "points") -> list[int]:
    """Indices into ``names`` (a description's point names) of ``points`` (those names, or
    the aliases ``center, front, rear`` of C, B1, B2 when the vehicle has them)."""
    aliases = {n: n for n in names}
    aliases.update({a: n for a, n in REFERENCE_POINTS.items() if n in names})
    return [names.index(aliases[one_of(argname, p, list(aliases))]) for p in points]


def template_vehicle(vehicle, params, fname: str = "nmv_gradient") -> Vehicle:
    """The vehicle whose carbody and points a gradient uses: ``vehicle``, or the reference
    layout with ``params`` (Table 2 by default); both given is refused."""
    if vehicle is not None and params is not None:
        raise ValueError(f"{fname}: vehicle= and params= are not allowed together: expected "
                         "one (a Vehicle carries its own parameters)")
    if vehicle is None:
        params = params or VehicleParameters()
        if not isinstance(params, VehicleParameters):
            raise ValueError(f"params={params!r} is not allowed: expected a VehicleParameters")
        return Vehicle(params, None)
    if not isinstance(vehicle, Vehicle):
        raise ValueError(f"vehicle={vehicle!r} is not allowed: expected an ayd_ss.Vehicle "
                         "(e.g. ayd_ss.load_vehicle('manchester'))")
    refuse_nonlinear(vehicle, fname, BATCH_INSTEAD)
    return vehicle


def nmv_gradient(
    speed_kmh: float | OperatingPoint,
    *,
    k: float = 1e7,
    c: float = 5e5,
    alpha_deg: float = 10.0,
    wrt=DAMPER_PARAMETERS,
    params: VehicleParameters | None = None,
    vehicle: Vehicle | None = None,
    track=None,
    weighting: str | None = None,
    points=None,
) -> Gradient:
    """NMV_z, the weighted variance and their analytic gradients (exact delays).

    Parameters
    ----------
    speed_kmh : float or OperatingPoint
        km/h, in (0, 600]; or an :class:`~ayd_ss.comfort.operating_point.OperatingPoint`
        of one speed (with its track and weighting, then not given here).
    k, c : float
        Maxwell anti-yaw damper stiffness (N/m) and damping (N s/m), > 0.
    alpha_deg : float
        Mounting angle, degrees in ``[0, 90]``.
    wrt : sequence of str
        Any of :data:`DAMPER_PARAMETERS` and :data:`AFFINE_FIELDS`.
    params : VehicleParameters, optional
        The paper's layout (its carbody, points C, B1, B2) with these parameters (Table 2
        by default). Not together with ``vehicle``.
    vehicle : Vehicle, optional
        Any vertical vehicle (e.g. ``ayd_ss.load_vehicle("manchester")``, or one with
        ``Carbody(bending_modes=0..4)`` and its own points): its parameters, carbody,
        points, wheelsets and wheelset distances (from its description). **Its own
        anti-yaw damper and angle are replaced** by the Maxwell ``(k, c, alpha_deg)``
        being differentiated, as in :func:`ayd_ss.comfort.batched.nmv_many`; the
        :data:`AFFINE_FIELDS` are differentiated on its parameters, carbody and points.
    track : str, float or TrackSpectrum, optional
        A spectrum with ``shaping_matrices`` (a stationary displacement); ``"low"`` when
        None.
    weighting : str, optional
        A name of :data:`ayd_ss.weighting.filters.WEIGHTINGS` (``"en12299"`` when None).
    points : sequence of str, optional
        Only these points: the vehicle's point names (``C, B1, B2`` by default), or the
        aliases ``center, front, rear`` of those it has; all by default. Each point costs
        one chain (two Lyapunov equations, one ``expm`` and one Fréchet derivative per
        wheelset pair).

    Returns
    -------
    Gradient
        Rows in the order of ``points`` (description order by default).

    Raises
    ------
    ValueError
        Naming the first argument out of range, for ``vehicle`` and ``params``
        together, or for a ``vehicle`` with a nonlinear damper.
    UnstableSystemError
        If the vehicle is unstable or a Lyapunov solve is inaccurate.

    Examples
    --------
    >>> from ayd_ss import nmv
    >>> g = nmv_gradient(300.0, k=1e7, c=5e5, wrt=("c",))
    >>> bool(abs(g.nmv[0] / nmv(300.0, k=1e7, c=5e5).center - 1) < 1e-9)
    True
    >>> g.d_nmv.shape
    (3, 1)

    Another vehicle: the Manchester coach (rigid carbody) with the Maxwell damper given
    here in its anti-yaw positions, the gradient at its leading bogie B1.

    >>> from ayd_ss import load_vehicle
    >>> g = nmv_gradient(200.0, k=1e7, c=5e5, vehicle=load_vehicle("manchester"),
    ...                  wrt=("c", "k_secondary_bogie"), points=("B1",))
    >>> g.points, g.d_nmv.shape
    (('B1',), (1, 2))
    """
    point = user_point(speed_kmh, track, weighting, "nmv_gradient")  # the one conversion
    speed, spec, weighting = float(point.speeds[0]), point.spectrum, point.weighting
    k = positive("k", k, "N/m")
    c = positive("c", c, "N s/m")
    alpha_deg = in_range("alpha_deg", alpha_deg, 0.0, 90.0, "deg")
    template = template_vehicle(vehicle, params)
    params = template.params
    wrt = tuple(wrt)
    for name in wrt:
        one_of("wrt", name, DAMPER_PARAMETERS + AFFINE_FIELDS)
    if not hasattr(spec, "shaping_matrices"):
        raise ValueError(f"track={spec!r} is not allowed: the gradient needs a spectrum "
                         "with shaping_matrices(speed) (a stationary displacement)")
    veh = _vehicle(template, params, k, c, alpha_deg)
    m = veh.matrices
    # point names and wheelset distances as the comfort pipeline reads them (Plant)
    plant = Plant.from_matrices(m, veh.description)
    names = list(plant.points)
    npt = len(names)
    rows = list(range(npt)) if points is None else point_rows(names, points)
    ders = _derivatives(template, params, k, c, alpha_deg, wrt, npt)
    (Aw, Bw, Cw, _), _ = _wab_modal(weighting)
    ch = WeightedChain(m.A, m.B, m.C, m.D, spec.shaping_matrices(speed)[:3], (Aw, Bw, Cw),
                       plant.distances / speed)
    Bs, cw, taus = ch.Bs, ch.c, ch.taus
    var = np.empty(len(rows))
    dvar = np.empty((len(rows), len(wrt)))
    for r, p in enumerate(rows):
        A = ch.matrix(p)
        dAs = [ch.derivative(p, *ders[name]) for name in wrt]
        var[r], dvar[r] = chain_gradient(A, Bs, cw, taus, dAs)
    if not np.all(var > 0):
        raise UnstableSystemError(f"non-physical variances {var.tolist()}")
    rms = np.sqrt(var)
    f = 6.0 * Z95
    pts = tuple(names[p] for p in rows)
    return Gradient(pts, wrt, var, f * rms, dvar, f * dvar / (2.0 * rms)[:, None])
