// The task energy (energy.task_cosine / energy.task_l2, the same plugin synthesis runs) and
// its gradient with respect to contact points and normals: on numpy arrays (CPU, float64),
// and on device arrays given through __cuda_array_interface__ (CUDA, float32, no copies).
#include <pybind11/stl.h>

#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/energy.h"
#include "dexwrench/error.h"
#include "dexwrench/kinematics.h"

namespace dexwrench::python {
namespace {

// The energy interface is handed a synthesis setup; the task energy reads only its contact
// fields, so a one-link hand with no joints stands in for the hand.
HandModel contacts_only_hand() {
  HandModel hand;
  hand.name = "contacts";
  hand.source = "dexwrench python";
  hand.links = {{"root", -1}};
  hand.self_collision_buffer = {0.0};
  return hand;
}

// A device array described by __cuda_array_interface__ (PyTorch, CuPy, Numba).
struct DeviceView {
  float* data = nullptr;
  std::vector<py::ssize_t> shape;
};

DeviceView device_view(const py::object& array, const std::string& what, bool writable) {
  require(py::hasattr(array, "__cuda_array_interface__"),
          what + ": expected a CUDA array (an object with __cuda_array_interface__, e.g. a torch tensor on the GPU)");
  const py::dict cai = array.attr("__cuda_array_interface__");
  const std::string typestr = py::str(cai["typestr"]);
  require(typestr == "<f4", what + ": expected float32 (typestr <f4), got " + typestr);
  DeviceView view;
  for (const auto& d : py::tuple(cai["shape"])) view.shape.push_back(d.cast<py::ssize_t>());
  // Strides: absent (None) means C order; otherwise they must be C order too.
  if (cai.contains("strides") && !cai["strides"].is_none()) {
    const py::tuple strides = cai["strides"];
    py::ssize_t expected = sizeof(float);
    for (std::size_t d = view.shape.size(); d-- > 0;) {
      require(view.shape[d] == 1 || strides[d].cast<py::ssize_t>() == expected,
              what + ": expected a contiguous (C-ordered) array");
      expected *= view.shape[d];
    }
  }
  const py::tuple data = cai["data"];
  require(!(writable && data[1].cast<bool>()), what + ": expected a writable array");
  view.data = reinterpret_cast<float*>(data[0].cast<std::uintptr_t>());
  return view;
}

class TaskEnergyBinding {
 public:
  TaskEnergyBinding(const std::vector<double>& w, double gamma_deg, double mu, std::int64_t samples,
                    double delta, const std::string& model, double mu2, std::uint64_t seed,
                    const std::string& distance, bool normalize)
      : friction_{mu, mu2}, normalize_(normalize), hand_(contacts_only_hand()), kinematics_(hand_, "contacts") {
    require(distance == "cosine" || distance == "l2",
            "TaskEnergy: distance: expected \"cosine\" or \"l2\", got \"" + distance + "\"");
    require(samples >= 1, "TaskEnergy: samples: expected K >= 1, got " + std::to_string(samples));
    try {
      tws_ = make_tws(w, gamma_deg);
    } catch (...) {
      rethrow_with_context("TaskEnergy: w/gamma_deg");
    }
    model_ = registry().create<ContactModel>(nlohmann::json{{"type", "contact." + model}, {"delta_deg", delta}},
                                             "TaskEnergy: model=" + model);
    try {
      model_->check(friction_);
    } catch (...) {
      rethrow_with_context("TaskEnergy: mu/mu2");
    }
    type_ = "energy.task_" + distance;
    u_ = sample_directions(samples, seed);
  }

  // energy [B] (or a float), and dE/dp, dE/dn of the shape of the input.
  py::tuple evaluate(const InArray& points, const InArray& normals, bool gradient) {
    const ContactShape s = contact_shape(points, normals, "TaskEnergy");
    const py::ssize_t B = s.batch;
    const int m = s.m;
    std::vector<double> cost(B), gp(gradient ? 3 * m * B : 0, 0.0), gn(gradient ? 3 * m * B : 0, 0.0);
    {
      py::gil_scoped_release release;
      for (py::ssize_t b = 0; b < B; ++b) {
        try {
          check_contacts(points.data() + 3 * m * b, normals.data() + 3 * m * b, m);
        } catch (...) {
          rethrow_with_context(s.batched ? "TaskEnergy: case " + std::to_string(b) : std::string("TaskEnergy"));
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      prepare(m);
      PoseBatch poses;
      poses.batch = B;
      poses.contacts = m;
      poses.surface_points = points.data();
      poses.surface_normals = normals.data();
      PoseBatchGradient g;
      g.surface_points = gp.data();
      g.surface_normals = gn.data();
      energy_->evaluate(poses, cost.data(), gradient ? &g : nullptr);
    }
    std::vector<py::ssize_t> shape = {m, 3};
    if (s.batched) shape.insert(shape.begin(), B);
    py::object e = s.batched ? py::object(owning_array(std::move(cost), {B})) : py::object(py::float_(cost[0]));
    if (!gradient) return py::make_tuple(e, py::none(), py::none());
    return py::make_tuple(e, owning_array(std::move(gp), shape), owning_array(std::move(gn), shape));
  }

  // The same on the GPU, in float32, on arrays that stay there: points, normals (B, m, 3)
  // in; energy (B,) and, when given, grad_points, grad_normals (B, m, 3) overwritten. The
  // kernels queue on `stream` (a cudaStream_t as an integer, e.g. torch's current stream),
  // which is then synchronized; nothing is copied to or from the host.
  void evaluate_device(const py::object& points, const py::object& normals, const py::object& energy,
                       const py::object& grad_points, const py::object& grad_normals, std::uintptr_t stream) {
    require(cuda_available(), "TaskEnergy.evaluate_device: " + cuda_device_description());
    const DeviceView p = device_view(points, "points", false), n = device_view(normals, "normals", false),
                     e = device_view(energy, "energy", true);
    require(p.shape.size() == 3 && p.shape[2] == 3, "points: expected shape (B, m, 3)");
    require(n.shape == p.shape, "normals: expected the shape of points");
    const py::ssize_t B = p.shape[0];
    const int m = static_cast<int>(p.shape[1]);
    require(e.shape == std::vector<py::ssize_t>{B}, "energy: expected shape (B,)");
    const bool gradient = !grad_points.is_none() || !grad_normals.is_none();
    DeviceView gp, gn;
    if (gradient) {
      gp = device_view(grad_points, "grad_points", true);
      gn = device_view(grad_normals, "grad_normals", true);
      require(gp.shape == p.shape && gn.shape == p.shape, "grad_points, grad_normals: expected the shape of points");
    }
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    prepare(m);
    if (prepared_batch_ < B) {
      require(energy_->prepare_cuda(*setup_, B), type_ + ": this build has no CUDA kernels for it");
      prepared_batch_ = B;
    }
    void* s = reinterpret_cast<void*>(stream);
    DevicePoseBatch poses;
    poses.batch = B;
    poses.contacts = m;
    poses.surface_points = p.data;
    poses.surface_normals = n.data;
    DevicePoseBatchGradient g;
    if (gradient) {
      const std::size_t bytes = sizeof(float) * 3 * m * B;
      device_memset_async(gp.data, 0, bytes, s);  // the energy adds into its gradient
      device_memset_async(gn.data, 0, bytes, s);
      g.surface_points = gp.data;
      g.surface_normals = gn.data;
    }
    energy_->evaluate_cuda(poses, e.data, gradient ? &g : nullptr, s);
    device_synchronize(s);
  }

  py::array directions() const {
    std::vector<float> copy(u_.values.begin(), u_.values.end());
    const py::ssize_t K = u_.count, f = sizeof(float);
    return owning_array(std::move(copy), {K, 6}, {f, K * f});
  }
  std::int64_t samples() const { return u_.count; }

 private:
  // (Re)builds the energy for m contacts (the energy is prepared for one m at a time).
  void prepare(int m) {
    if (energy_ && prepared_m_ == m) return;
    energy_ = registry().create<Energy>(nlohmann::json{{"type", type_}}, "TaskEnergy");
    setup_ = std::make_unique<SynthesisSetup>(
        SynthesisSetup{hand_, kinematics_, std::vector<int>(m, 0), tws_, friction_, *model_, u_, normalize_});
    energy_->prepare(*setup_);
    prepared_m_ = m;
    prepared_batch_ = 0;
  }

  Friction friction_;
  bool normalize_;
  TaskWrenchSpace tws_;
  std::string type_;
  Directions u_;
  std::unique_ptr<ContactModel> model_;
  HandModel hand_;
  Kinematics kinematics_;
  std::unique_ptr<SynthesisSetup> setup_;
  std::unique_ptr<Energy> energy_;
  int prepared_m_ = -1;
  py::ssize_t prepared_batch_ = 0;
  std::mutex mutex_;
};

}  // namespace

void bind_energy(py::module_& m) {
  py::class_<TaskEnergyBinding>(m, "TaskEnergy")
      .def(py::init<const std::vector<double>&, double, double, std::int64_t, double, const std::string&, double,
                    std::uint64_t, const std::string&, bool>(),
           py::arg("w"), py::arg("gamma_deg"), py::arg("mu"), py::arg("samples") = 100, py::arg("delta") = 15.0,
           py::arg("model") = "pcf", py::arg("mu2") = 0.0, py::arg("seed") = 0, py::arg("distance") = "cosine",
           py::arg("normalize") = true)
      .def("evaluate", &TaskEnergyBinding::evaluate, py::arg("points"), py::arg("normals"),
           py::arg("gradient") = true)
      .def("evaluate_device", &TaskEnergyBinding::evaluate_device, py::arg("points"), py::arg("normals"),
           py::arg("energy"), py::arg("grad_points") = py::none(), py::arg("grad_normals") = py::none(),
           py::arg("stream") = 0)
      .def_property_readonly("directions", &TaskEnergyBinding::directions)
      .def_property_readonly("samples", &TaskEnergyBinding::samples);
}

}  // namespace dexwrench::python
