"""Execute every tutorial notebook in ``notebooks/`` and check what the issue asks of it.

Each notebook runs in a fresh ``python3`` kernel (nbclient), with the working directory
``notebooks/``, ``MPLBACKEND=Agg`` (no display needed) and single-threaded BLAS. Around the notebook's own cells
the test adds

* a first cell that turns every warning into an error, so a notebook that warns fails;
* a last cell that draws every open figure (matplotlib reports bad mathtext only when it
  draws) and checks that each axes holding data has x and y labels with units in
  parentheses (an axis shared with a labelled one counts as labelled).

The committed files must carry no outputs and no execution counts, and each notebook must
run in under 60 s on this machine (kernel start included).
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

NB_DIR = Path(__file__).resolve().parents[1] / "notebooks"
EXPECTED = (
    "01_model_tour.ipynb",
    "02_comfort_by_h2.ipynb",
    "03_paper_study.ipynb",
    "04_swap_damper_models.ipynb",
)
NOTEBOOKS = sorted(NB_DIR.glob("[0-9][0-9]_*.ipynb"))
TIME_LIMIT_S = 60.0
_ANSI = re.compile(r"\x1b\[[0-9;]*m")

PRELUDE = """\
import warnings
warnings.simplefilter("error")
"""

CHECK_FIGURES = r"""
import re as _re

import matplotlib.pyplot as _plt

_UNIT = _re.compile(r"\(.+\)\s*$")


def _has_data(ax):
    return bool(ax.lines or ax.collections or ax.patches or ax.images)


def _labelled(ax, which):
    sibs = getattr(ax, f"get_shared_{which}_axes")().get_siblings(ax)
    return any(_UNIT.search(getattr(a, f"get_{which}label")()) for a in sibs)


_problems = []
_nfig = len(_plt.get_fignums())
for _num in _plt.get_fignums():
    _fig = _plt.figure(_num)
    _fig.canvas.draw()
    for _k, _ax in enumerate(_fig.axes):
        if not _has_data(_ax):
            continue
        _where = f"figure {_num} axes {_k} ({_ax.get_title()!r})"
        for _which in ("x", "y"):
            if not _labelled(_ax, _which):
                _lab = getattr(_ax, f"get_{_which}label")()
                _problems.append(f"{_where}: {_which} label {_lab!r} has no unit")
assert _nfig > 0, "the notebook made no figure"
assert not _problems, "; ".join(_problems)
print(f"checked {_nfig} figures")
warnings.resetwarnings()  # the kernel's own shutdown may warn; that is not the notebook's
"""


def _load(path: Path) -> nbformat.NotebookNode:
    return nbformat.read(path, as_version=4)


def test_all_notebooks_present():
    names = [p.name for p in NOTEBOOKS]
    missing = [n for n in EXPECTED if n not in names]
    assert not missing, f"missing notebooks: {missing}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_committed_without_outputs(path):
    nb = _load(path)
    nbformat.validate(nb)
    dirty = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"
             and (c.get("outputs") or c.get("execution_count") is not None)]
    assert not dirty, f"{path.name}: cells {dirty} carry outputs or execution counts"
    assert any(c.cell_type == "markdown" for c in nb.cells)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")  # inherited by the kernel
    # Single-threaded BLAS: on this shared 2-core machine OpenBLAS threads oversubscribe the
    # cores and made the Padé cells ~30x slower (19.5 s against 0.6 s for 48 Lyapunov solves).
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.setenv(var, "1")
    nb = _load(path)
    n_own = len(nb.cells)
    nb.cells.insert(0, nbformat.v4.new_code_cell(PRELUDE))
    nb.cells.append(nbformat.v4.new_code_cell(CHECK_FIGURES))
    client = NotebookClient(nb, timeout=120, kernel_name="python3",
                            resources={"metadata": {"path": str(NB_DIR)}})
    t0 = time.perf_counter()
    try:
        client.execute()
    except CellExecutionError as exc:
        tail = _ANSI.sub("", str(exc))[-2500:]
        pytest.fail(f"{path.name}: {exc.ename}: {exc.evalue}\n...{tail}", pytrace=False)
    elapsed = time.perf_counter() - t0
    print(f"{path.name}: {n_own} cells executed in {elapsed:.1f} s")
    streams = [o for c in nb.cells for o in c.get("outputs", [])
               if o.get("output_type") == "stream" and o.get("name") == "stderr"]
    assert not streams, f"{path.name} wrote to stderr: {streams[0].get('text', '')[:300]}"
    assert elapsed < TIME_LIMIT_S, f"{path.name} took {elapsed:.1f} s (limit {TIME_LIMIT_S} s)"
