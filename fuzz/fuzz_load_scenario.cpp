// libFuzzer target: any byte string given to the config loader either loads or is refused
// with a ConfigError; nothing else may escape, crash, hang or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)flexarm::config::parse_scenario(text, "fuzz.yaml");
  } catch (const flexarm::ConfigError&) {
  }
  return 0;
}
