// Shared pieces of the Python module's translation units: the process-wide plugin
// registry, numpy arrays that own C++ buffers (no copy on the way out) and argument checks.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dexwrench/registry.h"

namespace dexwrench::python {

namespace py = pybind11;

// Float64 C-order input: no copy when the caller's array already is one.
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The registry every call uses; load_plugins (once, at import) fills it.
Registry& registry();

// A numpy array viewing `buffer` (moved onto the heap and freed with the array).
template <class T>
py::array owning_array(std::vector<T>&& buffer, std::vector<py::ssize_t> shape,
                       std::vector<py::ssize_t> strides = {}) {
  auto* owned = new std::vector<T>(std::move(buffer));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (strides.empty()) return py::array_t<T>(shape, owned->data(), free_when_done);
  return py::array_t<T>(shape, strides, owned->data(), free_when_done);
}

// Contacts given as (m, 3) or (B, m, 3): the batch, m and whether a batch axis was given.
struct ContactShape {
  py::ssize_t batch = 1;
  int m = 0;
  bool batched = false;
};
ContactShape contact_shape(const InArray& points, const InArray& normals, const std::string& where);

py::list plugin_list();
py::list load_plugins_from(const std::vector<std::string>& extra_dirs);

void bind_gws(py::module_& m);
void bind_energy(py::module_& m);
void bind_pipelines(py::module_& m);
void bind_hand(py::module_& m);

}  // namespace dexwrench::python
