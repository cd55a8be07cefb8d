// The Python module `shs` (pybind11): what its files share. Arrays cross as numpy buffers,
// checked here so that a wrong dtype, shape or layout is a TypeError or ValueError naming the
// argument before the engine sees a pointer.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "shs/sequence.h"

namespace shs::python {

namespace py = pybind11;

// A Python SequenceSet: the engine's shared, immutable set.
struct Set {
  std::shared_ptr<const SequenceSet> set;
};

// The enum whose name (the engine's spelling, FooName) is `name`, or a ValueError that lists
// the accepted ones.
template <typename E, size_t N>
E ParseName(const char* where, const char* argument, const std::string& name,
            const char* (*name_of)(E), const std::array<E, N>& values) {
  std::string accepted;
  for (const E value : values) {
    if (name == name_of(value)) return value;
    accepted += (accepted.empty() ? "" : ", ") + std::string(name_of(value));
  }
  throw py::value_error(std::string(where) + ": " + argument + " '" + name + "' is not one of " +
                        accepted);
}

inline constexpr std::array kDomains = {Domain::kSphere, Domain::kHemisphere};

// Directions in structure-of-arrays form, as the engine's batch calls take them, and the shape
// of the array they came from without its last axis (the shape of a result per direction).
struct Directions {
  std::vector<double> x, y, z;
  std::vector<py::ssize_t> shape;
};

// `dirs`: any float array-like of shape (..., 3), float32 or float64, any strides.
Directions ReadDirections(const py::handle& dirs, const char* where);

// A float64 array of `shape` holding `values`.
py::array_t<double> ToArray(const std::vector<double>& values,
                            const std::vector<py::ssize_t>& shape);

// str(value), for messages.
inline std::string Str(const py::handle& value) { return py::str(value).cast<std::string>(); }

// numpy's float32 or float64, or a TypeError naming the argument.
bool IsFloat32(const py::dtype& dtype, const char* where, const char* argument);

void RegisterSet(py::module_& m);
void RegisterDensity(py::module_& m);
void RegisterSampler(py::module_& m);

}  // namespace shs::python
