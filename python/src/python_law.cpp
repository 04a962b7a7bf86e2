#include "python_law.hpp"

#include <cmath>

#include <pybind11/numpy.h>

#include "flexarm/error.hpp"

namespace py = pybind11;

namespace flexarm::python {

namespace {

std::vector<std::string> names_of(const py::object& law, const char* attribute, const std::string& who)
{
  const py::object value = law.attr(attribute);
  const std::string where = who + "." + attribute;
  if (py::isinstance<py::str>(value) || !py::isinstance<py::iterable>(value))
    throw ConfigError(where + ": a list of names, e.g. [\"contact_force\"], not " +
                      std::string(py::str(py::repr(value))));
  std::vector<std::string> names;
  for (const py::handle item : value) {
    if (!py::isinstance<py::str>(item))
      throw ConfigError(where + ": each name is a string, not " + std::string(py::str(py::repr(item))));
    names.push_back(item.cast<std::string>());
  }
  return names;
}

}  // namespace

PythonLaw::PythonLaw(py::object law, double sample_period) : period(sample_period), law_(std::move(law))
{
  name = py::str(law_.attr("name"));
  readings = names_of(law_, "readings", name);
  actuators = names_of(law_, "actuators", name);
  if (actuators.empty()) throw ConfigError(name + ".actuators: the law commands no actuator");
  command_ = law_.attr("command");
}

void PythonLaw::command(double t, const Eigen::Ref<const Eigen::VectorXd>& m, Eigen::Ref<Eigen::VectorXd> u) const
{
  const py::gil_scoped_acquire gil;
  py::array_t<double> readings_now(m.size());
  std::copy(m.data(), m.data() + m.size(), readings_now.mutable_data());
  const py::object out = command_(t, readings_now);
  const auto fail = [&](const std::string& why) {
    throw py::type_error(name + ".command(t = " + std::to_string(t) + ", m) " + why + "; it must return " +
                         std::to_string(u.size()) + " number(s), one per actuator (" + actuators.front() +
                         (actuators.size() > 1 ? ", ..." : "") + ")");
  };
  const Eigen::Index n = u.size();
  if (PyFloat_Check(out.ptr()) || PyLong_Check(out.ptr())) {
    if (n != 1) fail("returned a single number");
    u[0] = out.cast<double>();
  } else if (py::isinstance<py::array>(out)) {
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
    if (!values || values.ndim() > 1 || values.size() != n)
      fail("returned an array of shape " + std::string(py::str(out.attr("shape"))));
    std::copy(values.data(), values.data() + n, u.data());
  } else if (PySequence_Check(out.ptr()) && !py::isinstance<py::str>(out)) {
    const auto items = py::reinterpret_borrow<py::sequence>(out);
    if (Eigen::Index(items.size()) != n) fail("returned " + std::to_string(items.size()) + " value(s)");
    for (Eigen::Index j = 0; j < n; ++j) {
      const double v = PyFloat_AsDouble(items[std::size_t(j)].ptr());
      if (v == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        fail("returned " + std::string(py::str(py::repr(items[std::size_t(j)]))) + " for " + actuators[std::size_t(j)] +
             ", not a number");
      }
      u[j] = v;
    }
  } else {
    fail("returned " + std::string(py::str(py::repr(out))));
  }
  for (Eigen::Index j = 0; j < n; ++j)
    if (!std::isfinite(u[j]))
      throw SolverError(t, name + ".command returned " + std::to_string(u[j]) + " for " + actuators[std::size_t(j)] +
                               " (a command must be a finite number)");
}

}  // namespace flexarm::python
