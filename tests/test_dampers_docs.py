"""The Python examples of docs/readme/dampers.md run as written."""

import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parent.parent / "docs" / "readme" / "dampers.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_doc_has_the_raw_statespace_example():
    assert any("ct.ss(" in b and "Vehicle(damper=damper" in b for b in BLOCKS)


@pytest.mark.parametrize("i", range(len(BLOCKS)))
def test_doc_example_runs(i, capsys):
    exec(compile(BLOCKS[i], f"{DOC.name}[block {i}]", "exec"), {})
    out = capsys.readouterr().out
    if "Vehicle(damper=damper" in BLOCKS[i]:
        assert out.splitlines()[0] == "18"
