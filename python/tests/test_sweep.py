"""flexarm.sweep against `flexsim sweep run`: the same table, in this process and on a
concurrent.futures executor."""
import concurrent.futures
import csv
import math
import os

import numpy as np
import pytest

import flexarm
from conftest import ROOT, flexsim

PDS_STEP = os.path.join(ROOT, "data", "morita2002", "pds_step.yaml")


@pytest.fixture
def sweep_file(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(f"""base: {PDS_STEP}
set: {{solver.t_end: 0.3}}
grid:
  controller.kp: {{from: 5, to: 80, count: 3, scale: log}}
  controller.ks: [0, 2, -3]
metrics: [final_contact_force, overshoot, settling_time, peak_torque, spectral_abscissa, exit]
""")
    return path


def cli_table(sweep_file, tmp_path):
    code, out, err = flexsim("sweep", "run", sweep_file, "-o", tmp_path / "cli.csv", "--jobs", 1)
    assert code == 0, err
    with open(tmp_path / "cli.csv", newline="") as f:
        return list(csv.DictReader(f))


def assert_table(table, rows):
    assert list(table["id"]) == [int(r["id"]) for r in rows]
    for column in rows[0]:
        if column == "id":
            continue
        got = table[column]
        if column in ("controller.kp", "controller.ks", "message"):
            assert got == [r[column] for r in rows], column
        elif column == "exit":
            assert got.dtype == np.int64 and list(got) == [int(r[column]) for r in rows]
        else:
            want = np.array([math.nan if r[column] == "" else float(r[column]) for r in rows])
            assert np.array_equal(got, want, equal_nan=True), column


def test_sweep_here_equals_the_cli(sweep_file, tmp_path):
    rows = cli_table(sweep_file, tmp_path)
    table = flexarm.sweep(sweep_file)
    assert_table(table, rows)
    assert list(table["exit"]).count(2) == 3 and "controller.ks" in table["message"][2]


def test_sweep_on_a_process_pool_equals_the_cli(sweep_file, tmp_path):
    rows = cli_table(sweep_file, tmp_path)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        table = flexarm.sweep(sweep_file, executor=pool)
    assert_table(table, rows)


def test_a_bad_sweep_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(f"base: {PDS_STEP}\ngrid: {{controller.kp: []}}\n")
    with pytest.raises(flexarm.ConfigError, match=r"bad\.yaml:2:\d+: grid\.controller\.kp: an empty list"):
        flexarm.sweep(path)
