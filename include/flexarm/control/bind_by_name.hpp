#pragma once
/// @file Config items (sensors, actuator limits) bound to a law's readings or actuators by name.
#include <algorithm>
#include <string>
#include <vector>

#include "flexarm/error.hpp"

namespace flexarm::control {

/// The item of each of a law's `names` (null: none), an item's name being `item.*name_of`. An
/// item on a name the law lacks would change nothing: ConfigError at its `location`, "the
/// controller (`law`) does not `verb` X, so this `what` would change nothing (it `verb`s …)".
template <class Item>
[[nodiscard]] std::vector<const Item*> bind_by_name(const std::vector<Item>& items,
                                                    const std::vector<std::string>& names, std::string Item::*name_of,
                                                    const std::string& law, const char* verb, const char* what)
{
  std::vector<const Item*> out(names.size(), nullptr);
  for (const Item& item : items) {
    const auto it = std::find(names.begin(), names.end(), item.*name_of);
    if (it == names.end()) {
      std::string listed;
      for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
      throw ConfigError(item.location + ": the controller (" + law + ") does not " + verb + " " + item.*name_of +
                        ", so this " + what + " would change nothing" +
                        (names.empty() ? std::string() : " (it " + std::string(verb) + "s " + listed + ")"));
    }
    out[std::size_t(it - names.begin())] = &item;
  }
  return out;
}

}  // namespace flexarm::control
