// The testing kit for plugin authors: gradient checks in contact space and through a
// hand's kinematics in tangent space, and one conformance check per plugin kind that
// every plugin of that kind passes (the in-tree ones run it in tests/conformance_test.cc).
// find_package(dexwrench) provides it as the library dexwrench::testing; it uses no test
// framework, so checks return what they found:
//
//   dexwrench::Registry registry;
//   my_lab::register_plugins(registry);        // or load_plugins(registry, dirs)
//   const dexwrench::testing::Conformance c =
//       dexwrench::testing::check_energy(registry, nlohmann::json{{"type", "energy.mine"}});
//   EXPECT_TRUE(c.ok()) << c.report();
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/energy.h"
#include "dexwrench/hand.h"
#include "dexwrench/kinematics.h"

namespace dexwrench {
class Registry;
}

namespace dexwrench::testing {

// ---- gradients ----------------------------------------------------------------------

// f(x, grad) returns the value and, when grad is non-null, writes df/dx.
using GradientFunction = std::function<double(const std::vector<double>& x, std::vector<double>* grad)>;

struct GradientCheck {
  double max_abs_error = 0;  // over components
  double max_rel_error = 0;  // |a - fd| / max(|fd|, scale)
  std::int64_t worst = -1;   // component index of max_rel_error
  std::vector<double> analytic, numeric;
  std::string describe() const;  // "worst component 4: analytic 0.3, finite differences 0.31"
};

// Central differences with step h on every component of x.
GradientCheck check_gradient(const GradientFunction& f, const std::vector<double>& x, double h = 1e-6,
                             double scale = 1e-3);

// ---- an energy's setting --------------------------------------------------------------

// A small hand built in code: fingers "thumb" and "index", revolute, prismatic, fixed and
// coupled joints, seven collision spheres, the palm frame on the root link.
HandModel test_hand();

// Largest |a - b| relative to the largest |b| of a buffer (0 for two empty buffers): a
// float device result a against the double CPU one b.
double relative_difference(const std::vector<float>& a, const std::vector<double>& b);

// What EnergyCase builds a SynthesisSetup from. The object is a sphere, whose closest
// points, inward normals and signed distances (and their derivatives) are exact.
struct EnergyCaseOptions {
  std::vector<std::string> fingers = {"thumb", "index"};
  std::vector<double> wrench = {0, 0, 1, 0, 0, 0};  // the TWS direction
  double gamma_deg = 180;
  double mu = 0.5, mu2 = 0.0;
  std::int64_t directions = 64;                            // K
  std::string contact = R"({"type": "contact.pcf", "delta_deg": 15})";  // a contact block (JSON text)
  std::array<double, 3> sphere_centre = {0.0, 0.0, 0.0};
  double sphere_radius = 0.03;
};

// A prepared setting for energies: hand, kinematics, task, contact model and the sphere,
// and the evaluation the synthesis job does (kinematics -> sphere queries -> energy ->
// adjoints chained back to the tangent space).
class EnergyCase {
 public:
  explicit EnergyCase(const Registry& registry, HandModel hand = test_hand(), EnergyCaseOptions options = {});
  ~EnergyCase();
  EnergyCase(const EnergyCase&) = delete;
  EnergyCase& operator=(const EnergyCase&) = delete;

  const SynthesisSetup& setup() const;
  const Kinematics& kinematics() const;
  // B poses [B][D], seeded: the hand a few centimetres from the sphere, joints inside
  // their limits with a margin (so that finite differences do not meet a clamp).
  std::vector<double> poses(std::int64_t B, std::uint64_t seed) const;

  // cost [B] of a prepared `energy` at q [B][D]; with `tangent` non-null also the gradient
  // [B][T] in tangent coordinates, chained as the synthesis job chains it.
  void evaluate(const Energy& energy, const std::vector<double>& q, std::vector<double>& cost,
                std::vector<double>* tangent = nullptr) const;
  // The poses' PoseBatch at q (kinematics and sphere queries), for calling evaluate yourself.
  PoseBatch batch(const std::vector<double>& q) const;

  // E(pose ⊕ δ) of one pose [D] as a function of δ [T]: check it at δ = 0.
  GradientFunction tangent_function(const Energy& energy, std::vector<double> pose) const;
  // E of one pose as a function of its contact points x [m][3] (the sphere's p, n, d
  // follow x; the collision spheres stay where `pose` puts them): dE/dx in contact space.
  GradientFunction contact_function(const Energy& energy, std::vector<double> pose) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// ---- conformance ------------------------------------------------------------------------

// What a conformance check found: no failures when the plugin passes; `notes` say what
// was skipped and why.
struct Conformance {
  std::vector<std::string> failures, notes;
  bool ok() const { return failures.empty(); }
  std::string report() const;  // every failure and note, one a line
};

struct ConformanceOptions {
  std::int64_t batch = 5;
  std::uint64_t seed = 1;
  double step = 1e-6;                // finite-difference step
  double gradient_tolerance = 1e-4;  // relative error, |a - fd| / max(|fd|, gradient_scale)
  double gradient_scale = 1e-3;
  // More configs the plugin must refuse: a block (JSON text) and a piece of the expected
  // message (the JSON path it names). Bad values of every declared key are tried anyway.
  std::vector<std::pair<std::string, std::string>> bad_configs;
};

// Energy `block` ({"type": "energy.x", ...keys}): it builds; it refuses an unknown key and
// bad values of its keys, naming the JSON path; prepare runs on an EnergyCase; costs and
// gradient buffers are finite; costs are the same with and without gradient, only active
// poses are written, and partials are added into the buffers (not assigned); the tangent
// gradient through the kinematics and the contact-space gradient match central differences;
// its CUDA twin matches the CPU where this build has CUDA and a GPU is present.
Conformance check_energy(const Registry& registry, const nlohmann::json& block, const ConformanceOptions& options = {},
                         const EnergyCaseOptions& setting = {});

// Optimizer `block`: it builds and refuses bad configs; on a batch of shifted quadratics on
// the pose manifold it lowers every pose's cost, leaves finite poses, and reports consistently
// (termination counts over all poses, mean_cost from the start's, evaluations > 0).
Conformance check_optimizer(const Registry& registry, const nlohmann::json& block,
                            const ConformanceOptions& options = {});

// Contact model `block`: it builds and refuses bad configs; accepts mu = 0.5, mu2 = 0.1;
// delta() in [0, pi/4]; support in float and double agree and are finite; the
// VJP matches central differences; support_cuda matches the CPU where built with a GPU.
Conformance check_contact_model(const Registry& registry, const nlohmann::json& block,
                                const ConformanceOptions& options = {});

// ---- files and commands -------------------------------------------------------------------

// A fresh empty folder under the system temporary folder.
std::string make_temp_dir(const std::string& prefix);
// Writes text to a file (creating parents); reads one whole.
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing its output.
CommandResult run_command(const std::string& command_line);

}  // namespace dexwrench::testing
