"""The batch template: a vehicle's matrices as affine functions of its Maxwell anti-yaw dampers.

With Maxwell anti-yaw dampers the vehicle matrix is ``A = A0 + k S(alpha) + (k/c) T(alpha)``:
``A0`` is the vehicle without anti-yaw dampers (one extra, decoupled state per damper), the
damper's kinematic row is ``G_e = sin(alpha) u_e + cos(alpha) w_e`` and, per damper ``e``,
the law in its rate-driven form (:class:`~ayd_ss.dampers.Maxwell`: spring elongation ``r``,
``r' = delta_dot - (k/c) r``, ``F = k r``) adds ``-k G_e^T s_e / m`` to the acceleration
rows and ``G_e / s_e`` (on the velocities), ``-k/c`` to its own state row, where ``s_e`` is
the assembly's power-of-two state scaling of stiff laws (:func:`ayd_ss.model.assembly.
_balanced`, reproduced here per configuration). ``A0``, ``u_e`` and ``w_e`` are read from
the descriptions and the assembly of the vehicle's layout (:func:`as_layout`), so the
template cannot drift from the per-configuration assembly: :func:`maxwell_batch` compares
the two before returning a template.

:class:`PlantFamily` is the family of plants of :func:`ayd_ss.nmv_many`, the design grid and
the sweeps, affine in the damper's ``k`` and ``k/c``: :func:`plant_family` builds it from a
vehicle and :meth:`PlantFamily.at` gives the frozen :class:`PlantStack` of any set of
configurations, which the kernel (:mod:`ayd_ss.comfort.kernel`) takes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..dampers import Maxwell
from ..model.assembly import assemble
from ..model.parameters import VehicleParameters
from .caches import owned
from .layouts import TEMPLATES, DescribedLayout, VehicleLayout, as_layout

__all__ = ["PlantFamily", "PlantStack", "plant_family", "maxwell_batch", "reduced_batch",
           "VehicleLayout",
           "DescribedLayout", "as_layout", "SELF_CHECK", "MIRROR_PAIRS", "MIRROR_DAMPERS"]


# -- the batch template ------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class PlantStack:
    """``b`` plants of one family: one vehicle with ``b`` damper configurations.

    Build with :meth:`PlantFamily.at`. The kernel's input
    (:func:`ayd_ss.comfort.kernel.stack_modal`).

    Attributes
    ----------
    A : ndarray (b, n, n)
    Ca : ndarray (b, npoints, n)
    B : ndarray (n, 2 nw)
        Shared by the stack (the dampers do not touch the wheelsets).
    Da : ndarray (npoints, 2 nw)
    distances : ndarray (nw,)
        Wheelset distances behind the leading one (m).
    blocks : tuple of ndarray
        Independent diagonal blocks of ``A`` that reach the outputs (empty: one block).
    points, wheelsets : tuple of str
    """

    A: np.ndarray
    Ca: np.ndarray
    B: np.ndarray
    Da: np.ndarray
    distances: np.ndarray
    blocks: tuple
    points: tuple[str, ...]
    wheelsets: tuple[str, ...]

    def __len__(self) -> int:
        return self.A.shape[0]


@dataclass(frozen=True, eq=False)
class PlantFamily:
    """A vehicle's matrices as affine functions of its Maxwell anti-yaw dampers.

    Build with :func:`plant_family` (or :func:`maxwell_batch`, :func:`reduced_batch`).
    Arrays are read-only.

    Attributes
    ----------
    A0 : ndarray (n, n)
        The vehicle without anti-yaw dampers, padded with one zero row and column per
        damper state (state order of :func:`~ayd_ss.model.assembly.assemble`).
    B : ndarray (n, 2 nw)
        Track inputs (the anti-yaw dampers do not touch the wheelsets).
    Ca0 : ndarray (npoints, n)
    Da : ndarray (npoints, 2 nw)
    U, W : ndarray (ndampers, ncoords)
        Damper kinematic rows ``G_e = sin(alpha) U_e + cos(alpha) W_e``.
    minv : ndarray (ncoords,)
        Inverse masses of the coordinates.
    P : ndarray (npoints, ncoords)
        Displacement rows of the output points (``Ca = P A[acc]``).
    points, wheelsets : tuple of str
    distances : ndarray (nw,)
        Wheelset distances behind the leading one (m).
    layout : VehicleLayout or DescribedLayout
        The vehicle it was read from (:func:`as_layout`).
    transform : ndarray (n, n) or None
        ``None``: the coordinates of the assembly. Else the orthogonal ``T`` with
        ``x = T y`` of the reduced template (:func:`reduced_batch`): these arrays are then
        in ``y``, and ``T A_y T^T`` is the assembled ``A``.
    blocks : tuple of ndarray
        Index sets (in these coordinates) of the independent diagonal blocks of ``A``
        that reach the outputs; states outside every block do not affect them.
    dampers : tuple of str
        Names of the anti-yaw elements (rows of ``U``, ``W``), in description order.
    coordinates : tuple of str
        Names of the generalised coordinates (of the assembly, before ``transform``).
    """

    A0: np.ndarray
    B: np.ndarray
    Ca0: np.ndarray
    Da: np.ndarray
    U: np.ndarray
    W: np.ndarray
    minv: np.ndarray
    P: np.ndarray
    points: tuple[str, ...]
    wheelsets: tuple[str, ...]
    distances: np.ndarray
    layout: object
    transform: np.ndarray | None = None
    blocks: tuple[np.ndarray, ...] = ()
    U_orig: np.ndarray | None = None
    W_orig: np.ndarray | None = None
    pair_avg: np.ndarray | None = None
    dampers: tuple[str, ...] = ()
    coordinates: tuple[str, ...] = ()

    @property
    def params(self) -> VehicleParameters | None:
        """The layout's VehicleParameters (None for a :class:`DescribedLayout`)."""
        return getattr(self.layout, "params", None)

    @property
    def closed_form(self) -> bool:
        """Whether the closed form applies at all: no direct feed-through of the wheelset
        rates to the points (as :func:`~ayd_ss.comfort.methods.exact.modal_form`)."""
        return not np.any(self.Da[:, len(self.wheelsets):])

    @property
    def nq(self) -> int:
        return self.U.shape[1]

    @property
    def ne(self) -> int:
        return self.U.shape[0]

    @property
    def n(self) -> int:
        return self.A0.shape[0]

    def _parts(self, k, c, alpha):
        """Damper rows and their coefficient blocks for arrays ``k, c, alpha`` (N,)."""
        k = np.asarray(k, dtype=float).reshape(-1)
        r = k / np.asarray(c, dtype=float).reshape(-1)
        a = np.asarray(alpha, dtype=float).reshape(-1)
        sa, ca = np.sin(a), np.cos(a)
        G = sa[:, None, None] * self.U + ca[:, None, None] * self.W  # (N, e, q)
        return k, r, sa, ca, G

    def scales(self, k, alpha) -> np.ndarray:
        """The assembly's power-of-two scaling ``s_e`` of each damper state, (N, e).

        The same rule as :func:`ayd_ss.model.assembly._balanced` for the rate-driven
        Maxwell law (``B = [0, 1]``, ``C = k``), evaluated on the dampers' own rows (in
        the mirror coordinates, mirrored dampers share their scale)."""
        from ..model.assembly import _IMBALANCE

        k = np.asarray(k, dtype=float).reshape(-1)
        a = np.asarray(alpha, dtype=float).reshape(-1)
        U = self.U if self.U_orig is None else self.U_orig
        W = self.W if self.W_orig is None else self.W_orig
        G = np.abs(np.sin(a)[:, None, None] * U + np.cos(a)[:, None, None] * W)
        into = G.sum(axis=2)
        outof = k[:, None] * (G * self.minv).sum(axis=2)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where((into > 0) & (outof > 0), outof / np.where(into > 0, into, 1.0),
                             1.0)
            s = np.where((ratio > 1.0 / _IMBALANCE) & (ratio < _IMBALANCE), 1.0,
                         2.0 ** np.round(-0.5 * np.log2(ratio)))
        return s if self.pair_avg is None else s @ self.pair_avg

    def _fill(self, A, k, r, G, s):
        nq, n0 = self.nq, self.n - self.ne
        vel = slice(nq, 2 * nq)
        km = k[:, None, None] * self.minv[:, None]
        A[:, vel, n0:] = -km * G.transpose(0, 2, 1) * s[:, None, :]
        A[:, n0:, vel] = G / s[:, :, None]
        ii = np.arange(n0, self.n)
        A[:, ii, ii] = -r[:, None]
        return A

    def at(self, k, c, alpha) -> PlantStack:
        """The frozen stack of the plants of configurations ``(k, c, alpha)``.

        Parameters
        ----------
        k, c, alpha : array_like (N,)
            Maxwell stiffness (N/m) and damping (N s/m), mounting angle (rad); not checked
            here (the public functions check them).

        Returns
        -------
        PlantStack

        Examples
        --------
        >>> import numpy as np
        >>> fam = plant_family()
        >>> st = fam.at([1e7, 2e7], [5e5, 5e5], np.radians([10.0, 10.0]))
        >>> len(st), st.points
        (2, ('C', 'B1', 'B2'))
        """
        A, Ca = self.matrices(k, c, alpha)
        for x in (A, Ca):
            x.flags.writeable = False
        return PlantStack(A, Ca, self.B, self.Da, self.distances, self.blocks, self.points,
                          self.wheelsets)

    def matrices(self, k, c, alpha) -> tuple[np.ndarray, np.ndarray]:
        """``A`` and ``Ca`` of every configuration.

        Parameters
        ----------
        k, c, alpha : array_like (N,)
            Maxwell stiffness (N/m) and damping (N s/m), mounting angle (rad); not checked
            here (:func:`nmv_many` checks them).

        Returns
        -------
        A : ndarray (N, n, n)
        Ca : ndarray (N, npoints, n)
            ``B`` and ``Da`` are the same for every configuration (attributes).
        """
        k, r, _, _, G = self._parts(k, c, alpha)
        A = np.broadcast_to(self.A0, (len(k), self.n, self.n)).copy()
        self._fill(A, k, r, G, self.scales(k, alpha))
        Ca = self.P @ A[:, self.nq:2 * self.nq]
        return A, Ca

    def derivatives(self, k: float, c: float, alpha: float) -> dict[str, tuple]:
        """``(dA, dCa)`` with respect to ``k``, ``c`` and ``alpha`` (rad) at one point.

        ``A`` is affine in ``k`` and ``r = k/c`` and quadratic in ``sin, cos alpha``, so
        these are exact (no differencing).
        """
        nq, n0, n = self.nq, self.n - self.ne, self.n
        acc = slice(nq, 2 * nq)
        _, r, sa, ca, G = self._parts([k], [c], [alpha])
        G = G[0]
        s = self.scales([k], [alpha])[0]  # piecewise constant in k, alpha: held fixed
        dG = ca[0] * self.U - sa[0] * self.W
        ii = np.arange(n0, n)

        def block(kk, rr, g):  # the damper part for coefficients kk, rr and rows g
            out = np.zeros((n, n))
            out[acc, n0:] = -kk * self.minv[:, None] * g.T * s[None, :]
            out[n0:, acc] = g / s[:, None]
            out[ii, ii] = -rr
            return out

        S = block(1.0, 0.0, G)
        S[n0:, acc] = 0.0  # dA/dk at fixed r: only the force rows
        T = np.zeros((n, n))
        T[ii, ii] = -1.0  # dA/dr at fixed k
        dA_k = S + T / c
        dA_c = -(k / c ** 2) * T
        dA_a = block(k, 0.0, dG)
        dA_a[ii, ii] = 0.0
        out = {}
        for name, dA in (("k", dA_k), ("c", dA_c), ("alpha", dA_a)):
            out[name] = (dA, self.P @ dA[acc])
        return out


def _ro(a):
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


def _rows(desc, names, law):
    """Kinematic rows of the elements of ``desc`` whose law is ``law``, over ``names``."""
    idx = {c: i for i, c in enumerate(names)}
    rows = []
    for e in desc.elements:
        if e.law is law:
            g = np.zeros(len(names))
            for key, v in e.G.items():
                g[idx[key]] = v
            rows.append(g)
    return np.array(rows).reshape(-1, len(names))


def _check_layout(layout, base_desc, descs, law):
    """Refuse a layout whose damper elements are not what the template assumes."""
    others = [e.name for e in base_desc.elements]
    for d in descs:
        if d.coordinate_names != base_desc.coordinate_names \
                or list(d.wheelsets) != list(base_desc.wheelsets) \
                or [p.name for p in d.points] != [p.name for p in base_desc.points]:
            raise RuntimeError(f"vehicle {layout!r}: the description with dampers has other "
                               "coordinates, wheelsets or points than the one without")
        if [e.name for e in d.elements if e.law is not law] != others:
            raise RuntimeError(f"vehicle {layout!r}: adding the anti-yaw law must add its "
                               "elements only (the other elements differ)")
        if any(e.E for e in d.elements if e.law is law):
            raise RuntimeError(f"vehicle {layout!r}: an anti-yaw element touches a wheelset "
                               "(the batch template assumes carbody-bogie dampers)")


SELF_CHECK = (2.0e7, 3.0e5, 0.3)
"""(k N/m, c N s/m, alpha rad) at which :func:`maxwell_batch` compares its template with the
layout's own assembly before returning it (to 1e-12 relative)."""


def maxwell_batch(vehicle=None) -> PlantFamily:
    """The batch template of a vehicle with Maxwell anti-yaw dampers.

    Every array is read from the layout's descriptions and assembly
    (:func:`~ayd_ss.model.assembly.assemble`): the vehicle without anti-yaw dampers, and
    the damper rows at ``alpha = 0`` and ``pi/2``. Before it is returned, the template is
    compared with the assembly at :data:`SELF_CHECK`, so it cannot drift from it. It is
    built once per layout and kept by the layout (:func:`as_layout`).

    Parameters
    ----------
    vehicle : None, VehicleParameters, Vehicle or callable
        See :func:`as_layout` (Table 2's vehicle by default). A Vehicle's own damper is
        ignored: the template is for the Maxwell ``(k, c, alpha)`` of each configuration.

    Returns
    -------
    PlantFamily

    Raises
    ------
    ValueError
        If ``vehicle`` is none of these.
    RuntimeError
        If the layout's damper rows are not of the form ``sin(a) U + cos(a) W``, its
        damper elements touch the wheelsets or change other elements, or the template
        differs from the assembly.

    Examples
    --------
    >>> import math
    >>> from ayd_ss import Vehicle, load_vehicle
    >>> t = maxwell_batch()
    >>> A, Ca = t.matrices([1e7], [5e5], [math.radians(10.0)])
    >>> ref = Vehicle.from_paper(1e7, 5e5, 10.0).matrices.A
    >>> bool(abs(A[0] - ref).max() <= 1e-12 * abs(ref).max())
    True
    >>> maxwell_batch(load_vehicle("manchester")).n  # rigid carbody: 6 coordinates
    16
    """
    layout = as_layout(vehicle)  # the layout owns its templates
    return owned(layout, TEMPLATES, "maxwell", lambda: _maxwell_batch(layout))


def _maxwell_batch(layout) -> PlantFamily:
    base_desc = layout.description(None, 0.0)
    base = assemble(base_desc)
    names = base_desc.coordinate_names
    unit = Maxwell(1.0, 1.0)
    d0 = layout.description(unit, 0.0)
    d90 = layout.description(unit, math.pi / 2)
    test_a = 0.3
    d_t = layout.description(unit, test_a)
    _check_layout(layout, base_desc, (d0, d90, d_t), unit)
    W = _rows(d0, names, unit)
    U = _rows(d90, names, unit) - math.cos(math.pi / 2) * W
    if not len(W):
        raise RuntimeError(f"vehicle {layout!r} has no anti-yaw element (none carries the "
                           "law passed to its description)")
    if not np.allclose(_rows(d_t, names, unit), math.sin(test_a) * U + math.cos(test_a) * W,
                       rtol=1e-14, atol=1e-14 * max(np.abs(W).max(), np.abs(U).max())):
        raise RuntimeError("the anti-yaw rows of the layout are not sin(a) U + cos(a) W")
    ne, nq = U.shape
    n0 = base.A.shape[0]
    n = n0 + ne
    if n0 != 2 * nq:
        raise RuntimeError("the vehicle without dampers has states other than q, q_dot")
    A0 = np.zeros((n, n))
    A0[:n0, :n0] = base.A
    B = np.zeros((n, base.B.shape[1]))
    B[:n0] = base.B
    npt = len(base_desc.points)
    Ca0 = np.zeros((npt, n))
    Ca0[:, :n0] = base.C[:npt]
    minv = np.array([1.0 / co.mass for co in base_desc.coordinates])
    P = np.zeros((npt, nq))
    for i, pt in enumerate(base_desc.points):
        for key, v in pt.row.items():
            P[i, names.index(key)] = v
    dnames = tuple(e.name for e in d0.elements if e.law is unit)
    t = PlantFamily(_ro(A0), _ro(B), _ro(Ca0), _ro(base.D[:npt]), _ro(U), _ro(W),
                     _ro(minv), _ro(P), tuple(pt.name for pt in base_desc.points),
                     tuple(base_desc.wheelsets), _ro(base_desc.wheelset_distances), layout,
                     dampers=dnames, coordinates=tuple(names))
    _self_check(t)
    return t


def _self_check(t: PlantFamily) -> None:
    k, c, a = SELF_CHECK
    ref = t.layout.matrices(Maxwell(k, c), a)
    A, Ca = t.matrices([k], [c], [a])
    if t.transform is not None:
        T = t.transform
        A, Ca = T @ A[0] @ T.T, Ca[0] @ T.T
        Bx = T @ t.B
    else:
        A, Ca, Bx = A[0], Ca[0], t.B
    npt = len(t.points)
    for got, want, what in ((A, ref.A, "A"), (Ca, ref.C[:npt], "Ca"), (Bx, ref.B, "B"),
                            (t.Da, ref.D[:npt], "Da")):
        if got.shape != want.shape or not np.abs(got - want).max() <= 1e-12 * max(
                np.abs(want).max(), 1e-300):
            raise RuntimeError(f"the batch template of {t.layout!r} differs from its assembly "
                               f"in {what} (a layout the template does not describe)")


MIRROR_PAIRS = (("zb1", "zb2"), ("thb1", "thb2"))
"""Coordinates of the reference layout that exchange under the front-rear mirror."""

MIRROR_DAMPERS = (("ayd_front_outer", "ayd_rear_outer"), ("ayd_front_inner", "ayd_rear_inner"))
"""Anti-yaw dampers of the reference layout that exchange under the front-rear mirror."""

_ZERO = 1e-14
"""Entries below this fraction of a matrix's largest are structural zeros of the mirror
transform (rounding of ``(a - b)/sqrt 2`` with ``a = b``)."""


def _pair_transform(names, pairs):
    """Orthogonal ``T`` (x = T y): each pair ``(a, b)`` -> ``(a + b, a - b) / sqrt 2``."""
    T = np.eye(len(names))
    h = math.sqrt(0.5)
    for a, b in pairs:
        if a in names and b in names:
            i, j = names.index(a), names.index(b)
            T[[i, j, i, j], [i, i, j, j]] = [h, h, h, -h]
    return T


def _clean(x, scale):
    x = np.array(x)
    x[np.abs(x) <= _ZERO * scale] = 0.0
    return x


def reduced_batch(vehicle=None) -> PlantFamily:
    """The template in mirror coordinates, split into independent blocks (the fast path).

    The front-rear mirror symmetry of the paper's layout (equal bogies, mirrored
    dampers) makes ``A`` block diagonal in the sums and differences of mirrored
    coordinates (:data:`MIRROR_PAIRS`, :data:`MIRROR_DAMPERS`); the bogie pitch states
    do not reach the carbody points at all (the primary springs sit at ``+-ab``). Each
    block is eigendecomposed on its own: two blocks of 8 and 6 states instead of one of
    18, about 8x less work per configuration. The split is found from the matrices
    (their zero pattern), not assumed: an asymmetric vehicle gives one block. A layout
    given by a callable (:class:`DescribedLayout`) is not transformed, only split.

    Parameters
    ----------
    vehicle : None, VehicleParameters, Vehicle or callable
        As :func:`maxwell_batch`.

    Returns
    -------
    PlantFamily
        With :attr:`~PlantFamily.transform` and :attr:`~PlantFamily.blocks` set.
    """
    layout = as_layout(vehicle)  # the layout owns its templates
    return owned(layout, TEMPLATES, "reduced", lambda: _reduced_batch(layout))


def _reduced_batch(layout) -> PlantFamily:
    t = maxwell_batch(layout)
    nq = t.nq
    names = list(t.coordinates)
    dnames = list(t.dampers)
    pairs = MIRROR_PAIRS if layout.mirror else ()
    Tq = _pair_transform(names, pairs)
    if any(t.minv[names.index(a)] != t.minv[names.index(b)] for a, b in pairs
           if a in names and b in names):
        Tq = np.eye(nq)  # mirrored masses differ: the transform would not commute
    Te = _pair_transform(dnames, MIRROR_DAMPERS if layout.mirror else ())
    Tm = np.zeros((t.n, t.n))
    Tm[:nq, :nq] = Tq
    Tm[nq:2 * nq, nq:2 * nq] = Tq
    Tm[2 * nq:, 2 * nq:] = Te
    sA = np.abs(t.A0).max()
    A0 = _clean(Tm.T @ t.A0 @ Tm, sA)
    B = _clean(Tm.T @ t.B, np.abs(t.B).max())
    U = _clean(Te.T @ t.U @ Tq, np.abs(t.U).max())
    W = _clean(Te.T @ t.W @ Tq, np.abs(t.W).max())
    P = _clean(t.P @ Tq, np.abs(t.P).max())
    Ca0 = _clean(t.Ca0 @ Tm, np.abs(t.Ca0).max())
    pair_avg = np.abs(Te) / np.abs(Te).sum(axis=0, keepdims=True)  # a pair shares its scale
    y = PlantFamily(_ro(A0), _ro(B), _ro(Ca0), t.Da, _ro(U), _ro(W), t.minv, _ro(P),
                     t.points, t.wheelsets, t.distances, t.layout, _ro(Tm), (),
                     t.U, t.W, _ro(pair_avg), t.dampers, t.coordinates)
    # zero pattern of A over a few configurations (any k, c, alpha: the same pattern)
    rng = np.random.default_rng(0)
    A, Ca = y.matrices(10 ** rng.uniform(6, 8, 3), 10 ** rng.uniform(4, 6, 3),
                       rng.uniform(0.1, 1.4, 3))
    pat = np.any(np.abs(A) > _ZERO * np.abs(A).max(axis=(1, 2), keepdims=True), axis=0)
    seen = np.any(np.abs(Ca) > _ZERO * np.abs(Ca).max(), axis=(0, 1))
    # the states that reach the outputs, then the connected parts among them
    while True:
        more = seen | pat[seen].any(axis=0)
        if (more == seen).all():
            break
        seen = more
    changed = np.abs(A - A0) > 0
    touched = changed.any(axis=(0, 1)) | changed.any(axis=(0, 2))  # rows, columns
    dropped = ~seen
    if (touched & dropped).any() or (dropped.any() and not np.all(np.linalg.eigvals(
            A0[np.ix_(dropped, dropped)]).real < 0)):
        seen[:] = True  # keep everything (no dropped state may depend on the damper)
    link = pat | pat.T
    left = list(np.flatnonzero(seen))
    blocks = []
    while left:
        comp = {left[0]}
        front = [left[0]]
        while front:
            i = front.pop()
            for j in np.flatnonzero(link[i] & seen):
                if j not in comp:
                    comp.add(int(j))
                    front.append(int(j))
        blocks.append(np.array(sorted(comp)))
        left = [i for i in left if i not in comp]
    for b in blocks:
        b.flags.writeable = False
    out = dataclasses.replace(y, blocks=tuple(blocks))
    _self_check(out)
    return out


def plant_family(vehicle=None) -> PlantFamily:
    """The plant family of a vehicle with Maxwell anti-yaw dampers (the fast form).

    Parameters
    ----------
    vehicle : None, VehicleParameters, Vehicle or callable
        As :func:`as_layout`: the vehicle whose anti-yaw dampers are replaced by each
        configuration's Maxwell law.

    Returns
    -------
    PlantFamily
        :func:`reduced_batch` of the vehicle: in mirror coordinates, split into independent
        blocks; :meth:`PlantFamily.at` gives stacks of its plants.
    """
    return reduced_batch(as_layout(vehicle))


def __getattr__(name: str):
    if name == "MaxwellBatch":  # the former name of the family
        import warnings

        warnings.warn("ayd_ss.comfort.template.MaxwellBatch is deprecated: use PlantFamily",
                      DeprecationWarning, stacklevel=2)
        return PlantFamily
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
