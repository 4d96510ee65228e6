// DexGraspNet's energy terms as dexwrench energies (README.md: the correspondence with
// grasp_generation/utils/energy.py, hand_model.py and optimizer.py).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/device.h"
#include "dexwrench/energy.h"
#include "link_points.h"

namespace dexwrench::dgn {

// Each pose's k contact indices among C candidates; every proposal redraws each index with
// probability `switch_probability` (DexGraspNet's Annealing.try_step), and settle keeps or
// restores them per pose. Pose p's first indices are drawn from (seed, p), so they do not
// depend on which problem evaluated the pose first.
class ContactSample final : public Resampling {
 public:
  ContactSample(int contacts, int candidates, double switch_probability, std::uint64_t seed)
      : k_(contacts), candidates_(candidates), switch_(switch_probability), seed_(seed) {}
  void propose(std::uint64_t seed, std::int64_t batch) override;
  void settle(const unsigned char* keep, std::int64_t batch) override;
  // Forgets every pose's indices: each is drawn again from (seed, pose) when next asked.
  void reset();
  // The k indices of pose p (drawn when first asked).
  const int* of(std::int64_t pose);
  // Changes at every propose and settle (the CUDA path uploads the indices again then).
  std::uint64_t version() const { return version_; }

 private:
  void ensure(std::int64_t poses);
  int k_, candidates_;
  double switch_;
  std::uint64_t seed_, version_ = 0;
  std::vector<int> current_, previous_;  // [poses][k]
};

// E_fc + distance_weight * E_dis over k contacts picked among the candidate points.
class ContactEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  ContactEnergy(int contacts, double switch_probability, double distance_weight, bool normal_gradient,
                nlohmann::json candidates, std::uint64_t seed, std::string where);
  ~ContactEnergy() override;
  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;
  // One object per launch (setup.geometry with a CUDA path), or several (setup.objects, their
  // geometries with a set query, ObjectGeometry::make_set_cuda: each row's candidates are
  // queried on its own object); false otherwise. A launch of several starts the indices over
  // (its rows are new poses: a dataset's next batch, a restart round).
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override;
  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override;
  Resampling* resampling() override { return sample_.get(); }
  // The candidates' link points (after prepare), for tests and reports.
  const std::vector<LinkPoint>& candidates() const { return candidate_points_; }

 private:
  int k_;
  double switch_, distance_weight_;
  bool normal_gradient_;
  std::unique_ptr<nlohmann::json> candidates_block_;
  std::uint64_t seed_;
  std::string where_;
  std::vector<LinkPoint> candidate_points_;
  const ObjectGeometry* geometry_ = nullptr;
  mutable std::unique_ptr<LinkPoints> points_;
  mutable std::unique_ptr<ContactSample> sample_;
  mutable std::vector<SurfacePoint> queries_;
  mutable std::vector<double> x_, d_points_;
  // The CUDA path (prepare_cuda): the candidates' kinematics, each row's indices (uploaded
  // from sample_ for all max_batch_ rows when its version or the rows' poses change), and
  // buffers for max_batch_ rows.
  void upload_indices(std::int64_t poses) const;
  std::int64_t rows_map(std::int64_t poses) const;
  std::unique_ptr<CudaKinematics> cuda_points_;
  std::int64_t max_batch_ = 0;
  mutable std::vector<int> host_indices_;
  mutable std::uint64_t uploaded_version_ = 0;
  mutable std::int64_t uploaded_poses_ = 0;  // the rows map (rows_map) of the uploaded indices
  mutable DeviceArray<int> indices_;
  mutable DeviceArray<float> x_cuda_, closest_, normal_, distance_, dclosest_, dnormal_, g_, d_points_cuda_, tangent_;
  std::unique_ptr<ObjectSetCuda> objects_;  // several objects: each row's own object (else null)
};

// E_pen: sum over object surface samples of how deep each lies inside the hand (the
// deepest of the collision spheres it is in).
// surface_penetration_cost (dexgraspnet_kernels.cuh) bit for bit, for the CPU loop: each
// sample inside the spheres' box is tested against the spheres of its cell of a grid over
// them (in their order), not against all S; the others' depth is not positive. Exposed for tests.
double surface_penetration_cost_cpu(int S, int N, const double* samples, const double* radii, const double* c,
                                    double* gc);

class SurfacePenetrationEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  SurfacePenetrationEnergy(int points, std::uint64_t seed) : count_(points), seed_(seed) {}
  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;
  // One object per launch (setup.object), or several (setup.objects, each with its mesh: each
  // object's samples, drawn as for it alone, are concatenated and each row reads its own
  // object's; objects of the last launch keep theirs); false otherwise.
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override;
  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override;

 private:
  int count_;
  std::uint64_t seed_;
  bool has_object_ = false;
  std::vector<double> samples_;  // [N][3] object frame
  // The CUDA path: the launch's objects' samples one after another, object o's at
  // [offsets[o], offsets[o + 1]); each pose's object [poses_] (one object: {0}).
  DeviceArray<float> samples_cuda_;
  DeviceArray<int> offsets_cuda_, pose_object_cuda_;
  std::int64_t poses_ = 0;
  std::map<std::uint64_t, std::vector<double>> sampled_;  // the last launch's objects' samples by content
};

// E_spen: sum over ordered pairs of distinct keypoints of max(0, threshold - |k_i - k_j|).
class KeypointSelfPenetrationEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  KeypointSelfPenetrationEnergy(nlohmann::json keypoints, double threshold, std::string where);
  ~KeypointSelfPenetrationEnergy() override;
  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;
  // Reads no object: any setup (one object or several per launch).
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override;
  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override;

 private:
  std::unique_ptr<nlohmann::json> block_;
  double threshold_;
  std::string where_;
  mutable std::unique_ptr<LinkPoints> points_;
  mutable std::vector<double> d_points_;
  std::vector<int> body_;  // each keypoint's rigid body (its link, or the link it is fixed to)
  double constant_ = 0;    // the part of the pairs on one body
  // The CUDA path (prepare_cuda): the keypoints' kinematics and buffers for max_batch_ rows.
  std::unique_ptr<CudaKinematics> cuda_points_;
  std::int64_t max_batch_ = 0;
  mutable DeviceArray<float> d_points_cuda_, tangent_;
  DeviceArray<int> body_cuda_;
};

}  // namespace dexwrench::dgn
