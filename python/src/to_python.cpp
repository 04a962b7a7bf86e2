#include "to_python.hpp"

#include <cstddef>
#include <limits>

namespace py = pybind11;

namespace flexarm::python {

py::array_t<double> owned_array(std::vector<double>&& values)
{
  auto* owned = new std::vector<double>(std::move(values));
  const py::capsule free(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(py::ssize_t(owned->size()), owned->data(), free);
}

namespace {

bool numeric(const flexsim::Json& j) { return j.is_number() || j.is_null(); }

/// True for a non-empty array of numbers (or nulls, not all of them).
bool numbers(const flexsim::Json& a)
{
  if (!a.is_array() || a.empty()) return false;
  bool any = false;
  for (const auto& v : a) {
    if (!numeric(v)) return false;
    any = any || v.is_number();
  }
  return any;
}

double value(const flexsim::Json& v)
{
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

}  // namespace

py::object json_to_python(const flexsim::Json& j)
{
  switch (j.type()) {
    case flexsim::Json::value_t::null: return py::none();
    case flexsim::Json::value_t::boolean: return py::bool_(j.get<bool>());
    case flexsim::Json::value_t::number_integer: return py::int_(j.get<long long>());
    case flexsim::Json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case flexsim::Json::value_t::number_float: return py::float_(j.get<double>());
    case flexsim::Json::value_t::string: return py::str(j.get<std::string>());
    case flexsim::Json::value_t::object: {
      py::dict d;
      for (const auto& [key, v] : j.items()) d[py::str(key)] = json_to_python(v);
      return std::move(d);
    }
    case flexsim::Json::value_t::array: {
      if (numbers(j)) {
        std::vector<double> out;
        out.reserve(j.size());
        for (const auto& v : j) out.push_back(value(v));
        return owned_array(std::move(out));
      }
      // Rows of equal length, each of numbers: a matrix (eigenvalues as [re, im] pairs).
      bool matrix = !j.empty() && j.front().is_array() && !j.front().empty();
      for (const auto& row : j) matrix = matrix && row.is_array() && row.size() == j.front().size() && numbers(row);
      if (matrix) {
        const std::size_t rows = j.size(), cols = j.front().size();
        py::array_t<double> out({py::ssize_t(rows), py::ssize_t(cols)});
        auto at = out.mutable_unchecked<2>();
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t c = 0; c < cols; ++c) at(py::ssize_t(r), py::ssize_t(c)) = value(j[r][c]);
        return std::move(out);
      }
      py::list l;
      for (const auto& v : j) l.append(json_to_python(v));
      return std::move(l);
    }
    default: return py::none();  // binary and discarded values: the verbs write neither
  }
}

}  // namespace flexarm::python
