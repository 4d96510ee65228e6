// energy.@NAME@: E = sum_i (z_i - height)^2 over the task fingers' contact points x_i
// (object frame). Replace the body of evaluate() with your term; `ctest` checks it.
#include "@NAME@.h"

void @CLASS@::prepare(const dexwrench::SynthesisSetup& setup) {
  (void)setup;  // read what you need: setup.hand, setup.kinematics, setup.fingers, setup.tws, ...
}

void @CLASS@::evaluate(const dexwrench::PoseBatch& poses, double* cost, dexwrench::PoseBatchGradient* gradient) const {
  const int m = poses.contacts;
  for (std::int64_t b = 0; b < poses.batch; ++b) {
    if (!poses.is_active(b)) continue;
    double e = 0;
    for (int i = 0; i < m; ++i) {
      const double* x = poses.contact_points + 3 * (b * m + i);  // contact point i of pose b
      const double gap = x[2] - height_;
      e += gap * gap;
      if (gradient) gradient->contact_points[3 * (b * m + i) + 2] += 2 * gap;  // dE/dx: add, never assign
    }
    cost[b] = e;  // overwrite
  }
}
