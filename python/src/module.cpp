// _flexarm: the C++ half of the Python package flexarm (python/flexarm/__init__.py is the
// other, and the API users see). Each function here is a flexsim verb's own code path
// (apps/flexsim: build_for_run, summary_json, the verbs' JSON results), so that Python gets
// the CLI's answers to the last bit; what is new is how rows and laws cross the boundary.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "python_law.hpp"
#include "to_python.hpp"

#include "run_checks.hpp"
#include "run_report.hpp"
#include "sidecar.hpp"
#include "sweep/sweep_file.hpp"
#include "sweep/task_result.hpp"
#include "verb_results.hpp"

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/resource_estimate.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/trace/csv_writer.hpp"
#include "flexarm/version.hpp"

namespace py = pybind11;

namespace flexarm::python {

namespace {

/// A config as loaded: the parsed scenario, and the path and overrides it came from (the
/// verbs that rebuild it with more overrides, modes and spectrum, read those).
struct LoadedScenario {
  flexsim::ConfigInput input;
  config::Scenario scenario;
};

/// The Python exception types, the module's attributes (set once by its init).
py::handle solver_error_type, config_error_type, write_error_type;

std::string solver_message(const SolverError& e)
{
  return "solver failure at t = " + formatted("%.9g", e.time()) + " s: " + e.what();
}

/// A run's rows as they come, one buffer per column.
struct Columns {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> values;
  Columns() = default;
  Columns(std::vector<std::string> n, std::vector<std::string> u, long reserve)
      : names(std::move(n)), units(std::move(u)), values(names.size())
  {
    for (auto& v : values) v.reserve(std::size_t(std::max(0L, reserve)));
  }
  void add(const std::vector<double>& row)
  {
    for (std::size_t j = 0; j < values.size(); ++j) values[j].push_back(row[j]);
  }
  /// {"columns", "units", "data"}: the buffers handed to NumPy as they are (no copy).
  py::dict release()
  {
    py::dict d;
    d["columns"] = names;
    d["units"] = units;
    py::list data;
    for (auto& v : values) data.append(owned_array(std::move(v)));
    d["data"] = data;
    values.clear();
    return d;
  }
};

/// What a run gathers besides its trace rows.
struct RunRecord {
  Columns trace, field, events;
  std::vector<std::string> event_names;
  bool has_field = false, has_events = false;

  /// The dict run() returns, or the partial one kept on an exception.
  py::dict release(const std::optional<flexsim::Json>& summary)
  {
    py::dict d = trace.release();
    d["summary"] = summary ? json_to_python(*summary) : py::object(py::none());
    d["summary_json"] = summary ? py::object(py::str(flexsim::json_text(*summary))) : py::object(py::none());
    if (has_events) {
      py::dict e = events.release();
      e["event"] = event_names;
      d["events"] = e;
    } else {
      d["events"] = py::none();
    }
    d["field"] = has_field ? py::object(field.release()) : py::object(py::none());
    return d;
  }
};

/// Raises `type(message)` with attributes, as an error_already_set for the caller to throw.
[[noreturn]] void raise(py::handle type, const std::string& message, const py::dict& attributes)
{
  py::object error = type(message);
  for (const auto& [k, v] : attributes) error.attr(k) = v;
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

/// Re-raises the exception being handled as Python's, with the rows so far on it (attribute
/// _partial, made a flexarm.Result by the Python side).
[[noreturn]] void raise_with_partial(RunRecord& record)
{
  py::dict partial = record.release(std::nullopt);
  try {
    throw;
  } catch (py::error_already_set& e) {
    e.value().attr("_partial") = partial;
    throw;
  } catch (py::builtin_exception& e) {
    e.set_error();
    py::error_already_set python;
    python.value().attr("_partial") = partial;
    throw python;
  } catch (const SolverError& e) {
    py::dict a;
    a["time"] = e.time();
    a["_partial"] = partial;
    raise(solver_error_type, solver_message(e), a);
  } catch (const ConfigError& e) {
    py::dict a;
    a["_partial"] = partial;
    raise(config_error_type, e.what(), a);
  } catch (const WriteError& e) {
    py::dict a;
    a["_partial"] = partial;
    raise(write_error_type, e.what(), a);
  } catch (const std::exception& e) {
    py::dict a;
    a["_partial"] = partial;
    raise(PyExc_RuntimeError, e.what(), a);
  }
}

/// Calls Python between rows at most every 0.1 s of wall time: a pending KeyboardInterrupt
/// (Ctrl-C, which a run without the GIL cannot see) stops the run there, and `progress`, a
/// callable, hears (t, t_end), and once more at the end.
class Heartbeat {
 public:
  Heartbeat(py::object progress, double t_end) : progress_(std::move(progress)), t_end_(t_end) {}
  void beat(double t)
  {
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress_.is_none()) progress_(t, t_end_);
  }
  /// Once more at the end (GIL held), so that `progress` hears of the last row however short the run.
  void finish(double t)
  {
    if (!progress_.is_none()) progress_(t, t_end_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  py::object progress_;
  double t_end_;
  Clock::time_point last_ = Clock::now();
};

/// flexarm.run: the config's run (its controller, or `controller`, a flexarm.Controller).
py::dict run(const LoadedScenario& loaded, const py::object& controller, const py::object& progress)
{
  const config::Scenario& sc = loaded.scenario;
  SimulationOptions options = sc.simulation;
  std::optional<PythonLaw> law;
  bool continuous = false;
  if (!controller.is_none()) {
    continuous = py::bool_(controller.attr("continuous"));
    const std::string name = py::str(controller.attr("name"));
    double period = 0.0;
    if (continuous && options.sampling.active())
      throw ConfigError("controller.sample_period: " + name +
                        " is continuous (continuous = True): leave the config's sample period out, or sample it");
    if (!continuous) {
      const py::object given = controller.attr("sample_period");
      period = given.is_none() ? options.sampling.period : given.cast<double>();
      if (!(period > 0.0) || !std::isfinite(period))
        throw ConfigError(name + ".sample_period: " +
                          (given.is_none() ? std::string("none given, and the config has no controller.sample_period")
                                           : "must be a finite period > 0 [s], got " + std::to_string(period)) +
                          "; a Python law is sampled unless it says continuous = True");
      options.sampling.period = period;
    }
    law.emplace(controller, period);
    controller.attr("reset")();
  }
  RunRecord record;
  std::optional<flexsim::Json> summary;
  Heartbeat heartbeat(progress, sc.simulation.t_end);
  try {
    const py::gil_scoped_release no_gil;
    models::BuiltModel model = flexsim::build_for_run(sc);
    std::unique_ptr<control::Controller> configs_law;
    if (law && continuous) {  // in place of the config's law, which the model's watch is about
      configs_law = std::exchange(model.controller, std::make_unique<PythonContinuousLaw>(*law));
      model.non_increasing.clear();
      model.gains_proven = true;
    }
    const RunEstimate estimate = estimate_run(model, options);
    std::vector<std::string> names{"t"}, units{"s"};
    for (const auto& c : model.columns) {
      names.push_back(c.name);
      units.push_back(c.unit);
    }
    // The trace in memory is 8 bytes a value: refused where it would not fit.
    const double bytes = 8.0 * double(estimate.rows + 1) * double(names.size());
    if (bytes > 0.5 * estimate.memory_limit)
      throw ConfigError(printable(sc.source) + ": the trace would take " + formatted("%.3g", bytes * 1e-6) +
                        " MB as arrays, more than half of the " + formatted("%.3g", estimate.memory_limit * 1e-6) +
                        " MB this process may use: raise output.interval or shorten solver.t_end");
    record.trace = Columns(names, units, estimate.rows + 1);
    FieldSink field;
    if (sc.field.enabled) {
      field.stations = field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
      field.stride = sc.field.stride;
      std::vector<std::string> fn{"t", "x"}, fu{"s", "m"};
      for (const auto& q : model.field_quantities) {
        fn.push_back(q.name);
        fu.push_back(q.unit);
      }
      record.field = Columns(fn, fu, sc.field_rows);
      record.has_field = true;
      field.sink = [&](const std::vector<double>& row) { record.field.add(row); };
    }
    if (sc.simulation.contact.unilateral) {
      record.events = Columns({"t", "normal_velocity_before", "normal_velocity_after", "impulse", "contact"},
                              {"s", "m/s", "m/s", "N s", "-"}, 0);
      record.has_events = true;
    }
    const RowSink sink = [&](const std::vector<double>& row) {
      record.trace.add(row);
      heartbeat.beat(row[0]);
    };
    const EventObserver on_event = [&](const dae::ContactEvent& e) {
      if (!record.has_events) return;
      record.events.add(
          {e.t, e.velocity_before, e.velocity_after, e.impulse, e.mode_after == dae::ContactMode::closed ? 1.0 : 0.0});
      record.event_names.emplace_back(dae::event_name(e.kind));
    };
    std::optional<PythonSampledLaw> sampled;
    if (law && !continuous) sampled.emplace(*law);
    trace::RunSummary s = sampled ? run_model(model, options, sink, field, on_event, *sampled)
                                  : run_model(model, options, sink, field, on_event);
    if (law && continuous) {
      s.controller = law->name;
      s.own_law = true;
    }
    std::optional<flexsim::FieldShown> field_shown;
    if (record.has_field) field_shown = flexsim::FieldShown{"", field.stations.size(), field.stride};
    flexsim::Json j = flexsim::summary_json(sc, model, "", s, field_shown, std::nullopt);
    j["trace"] = nullptr;  // in memory: Result.write_csv writes it
    if (field_shown) j["field"]["file"] = nullptr;
    if (j["contact"].contains("events_file")) j["contact"]["events_file"] = nullptr;
    summary = std::move(j);
  } catch (...) {
    raise_with_partial(record);
  }
  heartbeat.finish(record.trace.values.empty() || record.trace.values[0].empty() ? 0.0 : record.trace.values[0].back());
  return record.release(summary);
}

/// Result.write_csv: the trace (and the events and field files beside it, as flexsim run
/// names them) written as flexsim run writes them: every target checked before any is written
/// (never the config, a directory or a device), each file complete or absent, a sidecar
/// <file>.json beside each.
py::list write_run(const std::string& path, const LoadedScenario& loaded, const py::dict& run)
{
  const std::string& config = loaded.input.config;
  const trace::OutputTarget target = trace::check_output(path, {config}, "write_csv");
  const bool events = !run["events"].is_none(), field = !run["field"].is_none();
  if (run["columns"].cast<std::vector<std::string>>().empty())
    throw ConfigError("write_csv: the run has no rows (it failed before its first)");
  std::optional<trace::OutputTarget> events_target, field_target;
  if (events && target.descriptor < 0)
    events_target = trace::check_output(trace::derived_name(target.path, "_events.csv"), {config}, "write_csv",
                                        "the contact's events");
  if (field && target.descriptor < 0)
    field_target =
        trace::check_output(trace::derived_name(target.path, "_field.csv"), {config}, "write_csv", "the field output");
  const auto sidecar = [&](const trace::OutputTarget& t) { return flexsim::sidecar_target(t, {config}); };
  const std::optional<trace::OutputTarget> trace_sidecar = sidecar(target);
  std::optional<trace::OutputTarget> field_sidecar;
  if (field_target) field_sidecar = sidecar(*field_target);

  const auto arrays = [](const py::dict& table) {
    std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> out;
    for (const py::handle a : table["data"]) out.emplace_back(py::reinterpret_borrow<py::object>(a));
    return out;
  };
  const auto write = [&](const trace::OutputTarget& t, const py::dict& table, const std::vector<std::string>* labels) {
    std::vector<std::string> names = table["columns"].cast<std::vector<std::string>>();
    const auto data = arrays(table);
    if (labels) names.insert(names.begin() + 1, "event");
    trace::CsvWriter writer(t, names);
    const std::size_t rows = data.empty() ? 0 : std::size_t(data.front().size());
    for (const auto& a : data)
      if (std::size_t(a.size()) != rows) throw ConfigError("write_csv: the columns differ in length");
    std::vector<double> row(names.size());
    for (std::size_t i = 0; i < rows; ++i) {
      std::size_t k = 0;
      for (std::size_t j = 0; j < data.size(); ++j) {
        row[k++] = data[j].data()[i];
        if (labels && j == 0) row[k++] = 0.0;
      }
      if (labels) writer.write(row, 1, (*labels)[i]);
      else writer.write(row);
    }
    writer.commit();
  };
  py::list written;
  const py::dict trace_table = run;
  write(target, trace_table, nullptr);
  written.append(target.path);
  if (events_target) {
    const auto e = run["events"].cast<py::dict>();
    const auto labels = e["event"].cast<std::vector<std::string>>();
    write(*events_target, e, &labels);
    written.append(events_target->path);
  }
  if (field_target) {
    write(*field_target, run["field"].cast<py::dict>(), nullptr);
    written.append(field_target->path);
  }
  flexsim::Json common = flexsim::provenance("flexarm.run", loaded.input, loaded.scenario);
  flexsim::Json summary = nullptr;
  if (!run["summary_json"].is_none()) {
    summary = flexsim::Json::parse(run["summary_json"].cast<std::string>());
    summary["trace"] = target.path;
    if (field_target) summary["field"]["file"] = field_target->path;
    if (events_target && summary["contact"].contains("events_file"))
      summary["contact"]["events_file"] = events_target->path;
  }
  common["method"] = summary.is_null() ? flexsim::Json(nullptr) : summary["method"];
  const auto columns = [](const py::dict& table) {
    return flexsim::column_list(table["columns"].cast<std::vector<std::string>>(),
                                table["units"].cast<std::vector<std::string>>());
  };
  if (trace_sidecar) {
    flexsim::Json j = common;
    j["columns"] = columns(trace_table);
    j["summary"] = summary;
    flexsim::write_sidecar(*trace_sidecar, target.path, j);
  }
  if (field_sidecar) {
    flexsim::Json j = common;
    j["columns"] = columns(run["field"].cast<py::dict>());
    j["trace"] = target.path;
    flexsim::write_sidecar(*field_sidecar, field_target->path, j);
  }
  return written;
}

/// flexarm.reference: the continuum reference's rows and the sidecar's summary.
py::dict reference(const LoadedScenario& loaded, double frequency)
{
  const config::Scenario& sc = loaded.scenario;
  flexsim::check_reference_config(sc);
  flexsim::ReferenceSummary summary;
  std::optional<Columns> rows;
  analysis::ReferenceTrace trace;
  {
    const py::gil_scoped_release no_gil;
    const models::BuiltModel model = sc.spec->build();
    trace = flexsim::continuum_reference(sc, model, frequency,
                                         [&](const analysis::ReferenceTrace& so_far, const std::vector<double>& row) {
                                           summary.add(so_far, row);
                                           if (!rows) {
                                             std::vector<std::string> units{"s"};
                                             for (int twice = 0; twice < 2; ++twice)
                                               units.insert(units.end(), so_far.units.begin(), so_far.units.end());
                                             rows.emplace(so_far.header, units, 0);
                                           }
                                           rows->add(row);
                                         });
  }
  py::dict d = rows ? rows->release() : py::dict();
  d["summary"] = json_to_python(summary.json(trace));
  return d;
}

/// Runs a verb's computation without the GIL; its JSON object as Python values.
template <class Work>
py::object answer(Work work)
{
  flexsim::Json j;
  {
    const py::gil_scoped_release no_gil;
    j = work();
  }
  return json_to_python(j);
}

}  // namespace

}  // namespace flexarm::python

PYBIND11_MODULE(_flexarm, m)
{
  using namespace flexarm::python;
  m.doc() = "flexarm's C++ core; use the package flexarm.";
  m.attr("__version__") = FLEXARM_VERSION_STRING;
  flexsim::show_notes(false);  // the Python side warns of them (Scenario.notes)

  py::register_exception<flexarm::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<flexarm::SolverError>(m, "SolverError", PyExc_RuntimeError);
  py::register_exception<flexarm::WriteError>(m, "WriteError", PyExc_OSError);
  config_error_type = m.attr("ConfigError");
  solver_error_type = m.attr("SolverError");
  write_error_type = m.attr("WriteError");
  py::register_exception_translator([](std::exception_ptr p) {  // tried first: the last registered
    try {
      if (p) std::rethrow_exception(p);
    } catch (const flexarm::SolverError& e) {
      py::object error = solver_error_type(solver_message(e));
      error.attr("time") = e.time();
      PyErr_SetObject(solver_error_type.ptr(), error.ptr());
    } catch (const flexarm::ConfigError& e) {
      PyErr_SetString(config_error_type.ptr(), e.what());
    } catch (const flexarm::WriteError& e) {
      PyErr_SetString(write_error_type.ptr(), e.what());
    } catch (const flexarm::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<LoadedScenario, std::shared_ptr<LoadedScenario>>(m, "Scenario")
      .def_property_readonly("path", [](const LoadedScenario& s) { return s.input.config; })
      .def_property_readonly("sets", [](const LoadedScenario& s) { return s.input.sets; })
      .def_property_readonly("model", [](const LoadedScenario& s) { return s.scenario.model; })
      .def_property_readonly("text", [](const LoadedScenario& s) { return s.scenario.text; })
      .def_property_readonly("notes", [](const LoadedScenario& s) { return s.scenario.notes; })
      .def_property_readonly("t_end", [](const LoadedScenario& s) { return s.scenario.simulation.t_end; })
      .def_property_readonly("sample_period",
                             [](const LoadedScenario& s) { return s.scenario.simulation.sampling.period; })
      .def("validate",
           [](const LoadedScenario& s) { return answer([&] { return flexsim::validate_result(s.scenario); }); });

  m.def("load", [](const std::string& path, const std::vector<std::string>& sets) {
    auto s = std::make_shared<LoadedScenario>();
    s->input = {path, sets};
    {
      const py::gil_scoped_release no_gil;
      s->scenario = flexarm::config::load_scenario(path, sets);
    }
    return s;
  });
  py::class_<flexsim::sweep::Sweep, std::shared_ptr<flexsim::sweep::Sweep>>(m, "Sweep")
      .def_readonly("path", &flexsim::sweep::Sweep::path)
      .def_readonly("base", &flexsim::sweep::Sweep::base)
      .def_readonly("kind", &flexsim::sweep::Sweep::kind)
      .def_readonly("keys", &flexsim::sweep::Sweep::keys)
      .def_readonly("metrics", &flexsim::sweep::Sweep::metrics)
      .def_property_readonly("tasks", [](const flexsim::sweep::Sweep& sw) {
        py::list tasks;
        for (const auto& t : sw.tasks) {
          py::dict d;
          d["id"] = t.id;
          d["values"] = t.values;
          d["seed"] = t.seed;
          d["sets"] = t.sets;
          d["hash"] = t.hash;
          tasks.append(d);
        }
        return tasks;
      });
  m.def("read_sweep", [](const std::string& path) {
    const py::gil_scoped_release no_gil;
    return std::make_shared<flexsim::sweep::Sweep>(flexsim::sweep::read_sweep(path));
  });
  // One task, as `flexsim sweep run` runs it: (exit, message, the metrics but exit, seconds).
  m.def("run_sweep_task", [](const flexsim::sweep::Sweep& sw, long id) {
    if (id < 1 || id > long(sw.tasks.size()))
      throw flexarm::ConfigError("sweep: no task " + std::to_string(id) + " (1 to " + std::to_string(sw.tasks.size()) +
                                 ")");
    flexsim::sweep::TaskResult r;
    {
      const py::gil_scoped_release no_gil;
      r = flexsim::sweep::run_task(sw, sw.tasks[std::size_t(id - 1)]);
    }
    py::list values;
    for (const auto& v : r.values) values.append(v ? py::object(py::float_(*v)) : py::object(py::none()));
    return py::make_tuple(r.exit, r.message, values, r.seconds);
  });
  m.def("run", &run);
  m.def("write_run", &write_run);
  m.def("reference", &reference);
  m.def("equilibrium",
        [](const LoadedScenario& s) { return answer([&] { return flexsim::equilibrium_result(s.input); }); });
  m.def("modes", [](const LoadedScenario& s, const std::string& hub, int count, bool exact, const std::string& method,
                    std::optional<std::string> shapes, int stations) {
    const flexsim::ModesRequest r{s.input, hub, count, exact, "json", std::move(shapes), stations, method};
    return answer([&] { return flexsim::modes_result(r); });
  });
  m.def("spectrum", [](const LoadedScenario& s, std::optional<int> count, bool exact, double frequency,
                       const std::string& sample_periods) {
    const flexsim::SpectrumRequest r{s.input, count, "json", exact, frequency, sample_periods};
    return answer([&] { return flexsim::spectrum_result(r); });
  });
}
