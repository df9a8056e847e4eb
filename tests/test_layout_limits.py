"""Layout limits of the library: no source file over MAX_LINES lines.

A file that holds several jobs is split by job; no file is over the limit.
"""

from pathlib import Path

import ayd_ss

MAX_LINES = 700
PACKAGE = Path(ayd_ss.__file__).resolve().parent

def _line_counts(root: Path = PACKAGE) -> dict[str, int]:
    return {p.relative_to(root).as_posix(): len(p.read_text(encoding="utf-8").splitlines())
            for p in sorted(root.rglob("*.py"))}


def test_the_package_under_test_is_this_tree():
    # the limit is checked on the files being edited, not on an installed copy
    assert (PACKAGE / "io" / "vehicle_file.py").is_file()


def test_no_file_over_the_limit():
    over = {path: n for path, n in _line_counts().items() if n > MAX_LINES}
    assert not over, f"files over {MAX_LINES} lines: {over}; split them by job"


def test_the_counter_sees_a_long_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "long.py").write_text("x = 1\n" * (MAX_LINES + 1), encoding="utf-8")
    (tmp_path / "short.py").write_text("x = 1\n" * MAX_LINES, encoding="utf-8")
    assert _line_counts(tmp_path) == {"short.py": MAX_LINES, "sub/long.py": MAX_LINES + 1}
