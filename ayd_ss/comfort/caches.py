"""The library's caches, documented in one place, and :func:`clear_caches`.

Each cache holds immutable values (frozen dataclasses, read-only arrays), so it can never
change a result; each pays for itself in sweeps, where the same parts recur thousands of
times:

=====================================================  =====================================
cache                                                  what it saves
=====================================================  =====================================
``comfort.model._preset_spectrum`` (8)                 the ``"low"``/``"high"`` spectra
``comfort.model._wab_modal`` (8)                       ``Wab`` matrices and modal form per
                                                       weighting (an eigendecomposition)
``comfort.h2._terms`` (16)                             the index pairs of the closed form
``comfort.h2._filter_terms`` (64)                      the closed form's track-filter and
                                                       delay factors per batch of speeds
``comfort.plant._distances`` (64)                      wheelset distances per layout
``excitation.delays._unit_poles``                      Padé poles per order (``np.roots``)
``model.vehicle._table2`` (1)                          validating Table 2
``model.layout._fixed_parts`` (64)                     bending mode, coordinates and fixed
                                                       elements per parameter set
``model.assembly._frame`` (64)                         index maps and point rows
``model.bending._bending_mode``                        the beam integrals per parameter set
``model.assembly._cached_residualisation`` (512)       a law's reduction (fast states)
``dampers._base._cached_matrices`` (512)               a law's validated matrices
``dampers.passivity._cached_is_passive``               the exact passivity test per law
``dampers.passivity._field_names``                     dataclass field names per law class
``comfort.template.maxwell_batch``, ``reduced_batch``  the batch templates of ``nmv_many``
``comfort.closed_form._pair_terms``, ``_half_cached``  index pairs and the weighting's halves
``comfort.batched._no_damper_model``                   the no-damper model per weighting
``Vehicle.description``, ``Vehicle.matrices``          per vehicle (``cached_property``;
                                                       they go with the vehicle)
``Element._dense_rows``                                an element's dense kinematic rows
                                                       (``model.assembly``), kept on an
                                                       element with read-only rows only
=====================================================  =====================================

Sizes are ``lru_cache`` bounds (unbounded where none is given; ``_unit_poles`` has at most
:data:`~ayd_ss.excitation.delays.MAX_ORDER` entries).
"""

from __future__ import annotations

import importlib

__all__ = ["clear_caches", "CACHES"]

CACHES = (
    ("ayd_ss.comfort.model", "_preset_spectrum"),
    ("ayd_ss.comfort.model", "_wab_modal"),
    ("ayd_ss.comfort.h2", "_terms"),
    ("ayd_ss.comfort.h2", "_filter_terms"),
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
    ("ayd_ss.comfort.template", "maxwell_batch"),
    ("ayd_ss.comfort.template", "reduced_batch"),
    ("ayd_ss.comfort.closed_form", "_pair_terms"),
    ("ayd_ss.comfort.closed_form", "_half_cached"),
    ("ayd_ss.comfort.batched", "_no_damper_model"),
)
"""(module, function) of every module-level cache."""


def clear_caches() -> int:
    """Empty every module-level cache of :data:`CACHES` (e.g. to free memory after a
    large sweep); results are unchanged, the next calls rebuild what they need.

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
