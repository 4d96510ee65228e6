// The testing kit: gradient checks, the sphere setting of energies, files and commands.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <sys/wait.h>

#include "../src/test_hand.h"
#include "dexwrench/contact_model.h"
#include "dexwrench/geometry.h"
#include "dexwrench/gws.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "dexwrench/task.h"
#include "dexwrench/testing.h"

namespace dexwrench::testing {

GradientCheck check_gradient(const GradientFunction& f, const std::vector<double>& x, double h, double scale) {
  GradientCheck result;
  result.analytic.assign(x.size(), 0.0);
  f(x, &result.analytic);
  result.numeric.resize(x.size());
  std::vector<double> probe = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    probe[i] = x[i] + h;
    const double up = f(probe, nullptr);
    probe[i] = x[i] - h;
    const double down = f(probe, nullptr);
    probe[i] = x[i];
    result.numeric[i] = (up - down) / (2 * h);
    const double abs_error = std::abs(result.analytic[i] - result.numeric[i]);
    const double rel_error = abs_error / std::max(std::abs(result.numeric[i]), scale);
    // NaN counts as the worst error there is.
    if (rel_error > result.max_rel_error || std::isnan(rel_error)) {
      result.max_rel_error = std::isnan(rel_error) ? INFINITY : rel_error;
      result.worst = static_cast<std::int64_t>(i);
    }
    result.max_abs_error = std::max(result.max_abs_error, std::isnan(abs_error) ? INFINITY : abs_error);
  }
  return result;
}

std::string GradientCheck::describe() const {
  if (worst < 0) return "every component agrees exactly";
  std::ostringstream out;
  out << "worst component " << worst << ": analytic " << analytic[worst] << ", finite differences " << numeric[worst]
      << " (relative error " << max_rel_error << ")";
  return out.str();
}

HandModel test_hand() { return make_test_hand(); }

// ---- EnergyCase ------------------------------------------------------------------------

namespace {

// The energy's partials, zeroed as the job zeroes them.
struct Partials {
  std::vector<double> x, p, n, d, c, cd, t;
  Partials(std::int64_t B, int m, int S, int T)
      : x(3 * m * B), p(3 * m * B), n(3 * m * B), d(m * B), c(3 * S * B), cd(S * B), t(T * B) {}
  PoseBatchGradient view() { return {x.data(), p.data(), n.data(), d.data(), c.data(), cd.data(), t.data()}; }
};

}  // namespace

// The sphere as an ObjectGeometry and a mesh, for energies that query the object at points
// of their own (SynthesisSetup::geometry, ::object).
class SphereGeometry final : public ObjectGeometry {
 public:
  explicit SphereGeometry(std::function<SurfacePoint(const double*, bool)> query) : query_(std::move(query)) {}
  void query(const double* x, std::int64_t N, SurfacePoint* out, bool derivatives) const override {
    for (std::int64_t i = 0; i < N; ++i) out[i] = query_(x + 3 * i, derivatives);
  }
  void signed_distance(const double* x, std::int64_t N, double* distance, double* gradient,
                       double = kNoHorizon) const override {  // exact everywhere: the horizon allows it
    for (std::int64_t i = 0; i < N; ++i) {
      const SurfacePoint s = query_(x + 3 * i, false);
      distance[i] = s.distance;
      if (gradient)
        for (int c = 0; c < 3; ++c) gradient[3 * i + c] = -s.normal[c];
    }
  }

 private:
  std::function<SurfacePoint(const double*, bool)> query_;
};

// A UV sphere of `radius` about `centre` (closed, outward-wound).
TriangleMesh sphere_mesh(const std::array<double, 3>& centre, double radius) {
  constexpr int kRings = 12, kSegments = 24;
  TriangleMesh mesh;
  mesh.name = "sphere";
  const auto vertex = [&](double theta, double phi) {
    mesh.vertices.insert(mesh.vertices.end(), {centre[0] + radius * std::sin(theta) * std::cos(phi),
                                               centre[1] + radius * std::sin(theta) * std::sin(phi),
                                               centre[2] + radius * std::cos(theta)});
  };
  vertex(0, 0);
  for (int r = 1; r < kRings; ++r)
    for (int k = 0; k < kSegments; ++k) vertex(M_PI * r / kRings, 2 * M_PI * k / kSegments);
  vertex(M_PI, 0);
  const int bottom = 1 + (kRings - 1) * kSegments;
  const auto at = [](int r, int k) { return 1 + (r - 1) * kSegments + (k % kSegments); };
  for (int k = 0; k < kSegments; ++k) {
    mesh.triangles.insert(mesh.triangles.end(), {0, at(1, k), at(1, k + 1)});
    mesh.triangles.insert(mesh.triangles.end(), {bottom, at(kRings - 1, k + 1), at(kRings - 1, k)});
    for (int r = 1; r + 1 < kRings; ++r) {
      mesh.triangles.insert(mesh.triangles.end(), {at(r, k), at(r + 1, k), at(r + 1, k + 1)});
      mesh.triangles.insert(mesh.triangles.end(), {at(r, k), at(r + 1, k + 1), at(r, k + 1)});
    }
  }
  return mesh;
}

struct EnergyCase::State {
  HandModel hand;
  Kinematics kinematics;
  EnergyCaseOptions options;
  std::vector<int> fingers;
  TaskWrenchSpace tws;
  std::unique_ptr<ContactModel> contact;
  Directions directions;
  std::unique_ptr<SynthesisSetup> setup;
  std::vector<double> radii;
  std::unique_ptr<SphereGeometry> geometry;
  TriangleMesh mesh;

  // Buffers of the last batch (batch() hands out pointers into them).
  mutable KinematicsState kin;
  mutable std::vector<SurfacePoint> queries;  // [B][m]
  mutable std::vector<double> p, n, d, sphere_d, sphere_grad;

  State(HandModel h, EnergyCaseOptions o) : hand(h), kinematics(std::move(h), "test hand"), options(std::move(o)) {}

  // The sphere's query at x [3]: closest point, inward normal, signed distance, and
  // dp/dx, dn/dx (row-major) when `derivatives`.
  SurfacePoint query(const double* x, bool derivatives = true) const {
    SurfacePoint s{};
    double v[3], length = 0;
    for (int c = 0; c < 3; ++c) v[c] = x[c] - options.sphere_centre[c], length += v[c] * v[c];
    length = std::max(std::sqrt(length), 1e-12);
    const double r = options.sphere_radius;
    for (int c = 0; c < 3; ++c) {
      s.closest[c] = options.sphere_centre[c] + r * v[c] / length;
      s.normal[c] = -v[c] / length;
    }
    s.distance = length - r;
    if (derivatives)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const double projector = ((i == j) - v[i] * v[j] / (length * length)) / length;
          s.dclosest_dx[3 * i + j] = r * projector;
          s.dnormal_dx[3 * i + j] = -projector;
        }
    return s;
  }

  // Contact i's query at x [3], into the batch's p, n, d.
  void set_contact(std::int64_t i, const double* x) const {
    queries[i] = query(x);
    std::copy(queries[i].closest, queries[i].closest + 3, &p[3 * i]);
    std::copy(queries[i].normal, queries[i].normal + 3, &n[3 * i]);
    d[i] = queries[i].distance;
  }

  PoseBatch fill(const double* q, std::int64_t B) const {
    const int m = static_cast<int>(fingers.size()), S = kinematics.sphere_count();
    kinematics.forward(q, static_cast<int>(B), fingers, kin);
    queries.resize(m * B), p.resize(3 * m * B), n.resize(3 * m * B), d.resize(m * B);
    for (std::int64_t i = 0; i < m * B; ++i) set_contact(i, &kin.contacts[3 * i]);
    sphere_d.resize(S * B), sphere_grad.resize(3 * S * B);
    for (std::int64_t i = 0; i < S * B; ++i) {
      const SurfacePoint s = query(&kin.spheres[3 * i], false);
      sphere_d[i] = s.distance;
      for (int c = 0; c < 3; ++c) sphere_grad[3 * i + c] = -s.normal[c];
    }
    return contact_batch(q, B, kin.contacts.data());
  }

  // dE/dx of contact i [3] with the sphere's p, n, d following x: the job's chain rule.
  void chain_contact(const Partials& g, std::int64_t i, double* out) const {
    query_adjoint(queries[i], &g.x[3 * i], &g.p[3 * i], &g.n[3 * i], g.d[i], out);
  }

  PoseBatch contact_batch(const double* q, std::int64_t B, const double* x) const {
    return PoseBatch{B, static_cast<int>(fingers.size()), kinematics.sphere_count(), kinematics.tangent_size(), q, x,
                     p.data(), n.data(), d.data(), kin.spheres.data(), radii.data(), sphere_d.data(), nullptr};
  }
};

EnergyCase::EnergyCase(const Registry& registry, HandModel hand, EnergyCaseOptions options)
    : state_(std::make_unique<State>(std::move(hand), std::move(options))) {
  State& s = *state_;
  s.fingers = find_fingers(s.hand, s.options.fingers, "EnergyCase: fingers");
  s.tws = make_tws(s.options.wrench, s.options.gamma_deg);
  s.contact = registry.create<ContactModel>(nlohmann::json::parse(s.options.contact), "EnergyCase: contact");
  s.directions = sample_directions(s.options.directions, 7);
  for (const CollisionSphere& sphere : s.hand.spheres) s.radii.push_back(sphere.radius);
  s.setup.reset(new SynthesisSetup{s.kinematics.model(), s.kinematics, s.fingers, s.tws,
                                   Friction{s.options.mu, s.options.mu2}, *s.contact, s.directions, true});
  s.geometry = std::make_unique<SphereGeometry>([&s](const double* x, bool derivatives) { return s.query(x, derivatives); });
  s.mesh = sphere_mesh(s.options.sphere_centre, s.options.sphere_radius);
  s.setup->geometry = s.geometry.get();
  s.setup->object = &s.mesh;
}

EnergyCase::~EnergyCase() = default;

const SynthesisSetup& EnergyCase::setup() const { return *state_->setup; }
const Kinematics& EnergyCase::kinematics() const { return state_->kinematics; }

std::vector<double> EnergyCase::poses(std::int64_t B, std::uint64_t seed) const {
  const Kinematics& kin = state_->kinematics;
  const int D = kin.q_size();
  Rng rng(mix_seed(seed, 11));
  std::vector<double> q(B * D);
  for (std::int64_t b = 0; b < B; ++b) {
    double* pose = &q[b * D];
    // The palm about a sphere radius out, so that some spheres reach in and fingers are near.
    for (int c = 0; c < 3; ++c) pose[c] = state_->options.sphere_centre[c] + 0.02 * rng.normal();
    pose[2] += state_->options.sphere_radius;
    for (int c = 3; c < 7; ++c) pose[c] = rng.normal();
    for (int j = 0; j < kin.dof_count(); ++j) {
      const HandDof& dof = kin.model().dofs[j];
      pose[7 + j] = dof.lower + (0.15 + 0.7 * rng.uniform()) * (dof.upper - dof.lower);
    }
  }
  return q;
}

PoseBatch EnergyCase::batch(const std::vector<double>& q) const {
  return state_->fill(q.data(), static_cast<std::int64_t>(q.size()) / state_->kinematics.q_size());
}

void EnergyCase::evaluate(const Energy& energy, const std::vector<double>& q, std::vector<double>& cost,
                          std::vector<double>* tangent) const {
  const State& s = *state_;
  const PoseBatch poses = batch(q);
  const std::int64_t B = poses.batch;
  const int m = poses.contacts, S = poses.spheres, T = poses.tangent;
  cost.assign(B, 0.0);
  if (!tangent) {
    energy.evaluate(poses, cost.data(), nullptr);
    return;
  }
  Partials g(B, m, S, T);
  PoseBatchGradient view = g.view();
  energy.evaluate(poses, cost.data(), &view);
  // The job's chain: contact points through the sphere's p, n, d; centres through their distance.
  std::vector<double> dx(3 * m * B), dc(3 * S * B);
  for (std::int64_t i = 0; i < m * B; ++i) s.chain_contact(g, i, &dx[3 * i]);
  for (std::int64_t i = 0; i < S * B; ++i)
    for (int c = 0; c < 3; ++c) dc[3 * i + c] = g.c[3 * i + c] + g.cd[i] * s.sphere_grad[3 * i + c];
  tangent->assign(B * T, 0.0);
  s.kinematics.backward(s.kin, dc.data(), dx.data(), tangent->data());
  for (std::int64_t i = 0; i < B * T; ++i) (*tangent)[i] += g.t[i];
}

GradientFunction EnergyCase::tangent_function(const Energy& energy, std::vector<double> pose) const {
  return [this, &energy, pose](const std::vector<double>& delta, std::vector<double>* grad) {
    std::vector<double> moved(pose.size()), cost;
    state_->kinematics.retract(pose.data(), delta.data(), 1, moved.data());
    evaluate(energy, moved, cost, grad);
    return cost[0];
  };
}

GradientFunction EnergyCase::contact_function(const Energy& energy, std::vector<double> pose) const {
  return [this, &energy, pose](const std::vector<double>& x, std::vector<double>* grad) {
    const State& s = *state_;
    const int m = static_cast<int>(s.fingers.size()), S = s.kinematics.sphere_count(), T = s.kinematics.tangent_size();
    s.fill(pose.data(), 1);  // the spheres at the pose; the contacts at x instead
    for (int i = 0; i < m; ++i) s.set_contact(i, &x[3 * i]);
    const PoseBatch poses = s.contact_batch(pose.data(), 1, x.data());
    double cost = 0;
    if (!grad) {
      energy.evaluate(poses, &cost, nullptr);
      return cost;
    }
    Partials g(1, m, S, T);
    PoseBatchGradient view = g.view();
    energy.evaluate(poses, &cost, &view);
    grad->assign(3 * m, 0.0);
    for (int i = 0; i < m; ++i) s.chain_contact(g, i, &(*grad)[3 * i]);
    return cost;
  };
}

// ---- files and commands ---------------------------------------------------------------------

std::string make_temp_dir(const std::string& prefix) {
  static std::mt19937_64 rng(std::random_device{}());
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto dir = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(rng() % 1000000000));
    if (std::filesystem::create_directories(dir)) return dir.string();
  }
  return (std::filesystem::temp_directory_path() / prefix).string();
}

void write_text(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

}  // namespace dexwrench::testing
