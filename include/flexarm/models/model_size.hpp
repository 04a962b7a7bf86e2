#pragma once
/// @file What a model will build, known from its description alone (before anything is
/// assembled): what the up-front estimates of a build's and a run's cost need.
#include <string>
#include <vector>

namespace flexarm::models {

struct ModelSize {
  long elements = 0;        ///< N, elements along the arm
  long fe_coordinates = 0;  ///< the full FE arm's coordinates (hubs and beam), assembled in every case
  /// A modal arm's kept modes (0: the full FE arm) and its interior (the FE coordinates
  /// besides the hubs', whose lowest modes the basis computes).
  long modes = 0;
  long interior = 0;
  long coordinates = 0;                ///< the built system's: fe_coordinates, or hubs + static shapes + modes
  long constraints = 0;                ///< the contact row and one per locked or prescribed hub
  std::vector<std::string> actuators;  ///< e.g. slider_force, hub_torque
  std::vector<std::string> held;       ///< those whose hub a locked or prescribed drive holds
  long filter_states = 2;              ///< the force instrument's
  long controller_states = 0;
  /// Whether solver.method: auto takes exact propagation: a linear stateless controller and
  /// no motion without a linear generator (a spline table).
  bool exact_applies = true;
};

}  // namespace flexarm::models
