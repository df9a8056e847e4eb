"""Execute every tutorial notebook in ``notebooks/`` and check what the issue asks of it.

The notebooks are plain-text jupytext files in the percent format (``NN_name.py``), read
with ``jupytext``; the documentation build executes them too (docs/conf.py). Each notebook
runs in a fresh ``python3`` kernel (nbclient), with the working directory ``notebooks/``,
``MPLBACKEND=Agg`` (no display needed) and single-threaded BLAS. Around
the notebook's own cells the test adds

* a first cell that shows every warning (``simplefilter("always")``); a warning goes to
  the cell's stderr, and any stderr output fails the test. (Turning warnings into errors
  would hide those that a library catches, e.g. tqdm's notebook fallback.)
* a last cell that draws every open figure (matplotlib reports bad mathtext only when it
  draws) and checks that each axes holding data has x and y labels with units in
  parentheses (an axis shared with a labelled one counts as labelled).

The committed files must be percent-format text (no ``.ipynb`` beside them), and each
notebook must run in under 60 s on this machine (kernel start included).
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

# jupytext, nbformat and nbclient are imported where used: nbformat's schema validation
# takes seconds to import, and every pytest run collects this file (the fast tier too).
if TYPE_CHECKING:
    import nbformat

NB_DIR = Path(__file__).resolve().parents[1] / "notebooks"
EXPECTED = (
    "01_model_tour.py",
    "02_comfort_by_h2.py",
    "03_paper_study.py",
    "04_swap_damper_models.py",
)
NOTEBOOKS = sorted(NB_DIR.glob("[0-9][0-9]_*.py"))
TIME_LIMIT_S = 60.0
_ANSI = re.compile(r"\x1b\[[0-9;]*m")

PRELUDE = """\
import warnings
warnings.simplefilter("always")
"""

# Known stderr noise that is not the notebook's: (substring, why). Keep this list short.
KNOWN_STDERR: tuple[tuple[str, str], ...] = ()  # (message, why it is tolerated)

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
    import jupytext

    return jupytext.read(path, fmt="py:percent")


def test_all_notebooks_present():
    names = [p.name for p in NOTEBOOKS]
    missing = [n for n in EXPECTED if n not in names]
    assert not missing, f"missing notebooks: {missing}"


def test_no_ipynb_committed():
    stray = sorted(p.name for p in NB_DIR.glob("*.ipynb"))
    assert not stray, f"notebooks are jupytext .py files; remove {stray}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_plain_text_percent_format(path):
    import jupytext
    import nbformat

    text = path.read_text(encoding="utf-8")
    assert text.startswith("# %%"), f"{path.name}: expected a jupytext percent file ('# %%' first)"
    nb = _load(path)
    nbformat.validate(nb)
    kinds = {c.cell_type for c in nb.cells}
    assert kinds == {"code", "markdown"}, f"{path.name}: cell kinds {kinds}"
    # the round trip is lossless, so what is committed is exactly what runs
    assert jupytext.writes(nb, fmt="py:percent") == text


def _kernel_env(monkeypatch) -> None:
    monkeypatch.setenv("MPLBACKEND", "Agg")  # inherited by the kernel
    # Single-threaded BLAS: on this shared 2-core machine OpenBLAS threads oversubscribe the
    # cores and made the Padé cells ~30x slower (19.5 s against 0.6 s for 48 Lyapunov solves).
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.setenv(var, "1")


def _execute(nb, *, allow_errors: bool = False) -> float:
    """Run ``nb`` in place with the prelude and the figure check around it; seconds taken."""
    import nbformat
    from nbclient import NotebookClient

    nb.cells.insert(0, nbformat.v4.new_code_cell(PRELUDE))
    nb.cells.append(nbformat.v4.new_code_cell(CHECK_FIGURES))
    client = NotebookClient(nb, timeout=120, kernel_name="python3", allow_errors=allow_errors,
                            resources={"metadata": {"path": str(NB_DIR)}})
    t0 = time.perf_counter()
    client.execute()
    return time.perf_counter() - t0


def _stderr(nb) -> str:
    """Everything the cells wrote to stderr, less the known noise of KNOWN_STDERR."""
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", [])
                   if o.get("output_type") == "stream" and o.get("name") == "stderr")
    for key, _ in KNOWN_STDERR:  # the warning line and the source line printed after it
        text = re.sub(rf"[^\n]*{re.escape(key)}[^\n]*\n(?:  [^\n]*\n)?", "", text)
    return text.strip()


def test_harness_catches_warnings_and_unlabelled_axes(monkeypatch):
    # The checks above must be able to fail: a warning and an axis without units.
    import nbformat

    _kernel_env(monkeypatch)
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "import warnings\nimport matplotlib.pyplot as plt\n"
        "warnings.warn('deliberate warning')\n"
        "fig, ax = plt.subplots()\nax.plot([0, 1], [0, 1])\nax.set_xlabel('time')\n"
        "ax.set_ylabel('speed (m/s)')")])
    _execute(nb, allow_errors=True)
    assert "deliberate warning" in _stderr(nb)
    errors = [o for o in nb.cells[-1].outputs if o.get("output_type") == "error"]
    assert errors and "x label 'time' has no unit" in errors[0]["evalue"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path, monkeypatch):
    from nbclient.exceptions import CellExecutionError

    _kernel_env(monkeypatch)
    nb = _load(path)
    n_own = len(nb.cells)
    try:
        elapsed = _execute(nb)
    except CellExecutionError as exc:
        tail = _ANSI.sub("", str(exc))[-2500:]
        pytest.fail(f"{path.name}: {exc.ename}: {exc.evalue}\n...{tail}", pytrace=False)
    print(f"{path.name}: {n_own} cells executed in {elapsed:.1f} s")
    stderr = _stderr(nb)
    assert not stderr, f"{path.name} wrote to stderr (a warning?): {stderr[:400]}"
    assert elapsed < TIME_LIMIT_S, f"{path.name} took {elapsed:.1f} s (limit {TIME_LIMIT_S} s)"
