#include "verb.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"

namespace flexsim {

void add_config_options(CLI::App& verb, ConfigInput& input)
{
  verb.add_option("config", input.config, "scenario YAML file")->required();
  verb.add_option("--set", input.sets, "override a config value: key.path=value (repeatable)");
}

CLI::Option* add_format_option(CLI::App& verb, std::string& format, const std::string& help)
{
  return verb.add_option("--format", format, help)->check(CLI::IsMember({"text", "json"}))->capture_default_str();
}

namespace {
bool notes_shown = true;
}  // namespace

void show_notes(bool shown) { notes_shown = shown; }

flexarm::config::Scenario load_config(const ConfigInput& input)
{
  flexarm::config::Scenario sc = flexarm::config::load_scenario(input.config, input.sets);
  if (notes_shown)
    for (const auto& note : sc.notes)
      std::fprintf(stderr, "flexsim: note: %s\n", flexarm::printable(note, 4000).c_str());
  return sc;
}

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json finite_list(const std::vector<double>& values)
{
  Json list = Json::array();
  for (const double v : values) list.push_back(finite_or_null(v));
  return list;
}

std::string json_text(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

void print_json(const Json& j) { std::fputs(json_text(j).c_str(), stdout); }

int emit(const Json& j, Json* result)
{
  if (result) *result = j;
  else print_json(j);
  return 0;
}

int finish_stdout(int code)
{
  static bool reported = false;  // a verb that says more of a failed flush has called it first
  if (reported) return code == 0 ? 3 : code;
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;  // first: std::cout's flush is this one, and
  const int error = errno;                        // glibc drops the buffer of a failed write
  std::cout.flush();
  if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
  std::fprintf(stderr, "flexsim: cannot write to standard output: %s\n",
               error != 0 ? std::strerror(error) : "a write failed");
  reported = true;
  return code == 0 ? 3 : code;
}

const CLI::Validator frequency_value(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double w = std::strtod(text.c_str(), &end);
      if (end != text.c_str() && *end == '\0' && std::isfinite(w) && w > 0.0) return {};
      return "must be a finite frequency > 0 in rad/s (e.g. 3e4), got '" + flexarm::printable(text, 40) + "'";
    },
    "W > 0");

}  // namespace flexsim
