// The batched problem of hand pose synthesis (DESIGN §1): pose -> kinematics ->
// object queries -> weighted energies -> chain rule -> gradient in tangent space.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "composite_resampling.h"
#include "dexwrench/energy.h"
#include "dexwrench/geometry.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/optimizer.h"

namespace dexwrench {

struct WeightedEnergy {
  std::string name;  // plugin name, for reports
  double weight = 1;
  std::unique_ptr<Energy> energy;
};

// The distance beyond which no energy of the list looks at a sphere's distance (the
// largest of their sphere_distance_horizon; infinity when one needs them all).
double sphere_distance_horizon(const std::vector<WeightedEnergy>& energies);

class SynthesisProblem final : public BatchProblem {
 public:
  SynthesisProblem(const Kinematics& kinematics, std::vector<int> fingers,
                   const ObjectGeometry& object, std::vector<WeightedEnergy>& energies,
                   std::int64_t batch, const ObjectGeometry* surroundings = nullptr);

  std::int64_t batch() const override { return batch_; }
  int ambient_dim() const override { return kinematics_.q_size(); }
  int tangent_dim() const override { return kinematics_.tangent_size(); }
  // Evaluates only the active poses (gathered into a dense batch when some are not).
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override;
  void retract(const double* q, const double* delta, double* q_out, std::int64_t count) const override;
  std::vector<TangentGroup> tangent_groups() const override { return hand_tangent_groups(kinematics_.model()); }
  // The energies' random states as one (null when no energy has one).
  Resampling* resampling() override { return resampling_.or_null(); }
  // Translation, rotation, then the hand's dof groups when they are consecutive in q.
  static std::vector<TangentGroup> hand_tangent_groups(const HandModel& hand);

  // Per-energy costs [E][B] (unweighted) of the last evaluation, and its query results.
  const std::vector<double>& energy_costs() const { return energy_costs_; }
  const std::vector<SurfacePoint>& contact_queries() const { return queries_; }
  const KinematicsState& kinematics_state() const { return state_; }
  const std::vector<double>& sphere_distance() const { return sphere_distance_; }
  std::int64_t evaluations() const { return evaluations_; }

 private:
  // The pipeline on a dense batch of A <= B poses (all buffers hold rows 0..A-1); row a is
  // pose rows[a] (null: pose a).
  void evaluate_dense(const double* q, std::int64_t A, double* cost, double* grad, const std::int64_t* rows);

  const Kinematics& kinematics_;
  std::vector<int> fingers_;
  const ObjectGeometry& object_;        // contact queries: the moving object
  const ObjectGeometry& surroundings_;  // sphere distances: the object and its fixed parts
  std::vector<WeightedEnergy>& energies_;
  std::int64_t batch_;
  int m_, S_, T_;

  KinematicsState state_;
  std::vector<SurfacePoint> queries_;                 // [B][m]
  std::vector<double> surface_points_, surface_normals_, contact_distance_;
  std::vector<double> sphere_distance_, sphere_gradient_, sphere_radii_;
  std::vector<double> energy_costs_, scratch_cost_;
  // Adjoint totals and one energy's scratch, same layouts as PoseBatchGradient.
  struct Adjoint {
    std::vector<double> x, p, n, d, c, cd, t;
    void resize(std::int64_t B, int m, int S, int T);
    void zero();
    PoseBatchGradient view();
  };
  Adjoint total_, scratch_;
  std::vector<double> d_contacts_, d_spheres_;
  std::vector<double> gathered_q_, gathered_cost_, gathered_grad_, dense_costs_;
  std::int64_t evaluations_ = 0;
  CompositeResampling resampling_;
};

}  // namespace dexwrench
