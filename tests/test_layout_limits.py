"""Layout limits of the library: no source file over MAX_LINES lines.

A file that holds several jobs is split by job. The files that are over the limit today
are listed in ALLOWED, to be emptied as they are split; any other file over the limit
fails.
"""

from pathlib import Path

import ayd_ss

MAX_LINES = 700
PACKAGE = Path(ayd_ss.__file__).resolve().parent

ALLOWED = {
    "comfort/batched.py",
    "studies/report.py",
    "studies/sweep.py",
}
"""Files over the limit that are still to be split (paths relative to ``ayd_ss/``)."""


def _line_counts(root: Path = PACKAGE) -> dict[str, int]:
    return {p.relative_to(root).as_posix(): len(p.read_text(encoding="utf-8").splitlines())
            for p in sorted(root.rglob("*.py"))}


def test_the_package_under_test_is_this_tree():
    # the limit is checked on the files being edited, not on an installed copy
    assert (PACKAGE / "io" / "vehicle_file.py").is_file()


def test_no_new_file_over_the_limit():
    over = {path: n for path, n in _line_counts().items()
            if n > MAX_LINES and path not in ALLOWED}
    assert not over, (f"files over {MAX_LINES} lines: {over}; split them by job (the "
                      "allow-list is for files that predate the limit)")


def test_the_counter_sees_a_long_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "long.py").write_text("x = 1\n" * (MAX_LINES + 1), encoding="utf-8")
    (tmp_path / "short.py").write_text("x = 1\n" * MAX_LINES, encoding="utf-8")
    assert _line_counts(tmp_path) == {"short.py": MAX_LINES, "sub/long.py": MAX_LINES + 1}
