#pragma once
/// @file The core public API (flexarm::flexarm), in data-flow order:
/// elements → assembly → DAE → integrator ⇄ controller → trace; analyses; the shipped models.
/// YAML loading is flexarm::config: include flexarm/config/load_scenario.hpp.
#include "flexarm/version.hpp"
#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"

#include "flexarm/fe/element_traits.hpp"
#include "flexarm/fe/quadrature.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/torsion_bar.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"
#include "flexarm/fe/hub_coupling.hpp"

#include "flexarm/assembly/scatter.hpp"

#include "flexarm/dae/signal.hpp"
#include "flexarm/dae/motion.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/dae/residual_problem.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"

#include "flexarm/integrator/ida_integrator.hpp"

#include "flexarm/control/controller.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/control/disturbance.hpp"

#include "flexarm/simulation_options.hpp"
#include "flexarm/simulate.hpp"

#include "flexarm/trace/columns.hpp"
#include "flexarm/trace/linear_rows.hpp"
#include "flexarm/trace/run_summary.hpp"
#include "flexarm/trace/trace_difference.hpp"
#include "flexarm/trace/csv_table.hpp"
#include "flexarm/trace/csv_writer.hpp"

#include "flexarm/analysis/null_space.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/linear_closed_loop.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/analysis/bisect.hpp"
#include "flexarm/analysis/dynamic_stiffness.hpp"
#include "flexarm/analysis/laplace_response.hpp"

#include "flexarm/models/model.hpp"
#include "flexarm/models/model_size.hpp"
#include "flexarm/models/arm_options.hpp"
#include "flexarm/models/arm/description.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/arm/numerical_range.hpp"
#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/model.hpp"
#include "flexarm/models/morita2002/parameters.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"
#include "flexarm/models/morita2002/lyapunov.hpp"
#include "flexarm/models/morita2002/model.hpp"
#include "flexarm/models/endo/parameters.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/closed_forms.hpp"
#include "flexarm/models/endo/exact_spectrum.hpp"
#include "flexarm/models/endo/boundary_controller.hpp"
#include "flexarm/models/endo/model.hpp"

#include "flexarm/resource_estimate.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/reference.hpp"
