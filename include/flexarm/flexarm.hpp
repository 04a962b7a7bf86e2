#pragma once
/// @file The whole public API, in data-flow order:
/// config → model → elements → assembly → DAE → integrator ⇄ controller → trace; analysis.
#include "flexarm/version.hpp"
#include "flexarm/error.hpp"

#include "flexarm/config/scenario.hpp"
#include "flexarm/config/load_scenario.hpp"

#include "flexarm/model/morita_arm.hpp"

#include "flexarm/fe/element_traits.hpp"
#include "flexarm/fe/quadrature.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/torsion_bar.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/assembly/morita_arm.hpp"

#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/dae/residual_problem.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"

#include "flexarm/integrator/ida_integrator.hpp"

#include "flexarm/control/measurement.hpp"
#include "flexarm/control/controller.hpp"
#include "flexarm/control/pds_controller.hpp"
#include "flexarm/control/disturbance.hpp"

#include "flexarm/simulate.hpp"

#include "flexarm/trace/trace_row.hpp"
#include "flexarm/trace/morita_observer.hpp"
#include "flexarm/trace/run_summary.hpp"
#include "flexarm/trace/csv_writer.hpp"

#include "flexarm/analysis/statics.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/exact_spectrum.hpp"
#include "flexarm/analysis/linear_closed_loop.hpp"

#include "flexarm/scenario_runner.hpp"
