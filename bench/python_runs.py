#!/usr/bin/env python3
"""What the Python module costs: flexarm.run against flexsim run on Morita's PDS step (5 s,
5001 rows, exact), and a Python controller at 1 kHz against the built-in law sampled at 1 kHz.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_runs.py [--repeat N] [--flexsim PATH]

1. The same work in both: load, build, run and write the trace CSV. flexsim is timed as a
   process less an empty one (`flexsim --version`); flexarm in one process, after its import.
2. A Python PD law at 1 kHz (5000 calls) against the built-in PD law sampled at 1 kHz, both
   exact, in one process: the difference is what calling Python costs; per call, less the
   law's own Python time (timeit of command()), the binding's overhead.
3. The same law continuous (continuous = True) against the built-in PD law, both on IDA: it is
   called at every residual and Jacobian column.
Runs are interleaved (this machine is shared and noisy); medians.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

import flexarm

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
config = os.path.join(root, "data", "morita2002", "pds_step.yaml")


class Pd(flexarm.Controller):
    """Morita's PD law (eq. (51), K_s = 0), as data/morita2002/pd_step.yaml's."""
    readings = ["theta", "theta_dot"]
    actuators = ["hub_torque"]
    sample_period = 1e-3

    def __init__(self, theta_d, moment_d):
        self.theta_d, self.moment_d = theta_d, moment_d
        self.calls = 0

    def command(self, t, m):
        self.calls += 1
        return [-20.0 * (m[0] - self.theta_d) - 10.0 * m[1] + self.moment_d]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=11)
    p.add_argument("--flexsim", default=os.path.join(root, "build", "apps", "flexsim", "flexsim"))
    a = p.parse_args()
    work = tempfile.mkdtemp()
    trace = os.path.join(work, "t.csv")

    def process(*args):
        t0 = time.perf_counter()
        subprocess.run([a.flexsim, *args], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0

    def module_run():
        t0 = time.perf_counter()
        flexarm.run(config).write_csv(trace)
        return time.perf_counter() - t0

    pd_config = os.path.join(root, "data", "morita2002", "pd_step.yaml")
    targets = flexarm.equilibrium(pd_config)
    law = Pd(targets["theta_d"], targets["root_moment_d"])
    pd = flexarm.load(pd_config)
    pd_sampled = flexarm.load(pd_config, set={"controller.sample_period": 1e-3})
    pd_ida = flexarm.load(pd_config, set={"solver.method": "ida"})
    continuous = Pd(targets["theta_d"], targets["root_moment_d"])
    continuous.continuous = True
    continuous.sample_period = None

    def timed(f):
        t0 = time.perf_counter()
        f()
        return time.perf_counter() - t0

    module_run()  # first touches (pages, caches) out of the figures
    cli, empty, mod, builtin, python, ida, ida_python = [], [], [], [], [], [], []
    for _ in range(a.repeat):
        cli.append(process("run", config, "-o", trace, "-q"))
        empty.append(process("--version"))
        mod.append(module_run())
        builtin.append(timed(lambda: flexarm.run(pd_sampled)))
        python.append(timed(lambda: flexarm.run(pd, controller=law)))
        ida.append(timed(lambda: flexarm.run(pd_ida)))
        continuous.calls = 0
        ida_python.append(timed(lambda: flexarm.run(pd_ida, controller=continuous)))
    med = statistics.median
    cli_work = med(cli) - med(empty)
    print(f"Morita PDS step, 5 s, 5001 rows, exact; {a.repeat} runs each, medians; {os.cpu_count()} cores")
    print(f"  flexsim run, process {med(cli) * 1e3:.1f} ms less an empty one {med(empty) * 1e3:.1f} ms: "
          f"{cli_work * 1e3:.1f} ms")
    print(f"  flexarm.run + write_csv in Python: {med(mod) * 1e3:.1f} ms: ratio {med(mod) / cli_work:.2f} (goal <= 1.2)")
    added = med(python) - med(builtin)
    m = np.array([0.09, 0.0])
    own = timeit.timeit(lambda: law.command(0.0, m), number=20000) / 20000
    print(f"Morita PD sampled at 1 kHz, 5 s (5000 samples): built-in {med(builtin) * 1e3:.1f} ms, "
          f"Python law {med(python) * 1e3:.1f} ms")
    print(f"  added by the Python law: {added * 1e3:.1f} ms (goal <= 50 ms), {added / 5000 * 1e6:.2f} us per call, "
          f"of which the law's own Python {own * 1e6:.2f} us (timeit): the binding's overhead "
          f"{(added / 5000 - own) * 1e6:.2f} us per call")

    print(f"The same law continuous on IDA, 5 s: built-in {med(ida):.3f} s, Python law {med(ida_python):.3f} s, "
          f"{continuous.calls} calls: {(med(ida_python) - med(ida)) / continuous.calls * 1e6:.2f} us per call added")


if __name__ == "__main__":
    sys.exit(main())
