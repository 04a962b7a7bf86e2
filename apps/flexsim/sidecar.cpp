#include "sidecar.hpp"

#include <filesystem>
#include <unistd.h>

#include "signals.hpp"

#include "flexarm/error.hpp"
#include "flexarm/version.hpp"

namespace flexsim {

std::optional<flexarm::trace::OutputTarget> sidecar_target(const flexarm::trace::OutputTarget& output,
                                                           const std::vector<std::string>& inputs)
{
  if (output.descriptor >= 0) return std::nullopt;
  // "<file>.json", the file's stem shortened where the name would be too long for its directory.
  const std::string name =
      flexarm::trace::derived_name(output.target, std::filesystem::path(output.target).extension().string() + ".json");
  return flexarm::trace::check_output(name, inputs, "the sidecar of " + flexarm::printable(output.path), "the sidecar");
}

Json provenance(const std::string& verb, const ConfigInput& input, const flexarm::config::Scenario& sc)
{
  Json j;
  j["flexsim"] = {{"version", FLEXARM_VERSION_STRING}};
  j["verb"] = verb;
  j["config"] = {{"path", input.config}, {"text", sc.text}};
  j["sets"] = input.sets;
  // What the config's parser derived (e.g. EI from arm.section), absent where it derived nothing.
  for (const flexarm::models::DerivedQuantity& d : sc.spec->derived)
    j["derived"][d.key] = {{"value", d.value}, {"unit", d.unit}, {"formula", d.formula}, {"used", d.unused.empty()}};
  return j;
}

Json column_list(const std::vector<std::string>& names, const std::vector<std::string>& units)
{
  Json list = Json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    list.push_back({{"name", names[i]}, {"unit", i < units.size() ? units[i] : ""}});
  return list;
}

void write_sidecar(const flexarm::trace::OutputTarget& sidecar, const std::string& output, const Json& content)
{
  const EndingSignalsHeld held;
  try {
    flexarm::trace::write_text_file(sidecar, json_text(content));
  } catch (const flexarm::WriteError& e) {
    (void)::unlink(sidecar.target.c_str());
    throw flexarm::WriteError(std::string(e.what()) + " (" + flexarm::printable(output) +
                              " is complete; only the sidecar that says what produced it is missing)");
  }
}

}  // namespace flexsim
