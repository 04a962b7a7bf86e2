#pragma once
// The Morita et al. (2002) Section 5 parameters, shared by the tests.
#include "flexarm/model/morita_arm.hpp"

namespace test_support {

inline flexarm::model::MoritaArm morita_arm() { return flexarm::model::morita2002_arm(); }

}  // namespace test_support
