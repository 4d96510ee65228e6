#include "bodex_qp.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

constexpr const char* kName = "energy.bodex_qp";

// BODex's Shadow force-closure setting (manip/sim_shadow/fc.yml, pressure_constraints with its
// contact order FF, MF, RF, LF, TH), by finger name.
std::vector<PressureGroup> default_groups() {
  return {{{}, 1.0}, {{"index", "middle", "ring"}, 0.4}, {{"thumb"}, 0.5}};
}

std::vector<PressureGroup> parse_groups(const nlohmann::json& list, const std::string& where) {
  if (list.is_null()) return default_groups();
  require(list.is_array(), where + ": expected an array of {\"fingers\": [names] or \"all\", \"min\": number}");
  std::vector<PressureGroup> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = index_path(where, i);
    const nlohmann::json& item = list[i];
    require(item.is_object() && item.contains("fingers") && item.contains("min"),
            at + ": expected {\"fingers\": [names] or \"all\", \"min\": number}, got " + item.dump());
    for (auto it = item.begin(); it != item.end(); ++it)
      require(it.key() == "fingers" || it.key() == "min", child_path(at, it.key()) + ": unknown key (expected fingers, min)");
    PressureGroup group;
    const nlohmann::json& fingers = item["fingers"];
    if (fingers.is_string()) {
      require(fingers.get<std::string>() == "all", child_path(at, "fingers") + ": expected \"all\" or an array of finger names, got " + fingers.dump());
    } else {
      require(fingers.is_array() && !fingers.empty(), child_path(at, "fingers") + ": expected \"all\" or a non-empty array of finger names");
      for (std::size_t k = 0; k < fingers.size(); ++k) {
        require(fingers[k].is_string(), index_path(child_path(at, "fingers"), k) + ": expected a finger name, got " + fingers[k].dump());
        group.fingers.push_back(fingers[k].get<std::string>());
      }
    }
    const nlohmann::json& min = item["min"];
    require(min.is_number() && std::isfinite(min.get<double>()) && min.get<double>() >= 0,
            child_path(at, "min") + ": expected a number >= 0, got " + min.dump());
    group.min = min.get<double>();
    out.push_back(group);
  }
  require(out.size() <= static_cast<std::size_t>(bodex::kMaxGroups),
          where + ": at most " + std::to_string(bodex::kMaxGroups) + " constraints, got " + std::to_string(out.size()));
  return out;
}

}  // namespace

std::vector<double> bodex_force_closure_wrenches() {
  std::vector<double> t;
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {1.0, -1.0}) {
      double w[6] = {0, 0, 0, 0, 0, 0};
      w[axis] = sign;
      t.insert(t.end(), w, w + 6);
    }
  return t;
}

std::vector<double> bodex_task_wrenches(const double* w, double gamma) {
  std::vector<double> t(w, w + 6);
  if (gamma <= 0) return t;
  const double half_pi = 1.5707963267948966;
  if (gamma > half_pi) {
    for (int c = 0; c < 6; ++c) t.push_back(-w[c]);
    gamma = half_pi;  // BODex: an angle above 90 degrees is treated as 90
  }
  // Unit directions orthogonal to w (Gram-Schmidt of the axes).
  std::vector<std::vector<double>> basis = {std::vector<double>(w, w + 6)};
  for (int axis = 0; axis < 6 && basis.size() < 6; ++axis) {
    std::vector<double> v(6, 0.0);
    v[axis] = 1;
    for (const auto& b : basis) {
      double dot = 0;
      for (int c = 0; c < 6; ++c) dot += v[c] * b[c];
      for (int c = 0; c < 6; ++c) v[c] -= dot * b[c];
    }
    double len = 0;
    for (const double x : v) len += x * x;
    len = std::sqrt(len);
    if (len < 1e-6) continue;
    for (double& x : v) x /= len;
    basis.push_back(v);
  }
  for (std::size_t j = 1; j < basis.size(); ++j)
    for (const double sign : {1.0, -1.0})
      for (int c = 0; c < 6; ++c) t.push_back(std::cos(gamma) * w[c] + sign * std::sin(gamma) * basis[j][c]);
  return t;
}

std::vector<ConfigKey> BodexQpEnergy::keys() {
  const bodex::QpParams d;
  return {
      string_key("wrenches", "force_closure", {"force_closure", "task"},
                 "target wrench set t: BODex's force closure (+-x, +-y, +-z unit forces) or the task's "
                 "TWS (w, and for gamma > 0 its boundary directions, as BODex builds a set from a force "
                 "and an angle)"),
      number_key("mu", d.mu, 1e-3, 1, "friction coefficient of the QP's 8-facet pyramid (BODex miu_coef[0]: 0.1)"),
      number_key("beta", d.beta, 1e-6, 100,
                 "scale of the target wrench in |G f - beta t|^2 (BODex's k: k_lower 0.2, pinned at 0.21 "
                 "by its ReLU-QP bounds; README)"),
      number_key("pressure_weight", d.pressure_weight, 0, 10,
                 "weight of sum f0^2 in the QP (BODex: 0.01, 'to encourage more fingers to apply force')"),
      json_key("pressure_constraints",
               "[{\"fingers\": [names] or \"all\", \"min\": x}, ...]: sum of those fingers' pressures >= x "
               "(default BODex's Shadow set: all >= 1, index+middle+ring >= 0.4, thumb >= 0.5; [] for none)"),
      numbers_key("center", {0, 0, 0}, 3, "torque reference point, object frame, metres (BODex: the object's centre of gravity)"),
      number_key("length", 0, 0, 100,
                 "torque arms are divided by this, metres (BODex: half the object's OBB diagonal); 0: the "
                 "contacts' own frame (mean and mean distance, as gws.normalize)"),
  };
}

BodexQpEnergy::BodexQpEnergy(const Config& config)
    : where_(config.where()), wrench_set_(config.string("wrenches")) {
  qp_.mu = config.number("mu");
  qp_.beta = config.number("beta");
  qp_.pressure_weight = config.number("pressure_weight");
  groups_ = parse_groups(config.json("pressure_constraints"), config.where("pressure_constraints"));
  const std::vector<double>& c = config.numbers("center");
  std::copy(c.begin(), c.end(), center_);
  length_ = config.number("length");
}

void BodexQpEnergy::prepare(const SynthesisSetup& setup) {
  const int m = static_cast<int>(setup.fingers.size());
  require(m >= 1 && m <= bodex::kMaxContacts, std::string(kName) + ": takes 1 to " +
                                                  std::to_string(bodex::kMaxContacts) + " contacts, the task has " +
                                                  std::to_string(m));
  qp_.m = m;
  qp_.groups = 0;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    unsigned mask = 0;
    for (int i = 0; i < m; ++i) {
      const std::string& name = setup.hand.fingers[setup.fingers[i]].name;
      const bool named = groups_[g].fingers.empty() ||
                         std::find(groups_[g].fingers.begin(), groups_[g].fingers.end(), name) != groups_[g].fingers.end();
      if (named) mask |= 1u << i;
    }
    if (mask == 0) continue;  // none of its fingers in this task
    int count = 0;
    for (int i = 0; i < m; ++i) count += (mask >> i) & 1u;
    require(groups_[g].min <= count * qp_.pressure_max,
            std::string(kName) + ": pressure_constraints[" + std::to_string(g) + "] asks a pressure sum >= " +
                std::to_string(groups_[g].min) + " of " + std::to_string(count) +
                " contacts whose pressures are at most " + std::to_string(qp_.pressure_max) + " each");
    qp_.group_mask[qp_.groups] = mask;
    qp_.group_min[qp_.groups] = groups_[g].min;
    ++qp_.groups;
  }
  t_ = wrench_set_ == "task" ? bodex_task_wrenches(setup.tws.w, setup.tws.gamma) : bodex_force_closure_wrenches();
}

double BodexQpEnergy::evaluate_pose(const double* p, const double* n, double* gp, double* gn, double* forces,
                                    int* unsolved) const {
  const int m = qp_.m;
  const int W = static_cast<int>(t_.size() / 6);
  double rho[3 * bodex::kMaxContacts], g_rho[3 * bodex::kMaxContacts] = {}, f[bodex::kMaxVars];
  bodex::torque_frame(p, m, center_, length_, rho);
  const bool grad = gp != nullptr;
  double total = 0;
  for (int w = 0; w < W; ++w) {
    int status = 0;
    total += bodex::wrench_case(qp_, rho, n, &t_[6 * w], f, 1.0 / W, grad ? g_rho : nullptr, grad ? gn : nullptr, status);
    if (forces) std::copy(f, f + 3 * m, forces + 3 * m * w);
    if (unsolved && status < 0) ++*unsolved;
  }
  if (grad) bodex::torque_frame_vjp(p, m, length_, g_rho, gp);
  return total / W;
}

void BodexQpEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  const int m = poses.contacts;
  require(m == qp_.m, std::string(kName) + ": prepared for " + std::to_string(qp_.m) + " contacts, evaluated with " +
                          std::to_string(m));
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < poses.batch; ++b) {
    if (!poses.is_active(b)) continue;
    const std::int64_t c = 3 * m * b;
    cost[b] = evaluate_pose(poses.surface_points + c, poses.surface_normals + c,
                            gradient ? gradient->surface_points + c : nullptr,
                            gradient ? gradient->surface_normals + c : nullptr);
  }
}

bool BodexQpEnergy::prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) {
  (void)setup;
#ifndef DEXWRENCH_WITH_CUDA
  (void)max_batch;
  return false;
#else
  require(qp_.m > 0, std::string(kName) + ": prepare_cuda before prepare");
  require(max_batch >= 0, std::string(kName) + ": max_batch must be >= 0");
  t_device_.upload(t_);
  const std::size_t cases = static_cast<std::size_t>(max_batch) * (t_.size() / 6);
  case_cost_.resize(cases);
  case_status_.resize(cases);
  case_g_rho_.resize(cases * 3 * qp_.m);
  case_g_n_.resize(cases * 3 * qp_.m);
  max_batch_ = max_batch;
  return true;
#endif
}

void BodexQpEnergy::evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                                  void* stream) const {
  require(poses.batch <= max_batch_, std::string(kName) + ": evaluate_cuda of " + std::to_string(poses.batch) +
                                         " poses, prepared for " + std::to_string(max_batch_));
  require(poses.contacts == qp_.m, std::string(kName) + ": prepared for " + std::to_string(qp_.m) + " contacts");
  if (poses.batch <= 0) return;
  bodex::CudaArgs a;
  a.qp = qp_;
  a.batch = poses.batch;
  a.wrenches = static_cast<int>(t_.size() / 6);
  std::copy(center_, center_ + 3, a.center);
  a.length = length_;
  a.surface_points = poses.surface_points;
  a.surface_normals = poses.surface_normals;
  a.t = t_device_.data();
  a.case_cost = case_cost_.data();
  a.case_g_rho = case_g_rho_.data();
  a.case_g_n = case_g_n_.data();
  a.case_status = case_status_.data();
  a.cost = cost;
  if (gradient) {
    require(gradient->surface_points != nullptr && gradient->surface_normals != nullptr,
            std::string(kName) + ": the gradient needs its surface_points and surface_normals buffers");
    a.gradient = true;
    a.grad_p = gradient->surface_points;
    a.grad_n = gradient->surface_normals;
  }
  bodex::launch_cases(a, stream);
  bodex::launch_reduce(a, stream);
}

#ifndef DEXWRENCH_WITH_CUDA
namespace bodex {
void launch_cases(const CudaArgs&, void*) { throw Error("energy.bodex_qp: built without CUDA"); }
void launch_reduce(const CudaArgs&, void*) { throw Error("energy.bodex_qp: built without CUDA"); }
}  // namespace bodex
#endif

}  // namespace dexwrench
