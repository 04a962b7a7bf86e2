"""Controllers written in Python: sampled by default, against the built-in law sampled at the
same period; continuous on IDA; what a law may return; errors raised in it; set= errors."""
import os
import traceback

import numpy as np
import pytest

import flexarm
from conftest import ROOT

PD_STEP = os.path.join(ROOT, "data", "morita2002", "pd_step.yaml")
PDS_STEP = os.path.join(ROOT, "data", "morita2002", "pds_step.yaml")


class PythonPd(flexarm.Controller):
    """Morita's PD law, eq. (51) with K_s = 0: tau = -K_p (theta - theta_d) - K_d theta_dot + M_d."""
    readings = ["theta", "theta_dot"]
    actuators = ["hub_torque"]

    def __init__(self, scenario, sample_period=None, kp=20.0, kd=10.0):
        targets = flexarm.equilibrium(scenario)
        self.theta_d, self.moment_d = targets["theta_d"], targets["root_moment_d"]
        self.kp, self.kd = kp, kd
        self.sample_period = sample_period
        self.calls = 0

    def reset(self):
        self.calls = 0

    def command(self, t, m):
        self.calls += 1
        return [-self.kp * (m[0] - self.theta_d) - self.kd * m[1] + self.moment_d]


@pytest.mark.parametrize("period, delay", [(1e-3, 0.0), (2e-3, 0.7e-3), (5e-3, 5e-3)])
def test_python_pd_equals_builtin_sampled(period, delay):
    sets = {"controller.sample_period": period, "controller.delay": delay, "solver.t_end": 1.0}
    builtin = flexarm.run(PD_STEP, set=sets)
    law = PythonPd(PD_STEP)
    ours = flexarm.run(PD_STEP, set=sets, controller=law)
    assert builtin.summary["method"] == ours.summary["method"] == "exact"
    assert ours.summary["controller"] == "PythonPd" and builtin.summary["controller"] == "PD"
    assert ours.summary["sampling"] == builtin.summary["sampling"]
    assert law.calls == ours.summary["sampling"]["samples"] == round(1.0 / period)
    assert ours.summary["gains_proven"] is None  # the config's proof is not about this law
    for column in builtin.columns:
        scale = max(np.max(np.abs(builtin[column])), 1e-300)
        assert np.max(np.abs(ours[column] - builtin[column])) <= 1e-12 * scale, column


def test_python_law_from_equilibrium_holds_it():
    # From the equilibrium the hold starts at the static command, as the built-in law's does.
    sets = {"initial.state": "equilibrium", "solver.t_end": 0.2, "controller.sample_period": 1e-3}
    ours = flexarm.run(PD_STEP, set=sets, controller=PythonPd(PD_STEP))
    builtin = flexarm.run(PD_STEP, set=sets)
    assert np.max(np.abs(ours["contact_force"] - builtin["contact_force"])) <= 1e-12
    assert np.max(np.abs(ours["contact_force"] - 2.0)) < 1e-9


def test_python_pd_continuous_agrees_with_builtin_on_ida():
    sets = {"solver.t_end": 0.5, "solver.method": "ida", "solver.rtol": 1e-9, "solver.atol": 1e-11}
    builtin = flexarm.run(PD_STEP, set=sets)
    law = PythonPd(PD_STEP)
    law.continuous = True
    ours = flexarm.run(PD_STEP, set=sets, controller=law)
    assert ours.summary["method"] == "ida" and ours.summary["sampling"] is None
    assert np.max(np.abs(ours["theta"] - builtin["theta"])) < 1e-7 * np.max(np.abs(builtin["theta"]))
    assert law.calls > ours.summary["solver"]["steps"]  # called from the residual


def test_continuous_law_refuses_a_config_sample_period():
    law = PythonPd(PD_STEP)
    law.continuous = True
    with pytest.raises(flexarm.ConfigError, match="controller.sample_period"):
        flexarm.run(PD_STEP, set={"controller.sample_period": 1e-3}, controller=law)


def test_sample_period_from_the_config_or_refused():
    law = PythonPd(PD_STEP)  # sample_period None
    r = flexarm.run(PD_STEP, set={"controller.sample_period": 2e-3, "solver.t_end": 0.1}, controller=law)
    assert r.summary["sampling"]["sample_period"] == 2e-3
    with pytest.raises(flexarm.ConfigError, match="sample_period.*none given"):
        flexarm.run(PD_STEP, controller=law)
    law.sample_period = -1.0
    with pytest.raises(flexarm.ConfigError, match="finite period > 0"):
        flexarm.run(PD_STEP, controller=law)


class Raises(PythonPd):
    def command(self, t, m):
        if t >= 0.5:
            raise RuntimeError(f"boom at {t}")
        return super().command(t, m)


def test_exception_in_command_keeps_the_partial_trace():
    with pytest.raises(RuntimeError, match="boom at 0.5") as e:
        flexarm.run(PD_STEP, controller=Raises(PD_STEP, sample_period=1e-3))
    partial = e.value.partial
    assert isinstance(partial, flexarm.Result) and partial.summary is None
    assert 0.499 <= partial.t[-1] <= 0.5 and np.all(np.diff(partial.t) > 0)
    assert partial.columns[0] == "t" and len(partial["theta"]) == len(partial.t)
    frames = [f.name for f in traceback.extract_tb(e.value.__traceback__)]
    assert "command" in frames  # the law's own frame is on the traceback


class Returns(flexarm.Controller):
    readings = ["theta"]
    actuators = ["hub_torque"]
    sample_period = 1e-3

    def __init__(self, value):
        self.value = value

    def command(self, t, m):
        return self.value


@pytest.mark.parametrize("value", [1.0, 1, [1.0], (1.0,), np.array([1.0]), np.float64(1.0)])
def test_what_a_law_may_return(value):
    r = flexarm.run(PD_STEP, set={"solver.t_end": 0.01}, controller=Returns(value))
    assert r["tau"][-1] == 1.0


@pytest.mark.parametrize("value, error, message", [
    ([1.0, 2.0], TypeError, "returned 2 value"),
    ("1.0", TypeError, "returned '1.0'"),
    ([None], TypeError, "not a number"),
    (np.zeros((1, 1)), TypeError, "shape"),
    (float("nan"), flexarm.SolverError, "finite"),
])
def test_what_a_law_may_not_return(value, error, message):
    with pytest.raises(error, match=message) as e:
        flexarm.run(PD_STEP, set={"solver.t_end": 0.01}, controller=Returns(value))
    assert len(e.value.partial) == 0  # the sample at t = 0 comes before the first row


def test_a_law_names_what_the_model_has():
    law = Returns(0.0)
    law.readings = ["no_such_reading"]
    with pytest.raises(flexarm.ConfigError, match="no_such_reading"):
        flexarm.run(PD_STEP, controller=law)
    law.readings = "theta"
    with pytest.raises(flexarm.ConfigError, match="a list of names"):
        flexarm.run(PD_STEP, controller=law)
    with pytest.raises(TypeError, match="flexarm.Controller"):
        flexarm.run(PD_STEP, controller=object())


def test_a_law_of_its_own_refuses_a_force_trajectory():
    with pytest.raises(flexarm.ConfigError, match="desired_force"):
        flexarm.run(os.path.join(ROOT, "data", "morita2002", "pds_ramp.yaml"), controller=Returns(0.0))


def test_set_errors():
    with pytest.raises(flexarm.ConfigError, match="no_such_key") as e:
        flexarm.load(PDS_STEP, set={"controller.no_such_key": 1})
    assert isinstance(e.value, ValueError)
    with pytest.raises(flexarm.ConfigError, match="--set controller.kp"):
        flexarm.load(PDS_STEP, set={"controller.kp": "fast"})
    with pytest.raises(flexarm.ConfigError, match="expected key.path=value"):
        flexarm.load(PDS_STEP, set=["controller.kp"])
    with pytest.raises(TypeError, match="cannot give"):
        flexarm.load(PDS_STEP, set={"controller.kp": object()})
    # A file's error names its file, line and key.
    bad = os.path.join(ROOT, "tests", "config", "bad", "actuator_limit_inverted.yaml")
    with pytest.raises(flexarm.ConfigError, match=r"actuator_limit_inverted\.yaml:\d+:\d+: actuators"):
        flexarm.load(bad)


def test_set_values_round_trip():
    s = flexarm.load(PDS_STEP, set={"controller.kp": 40, "solver.t_end": 0.1 + 0.2, "solver.method": "ida",
                                    "initial.state": "equilibrium"})
    assert s.sets == ["controller.kp=40", "solver.t_end=0.30000000000000004", "solver.method=ida",
                      "initial.state=equilibrium"]
    assert s.t_end == 0.1 + 0.2
    again = flexarm.run(s, set={"solver.t_end": 0.05})  # a Scenario's overrides, then these
    assert again.t[-1] == 0.05
