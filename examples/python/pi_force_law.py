#!/usr/bin/env python3
"""A force law of your own, written in Python and run at 1 kHz on Morita's arm: a PI law on the
measured contact force with hub-rate damping, a torque limit and anti-windup, against the
built-in PDS law (continuous) on the same arm.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pi_force_law.py [-o pi_force_law.png]

The law is called once per sample (zero-order hold); between samples the arm runs on its exact
propagator, so the run is as fast as the built-in law's.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import flexarm

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
config = os.path.join(root, "data", "morita2002", "pds_step.yaml")


class PiForce(flexarm.Controller):
    """tau = clamp(k_f e + k_i (integral of e) - k_d theta_dot, +-tau_max), e = f_d - f.

    The integral stops while the torque is clamped (anti-windup), so that it does not grow
    while the actuator cannot follow."""

    readings = ["contact_force", "theta_dot"]
    actuators = ["hub_torque"]
    sample_period = 1e-3  # [s]: 1 kHz

    def __init__(self, desired_force, kf=0.1, ki=1.0, kd=10.0, tau_max=4.0):
        self.desired_force, self.kf, self.ki, self.kd, self.tau_max = desired_force, kf, ki, kd, tau_max

    def reset(self):
        self.integral = 0.0  # [N s]
        self.clamped = 0

    def command(self, t, m):
        force, hub_rate = m
        e = self.desired_force - force
        candidate = self.integral + self.sample_period * e
        raw = self.kf * e + self.ki * candidate - self.kd * hub_rate
        tau = min(max(raw, -self.tau_max), self.tau_max)
        if tau == raw:
            self.integral = candidate
        else:
            self.clamped += 1
        return tau


parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="pi_force_law.png")
args = parser.parse_args()

scenario = flexarm.load(config, set={"solver.t_end": 10.0})
pds = flexarm.run(scenario)
law = PiForce(desired_force=pds.summary["desired_force"])
pi = flexarm.run(scenario, controller=law)
for name, r in [("PDS (built-in, continuous)", pds), ("PI in Python at 1 kHz", pi)]:
    s = r.summary
    settled = f"{s['settling_time']:.3g} s" if s["settled"] else "not settled"
    print(f"{name:28s} final force {s['final_force']:.5f} N, overshoot {100 * s['overshoot']:5.1f} %, "
          f"2 % settling {settled}, peak |tau| {abs(r['tau']).max():.3g} N m, {s['method']}")
print(f"the PI law was called {pi.summary['sampling']['samples']} times; clamped at {law.tau_max} N m "
      f"on {law.clamped} samples")

fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
for r, label in [(pds, "PDS (built-in)"), (pi, "PI + saturation, Python, 1 kHz")]:
    axes[0].plot(r.t, r["contact_force"], lw=0.8, label=label)
    axes[1].plot(r.t, r["tau"], lw=0.8, label=label)
axes[0].axhline(pds.summary["desired_force"], color="k", lw=0.5, ls="--")
axes[0].set_ylabel("contact force [N]")
axes[1].set_ylabel("hub torque [N m]")
axes[1].set_xlabel("t [s]")
axes[0].legend()
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"plot: {args.output}")
