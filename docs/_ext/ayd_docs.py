"""Build steps and warning policy of the ayd_ss documentation (a small Sphinx extension).

At ``config-inited`` (before autosummary writes its stubs):

* ``api/index.rst`` is written from the ``ayd_ss`` namespace: every public name (no leading
  underscore) gets an autosummary entry, grouped by the subpackage that defines it, so a
  name re-exported in ``ayd_ss/__init__.py`` appears without editing the docs;
* every jupytext notebook ``notebooks/NN_*.py`` is converted to ``docs/notebooks/NN_*.ipynb``
  (no outputs), which myst-nb then executes.

Warning policy: the build runs with ``-W``, and every warning is an error, including a
docutils or numpydoc complaint inside a docstring (the docstrings are part of the site).
This extension installs no filter; the fix for a docstring warning is in the docstring.
``nitpicky`` is off (the docstrings' parameter types name many things that have no page),
but on the pages written for users (everything outside ``api/``) a Python role naming an
``ayd_ss`` object that has no API entry, ``{func}`ayd_ss.no_such_name```, is a warning:
a guide's link to the reference cannot silently become plain text.
"""

from __future__ import annotations

import importlib
import inspect
import logging
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
NOTEBOOK_SRC = ROOT / "notebooks"
NOTEBOOK_OUT = DOCS / "notebooks"
API_OUT = DOCS / "api" / "index.rst"

# Section titles for the subpackages, in reading order (the data flow).
GROUPS = {
    "model": "Vehicle model",
    "dampers": "Damper models",
    "excitation": "Track, profiles and wheelset delays",
    "weighting": "Comfort weighting (EN 12299)",
    "comfort": "Ride comfort",
    "io": "Measured signals",
    "studies": "Studies and the report",
}
OTHER = "Errors, warnings and other names"

# Modules that the guides and notebooks import from (``from ayd_ss.lateral.plots import
# ...``): each gets a page with the names it defines, including those that the top-level
# namespace does not re-export (``assemble``, ``plot_root_locus``, ...).
MODULES = (
    "ayd_ss.model.vehicle", "ayd_ss.model.assembly", "ayd_ss.model.layout",
    "ayd_ss.model.modal", "ayd_ss.model.drawing", "ayd_ss.dampers.fitting",
    "ayd_ss.excitation.track", "ayd_ss.excitation.delays", "ayd_ss.weighting.filters",
    "ayd_ss.comfort.model", "ayd_ss.comfort.methods", "ayd_ss.comfort.simulate",
    "ayd_ss.lateral.model", "ayd_ss.lateral.stability", "ayd_ss.lateral.comfort",
    "ayd_ss.lateral.plots", "ayd_ss.studies.sweep", "ayd_ss.studies.optimum",
    "ayd_ss.studies.plots", "ayd_ss.explorer", "ayd_ss.dampers.passivity",
    "ayd_ss.dampers.reduction", "ayd_ss.dampers.registry", "ayd_ss.comfort.batched",
    "ayd_ss.comfort.caches", "ayd_ss.weighting.wd", "ayd_ss.comfort.equivalent_linear",
    "ayd_ss.lateral.describing_function",
)
MODULES_OUT = DOCS / "api" / "modules"
# Subpackages that the guides import from (``from ayd_ss.dampers import Maxwell``): each
# gets a page listing every public name it offers, linked to where that name is documented
# (its top-level entry or a module page above); a name documented nowhere else is
# documented on the subpackage page itself (``ayd_ss.dampers.law_dynamic_stiffness``).
SUBPACKAGES = ("ayd_ss.dampers", "ayd_ss.lateral")


def public_names() -> list[str]:
    """Every public name of the ``ayd_ss`` namespace (no leading underscore, no modules)."""
    pkg = importlib.import_module("ayd_ss")
    names = getattr(pkg, "__all__", None) or [n for n in vars(pkg) if not n.startswith("_")]
    return sorted(n for n in names if not inspect.ismodule(getattr(pkg, n)))


def _group(name: str) -> tuple[str, str]:
    """(section title, autosummary entry) of a public name.

    A constant (a dict, a number) is listed under the module that defines it, where its
    docstring is (``NAME = ...`` then a string literal): autodoc reads such a docstring from
    the source of the module it is given, and ``ayd_ss/__init__.py`` only imports it.
    """
    obj = getattr(importlib.import_module("ayd_ss"), name)
    is_data = not (inspect.isclass(obj) or callable(obj))
    module = None if is_data else getattr(obj, "__module__", None)
    if module is None:  # data: find the submodule that defines it
        for sub in GROUPS:
            mod = importlib.import_module(f"ayd_ss.{sub}")
            for m in [mod, *(getattr(mod, a) for a in dir(mod)
                             if inspect.ismodule(getattr(mod, a)))]:
                if getattr(m, name, None) is obj and m.__name__.startswith("ayd_ss."):
                    module = m.__name__
                    if _defines(m, name):
                        break
            if module:
                break
    parts = (module or "").split(".")
    title = GROUPS.get(parts[1], OTHER) if len(parts) > 1 else OTHER
    # relative to ``.. currentmodule:: ayd_ss`` (autosummary refuses the full name)
    entry = f"~{module.removeprefix('ayd_ss.')}.{name}" if is_data and module else name
    return title, entry


def _defines(module, name: str) -> bool:
    """Whether the source of ``module`` assigns ``name`` at top level."""
    try:
        source = inspect.getsource(module)
    except (OSError, TypeError):
        return False
    return any(line.startswith((f"{name} =", f"{name}:")) for line in source.splitlines())


def write_api_page() -> int:
    groups: dict[str, list[str]] = {}
    for name in public_names():
        title, entry = _group(name)
        groups.setdefault(title, []).append(entry)
    lines = [
        ".. This file is generated by docs/_ext/ayd_docs.py at every build; do not edit.",
        "",
        "API reference",
        "=============",
        "",
        "Every public name of the ``ayd_ss`` namespace (``from ayd_ss import ...``), grouped",
        "by the subpackage that defines it. The list is generated from the package at build",
        "time. The physics behind each name is in :doc:`../model`.",
        "",
        ".. py:module:: ayd_ss",
        "",
        ".. currentmodule:: ayd_ss",
        "",
    ]
    for title in [*GROUPS.values(), OTHER]:
        if title not in groups:
            continue
        lines += [title, "-" * len(title), "", ".. autosummary::", "   :toctree: generated",
                  "   :nosignatures:", ""]
        lines += [f"   {n}" for n in groups[title]]
        lines.append("")
    # constants listed above under their module: not documented twice on its page
    listed = {e.removeprefix("~") for entries in groups.values() for e in entries
              if e.startswith("~")}
    modules = write_module_pages(listed)
    modules = write_subpackage_pages() + modules
    title = "Modules"
    lines += [title, "-" * len(title), "",
              "The modules that the guides import from, with every name they define.", "",
              ".. toctree::", "   :maxdepth: 1", ""]
    lines += [f"   modules/{m}" for m in modules]
    lines.append("")
    _write(API_OUT, "\n".join(lines))
    return sum(map(len, groups.values()))


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")  # rewrite only on change: no rebuild churn


def write_module_pages(listed: set[str]) -> list[str]:
    made = []
    for name in MODULES:
        try:
            importlib.import_module(name)
        except ImportError:
            continue  # listed ahead of a module that this checkout does not have
        title = f"``{name}``"
        short = name.removeprefix("ayd_ss.")
        skip = {e.rsplit(".", 1)[1] for e in listed if e.rsplit(".", 1)[0] == short}
        # names a package re-exports from its own modules that have their own page in the
        # top-level reference (``ayd_ss.studies.sweep.Execution`` is ``ayd_ss.Execution``)
        mod = importlib.import_module(name)
        top = set(getattr(importlib.import_module("ayd_ss"), "__all__", ()))
        skip |= {n for n in getattr(mod, "__all__", ()) if n in top
                 and getattr(getattr(mod, n, None), "__module__", name) != name}
        skip = sorted(skip)
        options = ["   :members:"] + ([f"   :exclude-members: {', '.join(skip)}"] if skip else [])
        _write(MODULES_OUT / f"{name}.rst", "\n".join([
            ".. This file is generated by docs/_ext/ayd_docs.py at every build; do not edit.",
            "", title, "=" * len(title), "", f".. automodule:: {name}", *options, ""]))
        made.append(name)
    keep = {MODULES_OUT / f"{m}.rst" for m in (*made, *SUBPACKAGES)}
    for stale in set(MODULES_OUT.glob("*.rst")) - keep:
        stale.unlink()
    return made


def _home(obj, name: str, sub: str) -> str | None:
    """Where ``obj`` (public name ``name`` of subpackage ``sub``) is documented, if anywhere:
    its top-level entry, or the module page of the module that defines it."""
    top = importlib.import_module("ayd_ss")
    if name in getattr(top, "__all__", ()) and getattr(top, name) is obj:
        return f"ayd_ss.{name}"
    is_data = not (inspect.isclass(obj) or callable(obj))
    for module in MODULES:
        if not module.startswith(sub + "."):
            continue
        mod = importlib.import_module(module)
        if getattr(mod, name, None) is not obj:
            continue
        # its module page documents what it defines and what its ``__all__`` re-exports
        if _defines(mod, name) or (not is_data and (
                getattr(obj, "__module__", None) == module or name in getattr(mod, "__all__", ()))):
            return f"{module}.{name}"
    return None


def _data_doc(sub: str, name: str) -> str:
    """The docstring written under ``name = ...`` in the submodule of ``sub`` defining it."""
    import pkgutil

    from sphinx.pycode import ModuleAnalyzer

    pkg = importlib.import_module(sub)
    for info in pkgutil.iter_modules(pkg.__path__, sub + "."):
        mod = importlib.import_module(info.name)
        if _defines(mod, name):
            docs = ModuleAnalyzer.for_module(info.name).find_attr_docs()
            return "\n".join(docs.get(("", name), [])).strip()
    return ""


def write_subpackage_pages() -> list[str]:
    made = []
    for sub in SUBPACKAGES:
        pkg = importlib.import_module(sub)
        names = sorted(n for n in vars(pkg) if not n.startswith("_")
                       and not inspect.ismodule(getattr(pkg, n)))
        title = f"``{sub}``"
        table, here = [], []
        for name in names:
            obj = getattr(pkg, name)
            home = _home(obj, name, sub)
            if home is None:
                here.append((name, obj))
                if not (inspect.isclass(obj) or callable(obj)):
                    continue  # a constant documented below: autosummary would show its type's doc
            # relative to ``.. currentmodule:: ayd_ss`` (autosummary refuses the full name)
            table.append(f"   ~{(home or f'{sub}.{name}').removeprefix('ayd_ss.')}")
        lines = [
            ".. This file is generated by docs/_ext/ayd_docs.py at every build; do not edit.",
            "", title, "=" * len(title), "", f".. automodule:: {sub}", "",
            f"Every public name of ``{sub}`` (``from {sub} import ...``), linked to its entry;",
            "the constants and names documented nowhere else follow the table.",
            "", ".. currentmodule:: ayd_ss", "", ".. autosummary::", "   :nosignatures:", "",
            *table, "", f".. currentmodule:: {sub}", ""]
        for name, obj in here:
            full = f"{sub}.{name}"
            if inspect.isclass(obj):
                lines += [f".. autoclass:: {full}", "   :members:", ""]
            elif callable(obj):
                lines += [f".. autofunction:: {full}", ""]
            else:
                lines += [f".. py:data:: {name}", f"   :value: {obj!r}", "",
                          *[f"   {ln}" if ln else "" for ln in
                            (_data_doc(sub, name) or "(no description)").splitlines()], ""]
        _write(MODULES_OUT / f"{sub}.rst", "\n".join(lines))
        made.append(sub)
    return made


def convert_notebooks() -> list[Path]:
    import jupytext
    import nbformat

    NOTEBOOK_OUT.mkdir(exist_ok=True)
    made = []
    for src in sorted(NOTEBOOK_SRC.glob("[0-9][0-9]_*.py")):
        nb = jupytext.read(src, fmt="py:percent")
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nb.metadata.pop("jupytext", None)
        out = NOTEBOOK_OUT / f"{src.stem}.ipynb"
        text = nbformat.writes(nb)
        if not out.exists() or out.read_text(encoding="utf-8") != text:
            out.write_text(text, encoding="utf-8")
        made.append(out)
    for stale in set(NOTEBOOK_OUT.glob("*.ipynb")) - set(made):
        stale.unlink()  # a notebook removed from notebooks/ leaves the site too
    return made


GALLERY_OUT = DOCS / "gallery.md"
LAYOUT_OUT = DOCS / "_static" / "vehicle-layout.png"


def _notebook_summary(src: Path) -> tuple[str, str]:
    """(title, what it shows) of a notebook: its first heading, and its row of the table
    on the Tutorials page (plain text: the gallery is raw HTML), or nothing."""
    import html
    import re

    first = src.read_text(encoding="utf-8").split("\n# #", 1)[1].split("\n", 1)[0]
    title = first.strip("# ").split("—", 1)[-1].strip()
    row = re.search(rf"^\| `{re.escape(src.name)}` \| (.*) \|$",
                    (DOCS / "tutorials.md").read_text(encoding="utf-8"), flags=re.M)
    text = row.group(1) if row else ""
    # a MyST role shows its title, or its target (``~`` keeps the last name only)
    text = re.sub(r"\{[\w:-]+\}`([^`<]*?)\s*<[^>`]*>`", r"\1", text)
    text = re.sub(r"\{[\w:-]+\}`~?([^`]*)`",
                  lambda m: m.group(1).rsplit(".", 1)[-1] if m.group(0).count("~") else m.group(1),
                  text)
    return title, html.escape(re.sub(r"[`*$]", "", text))


def write_gallery(notebooks: list[Path]) -> None:
    """The gallery page: a card per notebook (thumbnail, title, summary, .ipynb download).

    The thumbnails are the first figure of each executed notebook, copied into the built
    site when the build finishes (:func:`_copy_thumbnails`).
    """
    lines = [
        "% This file is generated by docs/_ext/ayd_docs.py at every build; do not edit.",
        "", "# Gallery of examples", "",
        "Every tutorial notebook, executed when this site was built. Click a picture to open",
        "the notebook's page; download it as a Jupyter notebook (`.ipynb`, without outputs:",
        "run it yourself) with the link under it. The same notebooks are plain-text files in",
        "`notebooks/` of the repository ({doc}`tutorials`).", "",
        "```{raw} html", '<div class="ayd-gallery">']
    for nb in notebooks:
        title, summary = _notebook_summary(NOTEBOOK_SRC / f"{nb.stem}.py")
        href = f"notebooks/{nb.stem}.html"
        lines += [
            '<div class="ayd-card">',
            f'<a href="{href}"><img src="_images/gallery-{nb.stem}.png" '
            f'alt="first figure of {title}"></a>',
            f'<p><a href="{href}"><b>{nb.stem[:2]}. {title}</b></a></p>',
            f"<p>{summary}</p>", "</div>"]
    lines += ["</div>", "```", "", "## Downloads", ""]
    for nb in notebooks:
        title, _ = _notebook_summary(NOTEBOOK_SRC / f"{nb.stem}.py")
        lines.append(f"- {title}: {{download}}`{nb.stem}.ipynb <notebooks/{nb.stem}.ipynb>`")
    lines.append("")
    _write(GALLERY_OUT, "\n".join(lines))


def write_layout_figure() -> None:
    """``_static/vehicle-layout.png``: the paper's car drawn by ``Vehicle.plot_layout``."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ayd_ss import Vehicle

    ax = Vehicle().plot_layout()
    ax.figure.savefig(LAYOUT_OUT, dpi=110)
    plt.close(ax.figure)


def write_lateral_figures() -> None:
    """The lateral guide's figures, drawn by the code its page shows (guide/lateral.md)."""
    import matplotlib.pyplot as plt
    import numpy as np

    from ayd_ss import best_design, design_map
    from ayd_ss.lateral import LateralVehicle, critical_speed, eigen_sweep
    from ayd_ss.lateral.plots import plot_design_map, plot_root_locus

    bare = LateralVehicle(damper=None)  # no anti-yaw dampers: it hunts below 600 km/h
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    plot_root_locus(eigen_sweep(bare, np.arange(20.0, 601.0, 5.0)), ax=ax,
                    critical=critical_speed(bare))
    fig.savefig(DOCS / "_static" / "lateral-root-locus.png", dpi=110)
    plt.close(fig)
    ds = design_map(np.logspace(6, 8, 9), np.logspace(4.5, 6.5, 9), step_kmh=10.0)
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    plot_design_map(ds, ax=ax, min_critical_speed_kmh=400.0, design=best_design(ds, 400.0))
    fig.savefig(DOCS / "_static" / "lateral-design-map.png", dpi=110)
    plt.close(fig)


def _copy_thumbnails(app, exc) -> None:
    """Copy each notebook page's first figure to ``_images/gallery-NN_name.png``."""
    import re
    import shutil

    if exc is not None or app.builder.name != "html":
        return
    out = Path(app.outdir)
    for nb in sorted(NOTEBOOK_OUT.glob("*.ipynb")):
        page = out / "notebooks" / f"{nb.stem}.html"
        dest = out / "_images" / f"gallery-{nb.stem}.png"
        dest.parent.mkdir(exist_ok=True)
        src = None
        if page.exists():
            m = re.search(r'<img[^>]+src="\.\./(_images/[^"]+\.png)"',
                          page.read_text(encoding="utf-8"))
            src = out / m.group(1) if m else None
        # a site built without executing the notebooks has no figures: the model drawing
        shutil.copyfile(src if src and src.exists() else out / "_static" / LAYOUT_OUT.name,
                        dest)


def _on_config_inited(app, config) -> None:
    n = write_api_page()
    nbs = convert_notebooks()
    write_gallery(nbs)
    write_layout_figure()
    write_lateral_figures()
    logging.getLogger("sphinx.ayd_docs").info(
        "ayd_docs: %d public names, %d notebooks", n, len(nbs))


def _unresolved_api_name(app, env, node, contnode):
    """Warn for a Python role on a user page whose ``ayd_ss...`` target has no entry.

    Connected last (priority 900): intersphinx and the Python domain have had their turn.
    """
    target = node.get("reftarget", "")
    if (node.get("refdomain") == "py" and target.split(".", 1)[0] == "ayd_ss"
            and not node.get("refdoc", "").startswith("api/")):
        from sphinx.util import logging as sphinx_logging  # warnings that -W turns into errors

        sphinx_logging.getLogger(__name__).warning(
            "%s role target %r has no entry in the API reference", node.get("reftype"),
            target, location=node)
    return None


def setup(app):
    # config-inited: before autosummary generates its stubs at builder-inited
    app.connect("config-inited", _on_config_inited)
    app.connect("build-finished", _copy_thumbnails)
    app.connect("missing-reference", _unresolved_api_name, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
