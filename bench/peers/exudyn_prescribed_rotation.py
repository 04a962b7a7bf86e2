#!/usr/bin/env python3
"""data/endo/prescribed_rotation.yaml modelled in Exudyn (1.13): the Endo beam (l = 1 m,
EI = 7.245e5 N m^2, kappa G A = 2.14777e7 N, EA = 6.4791e7 N, rho = 2.54 kg/m, I_rho = 2.83e-2
kg m) as N two-node ObjectBeamGeometricallyExact2D elements, clamped to a hub whose angle
follows theta(t) = 0.0005 (1 - cos 600 t) rad (the slider locked), the tip (a 0.5 kg point
mass) held on the surface y = 0 by a coordinate constraint whose force is the contact force;
stiffness-proportional damping beta = 5e-6 s as the elements' strain-rate damping (beta EI,
beta kappa G A, beta EA). Generalized-alpha, fixed step. Prints one JSON line:
{"elements", "dt", "wall_s", "force_end", "t_end", ...}.

    python bench/peers/exudyn_prescribed_rotation.py --elements 16 --dt 1e-4
"""
import argparse
import json
import math
import time

import exudyn as exu
from exudyn.itemInterface import (CoordinateConstraint, MarkerNodeCoordinate, NodePointGround, NodeRigidBody2D,
                                  ObjectBeamGeometricallyExact2D, ObjectRigidBody2D, SensorObject)

L, RHO, IRHO = 1.0, 2.54, 2.83e-2
EI = 69.0e9 * 1.05e-5
KGA = 0.89 * 2.57e10 * 9.39e-4
EA = 69.0e9 * 9.39e-4
TIP_MASS, BETA = 0.5, 5.0e-6
VERBOSE = 0
NEWTON_RTOL = 1e-7
AMPLITUDE, OMEGA = 1.0e-3, 600.0


def run(elements, dt, t_end, spectral_radius, sparse):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = L / elements
    nodes = [mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[i * h, 0.0, 0.0])) for i in range(elements + 1)]
    for e in range(elements):
        mbs.AddObject(ObjectBeamGeometricallyExact2D(
            nodeNumbers=[nodes[e], nodes[e + 1]], length=h, massPerLength=RHO, crossSectionInertia=IRHO,
            bendingStiffness=EI, axialStiffness=EA, shearStiffness=KGA, bendingDamping=BETA * EI,
            axialDamping=BETA * EA, shearDamping=BETA * KGA))
    mbs.AddObject(ObjectRigidBody2D(nodeNumber=nodes[-1], mass=TIP_MASS, inertia=0.0))
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))

    def hub_angle(mbs_, t, item, offset):
        return AMPLITUDE * (1.0 - math.cos(OMEGA * t)) / 2.0

    # The hub: x = y = 0, angle prescribed; the tip: y = 0.
    for coordinate in (0, 1, 2):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=coordinate))
        if coordinate == 2:
            mbs.AddObject(CoordinateConstraint(markerNumbers=[m, ground_marker], offsetUserFunction=hub_angle))
        else:
            mbs.AddObject(CoordinateConstraint(markerNumbers=[m, ground_marker]))
    tip_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[-1], coordinate=1))
    contact = mbs.AddObject(CoordinateConstraint(markerNumbers=[tip_marker, ground_marker]))
    sensor = mbs.AddSensor(SensorObject(objectNumber=contact, outputVariableType=exu.OutputVariableType.Force,
                                        storeInternal=True, writeToFile=False))
    mbs.Assemble()

    s = exu.SimulationSettings()
    s.timeIntegration.endTime = t_end
    s.timeIntegration.numberOfSteps = int(round(t_end / dt))
    s.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    s.timeIntegration.newton.useModifiedNewton = True
    s.timeIntegration.newton.modifiedNewtonJacUpdatePerStep = True
    # The default relative tolerance (1e-8) sits at the round-off of this stiff tube's residual
    # from N = 32 on (Newton stalls at 2e-8 and the step size collapses): 1e-7 converges.
    s.timeIntegration.newton.relativeTolerance = NEWTON_RTOL
    s.timeIntegration.verboseMode = VERBOSE
    s.solution.file.write = False
    s.solution.sensors.writePeriod = dt
    s.show.computationTime = False
    s.show.statistics = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse if sparse else exu.LinearSolverType.EXUdense

    start = time.perf_counter()
    mbs.SolveDynamic(s)
    wall = time.perf_counter() - start
    data = mbs.GetSensorStoredData(sensor)
    return wall, float(data[-1][1]), float(data[-1][0])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--elements", type=int, default=16)
    parser.add_argument("--dt", type=float, default=1e-4)
    parser.add_argument("--t-end", type=float, default=5.0)
    parser.add_argument("--spectral-radius", type=float, default=0.8)
    parser.add_argument("--solver", choices=["sparse", "dense"], default="sparse")
    parser.add_argument("--newton-rtol", type=float, default=NEWTON_RTOL)
    a = parser.parse_args()
    globals()["NEWTON_RTOL"] = a.newton_rtol
    wall, force, t = run(a.elements, a.dt, a.t_end, a.spectral_radius, a.solver == "sparse")
    print(json.dumps({"elements": a.elements, "dt": a.dt, "wall_s": wall, "force_end": force, "t_end": t,
                      "spectral_radius": a.spectral_radius, "solver": a.solver, "newton_rtol": a.newton_rtol,
                      "exudyn": exu.config.Version()}))


if __name__ == "__main__":
    main()
