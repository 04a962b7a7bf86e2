#pragma once
// Values crossing to Python: NumPy arrays that own a C++ buffer, and the verbs' JSON objects.
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "verb.hpp"

namespace flexarm::python {

/// `values` as a 1-D float64 array that owns them (moved, not copied).
[[nodiscard]] pybind11::array_t<double> owned_array(std::vector<double>&& values);

/// A JSON value as Python's: objects are dicts (in their order), strings, numbers, booleans and
/// null (None) as themselves; an array of numbers (null among them read as NaN: the verbs
/// write a non-finite figure as null) is a 1-D float64 array, an array of equally long such
/// arrays a 2-D one, and any other array a list.
[[nodiscard]] pybind11::object json_to_python(const flexsim::Json& j);

}  // namespace flexarm::python
