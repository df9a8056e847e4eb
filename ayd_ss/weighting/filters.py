"""EN 12299 frequency weighting ``Wab = Wa * Wb`` for vertical comfort
(docs/model.md#model-filters).

With ``w_i = 2 pi f_i``::

    Wa(s) = s^2 / (s^2 + w1/Q1 s + w1^2) * w2^2 / (s^2 + w2/Q1 s + w2^2)
    Wb(s) = g (s + w3) / (s^2 + w4/Q4 s + w4^2) * (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2)

``Wa`` is the band limitation (0.4-100 Hz), ``Wb`` the acceleration-velocity transition
and the upward step. In the EN 12299 convention ``g = 2 pi K f4^2 f6^2 / (f3 f5^2)``, so that
``Wb(0) = K``. ISO 8041 (and ISO 2631-4) write the upward step normalised to 1 at high
frequency, so their ``Wb(0) = K (f5/f6)^2``; with EN's ``K = 0.4`` and ISO's ``K = 1.024``
both give ``Wb(0) = 0.4`` and a pass-band level near 1 (:attr:`WbConstants.k_reference`).

Every weighting is realised as a cascade of second-order sections, each in a scaled form
``x1' = w0 x2``, ``x2' = -w0 x1 - (w0/Q) x2 + w0 u`` whose states are of the size of the
input, never as one 8th-order companion form (whose Lyapunov variances came out 5-8 %
wrong, docs/model.md#model-filters). Each section is normalised to unit gain at DC (low-pass,
Wb) or at
high frequency (high-pass); the constant gain ``K`` is applied last.

:data:`WEIGHTINGS` holds every registered weighting by name: the ``Wa Wb`` parameter sets
(:class:`WbConstants`: ``"en12299"``, ``"iso8041"``, ``"iso2631"`` = ISO 2631-1 ``Wk``) and any
other rational weighting given as first/second-order sections (:class:`RationalWeighting`:
``"sperling"`` = Sperling's ride-comfort weighting ``B_s``, :mod:`ayd_ss.weighting.sperling`).
:func:`wab_matrices`, :func:`wab` and :func:`weighting_response` accept every name, so
``ComfortModel(vehicle, weighting="sperling")`` works with all three methods.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._lazy import control as ct
from .._validation import one_of, positive

__all__ = [
    "WaConstants",
    "WbConstants",
    "EN12299_WA",
    "EN12299_WB",
    "ISO8041_WB",
    "ISO2631_WK",
    "RationalWeighting",
    "SPERLING_BS",
    "WEIGHTINGS",
    "wa",
    "wb",
    "wab",
    "wa_matrices",
    "wb_matrices",
    "wab_matrices",
    "weighting_response",
]

Matrices = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True)
class WaConstants:
    """Band-limiting weighting ``Wa`` (EN 12299:2009, Annex A, band limitation ``Ha``).

    Parameters
    ----------
    f1 : float
        High-pass corner (Hz), 0.4.
    f2 : float
        Low-pass corner (Hz), 100; above ``f1``.
    Q1 : float
        Quality factor of both corners: 0.71 in EN 12299 (:data:`EN12299_WA`); ISO 8041-1
        specifies exactly ``1/sqrt(2)`` = 0.7071 (a Butterworth pair, :data:`ISO_WA`), of
        which 0.71 is the rounding (0.44 % apart in ``|Wa|`` at 0.16-1 Hz and 40-250 Hz).
    """

    f1: float = 0.4
    f2: float = 100.0
    Q1: float = 0.71

    def __post_init__(self) -> None:
        for name in ("f1", "f2", "Q1"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        if not self.f1 < self.f2:
            raise ValueError(
                f"f2={self.f2:g} Hz is not allowed: expected a value above f1={self.f1:g} Hz"
            )


@dataclass(frozen=True)
class WbConstants:
    """Vertical weighting ``Wb`` (EN 12299:2009, Annex A, ``Hb``; ISO 8041 Table of weightings).

    Parameters
    ----------
    f3, f4, Q4 : float
        Acceleration-velocity transition ``(s + w3) / (s^2 + w4/Q4 s + w4^2)``: 16 Hz, 16 Hz,
        0.63 (EN 12299).
    f5, Q5, f6, Q6 : float
        Upward step ``(s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2)``: 2.5 Hz, 0.8, 4 Hz, 0.8
        (EN 12299; the paper omits ``Q5``).
    K : float
        Gain, 0.4 (EN 12299).
    k_reference : {"dc", "step_hf"}
        Where ``K`` is defined: ``"dc"`` (EN 12299, ``Wb(0) = K``) or ``"step_hf"`` (ISO 8041,
        upward step normalised to 1 at high frequency, ``Wb(0) = K (f5/f6)^2``).
    name : str
        Label.
    band : WaConstants
        The band limitation ``Wa`` used with this set: EN 12299's (``Q1 = 0.71``) by default,
        ISO 8041's exact ``Q1 = 1/sqrt(2)`` for the ISO-named sets.
    """

    f3: float = 16.0
    f4: float = 16.0
    Q4: float = 0.63
    f5: float = 2.5
    Q5: float = 0.8
    f6: float = 4.0
    Q6: float = 0.8
    K: float = 0.4
    k_reference: str = "dc"
    name: str = "EN 12299"
    band: WaConstants = WaConstants()

    def __post_init__(self) -> None:
        for name in ("f3", "f4", "Q4", "f5", "Q5", "f6", "Q6", "K"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        one_of("k_reference", self.k_reference, ("dc", "step_hf"))
        if not isinstance(self.band, WaConstants):
            raise ValueError(f"band={self.band!r} is not allowed: expected a WaConstants")

    @property
    def dc_gain(self) -> float:
        """``Wb(0)``."""
        return self.K if self.k_reference == "dc" else self.K * (self.f5 / self.f6) ** 2


EN12299_WA = WaConstants()
"""EN 12299 band limitation (f1 = 0.4 Hz, f2 = 100 Hz, Q1 = 0.71)."""

ISO_WA = WaConstants(Q1=1 / math.sqrt(2))
"""ISO 8041-1 / ISO 2631 band limitation (f1 = 0.4 Hz, f2 = 100 Hz, Q1 = 1/sqrt(2) exactly)."""

EN12299_WB = WbConstants()
"""EN 12299 ``Wb`` (docs/model.md#model-filters), the default everywhere; ``Wb(0) = K = 0.4``."""

ISO8041_WB = WbConstants(Q4=0.55, Q5=0.9, Q6=0.95, K=1.024, k_reference="step_hf",
                         name="ISO 8041", band=ISO_WA)
"""ISO 8041 / ISO 2631-4 ``Wb``: Q4 = 0.55, Q5 = 0.9, Q6 = 0.95, K = 1.024 with the upward step
normalised at high frequency, so ``Wb(0) = 1.024 (2.5/4)^2 = 0.4`` as in EN 12299, and ISO's
band limitation (``Q1 = 1/sqrt(2)``, :data:`ISO_WA`). A named alternative only."""

ISO2631_WK = WbConstants(
    f3=12.5, f4=12.5, Q4=0.63, f5=2.37, Q5=0.91, f6=3.35, Q6=0.91, K=1.0,
    k_reference="step_hf", name="ISO 2631-1 Wk", band=ISO_WA,
)
"""ISO 2631-1:1997 ``Wk`` (vertical, seated, Annex A, Table A.2): the ``Wb`` structure with
f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91, the upward step
normalised to 1 at high frequency (``K = 1``), band limitation 0.4-100 Hz with ISO's exact
Q1 = 1/sqrt(2) (:data:`ISO_WA`).
``|Wk(1 Hz)| = 0.482`` (ISO 2631-1 Table 3 gives 482 per mille at 1 Hz)."""


@dataclass(frozen=True)
class RationalWeighting:
    """Any rational weighting as a cascade of first- and second-order sections.

    ``H(s) = gain * prod_k num_k(s) / den_k(s)``, each ``den_k`` monic of degree 1 or 2 with
    positive coefficients (a stable section), ``num_k`` of degree ``<= deg den_k``. Each
    section is realised in the scaled form of the module docstring, never as one companion
    form.

    Parameters
    ----------
    sections : tuple of (num, den)
        Polynomial coefficients in ``s`` (rad/s), highest power first, e.g.
        ``((1.0, 0.0), (1.0, 4.5))`` for ``s / (s + 4.5)``.
    gain : float
        Constant applied after the cascade (finite, non-zero).
    name : str
        Label.
    source : str
        Where the formula comes from.

    Examples
    --------
    >>> w = RationalWeighting(sections=(((1.0,), (1.0, 10.0)),), gain=10.0, name="lag")
    >>> round(abs(complex(w.response(0.0))), 12)
    1.0
    """

    sections: tuple
    gain: float = 1.0
    name: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        secs = []
        for k, sec in enumerate(self.sections):
            try:
                num, den = (tuple(float(x) for x in part) for part in sec)
            except (TypeError, ValueError):
                raise ValueError(f"sections[{k}]={sec!r} is not allowed: expected a pair "
                                 "(num, den) of coefficient sequences") from None
            if len(den) not in (2, 3) or den[0] != 1.0 or not all(
                    math.isfinite(x) and x > 0 for x in den[1:]):
                raise ValueError(f"sections[{k}] den={den!r} is not allowed: expected a monic "
                                 "stable polynomial (1, a1) or (1, a1, a0) with a_i > 0")
            if not 1 <= len(num) <= len(den) or not all(math.isfinite(x) for x in num):
                raise ValueError(f"sections[{k}] num={num!r} is not allowed: expected finite "
                                 f"coefficients of degree <= {len(den) - 1}")
            secs.append((num, den))
        if not secs:
            raise ValueError("sections=() is not allowed: expected at least one section")
        object.__setattr__(self, "sections", tuple(secs))
        g = float(self.gain)
        if not math.isfinite(g) or g == 0.0:
            raise ValueError(f"gain={self.gain!r} is not allowed: expected a finite non-zero "
                             "value")
        object.__setattr__(self, "gain", g)

    def section_matrices(self) -> list[Matrices]:
        """``(A, B, C, D)`` of each section, in cascade order."""
        out = []
        for num, den in self.sections:
            if len(den) == 3:
                b2, b1, b0 = (0.0,) * (3 - len(num)) + num
                w0 = math.sqrt(den[2])
                out.append(_biquad(b2, b1, b0, w0, w0 / den[1]))
            else:
                b1, b0 = (0.0,) * (2 - len(num)) + num
                p = den[1]
                # state scaled to the input's size at DC: x' = -p x + p u
                out.append((np.array([[-p]]), np.array([[p]]),
                            np.array([[(b0 - b1 * p) / p]]), np.array([[b1]])))
        return out

    def matrices(self) -> Matrices:
        """``(A, B, C, D)`` of the whole cascade."""
        return _series(self.section_matrices(), self.gain)

    def response(self, f_hz: np.ndarray | float) -> np.ndarray:
        """Complex response at ``f_hz`` (Hz), from the polynomials (not the state space)."""
        s = 2j * math.pi * np.asarray(f_hz, dtype=float)
        h = np.full(s.shape, self.gain, dtype=complex)
        for num, den in self.sections:
            h = h * np.polyval(num, s) / np.polyval(den, s)
        return h


def _sperling_weighting() -> RationalWeighting:
    """Sperling's ``B_s`` from its polynomial in ``p = s / (2 pi)``, factored into sections."""
    from .sperling import BS_DEN, BS_GAIN, BS_NUM

    tp = 2 * math.pi
    # coefficients in s (highest first): c_k p^k = c_k s^k / (2 pi)^k
    num = np.array([c / tp**k for k, c in enumerate(BS_NUM)])[::-1]
    den = np.array([c / tp**k for k, c in enumerate(BS_DEN)])[::-1]
    lead_n, lead_d = num[0], den[0]
    num, den = num / lead_n, den / lead_d
    roots = np.roots(den)
    real = roots[np.abs(roots.imag) < 1e-9 * np.abs(roots)].real
    cplx = roots[roots.imag > 1e-9 * np.abs(roots)]
    if len(real) != 1 or len(cplx) != 1:  # pragma: no cover - fixed constants
        raise RuntimeError("Sperling B_s denominator: expected one real pole and one pair")
    zeros = np.roots(num)  # s = 0 and one real zero
    z = float(zeros[np.argmax(np.abs(zeros))].real)
    pair = (1.0, float(-2 * cplx[0].real), float(abs(cplx[0]) ** 2))
    return RationalWeighting(
        sections=(((1.0, 0.0), (1.0, float(-real[0]))), ((1.0, -z), pair)),
        gain=float(BS_GAIN * lead_n / lead_d), name="Sperling B_s",
        source="Sperling ride-comfort weighting (DB form), see ayd_ss.weighting.sperling",
    )


SPERLING_BS = _sperling_weighting()
"""Sperling's vertical ride-comfort weighting ``B_s`` (:mod:`ayd_ss.weighting.sperling`),
3 states, full band (no ``Wa`` band limitation)."""

Weighting = WbConstants | RationalWeighting

WEIGHTINGS: dict[str, Weighting] = {
    "en12299": EN12299_WB, "iso8041": ISO8041_WB, "iso2631": ISO2631_WK, "sperling": SPERLING_BS,
}
"""Registered weightings by name: ``Wb`` parameter sets (used with the ``Wa`` band limitation)
and other rational weightings (:class:`RationalWeighting`, used alone)."""


def _constants(weighting: object) -> Weighting:
    if isinstance(weighting, (WbConstants, RationalWeighting)):
        return weighting
    return WEIGHTINGS[one_of("weighting", weighting, WEIGHTINGS)]


def _wb_only(weighting: object) -> WbConstants:
    k = _constants(weighting)
    if not isinstance(k, WbConstants):
        names = [n for n, v in WEIGHTINGS.items() if isinstance(v, WbConstants)]
        raise ValueError(f"weighting={weighting!r} is not allowed here: it has no Wa/Wb split; "
                         f"expected one of {', '.join(map(repr, names))}")
    return k


# -- second-order sections ----------------------------------------------------------------------

def _biquad(b2: float, b1: float, b0: float, w0: float, Q: float) -> Matrices:
    """``(b2 s^2 + b1 s + b0) / (s^2 + w0/Q s + w0^2)`` in the scaled form of the docstring."""
    a1, a0 = w0 / Q, w0**2
    r1, r0 = b1 - b2 * a1, b0 - b2 * a0  # strictly proper remainder r1 s + r0
    A = np.array([[0.0, w0], [-w0, -a1]])
    B = np.array([[0.0], [w0]])
    # x1 = w0^2 U / den, x2 = w0 s U / den
    C = np.array([[r0 / w0**2, r1 / w0]])
    D = np.array([[b2]])
    return A, B, C, D


def _series(blocks: list[Matrices], gain: float = 1.0) -> Matrices:
    """SISO cascade ``blocks[0]`` first, then a constant ``gain`` on the output."""
    N = sum(b[0].shape[0] for b in blocks)
    A = np.zeros((N, N))
    B = np.zeros((N, 1))
    c = np.zeros((1, N))
    d = np.ones((1, 1))
    o = 0
    for Ak, Bk, Ck, Dk in blocks:
        s = Ak.shape[0]
        A[o : o + s, :o] = Bk @ c[:, :o]
        A[o : o + s, o : o + s] = Ak
        B[o : o + s] = Bk @ d
        c = Dk @ c
        c[:, o : o + s] = Ck
        d = Dk @ d
        o += s
    return A, B, gain * c, gain * d


def _wa_sections(k: WaConstants) -> list[Matrices]:
    w1, w2 = 2 * math.pi * k.f1, 2 * math.pi * k.f2
    return [_biquad(1.0, 0.0, 0.0, w1, k.Q1), _biquad(0.0, 0.0, w2**2, w2, k.Q1)]


def _wb_sections(k: WbConstants) -> list[Matrices]:
    w3, w4, w5, w6 = (2 * math.pi * f for f in (k.f3, k.f4, k.f5, k.f6))
    # both sections at unit DC gain; the constant Wb(0) is applied after the cascade
    transition = _biquad(0.0, w4**2 / w3, w4**2, w4, k.Q4)
    step = _biquad(w6**2 / w5**2, w6**2 / (w5 * k.Q5), w6**2, w6, k.Q6)
    return [transition, step]


def wa_matrices(weighting: str = "en12299") -> Matrices:
    """Numpy ``(A, B, C, D)`` of ``Wa`` (4 states), from which :func:`wa` is built.

    Parameters
    ----------
    weighting : {"en12299", "iso8041", "iso2631"}
        The ``Wb`` parameter set whose band limitation is wanted (EN's ``Q1 = 0.71`` or ISO's
        ``1/sqrt(2)``).
    """
    return _series(_wa_sections(_wb_only(weighting).band))


def wb_matrices(weighting: str = "en12299") -> Matrices:
    """Numpy ``(A, B, C, D)`` of ``Wb`` (4 states), from which :func:`wb` is built.

    Parameters
    ----------
    weighting : {"en12299", "iso8041", "iso2631"}
        ``Wb`` parameter set (:data:`WEIGHTINGS`).
    """
    k = _wb_only(weighting)
    return _series(_wb_sections(k), k.dc_gain)


def wab_matrices(weighting: str = "en12299") -> Matrices:
    """Numpy ``(A, B, C, D)`` of the comfort weighting, from which :func:`wab` is built.

    For a ``Wb`` parameter set this is ``Wab = Wa Wb`` (8 states); for a
    :class:`RationalWeighting` (e.g. ``"sperling"``) its own cascade.

    Parameters
    ----------
    weighting : str, WbConstants or RationalWeighting
        A name of :data:`WEIGHTINGS` (``"en12299"``, ``"iso8041"``, ``"iso2631"``,
        ``"sperling"``) or a weighting object.

    Returns
    -------
    tuple of numpy.ndarray
        ``A`` (8x8), ``B`` (8x1), ``C`` (1x8), ``D`` (1x1, zero) for ``Wab``.

    Examples
    --------
    >>> A, B, C, D = wab_matrices()
    >>> A.shape, float(D[0, 0])
    ((8, 8), 0.0)
    """
    k = _constants(weighting)
    if isinstance(k, RationalWeighting):
        return k.matrices()
    return _series(_wa_sections(k.band) + _wb_sections(k), k.dc_gain)


def _named(mats: Matrices, input: str, output: str, prefix: str) -> ct.StateSpace:
    A, B, C, D = mats
    return ct.ss(
        A, B, C, D,
        inputs=[input], outputs=[output],
        states=[f"{prefix}_x{i}" for i in range(A.shape[0])], name=prefix,
    )


def wa(*, input: str = "a", output: str = "a_wa", prefix: str = "wa",
       weighting: str = "en12299") -> ct.StateSpace:
    """Band-limiting weighting ``Wa`` as a named StateSpace (4 states).

    Parameters
    ----------
    input, output : str
        Signal names.
    prefix : str
        System name and state-name prefix (``f"{prefix}_x{i}"``).
    weighting : {"en12299", "iso8041", "iso2631"}
        Whose band limitation (:func:`wa_matrices`).

    Returns
    -------
    control.StateSpace
    """
    return _named(wa_matrices(weighting), input, output, prefix)


def wb(
    weighting: str = "en12299", *, input: str = "a", output: str = "a_wb", prefix: str = "wb"
) -> ct.StateSpace:
    """Weighting ``Wb`` as a named StateSpace (4 states).

    Parameters
    ----------
    weighting : {"en12299", "iso8041", "iso2631"}
        ``Wb`` parameter set (:data:`WEIGHTINGS`); EN 12299 by default.
    input, output, prefix : str
        Signal names; system name and state-name prefix.

    Returns
    -------
    control.StateSpace
    """
    return _named(wb_matrices(weighting), input, output, prefix)


def wab(
    weighting: str = "en12299", *, input: str = "a", output: str = "a_w", prefix: str = "wab"
) -> ct.StateSpace:
    """Comfort weighting (``Wab = Wa Wb``, or a rational weighting) as a named StateSpace.

    Parameters
    ----------
    weighting : str, WbConstants or RationalWeighting
        A name of :data:`WEIGHTINGS`; EN 12299 by default (8 states; ``"sperling"``: 3).
    input, output : str
        Input (acceleration, m/s^2) and output (weighted acceleration) names.
    prefix : str
        System name and state-name prefix (``f"{prefix}_x{i}"``).

    Returns
    -------
    control.StateSpace

    Examples
    --------
    >>> W = wab(input="a_C", output="aw_C", prefix="wab_C")
    >>> W.state_labels[0], W.nstates
    ('wab_C_x0', 8)
    """
    return _named(wab_matrices(weighting), input, output, prefix)


def weighting_response(
    f_hz: np.ndarray | float, which: str = "wab", weighting: str = "en12299"
) -> np.ndarray:
    """Closed-form complex response of ``Wa``, ``Wb`` or ``Wab`` at ``f_hz``.

    Evaluated from the factored formula of the module docstring, not from the state space.

    Parameters
    ----------
    f_hz : array_like
        Frequency (Hz), finite, >= 0.
    which : {"wab", "wa", "wb"}
        ``"wab"`` is the whole comfort weighting (for a :class:`RationalWeighting` its own
        response; ``"wa"``/``"wb"`` exist only for ``Wb`` parameter sets).
    weighting : str, WbConstants or RationalWeighting
        A name of :data:`WEIGHTINGS`.

    Returns
    -------
    numpy.ndarray
        Complex response.

    Examples
    --------
    >>> round(abs(complex(weighting_response(0.0, "wb"))), 12)
    0.4
    """
    which = one_of("which", which, ("wab", "wa", "wb"))
    kb = _constants(weighting) if which == "wab" else _wb_only(weighting)
    f = np.asarray(f_hz, dtype=float)
    if f.size and (not np.all(np.isfinite(f)) or np.any(f < 0)):
        raise ValueError(f"f_hz={f_hz!r} is not allowed: expected finite frequencies >= 0 Hz")
    if isinstance(kb, RationalWeighting):
        return kb.response(f)
    s = 2j * math.pi * f
    ka = kb.band
    w1, w2 = 2 * math.pi * ka.f1, 2 * math.pi * ka.f2
    Ha = s**2 * w2**2 / ((s**2 + w1 / ka.Q1 * s + w1**2) * (s**2 + w2 / ka.Q1 * s + w2**2))
    w3, w4, w5, w6 = (2 * math.pi * x for x in (kb.f3, kb.f4, kb.f5, kb.f6))
    g = kb.dc_gain * w4**2 * w6**2 / (w3 * w5**2)
    Hb = g * (s + w3) * (s**2 + w5 / kb.Q5 * s + w5**2) / (
        (s**2 + w4 / kb.Q4 * s + w4**2) * (s**2 + w6 / kb.Q6 * s + w6**2)
    )
    return {"wa": Ha, "wb": Hb, "wab": Ha * Hb}[which]
