"""Output paths: exit 2, one line naming --out, checked before computing, nothing left
behind or outside the target, foreign files kept unless --force."""

from importlib.resources import files

import pytest

from ayd_ss.cli import main

MAXWELL_CSV = str(files("ayd_ss") / "data" / "synthetic_maxwell.csv")


@pytest.mark.parametrize("argv", [
    ["sweep", "--speed", "100", "--no-progress"],
    ["report", "--quick", "--jobs", "1", "--no-progress"],
])
@pytest.mark.parametrize("bad", ["file_parent", "missing_root"])
def test_unwritable_out_is_a_one_line_error(argv, bad, tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    out = blocker / "x.nc" if bad == "file_parent" else tmp_path / "no" / "such" / "dir" / "x"
    if bad == "missing_root":
        out = "/proc/forbidden/x.nc"
    code = main(argv + ["--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "--out" in err and "Traceback" not in err
    assert blocker.read_text() == "not a directory"


# -- issue 13 item 6: output paths are checked before computing ---------------------------
SWEEP = ["sweep", "--speed", "100", "--jobs", "1", "--no-progress"]
REPORT = ["report", "--quick", "--jobs", "1", "--no-progress"]
FIT = ["fit-damper", MAXWELL_CSV]


def _one_line_exit_2(argv, capsys, *named):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for text in named:
        assert text in err, err
    return err


@pytest.mark.parametrize("argv", [SWEEP, REPORT, FIT], ids=["sweep", "report", "fit-damper"])
@pytest.mark.parametrize("empty", ["", "   "])
def test_empty_out_is_refused(argv, empty, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _one_line_exit_2(argv + ["--out", empty], capsys, "--out")
    assert list(tmp_path.iterdir()) == []  # nothing written, not even in the cwd


@pytest.mark.parametrize("argv", [SWEEP, FIT], ids=["sweep", "fit-damper"])
def test_a_directory_where_a_file_is_expected_is_refused(argv, capsys, tmp_path):
    target = tmp_path / "results"
    target.mkdir()
    _one_line_exit_2(argv + ["--out", str(target)], capsys, "--out", "directory")
    # nothing beside the target either (the sweep used to create results.parts there)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]
    assert list(target.iterdir()) == []


@pytest.mark.parametrize("suffix", ["/", "/.", "/.."])
def test_a_path_without_a_file_name_writes_nothing_outside(suffix, capsys, tmp_path):
    inner = tmp_path / "inner"
    inner.mkdir()
    _one_line_exit_2(SWEEP + ["--out", str(inner) + suffix], capsys, "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["inner"]


def test_report_refuses_a_file_as_its_directory(capsys, tmp_path):
    f = tmp_path / "report.txt"
    f.write_text("mine")
    _one_line_exit_2(REPORT + ["--out", str(f)], capsys, "--out", "file")
    assert f.read_text() == "mine"


@pytest.mark.parametrize("argv", [SWEEP, FIT], ids=["sweep", "fit-damper"])
def test_a_foreign_file_is_not_overwritten_without_force(argv, capsys, tmp_path):
    f = tmp_path / "precious.nc"
    f.write_text("someone else's data\n")
    _one_line_exit_2(argv + ["--out", str(f)], capsys, "--out", "--force")
    assert f.read_text() == "someone else's data\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["precious.nc"]
    assert main(argv + ["--out", str(f), "--force"]) == 0
    assert f.read_text(errors="replace") != "someone else's data\n"


def test_our_own_finished_sweep_of_other_options_needs_force(capsys, tmp_path):
    out = tmp_path / "s.nc"
    assert main(SWEEP + ["--out", str(out)]) == 0
    other = ["sweep", "--speed", "150", "--jobs", "1", "--no-progress", "--out", str(out)]
    _one_line_exit_2(other, capsys, "--force")
    from ayd_ss.studies.sweep import load_sweep

    assert list(load_sweep(out).speed_kmh.values) != [150.0]  # the finished sweep is kept
    assert main(other + ["--force"]) == 0
    assert list(load_sweep(out).speed_kmh.values) == [150.0]


def test_report_does_not_overwrite_a_foreign_file(capsys, tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "table3.csv").write_text("my own table\n")
    (out / "notes.txt").write_text("unrelated\n")
    _one_line_exit_2(REPORT + ["--out", str(out)], capsys, "--out", "table3.csv", "--force")
    assert (out / "table3.csv").read_text() == "my own table\n"
    assert main(REPORT + ["--out", str(out), "--force"]) == 0
    assert (out / "table3.csv").read_text() != "my own table\n"
    assert (out / "notes.txt").read_text() == "unrelated\n"  # not ours: never touched
    assert main(REPORT + ["--out", str(out)]) == 0  # now the table is the report's own
