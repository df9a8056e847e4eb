"""``import ayd_ss`` and the CLI's quick commands load no plotting or control package.

python-control imports ``matplotlib.pyplot`` and ``scipy.signal`` (together about 2.5 s
on a 2-core machine); the closed-form comfort path needs neither, so they are imported
where a ``StateSpace`` or a figure is made (``ayd_ss._lazy``).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

HEAVY = ("control", "matplotlib", "matplotlib.pyplot", "scipy.signal", "scipy.stats",
         "xarray", "ipywidgets")

PROBE = """
import json, sys, io, contextlib
{body}
print(json.dumps({{m: m in sys.modules for m in {heavy!r}}}))
"""


def _loaded(body: str) -> dict[str, bool]:
    code = PROBE.format(body=body, heavy=HEAVY)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=300)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_loads_no_heavy_package():
    loaded = _loaded("import ayd_ss")
    assert not any(loaded.values()), {m for m, v in loaded.items() if v}


@pytest.mark.parametrize("argv", [["nmv", "--speed", "300"], ["eig"]])
def test_quick_commands_load_no_heavy_package(argv):
    body = ("from ayd_ss.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    assert main({argv!r}) == 0")
    loaded = _loaded(body)
    assert not any(loaded.values()), {m for m, v in loaded.items() if v}


def test_statespace_still_returned():
    # the lazy module is python-control itself once used
    import control as ct

    from ayd_ss import Vehicle

    assert isinstance(Vehicle().system(), ct.StateSpace)


def test_is_statespace_without_control_loaded():
    from ayd_ss._lazy import is_statespace

    assert not is_statespace(object())
    import control as ct

    assert is_statespace(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]))


def test_z95_is_the_gaussian_quantile():
    from scipy.special import ndtri

    from ayd_ss.comfort.formulas import Z95

    assert Z95 == float(ndtri(0.95))


# Each module is imported by its own child of a fresh interpreter that has loaded no ayd_ss
# module, only the third-party packages the library builds on (their import is most of the
# cost, and it cannot change the order in which ayd_ss modules load). A child is a forked
# copy of that interpreter, so every module is still the first ayd_ss module imported in it.
FORKED_IMPORTS = """
import importlib, json, os, sys, traceback
for base in {base!r}:
    try:
        importlib.import_module(base)
    except ImportError:  # an optional extra that is not installed
        pass
assert not [m for m in sys.modules if m.split(".")[0] == "ayd_ss"]
running, bad = {{}}, []

def reap():
    pid, status = os.wait()
    name, r = running.pop(pid)
    with os.fdopen(r) as fh:
        err = fh.read()
    if status:
        bad.append([name, (err.strip().splitlines() or [str(status)])[-1]])

for name in json.loads(sys.stdin.read()):
    if len(running) >= 2:  # two at a time, one per core
        reap()
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        try:
            importlib.import_module(name)
            code = 0
        except BaseException:
            os.write(w, traceback.format_exc()[-2000:].encode())
            code = 1
        os._exit(code)
    os.close(w)
    running[pid] = (name, r)
while running:
    reap()
print(json.dumps(bad))
"""
BASE = ("numpy", "scipy.linalg", "scipy.signal", "scipy.special", "scipy.stats",
        "scipy.optimize", "scipy.integrate", "scipy.interpolate", "control",
        "matplotlib.pyplot", "xarray")


@pytest.mark.skipif(not hasattr(os, "fork"), reason="forks the fresh interpreter")
def test_every_module_imports_first_in_a_fresh_interpreter():
    # with a lazy top level, any module may be the first one imported: none may depend on
    # another having been imported before it (an import cycle shows only in that order)
    import pkgutil

    import ayd_ss

    mods = sorted(m.name for m in pkgutil.walk_packages(ayd_ss.__path__, "ayd_ss.")
                  if not m.name.endswith("__main__"))
    out = subprocess.run([sys.executable, "-c", FORKED_IMPORTS.format(base=BASE)],
                         input=json.dumps(mods), capture_output=True, text=True, check=True,
                         timeout=600)
    bad = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(mods) > 100 and not bad, bad
