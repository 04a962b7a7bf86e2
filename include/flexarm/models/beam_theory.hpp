#pragma once
/// @file Which Timoshenko element an arm uses (fe/timoshenko_beam.hpp).

namespace flexarm::models {

/// `exact`, interdependent interpolation with the exact static stiffness (static nodal values
/// exact for any N), or `linear`, linear w and section rotation with one-point shear
/// integration (errors O(h²)).
enum class TimoshenkoVariant { exact, linear };

}  // namespace flexarm::models
