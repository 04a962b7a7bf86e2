#pragma once
// The Morita et al. (2002) Section 5 parameters, shared by the tests.
#include "flexarm/model/morita_arm.hpp"

namespace test_support {

inline flexarm::model::MoritaArm morita_arm()
{
  flexarm::model::MoritaArm a;
  a.length = 0.85;
  a.mass_per_length = 0.307;
  a.torsional_inertia_per_length = 4.11e-5;
  a.bending_stiffness = 5.43;
  a.torsional_stiffness = 7.61;
  a.motor_inertia = 0.137;
  a.tip = {1.34, 4.50e-3, -0.05, 0.13};
  return a;
}

}  // namespace test_support
