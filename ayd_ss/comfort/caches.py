"""The library's caches, documented in one place, and :func:`clear_caches`.

Each cache holds immutable values (frozen dataclasses, read-only arrays), so it can never
change a result; each pays for itself in sweeps, where the same parts recur thousands of
times. Every key is a value (frozen parameters, names, bytes of arrays), never an object's
identity, so equal inputs built anew find the same entry.

Module-level caches (:data:`CACHES`), each shared by every object of equal value:

=====================================================  =====================================
cache                                                  what it saves
=====================================================  =====================================
``comfort.operating_point._preset_spectrum`` (8)       the ``"low"``/``"high"`` spectra
``comfort.prepared.weighting_modal`` (8)               ``Wab`` matrices and modal form per
                                                       weighting (an eigendecomposition)
``comfort.methods.exact._speed_parts`` (64 MB)         the kernel's track-filter and delay
                                                       factors per batch of speeds
``comfort.plant._distances`` (64)                      wheelset distances per layout
``excitation.delays._unit_poles``                      Padé poles per order (``np.roots``)
``model.vehicle._table2`` (1)                          validating Table 2
``model.layout._fixed_parts`` (64)                     bending mode, coordinates and fixed
                                                       elements per parameter set
``model.assembly._frame`` (64)                         index maps and point rows
``model.bending._bending_mode`` (256)                  the beam integrals per parameter set
``model.assembly._cached_residualisation`` (512)       a law's reduction (fast states)
``dampers._base._cached_matrices`` (512)               a law's validated matrices
``dampers.passivity._cached_is_passive``               the exact passivity test per law
``dampers.passivity._field_names``                     dataclass field names per law class
``comfort.layouts._interned`` (16)                     one layout object per layout value
                                                       (parameters, carbody, points): the
                                                       owner of its templates, shared by
                                                       every equal vehicle
``comfort.kernel._correlation_terms`` (16)             index pairs and their grouping by
                                                       wheelset distance
=====================================================  =====================================

Caches owned by objects (they go with the object; :func:`clear_caches` empties the
module-level ones, and with ``_interned`` the layouts it holds and what they own):

=====================================================  =====================================
owner: cache                                           what it saves
=====================================================  =====================================
layout (:func:`~ayd_ss.comfort.batched.as_layout`):    the plant families of ``nmv_many``,
``maxwell_batch``, ``reduced_batch``                   the grid and the gradients
a callable layout: its ``DescribedLayout``             (kept on the callable, or on the
                                                       object of a bound method) the layout
                                                       that owns the callable's templates
plant family: the no-damper model (8)                  ``nmv_many`` without anti-yaw dampers,
                                                       per weighting and policy
``Vehicle.description``, ``Vehicle.matrices``          per vehicle (``cached_property``)
``Element._dense_rows``                                an element's dense kinematic rows
                                                       (``model.assembly``), kept on an
                                                       element with read-only rows only,
                                                       with the frame's names and masses
=====================================================  =====================================

Sizes are ``lru_cache`` bounds (unbounded where none is given; ``_unit_poles`` has at most
:data:`~ayd_ss.excitation.delays.MAX_ORDER` entries), except
for the caches of speed batches, whose entries grow with the number of speeds: these are
bounded in bytes (:func:`byte_bounded`). The owned stores are bounded by their owners
(:func:`owned`): a layout has two templates, a family at most eight no-damper models.
"""

from __future__ import annotations

import functools
import importlib
import threading
from collections import OrderedDict

import numpy as np

__all__ = ["clear_caches", "CACHES", "byte_bounded", "owned"]


def _nbytes(x) -> int:
    if isinstance(x, np.ndarray):
        return x.nbytes
    if isinstance(x, (bytes, bytearray)):
        return len(x)
    if isinstance(x, (tuple, list)):
        return sum(_nbytes(y) for y in x)
    nb = getattr(x, "nbytes", None)  # an object that counts its own arrays
    if isinstance(nb, int):
        return nb
    key = getattr(x, "key", None)  # an object hashed by its bytes (e.g. a batch key)
    return 64 if key is None or key is x else 64 + _nbytes(key)


_MISSING = object()


def byte_bounded(max_bytes: int):
    """An LRU cache of a function of hashable arguments, bounded by the bytes of its keys
    and values (arrays, bytes and tuples of them) rather than by their number.

    The least recently used entries are dropped until the total is at most ``max_bytes``;
    a value larger than that is returned but not kept. The wrapped function has
    ``cache_clear()`` and ``cache_bytes()``.

    Examples
    --------
    >>> import numpy as np
    >>> @byte_bounded(2000)
    ... def zeros(n):
    ...     return np.zeros(n)
    >>> _ = zeros(100), zeros(100), zeros(150)   # 800 + 1200 bytes (and the keys)
    >>> zeros.cache_bytes() <= 2000
    True
    """
    def wrap(fn):
        store: OrderedDict = OrderedDict()
        size = {}
        lock = threading.Lock()

        @functools.wraps(fn)
        def cached(*args):
            with lock:
                value = store.get(args, _MISSING)
                if value is not _MISSING:
                    store.move_to_end(args)
                    return value
            value = fn(*args)
            n = _nbytes(args) + _nbytes(value)
            if n > max_bytes:
                return value
            with lock:
                if args not in store:
                    store[args] = value
                    size[args] = n
                    total = sum(size.values())
                    while total > max_bytes:
                        old, _ = store.popitem(last=False)
                        total -= size.pop(old)
            return value

        def cache_clear() -> None:
            with lock:
                store.clear()
                size.clear()

        cached.cache_clear = cache_clear
        cached.cache_bytes = lambda: sum(size.values())
        return cached
    return wrap

_OWNED_LOCK = threading.Lock()


def owned(obj, name: str, key, build, maxsize: int = 8):
    """``build()``, kept by ``obj`` itself under ``key`` (a hashable value): a cache that
    goes with the object, not a module-level one.

    The entries live in a small store in ``obj.__dict__[name]`` (written directly, so a
    frozen dataclass can own one), at most ``maxsize`` of them (the oldest built is dropped
    first). An object without a ``__dict__`` owns nothing: ``build()`` is then called
    every time.

    Examples
    --------
    >>> class Owner:
    ...     pass
    >>> o, calls = Owner(), []
    >>> _ = owned(o, "_parts", ("en12299",), lambda: calls.append(1) or 42)
    >>> owned(o, "_parts", ("en12299",), lambda: calls.append(1) or 43), len(calls)
    (42, 1)
    """
    d = getattr(obj, "__dict__", None)
    if not isinstance(d, dict):  # e.g. __slots__, a builtin, a class's mappingproxy
        return build()
    store = d.get(name)
    if store is not None:
        value = store.get(key, _MISSING)
        if value is not _MISSING:
            return value
    value = build()
    with _OWNED_LOCK:
        store = d.setdefault(name, OrderedDict())
        value = store.setdefault(key, value)  # a concurrent build: keep the first
        store.move_to_end(key)
        while len(store) > maxsize:
            store.popitem(last=False)
    return value


CACHES = (
    ("ayd_ss.comfort.operating_point", "_preset_spectrum"),
    ("ayd_ss.comfort.prepared", "weighting_modal"),
    ("ayd_ss.comfort.methods.exact", "_speed_parts"),
    ("ayd_ss.comfort.plant", "_distances"),
    ("ayd_ss.excitation.delays", "_unit_poles"),
    ("ayd_ss.model.vehicle", "_table2"),
    ("ayd_ss.model.layout", "_fixed_parts"),
    ("ayd_ss.model.assembly", "_frame"),
    ("ayd_ss.model.bending", "_bending_mode"),
    ("ayd_ss.model.assembly", "_cached_residualisation"),
    ("ayd_ss.dampers._base", "_cached_matrices"),
    ("ayd_ss.dampers.passivity", "_cached_is_passive"),
    ("ayd_ss.dampers.passivity", "_field_names"),
    ("ayd_ss.comfort.layouts", "_interned"),
    ("ayd_ss.comfort.kernel", "_correlation_terms"),
    ("ayd_ss._threads", "_controller"),  # the BLAS thread controller (one per process)
)
"""(module, function) of every module-level cache."""


def clear_caches() -> int:
    """Empty every module-level cache of :data:`CACHES` (e.g. to free memory after a
    large sweep); results are unchanged, the next calls rebuild what they need.

    The layouts of ``_interned`` go with it, and with them the templates and no-damper
    models they own; what other objects own (a vehicle's cached builds, a callable's
    layout) goes with those objects.

    Returns
    -------
    int
        The number of caches cleared.

    Examples
    --------
    >>> import ayd_ss
    >>> ayd_ss.clear_caches() >= 4
    True
    """
    n = 0
    for mod, name in CACHES:
        fn = getattr(importlib.import_module(mod), name, None)
        if hasattr(fn, "cache_clear"):
            fn.cache_clear()
            n += 1
    return n
