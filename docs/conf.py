"""Sphinx configuration for the ayd_ss documentation.

Build (warnings are errors):  python -m sphinx -W -b html docs docs/_build/html

Generated at build time, never committed (see ``_ext/ayd_docs.py``):
``api/index.rst`` (one autosummary entry per public name of the ``ayd_ss`` namespace) and
``notebooks/*.ipynb`` (converted from the jupytext files in ``../notebooks``, then executed
by myst-nb).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
sys.path.insert(0, str(HERE.parent))  # document the checkout being built, not an install

import ayd_ss  # noqa: E402

project = "ayd_ss"
author = "ayd_ss developers"
copyright = "ayd_ss developers, MIT licence"
release = version = ayd_ss.__version__

extensions = [
    "myst_nb",  # Markdown pages (MyST) and notebooks, executed at build time
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # serves MathJax from _static: the browser needs no network
    "numpydoc",
    "sphinx_codeautolink",  # names in code blocks link to their API pages
    "ayd_docs",  # this project's build steps and warning policy
    "ayd_cli",  # the CLI reference, generated from ayd_ss.cli.build_parser()
]

exclude_patterns = ["_build", "_ext", "_intersphinx", "**.ipynb_checkpoints", "jupyter_execute"]

# --- MyST -------------------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# --- notebooks (myst-nb) ------------------------------------------------------------------
# Markdown that a cell *outputs* (``_repr_markdown_`` tables) is parsed as MyST too: the
# default, CommonMark, has no tables and would show them as raw ``| a | b |`` text.
nb_render_markdown_format = "myst"

# Every notebook is executed on every build: a failing cell or anything written to stderr
# (a warning) fails the build under -W.
nb_execution_mode = os.environ.get("AYD_DOCS_NB_EXECUTION", "force")
# The kernels inherit this environment: with MPLBACKEND=Agg (as CI sets it for the tests)
# ipykernel keeps Agg instead of its inline backend and the pages get no figures. The
# build's own figures choose Agg themselves (docs/_ext/ayd_docs.py).
os.environ.pop("MPLBACKEND", None)
nb_execution_timeout = 180
nb_execution_raise_on_error = True
nb_output_stderr = "warn"
nb_merge_streams = True

# --- API reference ------------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()  # style is for ruff and review, not the build
numpydoc_xref_param_type = True
numpydoc_xref_ignore = {"optional", "default", "of", "or", "shape", "callable", "like",
                        "array", "array_like", "sequence", "mapping", "iterable", "N", "n"}
numpydoc_xref_aliases = {
    "StateSpace": "control.StateSpace",
    "ndarray": "numpy.ndarray",
    "Dataset": "xarray.Dataset",
    "DataArray": "xarray.DataArray",
    "Path": "pathlib.Path",
}

# --- cross references ----------------------------------------------------------------------
# The CI machine has no network, so nothing is fetched: each inventory is a small file in
# _intersphinx/, written by _intersphinx/make_inventories.py from names that exist in the
# installed packages (their documented URL patterns). Unknown names stay plain text
# (nitpicky is off); broken references *within* this site are still errors.
intersphinx_mapping = {
    name: (url, str(HERE / "_intersphinx" / f"{name}.inv"))
    for name, url in {
        "python": "https://docs.python.org/3/",
        "numpy": "https://numpy.org/doc/stable/",
        "scipy": "https://docs.scipy.org/doc/scipy/",
        "control": "https://python-control.readthedocs.io/en/latest/",
        "xarray": "https://docs.xarray.dev/en/stable/",
    }.items()
}
intersphinx_timeout = 1
nitpicky = False

# --- code blocks: names link to the API reference (sphinx-codeautolink) ----------------------
codeautolink_autodoc_inject = False
codeautolink_concat_default = True  # the blocks of a page run in order, like a session
codeautolink_warn_on_missing_inventory = False
codeautolink_warn_on_failed_resolve = False
# A block whose HTML codeautolink cannot match to its source (a doctest whose "# doctest:"
# flags Sphinx trims, an IPython cell) is shown without links; that is all it means.
suppress_warnings = ["codeautolink.match_block"]

# --- HTML ---------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"ayd_ss {release}"
html_static_path = ["_static"]
# readable figures (click to enlarge), room for 88 columns of code, padded result tables
html_css_files = ["ayd.css"]
html_js_files = ["ayd.js"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
# An explicit mode: with none, the theme's script logs "invalid theme mode" to the console.
html_context = {"default_mode": "light"}
# pages with no sub-pages: no (empty) section navigation on the left
html_sidebars = {page: [] for page in ("index", "getting-started", "cli", "model", "validation",
                                       "performance", "extending", "changelog")}
html_show_sourcelink = False
