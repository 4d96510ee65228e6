// energy.bodex_qp: BODex's bilevel grasp energy (Chen et al., BODex, ICRA 2025; its released
// qp.py): per pose and target wrench t a small QP over friction-pyramid contact forces,
// min |G f - beta t|^2 + regularization; the energy is the mean optimal value over the
// wrench set, its gradient the envelope gradient at the QP's solution. CPU and CUDA.
#pragma once

#include <string>
#include <vector>

#include "bodex_qp_kernels.cuh"
#include "dexwrench/config.h"
#include "dexwrench/energy.h"

namespace dexwrench {

// A pressure-sum constraint as written: the fingers by name ("all": every task finger).
struct PressureGroup {
  std::vector<std::string> fingers;  // empty: all
  double min = 0;
};

class BodexQpEnergy final : public Energy {
 public:
  double sphere_distance_horizon() const override { return 0; }  // reads no sphere distance
  static std::vector<ConfigKey> keys();
  explicit BodexQpEnergy(const Config& config);

  void prepare(const SynthesisSetup& setup) override;
  void evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const override;
  bool prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) override;
  void evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                     void* stream) const override;

  // After prepare: the QP's settings and the target wrenches [W][6].
  const bodex::QpParams& params() const { return qp_; }
  const std::vector<double>& wrenches() const { return t_; }
  // One pose (p, n [m][3], object frame): the energy, and when gp, gn are non-null its
  // gradient added into them. `forces` [W][3m] (optional) receives each wrench's solution;
  // `unsolved` counts the cases the active-set method did not finish.
  double evaluate_pose(const double* p, const double* n, double* gp, double* gn, double* forces = nullptr,
                       int* unsolved = nullptr) const;

 private:
  std::string where_;
  std::string wrench_set_;
  bodex::QpParams qp_;
  std::vector<PressureGroup> groups_;
  double center_[3] = {0, 0, 0};
  double length_ = 0;
  std::vector<double> t_;  // [W][6]

  std::int64_t max_batch_ = 0;
  DeviceArray<double> t_device_;
  mutable DeviceArray<double> case_cost_, case_g_rho_, case_g_n_;
  mutable DeviceArray<int> case_status_;
};

// The wrench sets (exposed for the tests). BODex's force closure (grasp_cost.py init_TWS with
// f = [0, 0, 1], gamma = 180): the six unit forces +-x, +-y, +-z, zero torque.
std::vector<double> bodex_force_closure_wrenches();
// The task's TWS (w unit, gamma) as BODex builds its set from a force and an angle, in 6D:
// w; -w when gamma > 90 deg; cos(g) w +- sin(g) b_j for the five unit b_j orthogonal to w,
// g = min(gamma, 90 deg) (none when gamma = 0).
std::vector<double> bodex_task_wrenches(const double* w, double gamma);

}  // namespace dexwrench
