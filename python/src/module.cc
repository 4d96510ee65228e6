// The dexwrench Python module (`dexwrench._core`): errors, plugins, the GWS estimator and
// its metrics. Energies, pipelines and hands are bound in their own files.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.h"
#include "dexwrench/config.h"
#include "dexwrench/cuda.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/task.h"
#ifdef DEXWRENCH_PY_EXACT_METRICS
#include "exact_metrics.h"
#endif

namespace dexwrench::python {

Registry& registry() {
  static Registry instance;
  return instance;
}

ContactShape contact_shape(const InArray& points, const InArray& normals, const std::string& where) {
  ContactShape s;
  const auto nd = points.ndim();
  require(nd == 2 || nd == 3, where + ": points: expected an array of shape (m, 3) or (B, m, 3), got " +
                                  std::to_string(nd) + " dimensions");
  require(points.shape(nd - 1) == 3, where + ": points: expected 3 coordinates per contact, got " +
                                         std::to_string(points.shape(nd - 1)));
  require(normals.ndim() == nd, where + ": normals: expected the shape of points");
  for (py::ssize_t d = 0; d < nd; ++d)
    require(normals.shape(d) == points.shape(d), where + ": normals: expected the shape of points");
  s.batched = nd == 3;
  s.batch = s.batched ? points.shape(0) : 1;
  s.m = static_cast<int>(points.shape(nd - 2));
  require(s.m > 0, where + ": points: expected at least one contact");
  require(s.batch > 0, where + ": points: expected at least one case");
  return s;
}

namespace {

// Directions are shared by calls with the same (K, seed): sampled once, viewed by every
// result array that returns them, and kept while some array views them (the last ones used
// are kept in any case, so that a loop of calls samples once).
std::shared_ptr<const Directions> shared_directions(std::int64_t K, std::uint64_t seed) {
  static std::mutex mutex;
  static std::map<std::pair<std::int64_t, std::uint64_t>, std::weak_ptr<const Directions>> cache;
  static std::shared_ptr<const Directions> last;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{K, seed}];
  auto found = slot.lock();
  if (!found) {
    found = std::make_shared<const Directions>(sample_directions(K, seed));
    slot = found;
  }
  last = found;
  return found;
}

// (K, 6) view of the [6][K] directions, keeping them alive.
py::array directions_view(std::shared_ptr<const Directions> u) {
  auto* keep = new std::shared_ptr<const Directions>(u);
  py::capsule owner(keep, [](void* p) { delete static_cast<std::shared_ptr<const Directions>*>(p); });
  const py::ssize_t K = u->count, f = sizeof(float);
  py::array view(py::dtype::of<float>(), {K, py::ssize_t(6)}, {f, K * f}, u->values.data(), owner);
  view.attr("setflags")(py::arg("write") = false);  // shared by every result of (K, seed)
  return view;
}

std::unique_ptr<ContactModel> make_model(const std::string& model, double delta_deg, const Friction& friction) {
  const nlohmann::json block = {{"type", "contact." + model}, {"delta_deg", delta_deg}};
  auto made = registry().create<ContactModel>(block, "model=" + model);
  try {
    made->check(friction);
  } catch (...) {
    rethrow_with_context("mu/mu2");
  }
  return made;
}

py::dict gws(const InArray& points, const InArray& normals, double mu, std::int64_t samples, double delta,
             const std::string& model_name, double mu2, std::uint64_t seed, bool normalize,
             const std::string& backend, bool support, const std::vector<double>& tws_w, double gamma_deg) {
  const ContactShape shape = contact_shape(points, normals, "gws");
  // With a TWS and support: Eq. 3's epsilon_t by the support function too.
  require(tws_w.empty() || support, "gws: tws: epsilon_t_support needs support=True as well");
  const bool task = !tws_w.empty();
  TaskWrenchSpace tws;
  if (task) {
    try {
      tws = make_tws(tws_w, gamma_deg);
    } catch (...) {
      rethrow_with_context("gws: tws/gamma_deg");
    }
  }
  require(samples >= 1, "gws: samples: expected K >= 1, got " + std::to_string(samples));
  require(backend == "cpu" || backend == "cuda", "gws: backend: expected \"cpu\" or \"cuda\", got \"" + backend + "\"");
  const Friction friction{mu, mu2};
  const auto model = make_model(model_name, delta, friction);
  const py::ssize_t B = shape.batch, K = samples;
  const int m = shape.m;
  std::shared_ptr<const Directions> u;
  std::vector<float> w(static_cast<std::size_t>(B) * 6 * K);
  std::vector<double> epsilon(B), center(3 * B), scale(B), epsilon_support(support ? B : 0),
      epsilon_t_support(task ? B : 0);
  std::vector<double> normalized(support ? 3 * m * B : 0);  // p' of every case, for support_epsilon
  {
    py::gil_scoped_release release;
    u = shared_directions(K, seed);
    const double* p = points.data();
    const double* n = normals.data();
    std::vector<float> pf(3 * m * B), nf(3 * m * B);
    std::vector<double> pn(3 * m);
    for (py::ssize_t b = 0; b < B; ++b) {
      try {
        check_contacts(p + 3 * m * b, n + 3 * m * b, m);
      } catch (...) {
        rethrow_with_context(shape.batched ? "gws: case " + std::to_string(b) : std::string("gws"));
      }
      const Normalization frame = normalization_of(p + 3 * m * b, m, normalize);
      apply_normalization(frame, p + 3 * m * b, m, pn.data());
      if (support) std::copy(pn.begin(), pn.end(), normalized.begin() + 3 * m * b);
      for (int i = 0; i < 3 * m; ++i) {
        pf[3 * m * b + i] = static_cast<float>(pn[i]);
        nf[3 * m * b + i] = static_cast<float>(n[3 * m * b + i]);
      }
      std::copy(frame.center, frame.center + 3, &center[3 * b]);
      scale[b] = frame.scale;
    }
    if (backend == "cuda") {
      if (!cuda_available()) throw Error("gws: backend cuda: " + cuda_device_description());
      CudaGws cuda(*u);
      for (py::ssize_t b = 0; b < B; ++b)
        cuda.estimate(*model, friction, &pf[3 * m * b], &nf[3 * m * b], m, &w[6 * K * b]);
    } else {
      SupportArgs<float> args;
      args.batch = B;
      args.m = m;
      args.p = pf.data();
      args.n = nf.data();
      args.u = u->values.data();
      args.K = K;
      args.w = w.data();
      model->support(friction, args);
    }
    for (py::ssize_t b = 0; b < B; ++b) epsilon[b] = min_norm(&w[6 * K * b], K);
    for (py::ssize_t b = 0; b < static_cast<py::ssize_t>(epsilon_support.size()); ++b)
      epsilon_support[b] =
          support_epsilon(*model, friction, &normalized[3 * m * b], normals.data() + 3 * m * b, m, *u, &w[6 * K * b])
              .value;
    for (py::ssize_t b = 0; b < static_cast<py::ssize_t>(epsilon_t_support.size()); ++b)
      epsilon_t_support[b] = support_epsilon_t(*model, friction, &normalized[3 * m * b], normals.data() + 3 * m * b, m,
                                               *u, &w[6 * K * b], tws)
                                 .value;
  }
  // Points [B][6][K] viewed as (B, K, 6): no transpose copy.
  const py::ssize_t f = sizeof(float);
  py::dict out;
  out["directions"] = directions_view(u);
  if (shape.batched) {
    out["points"] = owning_array(std::move(w), {B, K, 6}, {6 * K * f, f, K * f});
    out["epsilon"] = owning_array(std::move(epsilon), {B});
    out["epsilon_support"] = support ? py::object(owning_array(std::move(epsilon_support), {B})) : py::none();
    out["epsilon_t_support"] = task ? py::object(owning_array(std::move(epsilon_t_support), {B})) : py::none();
    out["center"] = owning_array(std::move(center), {B, 3});
    out["scale"] = owning_array(std::move(scale), {B});
  } else {
    out["points"] = owning_array(std::move(w), {K, 6}, {f, K * f});
    out["epsilon"] = epsilon[0];
    out["epsilon_support"] = support ? py::object(py::float_(epsilon_support[0])) : py::none();
    out["epsilon_t_support"] = task ? py::object(py::float_(epsilon_t_support[0])) : py::none();
    out["center"] = owning_array(std::move(center), {3});
    out["scale"] = scale[0];
  }
  return out;
}

// (K, 6) float32 samples as [6][K]: free for the arrays gws returns (their transpose is
// C-ordered), a copy for anything else.
using SoaArray = py::array_t<float, py::array::f_style | py::array::forcecast>;

std::int64_t soa_count(const SoaArray& a, const std::string& what) {
  require(a.ndim() == 2 && a.shape(1) == 6,
          what + ": expected an array of shape (K, 6)" +
              (a.ndim() == 2 ? ", got (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")"
                             : std::string()));
  require(a.shape(0) >= 1, what + ": expected at least one row");
  return a.shape(0);
}

double epsilon_of(const SoaArray& points) {
  const std::int64_t K = soa_count(points, "epsilon: points");
  py::gil_scoped_release release;
  return min_norm(points.data(), K);
}

double epsilon_t_of(const SoaArray& points, const SoaArray& directions, const std::vector<double>& w,
                    double gamma_deg) {
  const std::int64_t K = soa_count(points, "epsilon_t: points");
  require(soa_count(directions, "epsilon_t: directions") == K,
          "epsilon_t: directions: expected as many rows as points (" + std::to_string(K) + ")");
  TaskWrenchSpace tws;
  try {
    tws = make_tws(w, gamma_deg);
  } catch (...) {
    rethrow_with_context("epsilon_t: w/gamma_deg");
  }
  Directions u;
  u.count = K;
  u.values.assign(directions.data(), directions.data() + 6 * K);
  py::gil_scoped_release release;
  return epsilon_t(points.data(), u, tws);
}

}  // namespace

py::list plugin_list() {
  py::list out;
  for (const PluginInfo& info : registry().list()) {
    py::list keys;
    for (const ConfigKey& key : info.keys) {
      py::dict k;
      k["name"] = key.name;
      k["type"] = key_type_name(key.type);
      k["default"] = describe_default(key);
      k["range"] = describe_range(key);
      k["choices"] = key.choices;
      k["doc"] = key.doc;
      keys.append(k);
    }
    py::dict d;
    d["name"] = info.name;
    d["kind"] = info.kind;
    d["summary"] = info.summary;
    d["library"] = info.library;
    d["keys"] = keys;
    out.append(d);
  }
  return out;
}

py::list load_plugins_from(const std::vector<std::string>& extra_dirs) {
  // The extra folders first: an installed module finds the plugins installed beside it
  // before those of the build it came from.
  std::vector<std::string> dirs = extra_dirs;
  for (const std::string& dir : default_plugin_dirs()) dirs.push_back(dir);
  std::vector<LoadedLibrary> loaded;
  {
    py::gil_scoped_release release;
    loaded = load_plugins(registry(), dirs);
  }
  py::list out;
  for (const auto& library : loaded) out.append(library.path);
  return out;
}

void bind_gws(py::module_& m) {
  m.def("gws", &gws, py::arg("points"), py::arg("normals"), py::arg("mu"), py::arg("samples"),
        py::arg("delta"), py::arg("model") = "pcf", py::arg("mu2") = 0.0, py::arg("seed") = 0,
        py::arg("normalize") = true, py::arg("backend") = "cpu", py::arg("support") = false,
        py::arg("tws") = std::vector<double>{}, py::arg("gamma_deg") = 180.0);
  m.def(
      "directions",
      [](std::int64_t samples, std::uint64_t seed) {
        require(samples >= 1, "directions: samples: expected K >= 1, got " + std::to_string(samples));
        std::shared_ptr<const Directions> u;
        {
          py::gil_scoped_release release;
          u = shared_directions(samples, seed);
        }
        return directions_view(u);
      },
      py::arg("samples"), py::arg("seed") = 0);
  m.def("epsilon", &epsilon_of, py::arg("points"));
  m.def("epsilon_t", &epsilon_t_of, py::arg("points"), py::arg("directions"), py::arg("w"),
        py::arg("gamma_deg"));
#ifdef DEXWRENCH_PY_EXACT_METRICS
  m.def(
      "exact_ray_length",
      [](const InArray& points, const InArray& normals, const std::vector<double>& direction, double mu,
         double delta, const std::string& model_name, double mu2) {
        const ContactShape shape = contact_shape(points, normals, "exact_ray_length");
        require(!shape.batched, "exact_ray_length: expected one case of shape (m, 3)");
        require(direction.size() == 6, "exact_ray_length: direction: expected 6 numbers, got " +
                                           std::to_string(direction.size()));
        const Friction friction{mu, mu2};
        const auto model = make_model(model_name, delta, friction);
        py::gil_scoped_release release;
        check_contacts(points.data(), normals.data(), shape.m);
        return exact_ray_length(*model, friction, points.data(), normals.data(), shape.m, direction.data());
      },
      py::arg("points"), py::arg("normals"), py::arg("direction"), py::arg("mu"), py::arg("delta") = 0.0,
      py::arg("model") = "pcf", py::arg("mu2") = 0.0);
#endif
}

}  // namespace dexwrench::python

PYBIND11_MODULE(_core, m) {
  namespace dp = dexwrench::python;
  m.doc() = "dexwrench: the C++ core (use the `dexwrench` package)";
  // dexwrench::Error (bad input) keeps its message; a ValueError to Python code.
  pybind11::register_exception<dexwrench::Error>(m, "Error", PyExc_ValueError);
  m.attr("__version__") = DEXWRENCH_VERSION_STRING;
  m.def("load_plugins", &dp::load_plugins_from, pybind11::arg("extra_dirs") = std::vector<std::string>{},
        "Load the plugin libraries of `extra_dirs`, then of the default folders; returns their paths");
  m.def("plugins", &dp::plugin_list, "Every loaded plugin with its config keys");
  m.def("cuda_available", &dexwrench::cuda_available);
  m.def("cuda_device", &dexwrench::cuda_device_description);
  dp::bind_gws(m);
  dp::bind_energy(m);
  dp::bind_pipelines(m);
  dp::bind_hand(m);
}
