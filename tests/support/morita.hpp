#pragma once
// The Morita et al. (2002) Section 5 parameters, and shipped-config runs as in-memory traces.
#include <string>
#include <vector>

#include "trace.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/models/morita2002/model.hpp"
#include "flexarm/models/morita2002/parameters.hpp"

namespace test_support {

inline flexarm::models::morita2002::MoritaArm morita_arm() { return flexarm::models::morita2002::morita2002_arm(); }

inline flexarm::config::Scenario morita_scenario(const std::string& config, const std::vector<std::string>& sets = {})
{
  return flexarm::config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/morita2002/" + config, sets);
}

/// Loads data/morita2002/<config> with `sets` and runs it.
inline Trace run_morita(const std::string& config, const std::vector<std::string>& sets = {})
{
  const auto sc = morita_scenario(config, sets);
  return run(sc.spec->build(), sc.simulation);
}

}  // namespace test_support
