#pragma once
// A verb of flexsim is one file, verbs/<verb>.cpp, with one function that registers its
// subcommand and options and returns what runs it; main() lists them. What several verbs take
// (the config and its --set overrides, --format, --frequency) and do (load the config, print
// JSON, flush stdout) is here.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "flexarm/config/scenario.hpp"

namespace flexsim {

/// A verb registered: its subcommand, and what runs it once the command line is parsed
/// (returns the exit code; errors are thrown for main to report: flexarm::ConfigError is exit 2,
/// flexarm::SolverError and flexarm::WriteError exit 3).
struct Verb {
  CLI::App* command = nullptr;
  std::function<int()> run;
};

Verb add_run(CLI::App& app);
Verb add_validate(CLI::App& app);
Verb add_equilibrium(CLI::App& app);
Verb add_modes(CLI::App& app);
Verb add_spectrum(CLI::App& app);
Verb add_reference(CLI::App& app);
Verb add_compare(CLI::App& app);
Verb add_sweep(CLI::App& app);

/// A config and the overrides of its values, as every verb that reads one takes them.
struct ConfigInput {
  std::string config;
  std::vector<std::string> sets;
};
/// Registers `config` (positional, required) and `--set` (repeatable).
void add_config_options(CLI::App& verb, ConfigInput& input);
/// Registers `--format` (text | json).
CLI::Option* add_format_option(CLI::App& verb, std::string& format, const std::string& help = "text or json");

/// load_scenario, then the config's notes on stderr (what it asks for that a run will not do,
/// a build expected to take long): every verb says them before its work starts.
[[nodiscard]] flexarm::config::Scenario load_config(const ConfigInput& input);
/// Whether load_config says the notes (on by default; the Python module shows them its own way).
void show_notes(bool shown);

using Json = nlohmann::ordered_json;
/// `v`, or null where it is not finite (JSON has neither NaN nor infinity).
[[nodiscard]] Json finite_or_null(double v);
/// `values` as an array, each value finite_or_null.
[[nodiscard]] Json finite_list(const std::vector<double>& values);
/// Prints `j` on stdout, indented; bytes that are not UTF-8 (in paths, notes) are replaced
/// (U+FFFD), never a failure.
void print_json(const Json& j);
/// A verb's JSON answer: into `result` where a caller other than the command line asked for it
/// (verb_results.hpp), else printed (print_json); returns 0.
int emit(const Json& j, Json* result);
/// `j` as the text print_json prints.
[[nodiscard]] std::string json_text(const Json& j);

/// Flushes stdout: output that could not be written (a full disk, a closed pipe) is a
/// failure (exit 3), never exit 0; returns `code` otherwise.
[[nodiscard]] int finish_stdout(int code);

/// The most an analysis' solve (modes, spectrum) may take before the verb refuses it, on the
/// machine its cost model was measured on (docs/validation.md §11).
constexpr double max_solve_seconds = 120.0;

/// --frequency [rad/s]: one message for every value that is not a finite number > 0 (CLI11's
/// PositiveNumber prints its range as a 309-digit number and lets nan through).
extern const CLI::Validator frequency_value;

}  // namespace flexsim
