"""Write the small intersphinx inventories in this folder (run it after changing NAMES).

The CI machine has no network, so the documentation build cannot download the
``objects.inv`` of Python, numpy, scipy, python-control and xarray. Instead this script
writes, for each project, an inventory of the few names these docs refer to, with the
URL pattern each project's documentation uses. Every name is imported first, so an
inventory never lists a name that does not exist in the installed version. A name that
is not listed simply stays plain text in the docs (``nitpicky`` is off).

    python docs/_intersphinx/make_inventories.py
"""

from __future__ import annotations

import importlib
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent

# project -> (version module, {name: (role, uri)}); "$" in a uri stands for the name.
_GEN = "reference/generated/$.html"
NAMES: dict[str, tuple[str, dict[str, tuple[str, str]]]] = {
    "python": ("sys", {
        **{n: ("class", "library/functions.html#$") for n in ("float", "int", "bool")},
        **{n: ("class", "library/stdtypes.html#$") for n in ("str", "list", "dict", "tuple",
                                                              "set", "bytes")},
        **{n: ("exception", "library/exceptions.html#$") for n in (
            "ValueError", "TypeError", "RuntimeError", "KeyError", "OSError",
            "Warning", "UserWarning", "RuntimeWarning", "KeyboardInterrupt")},
        "None": ("data", "library/constants.html#$"),
        "pathlib.Path": ("class", "library/pathlib.html#$"),
        "os.PathLike": ("class", "library/os.html#$"),
        "concurrent.futures.Executor": ("class", "library/concurrent.futures.html#$"),
        "collections.abc.Sequence": ("class", "library/collections.abc.html#$"),
        "collections.abc.Mapping": ("class", "library/collections.abc.html#$"),
        "collections.abc.Iterable": ("class", "library/collections.abc.html#$"),
        "dataclasses.dataclass": ("function", "library/dataclasses.html#$"),
        "warnings.warn": ("function", "library/warnings.html#$"),
        "True": ("data", "library/constants.html#$"),
        "False": ("data", "library/constants.html#$"),
        "callable": ("function", "library/functions.html#$"),
        # labels and glossary terms that numpydoc's type cross-references point to
        "std:label:bltin-boolean-values": ("Boolean Values", "library/stdtypes.html#$"),
        "std:term:sequence": ("sequence", "glossary.html#term-sequence"),
        "std:term:iterable": ("iterable", "glossary.html#term-iterable"),
        "std:term:generator": ("generator", "glossary.html#term-generator"),
    }),
    "numpy": ("numpy", {
        "numpy.ndarray": ("class", _GEN),
        "std:term:array_like": ("array_like", "glossary.html#term-array_like"),
        "std:label:arrays.scalars": ("Scalars", "reference/arrays.scalars.html#$"),
        "numpy.random.Generator": ("class", "reference/random/generator.html#$"),
        "numpy.random.default_rng": ("function", "reference/random/generator.html#$"),
        **{f"numpy.{n}": ("function", _GEN) for n in (
            "logspace", "linspace", "asarray", "allclose", "trapezoid", "interp", "roots")},
    }),
    "scipy": ("scipy", {
        **{f"scipy.{n}": ("function", _GEN) for n in (
            "linalg.solve_continuous_lyapunov", "linalg.expm", "linalg.eig",
            "optimize.least_squares", "optimize.minimize_scalar", "optimize.nnls",
            "optimize.linear_sum_assignment", "signal.lsim", "signal.welch",
            "linalg.expm_frechet", "optimize.minimize", "optimize.brentq",
            "integrate.solve_ivp")},
        "scipy.stats.norm": ("data", _GEN),
    }),
    "control": ("control", {
        **{f"control.{n}": ("class", "generated/$.html") for n in (
            "StateSpace", "TransferFunction", "InputOutputSystem")},
        **{f"control.{n}": ("function", "generated/$.html") for n in (
            "ss", "tf", "interconnect", "bode_plot", "pade", "norm", "lyap", "series",
            "feedback", "forced_response", "poles", "zeros", "ss2tf")},
    }),
    "xarray": ("xarray", {
        "xarray.Dataset": ("class", "generated/$.html"),
        "xarray.DataArray": ("class", "generated/$.html"),
        "xarray.open_dataset": ("function", "generated/$.html"),
    }),
}


def _exists(name: str) -> bool:
    if name.startswith("std:") or name in ("None", "True", "False") or "." not in name:
        return True  # builtins
    parts = name.split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for p in parts[i:]:
                obj = getattr(obj, p)
        except AttributeError:
            return False
        return True
    return False


def write(project: str) -> Path:
    vmod, names = NAMES[project]
    mod = importlib.import_module(vmod)
    version = ".".join(map(str, mod.version_info[:2])) if project == "python" else getattr(
        mod, "__version__", "")
    missing = [n for n in names if not _exists(n)]
    if missing:
        raise SystemExit(f"{project}: these names do not exist: {missing}")
    lines = []
    for n, (role, uri) in sorted(names.items()):
        if n.startswith("std:"):  # (display name, uri) of a label or glossary term
            _, kind, key = n.split(":", 2)
            lines.append(f"{key} std:{kind} -1 {uri.replace('$', key)} {role}\n")
        else:
            # Sphinx expands "$" only at the end of a uri: spell any other out
            uri = uri if uri.endswith("$") else uri.replace("$", n)
            lines.append(f"{n} py:{role} 1 {uri} -\n")
    body = "".join(lines)
    head = (f"# Sphinx inventory version 2\n# Project: {project}\n# Version: {version}\n"
            "# The remainder of this file is compressed using zlib.\n")
    out = HERE / f"{project}.inv"
    out.write_bytes(head.encode() + zlib.compress(body.encode()))
    return out


if __name__ == "__main__":
    for p in NAMES:
        print(write(p))
