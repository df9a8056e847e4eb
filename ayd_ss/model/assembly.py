"""Turn a :class:`~ayd_ss.model.elements.VehicleDescription` into a state-space model.

Two builds of one model:

* :func:`build_interconnect` wires the element subsystems together with
  :func:`control.interconnect` by signal name. It is the readable definition: each
  element is a kinematic block and a constitutive-law block; the forces summed on each
  coordinate drive a rigid-body block.
* :func:`assemble` builds the same ``A, B, C, D`` directly with numpy (about 20x
  faster), for inner loops. A test holds the two equal.

State order (both builds): ``q`` (coordinates), ``q_dot``, then each element's law
states prefixed with the element name. Law states that relax faster than
:data:`~ayd_ss.dampers.reduction.FAST_RATE` are residualised first (both builds; see
:mod:`ayd_ss.dampers.reduction`): they do not appear, and the law acts through its
quasi-static spring and dashpot. A reduction is accepted only if every eigenvalue of the
assembled vehicle is below ``SEPARATION`` times the slowest removed rate, which bounds
the relative error it causes on any eigenvalue ``lambda`` by about ``|lambda| / rate``.
A law state whose coupling to the vehicle is badly balanced (``k G / m`` out, ``G`` in,
ratio above 2^16, i.e. k above about 1e9 N/m for the reference car) is scaled by a power
of two (exact): its value in the vehicle's state vector is then the law's state divided
by that factor. Below that ratio the eigenvector spread it causes costs at most about
eps x 2^16 ~ 1e-11 relative, so the paper's dampers (k <= 1e8 N/m) keep the plain
realisation.
Inputs: ``z_<wheelset>`` then ``zdot_<wheelset>``. Outputs: ``a_<point>`` (vertical
acceleration, m/s^2) then
``w_<point>`` (vertical displacement, m).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from itertools import chain
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .._lazy import control as ct
from ..dampers._base import (
    DamperModel,
    LawMatrices,
    _cached_matrices,
    law_matrices,
    value_keyed,
)
from ..dampers.reduction import FAST_RATE, Residualisation, StiffLawError, residualise
from .elements import VehicleDescription

__all__ = ["StateSpaceMatrices", "assemble", "build_interconnect", "to_statespace", "SEPARATION"]

SEPARATION = 1e-4
"""Largest accepted ``max |lambda_vehicle| / rate`` when law states of that rate (rad/s)
have been residualised (the relative eigenvalue error it causes is about that ratio)."""

_FLOOR = 1e-9
"""Fraction of the vehicle's largest plain stiffness below which an error in a
residualised law's stiffness is negligible."""


@lru_cache(maxsize=512)
def _cached_residualisation(law: DamperModel, floor: float) -> Residualisation:
    return residualise(law_matrices(law), floor=floor)


def _no_fast_states(m: LawMatrices) -> bool:
    """No state of the law reaches :data:`~ayd_ss.dampers.reduction.FAST_RATE` (a cheap
    sufficient test: every Gershgorin disc of ``A`` lies inside that radius)."""
    n = m.nstates
    if n == 0:
        return True
    if n == 1:  # the disc of a 1x1 matrix, without numpy's reductions
        return abs(float(m.A[0, 0])) < FAST_RATE
    return float(np.abs(m.A).sum(axis=1).max()) < FAST_RATE


def _vehicle_law(law, m: LawMatrices, what: str, floor: float) -> tuple[LawMatrices, float]:
    """The law as it enters the vehicle (``m``: its validated matrices), fast states
    residualised, and the slowest removed rate (``inf`` when none was removed)."""
    if _no_fast_states(m):  # the common case, decided without the cache or a copy
        return m, math.inf
    red = None
    if isinstance(law, DamperModel) and value_keyed(law):
        try:
            red = _cached_residualisation(law, floor)
        except TypeError:  # unhashable user model
            pass
        except StiffLawError:
            pass  # redo it below so that the error names ``what``
    if red is None:
        red = residualise(m, floor=floor, what=what)
    return red.law, red.slowest_removed_rate


@dataclass(frozen=True, eq=False)
class StateSpaceMatrices:
    """Plain matrices and signal names of an assembled model."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: list[str]
    outputs: list[str]
    states: list[str]


class _Frame(NamedTuple):
    """What assembly needs from a description's coordinates, wheelsets and points."""

    cidx: Mapping[str, int]
    widx: Mapping[str, int]
    minv: np.ndarray  # (n, 1): 1 / mass
    body: np.ndarray  # (n, 2n): -[diag(stiffness), diag(damping)], the coordinates' own
    P: np.ndarray  # (npoints, n): displacement rows of the output points
    states: tuple[str, ...]  # q, q_dot
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    minv_list: tuple[float, ...]  # 1 / mass, as floats
    kmax: float  # max(1, |own stiffness|): the scale of a negligible stiffness
    rows_key: tuple  # what an element's dense rows depend on: names and masses, by value


@lru_cache(maxsize=64)
def _frame(coordinates, wheelsets, points) -> _Frame:
    """Cached per coordinates, wheelsets and points (immutable: frozen, with read-only
    point rows), which the descriptions of a sweep share."""
    names = [c.name for c in coordinates]
    n = len(names)
    cidx = {c: i for i, c in enumerate(names)}
    mkc = np.array([(c.mass, c.stiffness, c.damping) for c in coordinates], dtype=float)
    body = np.zeros((n, 2 * n))
    body[:, :n] = -np.diag(mkc[:, 1])
    body[:, n:] = -np.diag(mkc[:, 2])
    P = np.zeros((len(points), n))
    for i, p in enumerate(points):
        for k, v in p.row.items():
            P[i, cidx[k]] = v
    minv = 1.0 / mkc[:, :1]
    for a in (minv, body, P):
        a.flags.writeable = False
    return _Frame(
        MappingProxyType(cidx), MappingProxyType({w: i for i, w in enumerate(wheelsets)}),
        minv, body, P, tuple(names) + tuple(f"{c}_dot" for c in names),
        tuple(f"z_{w}" for w in wheelsets) + tuple(f"zdot_{w}" for w in wheelsets),
        tuple(f"a_{p.name}" for p in points) + tuple(f"w_{p.name}" for p in points),
        tuple(minv[:, 0].tolist()), max([abs(c.stiffness) for c in coordinates] + [1.0]),
        (tuple(names), tuple(wheelsets), tuple(minv[:, 0].tolist())))


def _frame_of(desc: VehicleDescription) -> _Frame:
    # tuple(): a description given lists still hashes (tuple() of a tuple is a no-op)
    return _frame(tuple(desc.coordinates), tuple(desc.wheelsets), tuple(desc.points))


def _element_row(e, fr: _Frame) -> tuple:
    """``(g, ev, sum |G|, sum |G| / m)``: an element's dense kinematic rows over the frame's
    coordinates and wheelsets, and the row sums that decide its law's scaling.

    Kept on an element whose rows are read-only mappings (the layout's primary and
    secondary elements, which every vehicle of a sweep shares), with the frame's
    :attr:`~_Frame.rows_key` they were made for (compared by value: an equal frame built
    anew, e.g. after :func:`~ayd_ss.clear_caches`, finds them); a plain dict may change,
    so it is read every time.
    """
    hit = e.__dict__.get("_dense_rows")
    if hit is not None and (hit[0] is fr.rows_key or hit[0] == fr.rows_key):
        return hit[1]
    cidx, widx, minv = fr.cidx, fr.widx, fr.minv_list
    g = [0.0] * len(cidx)
    gsum = gm = 0.0
    for k, v in e.G.items():
        i = cidx[k]
        g[i] = v
        gsum += abs(v)
        gm += abs(v) * minv[i]
    ev = [0.0] * len(widx)
    for k, v in e.E.items():
        ev[widx[k]] = v
    row = (g, ev, gsum, gm)
    if type(e.G) is MappingProxyType and type(e.E) is MappingProxyType:
        row = (tuple(g), tuple(ev), gsum, gm)  # shared by every caller: immutable
        object.__setattr__(e, "_dense_rows", (fr.rows_key, row))  # frozen: a cache slot
    return row


def _law_matrices_of(e) -> LawMatrices:
    """:func:`~ayd_ss.dampers._base.law_matrices` of an element's law, its name formatted
    into the message only when there is one (a hashable library law is a cache hit)."""
    law = e.law
    if isinstance(law, DamperModel) and value_keyed(law):
        try:
            return _cached_matrices(law)
        except (TypeError, ValueError):
            pass  # unhashable, or refused: law_matrices says why, naming the element
    return law_matrices(law, what=f"law of element {e.name!r}")


class _Head(NamedTuple):
    """A description's leading run of constant elements as assembly reads them (see
    :func:`_head`), read-only."""

    rows_key: tuple  # the frame's rows_key it was made for
    rows: tuple  # (e, g, ev, law) of each, as _rows gives them (holding each element, so
    # that a later description's elements are compared with them by identity safely)
    scale: float  # max |D| of their laws (all without states)
    X: np.ndarray  # their stacked rows [G, Ev, dd, dr] (see _stack)


def _constant(e) -> bool:
    """An element whose rows and law cannot change and whose law has no state: immutable
    rows, a value-keyed library law without states (False for a law that is refused:
    :func:`_rows` says why)."""
    law = e.law
    if not (type(e.G) is MappingProxyType and type(e.E) is MappingProxyType
            and isinstance(law, DamperModel) and value_keyed(law)):
        return False
    try:
        return _cached_matrices(law).nstates == 0
    except (TypeError, ValueError):
        return False


def _head(elements, fr: _Frame) -> _Head | None:
    """The leading run of constant elements (:func:`_constant`: the layout's primary and
    secondary suspension, which every vehicle built on the layout shares), with the rows
    :func:`_rows` gives them and their stacked rows, kept on the run's first element.

    The values are those that :func:`_rows` and :func:`_stack` make for these elements:
    a description assembles to the same bits with or without it.
    """
    if not elements:
        return None
    e0 = elements[0]
    hit = e0.__dict__.get("_assembly_head")
    key = fr.rows_key
    if hit is not None and (hit.rows_key is key or hit.rows_key == key) \
            and len(hit.rows) <= len(elements) \
            and all(r[0] is e for r, e in zip(hit.rows, elements)) \
            and (len(hit.rows) == len(elements)
                 or not _constant(elements[len(hit.rows)])):  # the whole run
        return hit
    run = []
    for e in elements:
        if not _constant(e):
            break
        run.append(e)
    if not run:
        return None
    rows, scale = [], 0.0
    for e in run:
        m = _cached_matrices(e.law)
        scale = max(scale, abs(float(m.D[0, 0])))
        g, ev, _, _ = _element_row(e, fr)
        rows.append((e, g, ev, m))
    X = _stack(rows, len(fr.cidx), len(fr.widx))
    X.flags.writeable = False
    head = _Head(key, tuple(rows), scale, X)
    object.__setattr__(e0, "_assembly_head", head)  # frozen: a cache slot
    return head


def _stack(rows, n: int, nw: int) -> np.ndarray:
    """Elements' rows stacked: ``X = [G, Ev, dd, dr]`` (nel, n + nw + 2), with ``dd, dr``
    each law's feed-through."""
    dls: dict[int, tuple] = {}
    for _, _, _, law in rows:  # mirrored elements share a law: one conversion each
        if id(law) not in dls:
            dls[id(law)] = tuple(law.D[0].tolist())
    return np.fromiter(chain.from_iterable((*g, *ev, *dls[id(law)]) for _, g, ev, law in rows),
                       float, len(rows) * (n + nw + 2)).reshape(len(rows), n + nw + 2)


def _rows(desc: VehicleDescription, frame: _Frame | None = None):
    """Kinematic rows and law matrices per element, in description order, and the slowest
    residualised law rate (``inf`` when none)."""
    out, rate, _ = _rows_and_head(desc, frame or _frame_of(desc))
    return out, rate


def _rows_and_head(desc: VehicleDescription, fr: _Frame):
    """:func:`_rows` and the description's :func:`_head` (None if it has none)."""
    elements = desc.elements
    head = _head(elements, fr)
    if head is not None:  # its elements' rows are made
        elements = elements[len(head.rows):]
    # elements often share one law object: validate it once
    mats: dict[int, LawMatrices] = {}
    for e in elements:
        if id(e.law) not in mats:
            mats[id(e.law)] = _law_matrices_of(e)
    # a stiffness negligible for this vehicle: relative to its plain springs
    scale = fr.kmax if head is None else max(fr.kmax, head.scale)
    for m in mats.values():
        if not m.nstates:
            scale = max(scale, abs(float(m.D[0, 0])))
    floor = _FLOOR * scale
    laws: dict[int, tuple] = {}  # per law: (its matrices in the vehicle, coupling or None)
    key = fr.rows_key
    scaled: dict[tuple, LawMatrices] = {}
    rate = math.inf
    out = [] if head is None else list(head.rows)
    for e in elements:
        hit = e.__dict__.get("_dense_rows")
        g, ev, gsum, gm = (hit[1] if hit is not None and (hit[0] is key or hit[0] == key)
                           else _element_row(e, fr))
        entry = laws.get(id(e.law))
        if entry is None:
            law = mats[id(e.law)]
            if not _no_fast_states(law):  # else the law enters as it is
                law, r = _vehicle_law(e.law, law, f"law of element {e.name!r}", floor)
                rate = min(rate, r)
            # per law state, its B rows and C entries as floats, once
            entry = laws[id(e.law)] = (law, _coupling(law) if law.nstates else None)
        law, bc = entry
        if bc is not None:
            sc = _scales_of(bc, gsum, gm)
            if sc is not None:  # mirrored dampers share one scaled copy of their law
                law = scaled.get((id(law), sc)) or scaled.setdefault(
                    (id(law), sc), _scaled(law, sc))
        out.append((e, g, ev, law))  # rows as sequences: stacked by the callers in one call
    return out, rate, head


def _balanced(law: LawMatrices, g: list[float], minv: list[float]) -> LawMatrices:
    """The law with its states scaled by powers of two (exact) when the vehicle's coupling
    into them and out of them differ by more than ``_IMBALANCE``.

    A stiff law (``k`` of 1e12 ... 1e18 N/m) drives the accelerations with ``k G / m`` but
    is driven with ``G``; unscaled, the eigenvectors of the assembled matrix span that
    ratio and the comfort variances built on them lose up to 1e-2 relative accuracy
    (measured at k = 1e18 N/m, k/c = 1e9 1/s), balanced they keep 1e-7.
    """
    sc = _scales(law, g, minv)
    return law if sc is None else _scaled(law, sc)


def _scales(law: LawMatrices, g: list[float], minv: list[float]) -> tuple | None:
    """The powers of two of :func:`_balanced`, or None when no state needs one."""
    gsum = 0.0
    gm = 0.0
    for x, mi in zip(g, minv):
        gsum += abs(x)
        gm += abs(x) * mi
    return _scales_of(_coupling(law), gsum, gm)


def _coupling(law: LawMatrices) -> tuple:
    """Per law state: (|B_delta| + |B_delta_dot|, |C|)."""
    return tuple((abs(b0) + abs(b1), abs(c))
                 for (b0, b1), c in zip(law.B.tolist(), law.C[0].tolist()))


def _scales_of(coupling: tuple, gsum: float, gm: float) -> tuple | None:
    """:func:`_scales` from a law's :func:`_coupling` and its element's row sums
    (``sum |G|`` and ``sum |G| / m``)."""
    sc = None
    for i, (b, c) in enumerate(coupling):
        into, outof = b * gsum, c * gm  # from q, q_dot; to q_ddot
        ratio = outof / into if into > 0 and outof > 0 else 1.0
        if not 1.0 / _IMBALANCE < ratio < _IMBALANCE:
            x = 2.0 ** round(-0.5 * math.log2(ratio))  # x = S x_scaled: C S, S^-1 B meet
            if x != 1.0:
                if sc is None:
                    sc = [1.0] * len(coupling)
                sc[i] = x
    return None if sc is None else tuple(sc)


def _scaled(law: LawMatrices, sc: tuple) -> LawMatrices:
    sv = np.array(sc)
    out = (law.A * sv[None, :] / sv[:, None], law.B / sv[:, None], law.C * sv[None, :])
    for a in out:
        a.flags.writeable = False
    return LawMatrices(*out, law.D, law.state_labels)  # scaled by powers of two: still valid


_IMBALANCE = 2.0**16
"""Coupling ratio above which a law's states are rescaled (see :func:`_balanced`)."""


def _check_separation(A: np.ndarray, rate: float) -> None:
    """Refuse a residualisation that the vehicle's own time scales do not justify."""
    fastest = float(np.max(np.abs(np.linalg.eigvals(A)))) if A.size else 0.0
    if not fastest <= SEPARATION * rate:
        raise StiffLawError(
            f"a damper state relaxing at {rate:.3g} rad/s was residualised, but the vehicle "
            f"has an eigenvalue of modulus {fastest:.3g} rad/s: the time scales are not "
            f"separated (ratio {fastest / rate:.2g} > {SEPARATION:g}), no reliable result")


def _state_names(desc: VehicleDescription, rows, frame: _Frame | None = None) -> list[str]:
    states = list((frame or _frame_of(desc)).states)
    for e, _, _, law in rows:
        if law.state_labels:
            states += [f"{e.name}_{s}" for s in law.state_labels]
    return states


def assemble(desc: VehicleDescription) -> StateSpaceMatrices:
    """Assemble the vehicle's matrices with numpy (the fast path).

    ``M q'' + C_b q' + K_b q = -sum_e G_e^T F_e`` with, per element,
    ``F = C_e x_e + D_d delta + D_r delta_dot`` and
    ``x_e' = A_e x_e + B_d delta + B_r delta_dot``, ``delta = G q - E z``.

    Parameters
    ----------
    desc : VehicleDescription

    Returns
    -------
    StateSpaceMatrices
    """
    fr = _frame_of(desc)
    rows, rate, head = _rows_and_head(desc, fr)
    n = len(fr.cidx)
    nw = len(fr.widx)
    nel = len(rows)
    laws = [law for _, _, _, law in rows]
    ne = [law.A.shape[0] for law in laws]
    nl = sum(ne)
    nx = 2 * n + nl
    # Stack the elements in one array: kinematic rows G (nel, n), wheelset rows Ev (nel, nw)
    # and the feed-through dd, dr of each law (the leading constant elements' are kept).
    if head is None:
        X = _stack(rows, n, nw)
    elif len(head.rows) == nel:
        X = head.X
    else:
        X = np.concatenate([head.X, _stack(rows[len(head.rows):], n, nw)])
    G, Ev = X[:, :n], X[:, n:n + nw]

    A = np.zeros((nx, nx))
    B = np.zeros((nx, 2 * nw))
    A.reshape(-1)[n:n * (nx + 1):nx + 1] = 1.0  # q' = q_dot: A[i, n + i]
    # Generalised forces before scaling by M^-1, F = [Fq, Fv, Fx] x + Bz [z; zd]: each
    # element adds -G^T F_e with F_e = C_e x_e + dd delta + dr delta_dot, delta = G q - E z,
    # so one product G^T [dd G, dr G, dd E, dr E] gives the stiffness, damping and input terms.
    dd, dr = X[:, n + nw:n + nw + 1], X[:, n + nw + 1:]
    # (ndarray.dot: the same BLAS product as @ without the gufunc machinery)
    GF = G.T.dot(np.concatenate([dd * G, dr * G, dd * Ev, dr * Ev], axis=1))
    F = np.empty((n, nx))
    F[:, :2 * n] = fr.body - GF[:, :2 * n]
    Bz = GF[:, 2 * n:]
    if nl:
        own = np.repeat(np.arange(nel), ne)  # element of each law state
        dyn = [law for law in laws if law.A.shape[0]]
        bl = np.concatenate([law.B for law in dyn])  # (nl, 2)
        cl = np.concatenate([law.C[0] for law in dyn])  # (nl,)
        o0 = 2 * n
        for law in dyn:  # block diagonal of the laws
            k = law.A.shape[0]
            if k == 1:
                A[o0, o0] = law.A[0, 0]
            else:
                A[o0:o0 + k, o0:o0 + k] = law.A
            o0 += k
        Xs = X[own]
        Gs, Es = Xs[:, :n], Xs[:, n:n + nw]
        sl = slice(2 * n, nx)
        # [B_delta, B_delta_dot] times G into (q, q_dot), times -E into (z, z_dot)
        A[sl, :2 * n] = (bl[:, :, None] * Gs[:, None, :]).reshape(nl, 2 * n)
        B[sl] = (bl[:, :, None] * -Es[:, None, :]).reshape(nl, 2 * nw)
        F[:, 2 * n:] = -(Gs * cl[:, None]).T
    acc_rows = slice(n, 2 * n)
    A[acc_rows] = fr.minv * F
    B[acc_rows] = fr.minv * Bz

    P = fr.P
    npnt = P.shape[0]
    C = np.zeros((2 * npnt, nx))
    D = np.zeros((2 * npnt, 2 * nw))
    C[:npnt] = P.dot(A[acc_rows])
    D[:npnt] = P.dot(B[acc_rows])
    C[npnt:, :n] = P
    if rate < math.inf:
        _check_separation(A, rate)
    return StateSpaceMatrices(A, B, C, D, list(fr.inputs), list(fr.outputs),
                              _state_names(desc, rows, fr))


def _point_rows(desc: VehicleDescription) -> np.ndarray:
    return np.array(_frame_of(desc).P)


def to_statespace(m: StateSpaceMatrices, name: str = "vehicle") -> ct.StateSpace:
    """Wrap assembled matrices in a named :class:`control.StateSpace`."""
    return ct.ss(m.A, m.B, m.C, m.D, inputs=m.inputs, outputs=m.outputs, states=m.states,
                 name=name)


def build_interconnect(desc: VehicleDescription, name: str = "vehicle") -> ct.InterconnectedSystem:
    """Build the vehicle with :func:`control.interconnect` over element subsystems.

    Subsystems, joined by signal name:

    * ``body``: inputs ``Q_<coord>`` (generalised forces), states ``q, q_dot``, outputs
      ``<coord>``, ``<coord>_dot``, ``<coord>_ddot``;
    * per element ``<e>_kinematics`` (static): ``q, q_dot, z, zdot, <e>_F`` to
      ``<e>_delta, <e>_delta_dot`` and its ``Q_<coord>`` contributions ``-G^T F``
      (outputs that share a name are summed by ``interconnect``);
    * per element ``<e>``: the constitutive law, ``<e>_delta, <e>_delta_dot -> <e>_F``;
    * ``points`` (static): ``q, q_ddot`` to ``a_<point>``, ``w_<point>``.

    Returns
    -------
    control.LinearICSystem
        With the same signal names, state order and matrices as :func:`assemble`.
    """
    rows, _ = _rows(desc)
    names = desc.coordinate_names
    n = len(names)
    nw = len(desc.wheelsets)
    zin = desc.input_names
    qd = [f"{c}_dot" for c in names]
    qdd = [f"{c}_ddot" for c in names]
    minv = np.diag([1.0 / c.mass for c in desc.coordinates])
    K = np.diag([c.stiffness for c in desc.coordinates]).astype(float)
    Cd = np.diag([c.damping for c in desc.coordinates]).astype(float)
    body = ct.ss(
        np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ K, -minv @ Cd]]),
        np.vstack([np.zeros((n, n)), minv]),
        np.vstack([np.hstack([np.eye(n), np.zeros((n, n))]),
                   np.hstack([np.zeros((n, n)), np.eye(n)]),
                   np.hstack([-minv @ K, -minv @ Cd])]),
        np.vstack([np.zeros((2 * n, n)), minv]),
        inputs=[f"Q_{c}" for c in names], outputs=names + qd + qdd,
        states=names + qd, name="body")
    syslist: list[ct.InputOutputSystem] = [body]
    kin_blocks = []
    for e, g, ev, law in rows:
        # Kinematics: [delta; delta_dot; Q] = Dk [q; qd; z; zd; F]
        Dk = np.zeros((2 + n, 2 * n + 2 * nw + 1))
        Dk[0, :n] = g
        Dk[0, 2 * n:2 * n + nw] = -np.asarray(ev, dtype=float)
        Dk[1, n:2 * n] = g
        Dk[1, 2 * n + nw:2 * n + 2 * nw] = -np.asarray(ev, dtype=float)
        Dk[2:, -1] = -np.asarray(g, dtype=float)
        kin_blocks.append(ct.ss(
            np.zeros((0, 0)), np.zeros((0, Dk.shape[1])), np.zeros((Dk.shape[0], 0)), Dk,
            inputs=names + qd + zin + [f"{e.name}_F"],
            outputs=[f"{e.name}_delta", f"{e.name}_delta_dot"] + [f"Q_{c}" for c in names],
            name=f"{e.name}_kinematics"))
        syslist.append(ct.ss(
            law.A, law.B, law.C, law.D,
            inputs=[f"{e.name}_delta", f"{e.name}_delta_dot"], outputs=[f"{e.name}_F"],
            states=[f"{e.name}_{s}" for s in law.state_labels], name=e.name))
    P = _point_rows(desc)
    npnt = P.shape[0]
    Dp = np.block([[np.zeros((npnt, n)), P], [P, np.zeros((npnt, n))]])
    points = ct.ss(np.zeros((0, 0)), np.zeros((0, 2 * n)), np.zeros((2 * npnt, 0)), Dp,
                   inputs=names + qdd, outputs=desc.output_names, name="points")
    # Body first, then laws in element order: the state order of assemble().
    syslist = syslist + kin_blocks + [points]
    return ct.interconnect(
        syslist, inplist=zin, outlist=desc.output_names,
        inputs=zin, outputs=desc.output_names,
        states=_state_names(desc, rows), name=name)
