#include "flexarm/config/arm_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "flexarm/error.hpp"
#include "flexarm/models/arm/model.hpp"

namespace flexarm::config {

namespace {

/// The largest |g|, |dg/dt| and |d2g/dt2| of a motion, checked against max_drive at the
/// key whose value sets it (`at[i]`), with the formula that gives it (`how[i]`).
void check_peaks(const Section& m, const double (&peak)[3], const char* const (&at)[3], const char* const (&how)[3])
{
  static const char* const what[3] = {"value |g|", "rate |dg/dt|", "acceleration |d2g/dt2|"};
  for (int i = 0; i < 3; ++i) {
    if (peak[i] <= max_drive) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  "the motion's peak %s%s%s = %.3g exceeds %.0e (SI units: m or rad, per s, per s^2): beyond it the "
                  "forces and energies of the run are not representable in floating point (and the linear model "
                  "left its range long before)",
                  what[i], *how[i] != '\0' ? ", " : "", how[i], peak[i], max_drive);
    m.fail(at[i], text);
  }
}

}  // namespace

std::vector<std::string> with_sensor_channels(std::vector<std::string> keys, const Section& top)
{
  keys.emplace_back("seed");
  const YAML::Node sensors = Section::present(top.node("sensors"));
  if (sensors.IsMap())
    for (const auto& kv : sensors)
      if (kv.second.IsMap()) keys.push_back(kv.first.as<std::string>());
  return keys;
}

namespace {

/// The largest table file a config may name.
constexpr std::size_t max_table_bytes = std::size_t(64) << 20;

/// A table's rows: a YAML list of [t, f] pairs, or the CSV file a string names (relative to
/// the config's folder; t, f per line, a header line allowed, # comments).
std::vector<std::pair<double, double>> read_table(const Section& reference)
{
  const Reader& reader = reference.reader();
  const YAML::Node node = reference.node("table");
  std::vector<std::pair<double, double>> rows;
  const std::string where = reference.path("table");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node row = node[i];
      if (!row.IsSequence() || row.size() != 2 || !row[0].IsScalar() || !row[1].IsScalar())
        reader.fail(row, where + "[" + std::to_string(i) + "]", "expected a pair [t, f]");
      double t = 0.0, f = 0.0;
      if (!YAML::convert<double>::decode(row[0], t) || !YAML::convert<double>::decode(row[1], f))
        reader.fail(row, where + "[" + std::to_string(i) + "]", "expected two numbers [t, f]");
      rows.emplace_back(t, f);
    }
  } else if (node.IsScalar()) {
    std::filesystem::path path(node.Scalar());
    if (path.is_relative()) path = std::filesystem::path(reader.file()).parent_path() / path;
    // A regular file of bounded size: a device or a pipe named here must not hang the load.
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
      reference.fail("table", "cannot read the table file " + path.string() + " (not a regular file)");
    if (std::filesystem::file_size(path, error) > max_table_bytes)
      reference.fail(
          "table", formatted("the table file %s is larger than %zu MB", path.string().c_str(), max_table_bytes >> 20));
    std::ifstream in(path);
    if (!in) reference.fail("table", "cannot read the table file " + path.string());
    std::string line;
    long number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty() || line[0] == '#') continue;
      double t = 0.0, f = 0.0;
      char comma = 0;
      std::istringstream fields(line);
      if (!(fields >> t >> comma >> f) || comma != ',') {
        if (rows.empty() && number == 1) continue;  // a header
        reference.fail("table", path.string() + ":" + std::to_string(number) + ": expected t,f");
      }
      rows.emplace_back(t, f);
      if (rows.size() > 10000000) reference.fail("table", "more than 1e7 rows");
    }
  } else {
    reference.fail("table", "expected a list of [t, f] pairs or the name of a CSV file of t,f rows");
  }
  if (rows.empty()) reference.fail("table", "has no rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!std::isfinite(rows[i].first) || !(std::abs(rows[i].second) <= max_drive))
      reference.fail("table", formatted("row %zu: t must be finite and f within +-1e12", i + 1));
    if (i > 0 && !(rows[i].first > rows[i - 1].first))
      reference.fail("table", formatted("row %zu: the times must increase", i + 1));
  }
  return rows;
}

}  // namespace

control::ForceReference read_force_reference(const Section& contact, std::optional<double> fallback)
{
  control::ForceReference r;
  if (!contact.has("desired_force") || !contact.node("desired_force").IsMap()) {
    r.value = contact.real("desired_force", fallback, drive, drive_range);
    return r;
  }
  const Section s = contact.section("desired_force", {"ramp", "sine", "table"});
  int given = 0;
  for (const char* key : {"ramp", "sine", "table"}) given += s.has(key) ? 1 : 0;
  if (given != 1) s.fail("", "give one of ramp, sine or table (or a number: a step)");
  if (s.has("ramp")) {
    const Section ramp = s.section("ramp", {"from", "to", "duration"});
    r.kind = control::ForceReference::Kind::ramp;
    r.from = ramp.real("from", 0.0, drive, drive_range);
    r.to = ramp.real("to", std::nullopt, drive, drive_range);
    r.duration = ramp.real("duration", std::nullopt, positive, "> 0 [s]");
  } else if (s.has("sine")) {
    const Section sine = s.section("sine", {"mean", "amplitude", "frequency"});
    r.kind = control::ForceReference::Kind::sine;
    r.mean = sine.real("mean", std::nullopt, drive, drive_range);
    r.amplitude = sine.real(
        "amplitude", std::nullopt, [](double a) { return a >= 0.0 && a <= max_drive; }, ">= 0 and within 1e12");
    r.frequency = sine.real(
        "frequency", std::nullopt, [](double f) { return f > 0.0 && f <= 1e9; }, "in (0, 1e9] [Hz]");
  } else {
    r.kind = control::ForceReference::Kind::table;
    r.table = read_table(s);
  }
  return r;
}

double read_arm_length(const Section& arm)
{
  const double length = arm.real("length", std::nullopt, positive, "> 0");
  if (length < 1e-6 || length > 1e6)
    arm.fail("length", "must lie in [1e-6, 1e6] m (a flexible arm; the element matrices of a much shorter or "
                       "longer one are not representable in floating point)");
  return length;
}

models::TimoshenkoVariant read_timoshenko_element(const Section& disc)
{
  return disc.choice("timoshenko_element", "exact", {"exact", "linear"}) == "linear" ? models::TimoshenkoVariant::linear
                                                                                     : models::TimoshenkoVariant::exact;
}

models::arm::TorsionElement read_torsion_element(const Section& disc)
{
  return disc.choice("torsion_element", "quadratic", {"quadratic", "linear"}) == "linear"
             ? models::arm::TorsionElement::linear
             : models::arm::TorsionElement::quadratic;
}

models::arm::BeamTheory read_beam_theory(const Section& arm, const Section& disc,
                                         const std::vector<std::string>& timoshenko_keys,
                                         models::TimoshenkoVariant& element)
{
  if (disc.choice("beam", "euler_bernoulli", {"euler_bernoulli", "timoshenko"}) == "timoshenko") {
    element = read_timoshenko_element(disc);
    return models::arm::BeamTheory::timoshenko;
  }
  const char* why = "belongs to a Timoshenko beam: set discretization.beam: timoshenko or remove it";
  for (const auto& key : timoshenko_keys)
    if (arm.has(key)) arm.fail(key, why);
  if (disc.has("timoshenko_element")) disc.fail("timoshenko_element", why);
  return models::arm::BeamTheory::euler_bernoulli;
}

models::arm::Hub read_hub(const Section& hub, const char* inertia_key)
{
  models::arm::Hub h;
  h.present = true;
  h.inertia = hub.real(inertia_key, std::nullopt, positive, "> 0");
  h.drive = read_hub_drive(hub);
  return h;
}

void require_actuated(const Section& hub, const models::arm::HubDrive& drive, const std::string& commanded)
{
  if (drive.drive != models::arm::Drive::actuated)
    hub.fail("drive", std::string("this hub is ") +
                          (drive.drive == models::arm::Drive::locked ? "locked" : "prescribed") + ", but " + commanded);
}

models::LoadSensor read_load_sensor(const Section& sensors, const char* key)
{
  return sensors.choice(key, "consistent_reaction", {"consistent_reaction", "strain_gauge"}) == "strain_gauge"
             ? models::LoadSensor::strain_gauge
             : models::LoadSensor::consistent_reaction;
}

models::ModelSize arm_size(const models::arm::ArmModel& arm)
{
  const models::arm::ArmDofMap dofs = arm.dofs();
  models::ModelSize z;
  z.elements = dofs.n_elements;
  z.fe_coordinates = long(dofs.n_dofs());
  z.interior = long(dofs.n_dofs() - dofs.n_hub());
  z.modes = arm.modes;
  // The modal arm keeps the hub coordinates and adds the contact force's static shape.
  z.coordinates = arm.modes > 0 ? long(dofs.n_hub()) + 1 + arm.modes : z.fe_coordinates;
  z.constraints = 1;
  for (const auto& [hub, actuator] :
       {std::pair{&arm.arm.slider, "slider_force"}, std::pair{&arm.arm.motor, "hub_torque"}}) {
    if (!hub->present) continue;
    z.actuators.emplace_back(actuator);
    if (hub->drive.drive != models::arm::Drive::actuated) {
      ++z.constraints;
      z.held.emplace_back(actuator);
    }
    dae::Exosystem generator;
    if (hub->drive.drive == models::arm::Drive::prescribed && hub->drive.motion &&
        !hub->drive.motion->exosystem(generator))
      z.exact_applies = false;
  }
  return z;
}

ArmReduction read_arm_reduction(const Section& top, const Section& disc, int elements, long max_modes)
{
  ArmReduction r;
  // `all` (or absent): the full FE arm; k: the modal arm.
  const YAML::Node modes = disc.node("modes");
  const bool all_modes = modes.IsDefined() && modes.IsScalar() && modes.Scalar() == "all";
  r.modes = all_modes ? 0 : int(disc.integer("modes", 0, 1, max_modes));
  // The modal basis factorises the interior stiffness, whose condition grows like N⁴: past
  // about 3·10⁴ elements it is not positive definite in double precision (measured on
  // Morita's arm: 2·10⁴ works, 5·10⁴ fails), and the lowest modes are converged to round-off
  // long before.
  constexpr int modal_limit = 20000;
  if (r.modes > 0 && elements > modal_limit)
    disc.fail("elements",
              "a modal arm (discretization.modes) takes at most " + std::to_string(modal_limit) +
                  " elements: the interior stiffness it factorises has a condition number growing like "
                  "N^4 (its lowest modes are converged to round-off at N ~ 10^3); use fewer elements or modes: all");
  const Section damping = top.section("damping", {"rayleigh", "modal_ratio"});
  r.modal_ratio = damping.real("modal_ratio", 0.0, non_negative, ">= 0");
  if (r.modal_ratio > 0.0 && r.modes == 0)
    damping.fail("modal_ratio", "needs a modal arm (discretization.modes: k); on the full FE arm use damping.rayleigh");
  const Section rayleigh = damping.section("rayleigh", {"alpha", "beta"});
  r.damping.alpha = rayleigh.real("alpha", 0.0, non_negative, ">= 0");
  r.damping.beta = rayleigh.real("beta", 0.0, non_negative, ">= 0");
  return r;
}

/// A hub's `drive` (actuated, locked, prescribed) and, when prescribed, its `motion`.
models::arm::HubDrive read_hub_drive(const Section& hub)
{
  models::arm::HubDrive d;
  const std::string drive = hub.choice("drive", "actuated", {"actuated", "locked", "prescribed"});
  d.drive = drive == "locked"       ? models::arm::Drive::locked
            : drive == "prescribed" ? models::arm::Drive::prescribed
                                    : models::arm::Drive::actuated;
  if (d.drive != models::arm::Drive::prescribed) {
    if (hub.has("motion")) hub.fail("motion", "only a hub with drive: prescribed follows a motion");
    return d;
  }
  if (!hub.has("motion"))
    hub.fail("motion", "required for drive: prescribed ({type: cosine_ramp, amplitude, omega}, ...)");
  d.location = hub.reader().location(hub.node("motion"), hub.path("motion"));
  const Section m = hub.section("motion", {"type", "amplitude", "omega", "rate", "times", "values"});
  const std::string type = m.choice("type", "", {"cosine_ramp", "sine", "ramp", "table", "step"});
  auto allow = [&](std::initializer_list<const char*> used) {
    for (const char* key : {"amplitude", "omega", "rate", "times", "values"}) {
      bool ok = false;
      for (const char* u : used) ok = ok || std::string(u) == key;
      if (!ok && m.has(key)) m.fail(key, "does not belong to a " + type + " motion");
    }
  };
  if (type.empty()) m.fail("type", "required key is missing (cosine_ramp, sine, ramp or table)");
  if (type == "step")
    m.fail("type", "a position step cannot be followed by a constraint (it needs an infinite velocity and an "
                   "infinite force); use a cosine_ramp a (1 - cos w t)/2, which reaches a at t = pi/w, or a table");
  if (type == "cosine_ramp" || type == "sine") {
    allow({"amplitude", "omega"});
    const double a = m.real("amplitude", std::nullopt), w = m.real("omega", std::nullopt, positive, "> 0");
    const double f = type == "sine" ? 1.0 : 0.5;  // a sin wt; a (1 - cos wt)/2
    check_peaks(m, {std::abs(a), f * std::abs(a) * w, f * std::abs(a) * w * w}, {"amplitude", "omega", "omega"},
                {"", type == "sine" ? "a w" : "a w/2", type == "sine" ? "a w^2" : "a w^2/2"});
    d.motion = type == "sine" ? dae::sine(a, w) : dae::cosine_ramp(a, w);
  } else if (type == "ramp") {
    allow({"rate"});
    const double rate = m.real("rate", std::nullopt);
    check_peaks(m, {0.0, std::abs(rate), 0.0}, {"rate", "rate", "rate"}, {"", "", ""});
    d.motion = dae::ramp(rate);
  } else {
    allow({"times", "values"});
    std::vector<double> columns[2];
    const char* names[2] = {"times", "values"};
    for (int c = 0; c < 2; ++c) {
      if (!m.has(names[c])) m.fail(names[c], "required key is missing (a list of numbers)");
      const YAML::Node list = m.node(names[c]);
      if (!list.IsSequence() || list.size() < 2 || list.size() > 100000)
        m.fail(names[c], "expected a list of 2 to 100000 numbers");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = m.path(names[c]) + "[" + std::to_string(i) + "]";
        if (!list[i].IsScalar()) m.reader().fail(list[i], where, "expected a number");
        double v = 0.0;
        try {
          v = list[i].as<double>();
        } catch (const YAML::Exception&) {
          m.reader().fail(list[i], where, "expected a number");
        }
        if (!std::isfinite(v)) m.reader().fail(list[i], where, "must be finite");
        columns[c].push_back(v);
      }
    }
    if (columns[0].size() != columns[1].size()) m.fail("values", "needs one value per time");
    if (columns[0][0] != 0.0) m.fail("times", "must start at 0");
    for (std::size_t i = 1; i < columns[0].size(); ++i)
      if (!(columns[0][i] > columns[0][i - 1])) m.fail("times", "must increase strictly");
    d.motion = dae::table(columns[0], columns[1]);
    // A cubic spline's acceleration is linear between the points (its peak is at one); its
    // value and rate are near their peaks at a point or half-way.
    double peak[3] = {0.0, 0.0, 0.0};
    const auto raise = [](double& p, double v) { p = std::isnan(v) ? HUGE_VAL : std::max(p, std::abs(v)); };
    for (const double v : columns[1]) raise(peak[0], v);
    check_peaks(m, peak, {"values", "values", "values"}, {"", "", ""});
    for (std::size_t i = 0; i < columns[0].size(); ++i)
      for (const double t :
           {columns[0][i], i + 1 < columns[0].size() ? 0.5 * (columns[0][i] + columns[0][i + 1]) : columns[0][i]}) {
        raise(peak[0], d.motion->value(t));
        raise(peak[1], d.motion->rate(t));
        raise(peak[2], d.motion->acceleration(t));
      }
    const char* spline = "of the spline through the points (times closer together, or larger steps in value, raise it)";
    check_peaks(m, peak, {"times", "times", "times"}, {spline, spline, spline});
  }
  return d;
}

}  // namespace flexarm::config
