"""The EN 12299 standard method and the ride indices of a measured record.

The digital weighting of the samples is :func:`ayd_ss.weighting.en12299.weight_acceleration`;
this module evaluates the weighted history:

* :func:`standard_nmv`: ``NMV_z = 6 a_ZP95``, ``a_ZP95`` the 95th percentile of 60
  consecutive 5-s RMS values of the weighted acceleration (5 minutes).
* :func:`comfort_from_weighted`: every complete consecutive 5-minute zone gets its own
  ``NMV_z`` (EN 12299 evaluates the standard method zone by zone); the headline is the
  largest zone value (the worst 5 minutes), with its comfort class.
* :func:`index_from_acceleration`: any ride index of
  :data:`ayd_ss.comfort.indices.RIDE_INDICES` over a whole record, the index's formula of
  the RMS weighted with the index's own weighting (Sperling ``W_z``, ISO 2631-1 ``a_wz``),
  by the same checked realisation.
* :func:`continuous_comfort`: ``Cc_z(t) = sqrt((1/5 s) int_{t-5 s}^{t} a_w^2 dt)``, the
  running 5-s RMS of the weighted acceleration (m/s^2).

The 95th percentile of 60 values uses linear interpolation between order statistics
(``numpy.percentile``'s default: rank ``0.95 * 59 = 56.05`` counted from 0). Comfort
classes are read from the one UIC 513 / EN 12299 scale,
:data:`ayd_ss.weighting.scales.NMV_SCALE`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import one_of, positive, positive_int
from ..weighting.en12299 import _fs, _signal, weight_acceleration
from ..weighting.scales import comfort_class
from .formulas import nmv_from_rms

__all__ = [
    "BLOCK_S",
    "N_BLOCKS",
    "ContinuousComfort",
    "RecordIndex",
    "StandardComfort",
    "ZoneComfort",
    "check_record_length",
    "comfort_from_acceleration",
    "comfort_from_weighted",
    "continuous_comfort",
    "index_from_acceleration",
    "standard_nmv",
]

BLOCK_S = 5.0
"""Duration of one RMS block of the standard method, s."""
N_BLOCKS = 60
"""Number of consecutive 5-s blocks of the standard method (5 minutes)."""

def check_record_length(
    n_samples: int, fs: float, *, name: str = "len(accel)", block_s: float = BLOCK_S,
    n_blocks: int = N_BLOCKS,
) -> int:
    """Check that ``n_samples`` at ``fs`` hold the 300 s of the standard method.

    The one place where the minimum record length is enforced (arrays and files alike).

    Parameters
    ----------
    n_samples : int
        Number of samples.
    fs : float
        Sample rate (Hz).
    name : str
        How the caller's input is named in the message, e.g. ``"len(accel)"``.
    block_s, n_blocks : float, int
        Block duration (s) and number of blocks, 5 and 60 in the standard.

    Returns
    -------
    int
        Samples of one zone, ``round(block_s fs) * n_blocks``.

    Raises
    ------
    ValueError
        If ``n_samples`` is fewer than that.

    Examples
    --------
    >>> check_record_length(30000, 100.0)
    30000
    """
    need = int(round(block_s * fs)) * n_blocks
    if n_samples < need:
        raise ValueError(
            f"{name}={n_samples} samples ({n_samples / fs:.4g} s at {fs:.6g} Hz) is not "
            f"allowed: the standard method needs at least {n_blocks * block_s:g} s = "
            f"{n_blocks} x {block_s:g} s ({need} samples)"
        )
    return need


def _blocks(weighted: np.ndarray, fs: float, block_s: float, n_blocks: int) -> np.ndarray:
    nper = int(round(block_s * fs))
    if nper < 1:
        raise ValueError(f"block_s={block_s:g} s is not allowed: expected at least one sample")
    need = nper * n_blocks
    check_record_length(weighted.size, fs, name="len(weighted)", block_s=block_s,
                        n_blocks=n_blocks)
    return np.sqrt(np.mean(weighted[:need].reshape(n_blocks, nper) ** 2, axis=1))


def standard_nmv(
    weighted: object,
    fs: float,
    *,
    block_s: float = BLOCK_S,
    n_blocks: int = N_BLOCKS,
    percentile: float = 95.0,
) -> float:
    """``NMV_z`` by the EN 12299 standard method: ``6 x`` the 95th percentile of 5-s RMS.

    Parameters
    ----------
    weighted : array_like
        ``Wab``-weighted vertical acceleration (m/s^2). The first ``n_blocks * block_s``
        seconds are used.
    fs : float
        Sample rate (Hz).
    block_s : float
        RMS block duration (s), 5 in the standard.
    n_blocks : int
        Number of consecutive blocks, 60 in the standard.
    percentile : float
        Percentile of the block RMS values, 95 in the standard.

    Returns
    -------
    float
        ``NMV_z`` (dimensionless).

    Examples
    --------
    >>> import numpy as np
    >>> standard_nmv(np.full(300 * 100, 0.1), 100.0)  # constant |a_w| = 0.1 m/s^2
    0.6000000000000001
    """
    w = _signal("weighted", weighted)
    fs = positive("fs", fs, "Hz")
    block_s = positive("block_s", block_s, "s")
    n_blocks = positive_int("n_blocks", n_blocks)
    if not 0.0 < float(percentile) < 100.0:
        raise ValueError(f"percentile={percentile!r} is not allowed: expected a value in (0, 100)")
    return 6.0 * float(np.percentile(_blocks(w, fs, block_s, n_blocks), percentile))


@dataclass(frozen=True, eq=False)
class ContinuousComfort:
    """Continuous comfort ``Cc_z(t)``: running RMS of ``a_w`` over the preceding window.

    Attributes
    ----------
    t : numpy.ndarray
        End time of each window (s), from the first full window on.
    cc : numpy.ndarray
        ``Cc_z(t)`` (m/s^2).
    window_s : float
        Window duration (s), 5 in the standard.
    """

    t: np.ndarray = field(repr=False)
    cc: np.ndarray = field(repr=False)
    window_s: float = BLOCK_S

    def summary(self) -> dict[str, float]:
        """``max``, ``mean``, ``p50``, ``p95`` of ``Cc`` (m/s^2) and the covered duration."""
        return {
            "max": float(np.max(self.cc)),
            "mean": float(np.mean(self.cc)),
            "p50": float(np.percentile(self.cc, 50.0)),
            "p95": float(np.percentile(self.cc, 95.0)),
            "t_start_s": float(self.t[0]),
            "t_end_s": float(self.t[-1]),
            "window_s": float(self.window_s),
            "unit": "m/s^2",
        }


def continuous_comfort(
    weighted: object, fs: float, *, window_s: float = BLOCK_S, step_s: float | None = None
) -> ContinuousComfort:
    """``Cc_z(t) = sqrt((1/T) int_{t-T}^{t} a_w^2 dt)`` with ``T = 5`` s (EN 12299).

    Parameters
    ----------
    weighted : array_like
        ``Wab``-weighted vertical acceleration (m/s^2), sample 0 at ``t = 0``.
    fs : float
        Sample rate (Hz).
    window_s : float
        Window ``T`` (s).
    step_s : float, optional
        Output interval (s); default every sample. It does not change any value.

    Returns
    -------
    ContinuousComfort

    Examples
    --------
    >>> import numpy as np
    >>> cc = continuous_comfort(np.full(1000, 0.2), 100.0, step_s=1.0)
    >>> cc.t.tolist(), np.round(cc.cc, 12).tolist()
    ([5.0, 6.0, 7.0, 8.0, 9.0, 10.0], [0.2, 0.2, 0.2, 0.2, 0.2, 0.2])
    """
    w = _signal("weighted", weighted)
    fs = positive("fs", fs, "Hz")
    window_s = positive("window_s", window_s, "s")
    nwin = int(round(window_s * fs))
    if nwin < 1 or w.size < nwin:
        raise ValueError(
            f"len(weighted)={w.size} samples is not allowed: Cc needs at least one full "
            f"window of {window_s:g} s ({nwin} samples at {fs:g} Hz)"
        )
    step = 1 if step_s is None else int(round(positive("step_s", step_s, "s") * fs))
    if step < 1:
        raise ValueError(f"step_s={step_s:g} s is not allowed: expected at least 1/fs")
    # in place where possible: an hour at 1 kHz must not need many record-sized copies
    c = np.empty(w.size + 1)
    c[0] = 0.0
    np.square(w, out=c[1:])
    np.cumsum(c[1:], out=c[1:])
    if step == 1:
        ms = c[nwin:] - c[:-nwin]  # window = samples [end-nwin, end)
        ends = None
    else:
        ends = np.arange(nwin, w.size + 1, step)
        ms = c[ends] - c[ends - nwin]
    ms /= nwin
    # cumulative sums can leave a tiny negative from round-off where a_w ~ 0
    if np.any(ms < -1e-12 * c[-1]):
        raise ArithmeticError("running mean square came out negative: round-off too large")
    np.maximum(ms, 0.0, out=ms)
    np.sqrt(ms, out=ms)
    del c
    t = np.arange(nwin, w.size + 1, dtype=float) if ends is None else ends.astype(float)
    t /= fs
    return ContinuousComfort(t=t, cc=ms, window_s=window_s)


@dataclass(frozen=True, eq=False)
class ZoneComfort:
    """EN 12299 standard method over one 5-minute zone; every figure covers that zone.

    Attributes
    ----------
    index : int
        Zone number, from 0.
    t_start_s, t_end_s : float
        Start and end of the zone (s, on the record's time axis).
    nmv : float
        ``NMV_z = 6 a_p95`` of the zone.
    comfort : str
        EN 12299 / UIC 513 class of ``nmv`` (``< 1`` very comfortable, ``1-2`` comfortable,
        ``2-4`` medium, ``4-5`` uncomfortable, ``>= 5`` very uncomfortable).
    a_p95 : float
        95th percentile of the zone's 60 block RMS values (m/s^2).
    rms : float
        RMS of ``a_w`` over the zone (m/s^2).
    nmv_gaussian : float
        The Gaussian shortcut ``6 Phi^-1(0.95) rms`` of the zone.
    cc_max : float
        Largest ``Cc_z`` of the 5-s windows that lie inside the zone (m/s^2).
    """

    index: int
    t_start_s: float
    t_end_s: float
    nmv: float
    comfort: str
    a_p95: float
    rms: float
    nmv_gaussian: float
    cc_max: float

    def to_dict(self) -> dict:
        """JSON-ready dict of all attributes (units in the keys)."""
        return {
            "index": self.index, "t_start_s": self.t_start_s, "t_end_s": self.t_end_s,
            "nmv": self.nmv, "comfort": self.comfort, "a_p95_m_per_s2": self.a_p95,
            "rms_m_per_s2": self.rms, "nmv_gaussian": self.nmv_gaussian,
            "cc_max_m_per_s2": self.cc_max,
        }


@dataclass(frozen=True, eq=False)
class StandardComfort:
    """EN 12299 vertical comfort of one weighted-acceleration history.

    The record is cut into complete consecutive 5-minute zones from its start; a shorter
    tail is left out of every figure (:attr:`ignored_tail_s` says how much). The headline
    :attr:`nmv` is the **largest zone NMV** (the worst 5 minutes); all zones are in
    :attr:`zones`.

    Attributes
    ----------
    nmv : float
        Headline ``NMV_z``: the largest zone value.
    comfort : str
        Comfort class of :attr:`nmv`.
    headline_zone : int
        Index of the zone that gives :attr:`nmv` (the first, on ties).
    zones : tuple of ZoneComfort
        Every complete 5-minute zone, in time order.
    a_p95 : float
        95th percentile of the 60 block RMS values of the headline zone (m/s^2).
    block_rms : numpy.ndarray
        The 60 consecutive 5-s RMS values of the headline zone (m/s^2).
    rms : float
        RMS of ``a_w`` over all zones together (m/s^2).
    nmv_gaussian : float
        The paper's Gaussian shortcut ``6 Phi^-1(0.95) rms`` over all zones.
    nmv_zones : tuple of float
        ``NMV_z`` of each zone (the same as ``z.nmv for z in zones``).
    cc : ContinuousComfort
        ``Cc_z(t)`` of the windows inside the analysed zones.
    fs : float
        Sample rate (Hz).
    t0 : float
        Time of sample 0 (s).
    analysed_s : float
        Duration of the zones together (s).
    ignored_tail_s : float
        Duration after the last complete zone, left out (s).
    """

    nmv: float
    a_p95: float
    block_rms: np.ndarray = field(repr=False)
    rms: float
    nmv_gaussian: float
    nmv_zones: tuple[float, ...]
    cc: ContinuousComfort = field(repr=False)
    fs: float
    comfort: str = ""
    headline_zone: int = 0
    zones: tuple[ZoneComfort, ...] = field(default=(), repr=False)
    t0: float = 0.0
    analysed_s: float = 0.0
    ignored_tail_s: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready dict: headline, every zone, the all-zone RMS and the Cc summary."""
        return {
            "nmv": self.nmv,
            "nmv_definition": "largest NMV_z of the complete 5-minute zones",
            "comfort": self.comfort,
            "headline_zone": self.headline_zone,
            "a_p95_m_per_s2": self.a_p95,
            "zones": [z.to_dict() for z in self.zones],
            "nmv_zones": list(self.nmv_zones),
            "rms_m_per_s2": self.rms,
            "nmv_gaussian": self.nmv_gaussian,
            "cc": self.cc.summary(),
            "t_start_s": self.t0,
            "analysed_s": self.analysed_s,
            "ignored_tail_s": self.ignored_tail_s,
            "fs_hz": self.fs,
        }


def comfort_from_weighted(weighted: object, fs: float, *, t0: float = 0.0) -> StandardComfort:
    """Standard-method ``NMV_z`` of every 5-minute zone and ``Cc_z(t)`` of a weighted history.

    Parameters
    ----------
    weighted : array_like
        ``Wab``-weighted vertical acceleration (m/s^2), at least 300 s long.
    fs : float
        Sample rate (Hz).
    t0 : float
        Time of sample 0 (s); zone and Cc times are on that axis.

    Returns
    -------
    StandardComfort
        Headline: the largest zone NMV; RMS, Gaussian shortcut and Cc cover the same
        complete zones.

    Examples
    --------
    >>> import numpy as np
    >>> w = np.concatenate([np.full(30000, 0.1), np.full(30000, 0.2)])  # 2 zones at 100 Hz
    >>> res = comfort_from_weighted(w, 100.0)
    >>> [round(z.nmv, 9) for z in res.zones], round(res.nmv, 9), res.headline_zone
    ([0.6, 1.2], 1.2, 1)
    """
    w = _signal("weighted", weighted)
    fs = positive("fs", fs, "Hz")
    t0 = float(t0)
    if not np.isfinite(t0):
        raise ValueError(f"t0={t0!r} is not allowed: expected a finite time (s)")
    nzone = check_record_length(w.size, fs, name="len(weighted)")
    nper = nzone // N_BLOCKS
    count = w.size // nzone
    span = w[: count * nzone]
    cc = continuous_comfort(span, fs)
    if t0:
        t_cc = cc.t  # a fresh array of ours: shifted in place, not copied
        t_cc += t0
    zones, blocks_of = [], []
    for i in range(count):
        seg = span[i * nzone:(i + 1) * nzone]
        blocks = np.sqrt(np.mean(seg.reshape(N_BLOCKS, nper) ** 2, axis=1))
        a95 = float(np.percentile(blocks, 95.0))
        rms = float(np.sqrt(np.mean(seg**2)))
        # Cc windows ending at samples (i nzone + nper .. (i+1) nzone]: entries i nzone ..
        inside = cc.cc[i * nzone:(i + 1) * nzone - nper + 1]
        zones.append(ZoneComfort(
            index=i, t_start_s=t0 + i * nzone / fs, t_end_s=t0 + (i + 1) * nzone / fs,
            nmv=6.0 * a95, comfort=comfort_class(6.0 * a95), a_p95=a95, rms=rms,
            nmv_gaussian=nmv_from_rms(rms), cc_max=float(np.max(inside)),
        ))
        blocks_of.append(blocks)
    head = int(np.argmax([z.nmv for z in zones]))
    rms = float(np.sqrt(np.mean(span**2)))
    return StandardComfort(
        nmv=zones[head].nmv, a_p95=zones[head].a_p95, block_rms=blocks_of[head], rms=rms,
        nmv_gaussian=nmv_from_rms(rms), nmv_zones=tuple(z.nmv for z in zones), cc=cc, fs=fs,
        comfort=zones[head].comfort, headline_zone=head, zones=tuple(zones), t0=t0,
        analysed_s=span.size / fs, ignored_tail_s=(w.size - span.size) / fs,
    )


def comfort_from_acceleration(
    accel: object, fs: float, *, weighting: str = "en12299", method: str = "foh",
    t0: float = 0.0,
) -> StandardComfort:
    """Weight a measured vertical acceleration and apply :func:`comfort_from_weighted`.

    Parameters
    ----------
    accel : array_like
        Vertical acceleration (m/s^2), at least 300 s at ``fs``.
    fs : float
        Sample rate (Hz), >= :data:`~ayd_ss.weighting.en12299.MIN_FS_HZ`.
    weighting, method
        As :func:`~ayd_ss.weighting.en12299.weight_acceleration`.
    t0 : float
        Time of sample 0 (s), as :func:`comfort_from_weighted`.

    Returns
    -------
    StandardComfort
    """
    a = _signal("accel", accel)
    fs = _fs(fs)
    check_record_length(a.size, fs, name="len(accel)")
    aw = weight_acceleration(a, fs, weighting=weighting, method=method)
    return comfort_from_weighted(aw, fs, t0=t0)


@dataclass(frozen=True)
class RecordIndex:
    """A ride index of a whole record: the index formula of the weighted RMS.

    Attributes
    ----------
    index, symbol, unit, weighting : str
        From :data:`ayd_ss.comfort.indices.RIDE_INDICES`.
    value : float
        ``RIDE_INDICES[index].from_rms(rms)``.
    rms : float
        RMS of the weighted acceleration over the record (m/s^2).
    comfort : str
        Meaning of ``value`` on the index's scale.
    duration_s, fs, t0 : float
        Record length (s), sample rate (Hz), time of sample 0 (s).
    """

    index: str
    symbol: str
    value: float
    rms: float
    comfort: str
    unit: str
    weighting: str
    duration_s: float
    fs: float
    t0: float = 0.0

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {"index": self.index, "symbol": self.symbol, "value": self.value,
                "rms_m_per_s2": self.rms, "comfort": self.comfort, "unit": self.unit,
                "weighting": self.weighting, "duration_s": self.duration_s, "fs_hz": self.fs,
                "t_start_s": self.t0}


def index_from_acceleration(
    accel: object, fs: float, *, index: str = "wz", method: str = "foh", t0: float = 0.0,
) -> RecordIndex:
    """A ride index of a measured vertical acceleration: its formula of the weighted RMS.

    The record is weighted with the index's own weighting (Sperling ``B_s`` for ``"wz"``,
    ISO 2631-1 ``Wk`` for ``"iso2631"``, ``Wab`` for ``"nmv"``) by the same digital
    realisation as :func:`~ayd_ss.weighting.en12299.weight_acceleration`, checked to
    :data:`~ayd_ss.weighting.en12299.WAB_TOLERANCE` against that weighting's analog response
    below ``fs/4``; the RMS is taken over the whole record
    and mapped by ``RIDE_INDICES[index].from_rms``: ``W_z = (2e4 a_B^2)^0.15`` (Sperling),
    ``a_wz`` itself and its ISO 2631-1 Annex C comfort reaction. For ``"nmv"`` this is the
    Gaussian form ``6 Phi^-1(0.95) a_w``; the EN 12299 standard method is
    :func:`comfort_from_acceleration`.

    Parameters
    ----------
    accel : array_like
        Vertical acceleration (m/s^2), uniformly sampled, at least 2 samples.
    fs : float
        Sample rate (Hz), >= :data:`~ayd_ss.weighting.en12299.MIN_FS_HZ`.
    index : {"nmv", "wz", "iso2631"}
        A name of :data:`ayd_ss.comfort.indices.RIDE_INDICES`.
    method : {"foh", "zoh"}
        As :func:`~ayd_ss.weighting.en12299.weight_acceleration`.
    t0 : float
        Time of sample 0 (s), reported only.

    Returns
    -------
    RecordIndex

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 60, 1 / 200)
    >>> res = index_from_acceleration(0.3 * np.sin(2 * np.pi * 2.0 * t), 200.0, index="wz")
    >>> res.symbol, 1.0 < res.value < 4.0
    ('W_z', True)
    """
    from .indices import RIDE_INDICES

    ix = RIDE_INDICES[one_of("index", index, RIDE_INDICES)]
    a = _signal("accel", accel)
    fs = _fs(fs)
    aw = weight_acceleration(a, fs, weighting=ix.weighting, method=method)
    rms = float(np.sqrt(np.mean(aw**2)))
    value = ix.value(rms)
    return RecordIndex(index=ix.name, symbol=ix.symbol, value=value, rms=rms,
                       comfort=ix.scale.classify(value), unit=ix.unit, weighting=ix.weighting,
                       duration_s=a.size / fs, fs=fs, t0=float(t0))
