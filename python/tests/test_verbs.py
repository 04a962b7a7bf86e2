"""Every verb through the module against the CLI on the shipped configs: the same JSON keys and
values, the same trace, to the last bit; a config the CLI refuses (exit 2) raises ConfigError
with the CLI's message."""
import csv
import json
import os

import numpy as np
import pytest

import flexarm
from conftest import CONFIGS, ROOT, as_module_gives, assert_same, config_id, flexsim

# The continuum's poles take seconds per config: one config per model for those.
CONTINUUM = [os.path.join(ROOT, "data", p) for p in ("morita2002/pds_step.yaml", "endo/step.yaml",
                                                     "arm/aluminium_strip.yaml", "morita2002/pds_sampled_1khz.yaml")]
SHORT = {"solver.t_end": 0.5}  # as scripts/compare-flexsim.sh: every config's start, where the checks bite


def compare_verb(call, args, skip=()):
    """`call()` against `flexsim ARGS --format json`."""
    code, out, err = flexsim(*args, "--format", "json")
    if code == 0:
        got = call()
        assert_same(got, as_module_gives(json.loads(out)), skip=skip)
    else:
        assert code == 2, err
        with pytest.raises(flexarm.ConfigError) as e:
            call()
        assert "flexsim: " + str(e.value) in err


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_equilibrium(config):
    compare_verb(lambda: flexarm.equilibrium(config), ["equilibrium", config])


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
@pytest.mark.parametrize("hub", ["locked", "free"])
def test_modes(config, hub):
    compare_verb(lambda: flexarm.modes(config, hub=hub, count=12), ["modes", config, "--hub", hub, "--count", 12])


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_modes_exact(config):
    compare_verb(lambda: flexarm.modes(config, exact=True), ["modes", config, "--exact"])


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_spectrum(config):
    compare_verb(lambda: flexarm.spectrum(config), ["spectrum", config])


@pytest.mark.parametrize("config", [c for c in CONFIGS if "sampled" in c], ids=config_id)
def test_spectrum_sample_periods(config):
    compare_verb(lambda: flexarm.spectrum(config, sample_periods=[1e-3, 4e-3, 2e-2]),
                 ["spectrum", config, "--sample-periods", "0.001,0.004,0.02"])


@pytest.mark.parametrize("config", CONTINUUM, ids=config_id)
def test_spectrum_exact(config):
    compare_verb(lambda: flexarm.spectrum(config, exact=True, count=20), ["spectrum", config, "--exact", "--count", 20])


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_trace(result, path):
    header, rows = read_csv(path)
    assert result.columns == header
    for j, name in enumerate(header):
        assert np.array_equal(result[name], np.array([float(r[j]) for r in rows])), name


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_run(config, tmp_path):
    cli = tmp_path / "cli.csv"
    code, out, err = flexsim("run", config, "-o", cli, "--format", "json", "--set", "solver.t_end=0.5")
    if code != 0:
        assert code == 2, err
        with pytest.raises(flexarm.ConfigError) as e:
            flexarm.run(config, set=SHORT)
        assert "flexsim: " + str(e.value) in err
        return
    result = flexarm.run(config, set=SHORT)
    assert_trace(result, cli)
    want = as_module_gives(json.loads(out))
    # Paths: the module's trace is in memory; the wall time is the run's own.
    assert_same(result.summary, want, skip=("wall_seconds", "trace", "file", "events_file"))
    assert result.summary["trace"] is None
    # The same bytes written, and a sidecar beside them as run writes.
    written = result.write_csv(tmp_path / "module.csv")
    assert written[0] == str(tmp_path / "module.csv")
    assert (tmp_path / "module.csv").read_bytes() == cli.read_bytes()
    for suffix in ("_events.csv", "_field.csv"):
        if (tmp_path / ("cli" + suffix)).exists():
            assert (tmp_path / ("module" + suffix)).read_bytes() == (tmp_path / ("cli" + suffix)).read_bytes()
    sidecar = json.loads((tmp_path / "module.csv.json").read_text())
    cli_sidecar = json.loads((tmp_path / "cli.csv.json").read_text())
    assert sidecar["columns"] == cli_sidecar["columns"]
    assert sidecar["config"] == cli_sidecar["config"] and sidecar["sets"] == cli_sidecar["sets"]
    assert sidecar["summary"]["trace"] == str(tmp_path / "module.csv")
    if result.events is not None:
        header, rows = read_csv(tmp_path / "cli_events.csv")
        assert result.events["event"] == [r[1] for r in rows]
        assert np.array_equal(result.events["impulse"], np.array([float(r[4]) for r in rows]))


@pytest.mark.parametrize("config", CONTINUUM + [os.path.join(ROOT, "data/morita2002/pds_step_unilateral.yaml")],
                         ids=config_id)
def test_reference(config, tmp_path):
    cli = tmp_path / "ref.csv"
    code, out, err = flexsim("reference", config, "-o", cli, "-q", "--set", "solver.t_end=0.2")
    if code != 0:
        assert code == 2, err
        with pytest.raises(flexarm.ConfigError) as e:
            flexarm.reference(config, set={"solver.t_end": 0.2})
        assert "flexsim: " + str(e.value) in err
        return
    result = flexarm.reference(config, set={"solver.t_end": 0.2})
    assert_trace(result, cli)
    sidecar = json.loads((tmp_path / "ref.csv.json").read_text())
    assert_same(result.summary, as_module_gives(sidecar["summary"]))
    assert result.units == dict(zip(result.columns, [c["unit"] for c in sidecar["columns"]]))
