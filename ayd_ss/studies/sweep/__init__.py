"""Parameter sweeps: NMV_z, PSDs and eigenfrequencies over grids, in parallel, resumable.

The package's rooms: :mod:`~ayd_ss.studies.sweep.api` (the entry points),
:mod:`~ayd_ss.studies.sweep.plan` (the grid and the task layout),
:mod:`~ayd_ss.studies.sweep.tasks` (what a task computes, how tasks run),
:mod:`~ayd_ss.studies.sweep.checkpoints` (resuming) and
:mod:`~ayd_ss.studies.sweep.dataset` (the results as a dataset and a file; the file format
is :mod:`ayd_ss.io.sweep_store`).

:func:`sweep` evaluates the comfort chain over any grid of speed, anti-yaw damper
stiffness ``k`` and damping ``c`` (or any damper model and its own parameters),
mounting angle and track, for any base vehicle (``vehicle=``, default the paper's
reference vehicle), and returns an :class:`xarray.Dataset` with labelled dimensions and
units. The ``point`` dimension holds the vehicle description's output points
(``vehicle.description.points``: ``C``, ``B1``, ``B2`` for the reference vehicle).

What and how
    :class:`SweepSpec` (frozen) says what to compute: speeds, the damper/angle grid, the
    base vehicle, track, method, weighting and the optional outputs. :class:`Execution`
    (frozen) says how: executor, jobs, chunking, checkpoint file, resume, progress.
    :func:`run_sweep` takes the two; :func:`sweep` is the keyword form of the same call.
How the work is cut
    Configurations that share a vehicle (same damper and angle) are evaluated at every
    speed together. With the exact method and Maxwell dampers (the ``k`` x ``c`` grid, a
    list of Maxwell models) a task's vehicles x speeds go through one call of the
    batched closed form :func:`ayd_ss.comfort.batched.grid_variances` per track (one
    stacked eigendecomposition per configuration, no ComfortModel); the configurations it
    refuses (its robust fallback) or that warn are evaluated one by one instead, so
    their values, status and warnings are those of the per-configuration path
    (:data:`BATCHED` = ``False`` forces that path; both agree to 1e-9). Otherwise each
    vehicle builds one :class:`~ayd_ss.comfort.model.ComfortModel` and evaluates every
    speed with :meth:`~ayd_ss.comfort.model.ComfortModel.variances_batch`. PSDs and the
    modal analysis are per vehicle. A task is a chunk of vehicles and, for the costly
    methods (``"frequency"``, ``"pade"``), a block of speeds, sized from the method's
    cost to about half a second of work (:func:`chunk_layout`), so progress and
    checkpoints stay fine-grained with any method. A task returns plain arrays (texts
    as codes into a small table); the calling process takes them as they finish.
Nonlinear dampers
    A nonlinear law in the grid (``damper="bilinear"`` with its parameters, or a
    :class:`~ayd_ss.dampers.BlowOffDamper` model) is linearised at every (vehicle, speed,
    track) point by :func:`ayd_ss.comfort.equivalent_linear.linearise`, the route of
    :func:`ayd_ss.evaluate`: each point is that call's result, with each damper's
    ``c_eq`` and ``sigma_v`` and the estimated error as variables of the dataset (see
    :func:`sweep`). A point costs 3 to 7 exact evaluations (6 ms on the development
    machine, ``python benchmarks/bench_nonlinear.py --sweep``); tasks are sized for it.
Memory
    Without ``out`` the result arrays are allocated once for the whole grid and each
    finished task is copied into them and dropped. With ``out`` a finished task goes to
    its checkpoint file and leaves memory; at the end the checkpoints are streamed into
    the output file slab by slab (a block of the first vehicle dimension and of the
    speeds, whole chunks of the file, at most about 16 MB of values at once), so the
    grid's float variables never exist whole in memory; only ``status`` (one small
    integer per point) and the modal results are gathered whole.
Output file
    NetCDF-4 (HDF5, written with h5netcdf): every variable in chunks of about 1 MiB
    cut along every dimension, so a slice along any dimension reads a bounded part of
    the file; gzip with ``compress=1..9``; ``status`` and ``modal_status`` as integer
    codes into a table of their distinct texts, decoded by :func:`load_sweep` and
    :func:`open_sweep` (see :mod:`ayd_ss.io.sweep_store`). The dataset returned by a sweep
    with ``out`` is opened *lazily* from that file: values are read when used;
    ``ds.load()`` reads them all into memory, ``ds.close()`` closes the file.
Checkpoints
    With ``out="results.nc"`` each finished task goes to ``results.nc.parts/`` (one
    ``.npz`` per task, written atomically) beside a manifest keyed by a hash of the
    grid. Re-running the same sweep with the same ``out`` after an interruption (Ctrl-C,
    a kill) finds the finished tasks and computes only the rest; the final dataset is
    the one an uninterrupted run gives. The final file is written to a temporary name
    and moved into place with :func:`os.replace`, so no half-written output ever exists,
    and the parts directory is then removed.
Workers
    The default pool's workers exit when the calling process dies (even by SIGKILL) and
    ignore SIGINT; on Ctrl-C the caller keeps every finished task, terminates the workers
    at once and re-raises :class:`KeyboardInterrupt` (see :mod:`ayd_ss.studies._workers`).
A dask cluster
    ``executor`` may be a ``dask.distributed.Client`` (or its ``get_executor()``), of a
    local or a real cluster::

        from distributed import Client
        client = Client("tcp://scheduler:8786")   # the scheduler's address
        ds = sweep(speeds, k=ks, c=cs, alpha_deg=alphas, executor=client, out="grid.nc")

    (``ayd-ss sweep --scheduler tcp://scheduler:8786`` on the command line.) The
    workers need the same ``ayd_ss`` version installed (and its dependencies): a task
    is the function ``_run_chunk`` of :mod:`ayd_ss.studies.sweep.tasks`, sent by
    reference, with its vehicles
    and speeds; each result carries the worker's version and a task from another
    version is refused (``status`` ``"error: task failed: the worker runs ..."``). Only
    the calling process touches files: it writes every checkpoint as a result arrives
    and the final file, so the workers need no shared filesystem, and an interrupted
    cluster run resumes like a local one. Tasks are submitted with ``pure=False`` (a
    key per submission), so a re-run after an interrupt never meets the cancelled
    tasks of the previous run.
Failures
    A configuration that fails (an unstable vehicle, a variance that is not physical)
    is recorded in the ``status`` variable (``"ok"``, ``"warning: ..."`` or
    ``"error: ..."``) with NaN values; it never stops the sweep.
"""

from .api import Execution, SweepExistsError, SweepSpec, run_sweep, sweep
from .checkpoints import SWEEP_FORMAT, parts_dir
from .dataset import load_sweep, open_sweep, save_sweep
from .plan import (
    MAX_BATCHED_VEHICLES_PER_TASK,
    MAX_VEHICLES_PER_TASK,
    TASK_SECONDS,
    chunk_layout,
)

__all__ = ["sweep", "run_sweep", "SweepSpec", "Execution", "chunk_layout", "load_sweep",
           "open_sweep", "save_sweep", "parts_dir", "SWEEP_FORMAT", "BATCHED", "MODES",
           "SweepExistsError",
           "TASK_SECONDS", "MAX_VEHICLES_PER_TASK", "MAX_BATCHED_VEHICLES_PER_TASK"]

BATCHED = True
"""Evaluate the exact variances of Maxwell damper grids with the batched closed form
(:func:`ayd_ss.comfort.batched.grid_variances`, one call per task); ``False``: one
:class:`~ayd_ss.comfort.model.ComfortModel` per configuration. Both agree to 1e-9.
Read when a sweep starts."""

MODES = ("bounce", "pitch", "bending")
"""Carbody modes of the reference vehicle; a sweep takes its modes from its vehicle
(:func:`ayd_ss.model.modal.carbody_modes`)."""
