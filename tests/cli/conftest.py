"""Helpers shared by the command-line tests."""

from __future__ import annotations

import pytest

from ayd_ss.cli import main


def fails(capsys, argv, pattern):
    """Run ``ayd-ss argv``: exit code 2, one stderr line containing ``pattern``, no
    traceback. Returns that line."""
    with pytest.raises(SystemExit) as info:
        raise SystemExit(main(argv))
    assert info.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and pattern in lines[0] and "Traceback" not in err, err
    return lines[0]
