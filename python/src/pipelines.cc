// Pipelines (what `dexwrench run` does) and hands (forward kinematics) from Python.
#include <pybind11/stl.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.h"
#include "dexwrench/error.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/job.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/pipeline.h"

namespace dexwrench::python {
namespace {

// Runs a pipeline given as a file (`path`) or as JSON text (`document`, named `name` in
// messages, relative names resolving against `base_dir`), with --set style overrides.
// Returns the exit code and the pipeline as it ran (JSON text), so Python finds its output.
py::tuple run_pipeline(const std::string& path, const std::string& document, const std::string& name,
                       const std::string& base_dir, const std::vector<std::string>& overrides, bool quiet) {
  int code = 0;
  std::string resolved;
  {
    py::gil_scoped_release release;
    const Pipeline pipeline =
        document.empty() ? load_pipeline(path, overrides)
                         : load_pipeline_document(parse_json_text(document, name), name, base_dir, overrides);
    const std::string where = (document.empty() ? path : name) + ":";
    try {
      auto job = registry().create<Job>(*pipeline.json, where);
      code = job->run({registry(), pipeline.path, pipeline.base_dir, quiet});
    } catch (const Error& e) {
      throw Error(attribute_error(pipeline, e.what()));  // as the CLI: the file that wrote the key
    }
    resolved = pipeline.json->dump();
  }
  return py::make_tuple(code, resolved);
}

class HandBinding {
 public:
  explicit HandBinding(const std::string& block_text)
      : kinematics_(load(block_text), "hand") {}

  const HandModel& model() const { return kinematics_.model(); }

  std::vector<std::string> dof_names() const {
    std::vector<std::string> names;
    for (const HandDof& d : model().dofs) names.push_back(d.name);
    return names;
  }
  std::vector<std::string> link_names() const {
    std::vector<std::string> names;
    for (const HandLink& l : model().links) names.push_back(l.name);
    return names;
  }
  py::array limits() const {
    std::vector<double> v;
    for (const HandDof& d : model().dofs) v.insert(v.end(), {d.lower, d.upper});
    return owning_array(std::move(v), {static_cast<py::ssize_t>(model().dofs.size()), 2});
  }
  py::array seed_pose_array() const { return owning_array(seed_pose(model()), {model().q_size()}); }
  py::array sphere_radii() const {
    std::vector<double> r;
    for (const CollisionSphere& s : model().spheres) r.push_back(s.radius);
    return owning_array(std::move(r), {static_cast<py::ssize_t>(r.size())});
  }
  std::vector<int> sphere_links() const {
    std::vector<int> links;
    for (const CollisionSphere& s : model().spheres) links.push_back(s.link);
    return links;
  }

  // q (D,) or (B, D) -> link frames (B, L, 4, 4), sphere centres (B, S, 3) and the contact
  // points of `fingers` (all of them when empty) (B, m, 3); no batch axis out if none in.
  py::dict forward(const InArray& q, const std::vector<std::string>& finger_list) const {
    const int D = model().q_size();
    require((q.ndim() == 1 || q.ndim() == 2) && q.shape(q.ndim() - 1) == D,
            "Hand.forward: q: expected shape (" + std::to_string(D) + ",) or (B, " + std::to_string(D) +
                ") for " + model().name);
    const bool batched = q.ndim() == 2;
    const int B = batched ? static_cast<int>(q.shape(0)) : 1;
    for (py::ssize_t i = 0; i < q.size(); ++i)
      require(std::isfinite(q.data()[i]), "Hand.forward: q: expected finite numbers");
    const std::vector<std::string> names = finger_list.empty() ? finger_names(model()) : finger_list;
    const std::vector<int> fingers = find_fingers(model(), names, "fingers");
    KinematicsState state;
    {
      py::gil_scoped_release release;
      kinematics_.forward(q.data(), B, fingers, state);
    }
    const int L = kinematics_.link_count(), S = kinematics_.sphere_count(), m = static_cast<int>(fingers.size());
    std::vector<double> frames(16 * static_cast<std::size_t>(L) * B);
    for (std::size_t i = 0; i < static_cast<std::size_t>(L) * B; ++i) {
      const double* pose = &state.link_poses[12 * i];
      double* f = &frames[16 * i];
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) f[4 * r + c] = pose[3 * r + c];
        f[4 * r + 3] = pose[9 + r];
      }
      f[15] = 1;
    }
    auto shape = [&](std::vector<py::ssize_t> tail) {
      if (batched) tail.insert(tail.begin(), B);
      return tail;
    };
    py::dict out;
    out["link_frames"] = owning_array(std::move(frames), shape({L, 4, 4}));
    out["spheres"] = owning_array(std::move(state.spheres), shape({S, 3}));
    out["contacts"] = owning_array(std::move(state.contacts), shape({m, 3}));
    out["fingers"] = names;
    return out;
  }

 private:
  static HandModel load(const std::string& block_text) {
    const nlohmann::json block = parse_json_text(block_text, "Hand");
    py::gil_scoped_release release;
    return registry().create<HandSource>(block, "Hand:")->load();
  }

  Kinematics kinematics_;
};

}  // namespace

void bind_pipelines(py::module_& m) {
  m.def("run_pipeline", &run_pipeline, py::arg("path"), py::arg("document"), py::arg("name"),
        py::arg("base_dir"), py::arg("overrides"), py::arg("quiet"));
}

void bind_hand(py::module_& m) {
  py::class_<HandBinding>(m, "Hand")
      .def(py::init<const std::string&>(), py::arg("block"))
      .def_property_readonly("name", [](const HandBinding& h) { return h.model().name; })
      .def_property_readonly("dof_names", &HandBinding::dof_names)
      .def_property_readonly("link_names", &HandBinding::link_names)
      .def_property_readonly("finger_names", [](const HandBinding& h) { return finger_names(h.model()); })
      .def_property_readonly("limits", &HandBinding::limits)
      .def_property_readonly("sphere_radii", &HandBinding::sphere_radii)
      .def_property_readonly("sphere_links", &HandBinding::sphere_links)
      .def_property_readonly("q_size", [](const HandBinding& h) { return h.model().q_size(); })
      .def("seed_pose", &HandBinding::seed_pose_array)
      .def("forward", &HandBinding::forward, py::arg("q"), py::arg("fingers") = std::vector<std::string>{});
}

}  // namespace dexwrench::python
