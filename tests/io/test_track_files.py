"""Track files (PSD table, measured profile): one reader in ayd_ss.io, the old paths re-export
it; errors name the file line of the offending row."""

from __future__ import annotations

import numpy as np
import pytest

import ayd_ss
from ayd_ss.excitation import measured, tabulated
from ayd_ss.excitation.track import track_spectrum
from ayd_ss.io import track_files
from ayd_ss.io.track_files import (
    PROFILE_COLUMNS,
    PSD_COLUMNS,
    read_psd_csv,
    track_csv_kind,
)


def test_old_paths_re_export_the_readers():
    assert tabulated.read_psd_csv is track_files.read_psd_csv is ayd_ss.read_psd_csv
    assert measured.read_profile_csv is track_files.read_profile_csv is ayd_ss.read_profile_csv
    assert tabulated.PSD_COLUMNS == PSD_COLUMNS == ("omega_rad_per_m", "psd_m2_per_rad_per_m")
    assert measured.PROFILE_COLUMNS == PROFILE_COLUMNS == ("distance_m", "irregularity_m")


def _table(path, rows, comment=True):
    text = ("# my track\n\n" if comment else "") + ",".join(PSD_COLUMNS) + "\n"
    path.write_text(text + "\n".join(f"{o!r},{s!r}" for o, s in rows) + "\n")
    return path


def test_kind_by_header(tmp_path):
    om = np.geomspace(0.01, 10.0, 30)
    p = _table(tmp_path / "t.csv", zip(om, track_spectrum("low").spatial_psd(om)))
    assert track_csv_kind(p) == "psd"
    q = tmp_path / "p.csv"
    q.write_text(",".join(PROFILE_COLUMNS) + "\n0,0\n")
    assert track_csv_kind(q) == "profile"
    r = tmp_path / "x.csv"
    r.write_text("a,b\n1,2\n")
    assert track_csv_kind(r) is None


def test_short_tables_name_their_bad_rows_by_file_line(tmp_path):
    # line 1 comment, 2 blank, 3 header, rows from line 4
    neg = _table(tmp_path / "neg.csv", [(0.01, 1e-6), (0.02, -1e-7), (0.04, 1e-8)])
    with pytest.raises(ValueError, match=r"^PSD table .*neg.csv: line 5: psd=-1e-07 is not "
                                         r"allowed"):
        read_psd_csv(neg)
    uns = _table(tmp_path / "uns.csv", [(0.01, 1e-6), (0.04, 1e-7), (0.02, 1e-8)])
    with pytest.raises(ValueError, match=r"uns.csv: line 6: omega=0.02 is not allowed: expected "
                                         r"wavenumbers strictly increasing \(line 5 has 0.04\)"):
        read_psd_csv(uns)
    short = _table(tmp_path / "short.csv", [(0.01, 1e-6), (0.02, 1e-7)])
    with pytest.raises(ValueError, match=r"short.csv: a table of 2 rows is not allowed: "
                                         r"expected at least 5"):
        read_psd_csv(short)
