// The GPU twin of SynthesisProblem: pose -> kinematics -> object queries -> weighted
// energies -> chain rule -> gradient in tangent space, every stage a kernel on one
// stream, float32 (DESIGN §1). Poses may lie on several objects: the batch is cut into
// consecutive groups, each with its own query structures (queried in one launch where the
// geometry plugin has ObjectSetCuda).
//
//   CudaSynthesisProblem problem(kinematics, fingers, {{&object, &object, B}}, energies, setup);
//   problem.reserve(5 * B);
//   optimizer.minimize_cuda(problem, q_device, on_progress);
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "composite_resampling.h"
#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/device.h"
#include "dexwrench/energy.h"
#include "dexwrench/geometry.h"
#include "dexwrench/optimizer.h"
#include "synthesis_problem.h"

namespace dexwrench {

// Poses [begin, begin + count) of the batch (in order of the groups) and their object.
struct ObjectGroup {
  ObjectGeometry* contacts = nullptr;  // queries of the fingers' contact points (moving part)
  ObjectGeometry* spheres = nullptr;   // distances of the collision spheres (whole object)
  std::int64_t count = 0;
  const TriangleMesh* mesh = nullptr;  // the whole object, for energies that read it (or null)
};

class CudaSynthesisProblem final : public DeviceBatchProblem {
 public:
  // Uploads the hand and every object's query structure, and checks that each energy
  // and geometry has a CUDA path (Error naming the one that has none). With several groups
  // the energies' prepare_cuda gets `setup` with SynthesisSetup::objects listing them.
  CudaSynthesisProblem(const Kinematics& kinematics, std::vector<int> fingers,
                       std::vector<ObjectGroup> groups, std::vector<WeightedEnergy>& energies,
                       const SynthesisSetup& setup);

  std::int64_t batch() const override { return batch_; }
  int ambient_dim() const override { return kinematics_.q_size(); }
  int tangent_dim() const override { return kinematics_.tangent_size(); }
  std::vector<TangentGroup> tangent_groups() const override;
  void* stream() const override { return stream_.get(); }
  void reserve(std::int64_t rows) override;
  void evaluate(const float* q, std::int64_t N, float* cost, float* grad) override;
  void retract(const float* q, const float* delta, float* q_out, std::int64_t N) override;
  // The energies' random states as one (null when no energy has one), as SynthesisProblem's.
  Resampling* resampling() override { return resampling_.or_null(); }

  // Unweighted per-energy costs [E][B] of the first B rows of the last evaluation
  // (synchronizes; for progress records and the final state).
  std::vector<double> energy_costs_host();
  // The contact queries of the first B rows of the last evaluation: closest points and
  // normals [B][m][3], distances [B][m] (synchronizes; for diagnostics).
  struct HostQueries {
    std::vector<float> closest, normal, distance;
  };
  HostQueries contact_queries_host();
  std::int64_t reserved_rows() const { return rows_; }
  // Median device milliseconds of each stage of one evaluation of N rows, q [B][D] repeated
  // N / B times (kinematics, queries, each energy by name, chain rule), with or without
  // gradient. Allocates: call outside the loop.
  std::vector<std::pair<std::string, double>> time_stages(const float* q, std::int64_t N,
                                                          bool gradient, int repeats);

 private:
  void check_rows(std::int64_t N) const;
  void run(const float* q, std::int64_t N, float* cost, float* grad, DeviceClock* clock);
  DevicePoseBatch pose_view(const float* q, std::int64_t N) const;
  void queries(std::int64_t N, bool derivatives);
  void chain_rule(std::int64_t N, float* grad);

  const Kinematics& kinematics_;
  std::vector<int> fingers_;
  std::vector<ObjectGroup> groups_;
  std::unique_ptr<ObjectSetCuda> contact_set_, sphere_set_;  // several objects, one launch each
  std::vector<WeightedEnergy>& energies_;
  SynthesisSetup setup_;  // the caller's, plus the groups as `objects` when several
  std::int64_t batch_ = 0, rows_ = 0;
  int m_, S_, T_, D_;
  DeviceStream stream_;
  CudaKinematics device_kinematics_;

  // Query results and the adjoints (one contiguous block each, zeroed with one memset).
  DeviceArray<float> closest_, normal_, distance_, dclosest_, dnormal_;
  DeviceArray<float> sphere_distance_, sphere_gradient_;
  DeviceArray<float> total_, scratch_;  // 7 adjoint buffers each
  DeviceArray<float> scratch_cost_, energy_costs_, d_contacts_, d_spheres_;
  std::int64_t last_rows_ = 0;
  CompositeResampling resampling_;
};

}  // namespace dexwrench
