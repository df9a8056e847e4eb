"""The curated top-level namespace: every name of ``ayd_ss.__all__`` is importable and
documented, the namespace holds no other public name, and the names that left it still
resolve with a DeprecationWarning."""

from __future__ import annotations

import ast
import importlib
import inspect
import sys
import types
import warnings

import pytest

import ayd_ss
from ayd_ss import _DEPRECATED

PUBLIC = list(ayd_ss.__all__)


def test_all_has_no_duplicates_and_names_exist():
    assert len(ayd_ss.__all__) == len(set(ayd_ss.__all__))
    missing = [n for n in ayd_ss.__all__ if not hasattr(ayd_ss, n)]
    assert not missing


def test_names_load_on_first_use_from_the_stub():
    # every name of the stub resolves to the object of the module the stub names
    for name, module in ayd_ss._WHERE.items():
        mod = importlib.import_module(module, "ayd_ss")
        assert getattr(ayd_ss, name) is getattr(mod, name), name
    assert set(ayd_ss._WHERE) == set(ayd_ss.__all__)
    assert set(dir(ayd_ss)) >= set(ayd_ss.__all__)


def test_star_import_gives_exactly_all():
    ns: dict = {}
    exec("from ayd_ss import *", ns)
    assert set(ns) - {"__builtins__"} == set(ayd_ss.__all__)
    assert isinstance(ayd_ss.__version__, str)


def test_no_public_name_outside_all():
    # every public attribute is either listed or a subpackage
    extra = [n for n, v in vars(ayd_ss).items() if not n.startswith("_")
             and n not in ayd_ss.__all__ and not isinstance(v, types.ModuleType)
             and n not in ("annotations", "ast", "importlib", "warnings", "Path")]
    assert not extra


def _attribute_doc(name: str, obj) -> str | None:
    """The attribute docstring (string after the assignment) or ``#:`` comment of a
    module-level constant, from the source of the module that defines it."""
    for mod in list(sys.modules.values()):
        if not getattr(mod, "__name__", "").startswith("ayd_ss.") or vars(mod).get(name) is not obj:
            continue
        try:
            src = inspect.getsource(mod)
        except (OSError, TypeError):
            continue
        body = ast.parse(src).body
        lines = src.splitlines()
        for i, node in enumerate(body):
            targets = (node.targets if isinstance(node, ast.Assign)
                       else [node.target] if isinstance(node, ast.AnnAssign) else [])
            if not any(isinstance(t, ast.Name) and t.id == name for t in targets):
                continue
            nxt = body[i + 1] if i + 1 < len(body) else None
            if (isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant)
                    and isinstance(nxt.value.value, str)):
                return nxt.value.value
            above = lines[node.lineno - 2].strip() if node.lineno >= 2 else ""
            if above.startswith("#:"):
                return above[2:]
    return None


@pytest.mark.parametrize("name", PUBLIC)
def test_every_public_name_is_documented(name):
    obj = getattr(ayd_ss, name)
    if inspect.isclass(obj) or inspect.isroutine(obj):
        doc = inspect.getdoc(obj) or ""
        # a dataclass without a docstring gets its signature, "Name(field, ...)"
        assert doc.strip() and not doc.startswith(f"{obj.__name__}("), name
    else:  # a constant: its own attribute docstring in the module that defines it
        doc = _attribute_doc(name, obj)
        assert doc and doc.strip(), f"{name} has no attribute docstring"


@pytest.mark.parametrize("name", sorted(_DEPRECATED))
def test_removed_names_warn_and_still_resolve(name):
    module = importlib.import_module(_DEPRECATED[name][0])
    pattern = rf"ayd_ss\.{name} is deprecated.*{module.__name__}"
    with pytest.warns(DeprecationWarning, match=pattern):
        obj = getattr(ayd_ss, name)
    assert obj is getattr(module, name)
    assert name not in ayd_ss.__all__ and name not in dir(ayd_ss)


def test_from_import_of_a_removed_name_warns():
    with pytest.warns(DeprecationWarning, match="grid_variances"):
        from ayd_ss import grid_variances  # noqa: F401


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no_such_name"):
        ayd_ss.no_such_name  # noqa: B018


def test_dead_members_warn():
    from ayd_ss.dampers import registry

    veh = ayd_ss.Vehicle()
    with pytest.warns(DeprecationWarning, match="has_anti_yaw"):
        assert veh.has_anti_yaw is True
    desc = veh.description
    with pytest.warns(DeprecationWarning, match="VehicleDescription.element"):
        assert desc.element(desc.elements[0].name) is desc.elements[0]
    with pytest.warns(DeprecationWarning, match="parameter_names"):
        assert registry.parameter_names("maxwell") == ["k", "c"]
    assert "parameter_names" not in registry.__all__


def test_current_names_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name in ayd_ss.__all__:
            getattr(ayd_ss, name)
