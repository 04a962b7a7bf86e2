#include "flexarm/dae/mechanical_system.hpp"

#include "flexarm/error.hpp"

namespace flexarm::dae {

namespace {

template <class List>
std::string declared(const List& items)
{
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i.name;
  return s.empty() ? "none" : s;
}

}  // namespace

const Reading& MechanicalSystem::reading(const std::string& name) const
{
  const Eigen::Index k = find_reading(name);
  if (k < 0) throw ConfigError("the model has no reading '" + name + "' (it declares: " + declared(readings) + ")");
  return readings[std::size_t(k)];
}

Eigen::Index MechanicalSystem::actuator(const std::string& name) const
{
  const Eigen::Index k = find_actuator(name);
  if (k < 0) throw ConfigError("the model has no actuator '" + name + "' (it declares: " + declared(actuators) + ")");
  return k;
}

}  // namespace flexarm::dae
