// One batch of contacts on the device, with its cost and gradient buffers: what the CUDA test
// and the benchmark of energy.bodex_qp hand to evaluate_cuda.
#pragma once

#include <cmath>
#include <vector>

#include "dexwrench/device.h"

namespace dexwrench::bodex {

struct DeviceCase {
  DeviceArray<float> p, n, cost, gp, gn;
  DevicePoseBatch poses;
  DevicePoseBatchGradient gradient;

  // p, n [B][m][3] on the host; costs start as NaN (a cost never written shows), gradients at 0.
  DeviceCase(const std::vector<double>& p_host, const std::vector<double>& n_host, int m, std::int64_t B) {
    p.upload(std::vector<float>(p_host.begin(), p_host.end()));
    n.upload(std::vector<float>(n_host.begin(), n_host.end()));
    cost.upload(std::vector<float>(B, std::nanf("")));
    gp.upload(std::vector<float>(p_host.size(), 0.0f));
    gn.upload(std::vector<float>(n_host.size(), 0.0f));
    poses.batch = B;
    poses.contacts = m;
    poses.surface_points = p.data();
    poses.surface_normals = n.data();
    gradient.surface_points = gp.data();
    gradient.surface_normals = gn.data();
  }
};

}  // namespace dexwrench::bodex
