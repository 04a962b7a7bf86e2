#include "flexarm/trace/columns.hpp"

#include <utility>

namespace flexarm::trace {

Column functional_column(std::string name, std::string unit, dae::Functional functional)
{
  return {std::move(name),
          std::move(unit),
          [f = std::move(functional)](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y,
                                      const Eigen::VectorXd& yp) { return dae.read(f, y, yp); },
          Column::Form::affine,
          nullptr,
          {}};
}

Column reading_column(const dae::MechanicalSystem& system, const std::string& reading, std::string name)
{
  const dae::Reading& s = system.reading(reading);
  Column c = functional_column(name.empty() ? s.name : std::move(name), s.unit, s.functional);
  c.source = {Column::Source::Kind::reading, s.name};
  return c;
}

Column command_column(const dae::MechanicalSystem& system, const std::string& actuator, std::string name)
{
  const Eigen::Index a = system.actuator(actuator);
  Column c{name.empty() ? actuator : std::move(name),
           system.actuators[std::size_t(a)].unit,
           [a](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
             return y[dae.layout().u() + a];
           },
           Column::Form::affine,
           nullptr,
           {}};
  c.source = {Column::Source::Kind::command, actuator};
  return c;
}

Column disturbance_column(const dae::MechanicalSystem& system, const std::string& actuator, std::string name)
{
  const Eigen::Index a = system.actuator(actuator);
  Column c{name.empty() ? actuator + "_disturbance" : std::move(name),
           system.actuators[std::size_t(a)].unit,
           [a](const dae::ClosedLoopDae& dae, const Eigen::VectorXd&, const Eigen::VectorXd&) {
             return dae.disturbance()[a];
           },
           Column::Form::affine,
           nullptr,
           {}};
  c.source = {Column::Source::Kind::disturbance, actuator};
  return c;
}

Column filtered_column(std::string name, std::string unit)
{
  Column c{
      std::move(name),
      std::move(unit),
      [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) { return dae.filtered(y); },
      Column::Form::affine,
      nullptr,
      {}};
  c.source.kind = Column::Source::Kind::filtered;
  return c;
}

Column position_residual_column(Eigen::Index row, double scale, std::string name, std::string unit)
{
  return {std::move(name),
          std::move(unit),
          [row, scale](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
            const auto& L = dae.layout();
            return (dae.system().G * y.segment(L.q(), L.n_q))[row] / scale;
          },
          Column::Form::affine,
          nullptr,
          {}};
}

Column velocity_residual_column(Eigen::Index row, double scale, std::string name, std::string unit)
{
  return {std::move(name),
          std::move(unit),
          [row, scale](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
            const auto& L = dae.layout();
            return (dae.system().G * y.segment(L.v(), L.n_q))[row] / scale;
          },
          Column::Form::affine,
          nullptr,
          {}};
}

Column energy_column(std::string name, std::string unit, Energy energy)
{
  auto e = std::make_shared<const Energy>(std::move(energy));
  return {std::move(name),
          std::move(unit),
          [e](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
            const auto& L = dae.layout();
            return (*e)(y.segment(L.q(), L.n_q), y.segment(L.v(), L.n_q));
          },
          Column::Form::energy,
          e,
          {}};
}

std::vector<Column> default_columns(const dae::MechanicalSystem& system, const dae::OutputFilter& filter)
{
  std::vector<Column> c;
  for (const auto& s : system.readings) c.push_back(reading_column(system, s.name));
  for (const auto& a : system.actuators) {
    c.push_back(command_column(system, a.name));
    c.push_back(disturbance_column(system, a.name));
  }
  if (filter.bandwidth > 0.0)
    c.push_back(filtered_column(filter.reading + "_filtered", system.reading(filter.reading).unit));
  for (Eigen::Index r = 0; r < system.n_constraints(); ++r) {
    const std::string suffix = r == 0 ? "" : "_" + std::to_string(r + 1);
    c.push_back(position_residual_column(r, 1.0, "constraint_residual" + suffix, "m"));
    c.push_back(velocity_residual_column(r, 1.0, "velocity_residual" + suffix, "m/s"));
  }
  return c;
}

std::vector<std::string> header(const std::vector<Column>& columns)
{
  std::vector<std::string> names{"t"};
  for (const auto& c : columns) names.push_back(c.name);
  return names;
}

void evaluate(const std::vector<Column>& columns, const dae::ClosedLoopDae& dae, double t, const Eigen::VectorXd& y,
              const Eigen::VectorXd& yp, std::vector<double>& row)
{
  row.resize(columns.size() + 1);
  row[0] = t;
  for (std::size_t i = 0; i < columns.size(); ++i) row[i + 1] = columns[i].value(dae, y, yp);
}

}  // namespace flexarm::trace
