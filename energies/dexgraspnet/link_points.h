// Points fixed on the hand's links (DexGraspNet's contact candidates and self-penetration
// keypoints), moved by the hand's kinematics, with the adjoint back to tangent coordinates.
// A second Kinematics whose collision spheres are the points: the core's forward and backward.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/kinematics.h"
#include "dexwrench/mesh.h"

namespace dexwrench::dgn {

struct LinkPoint {
  int link = 0;
  double local[3] = {0, 0, 0};  // link frame, metres
};

class LinkPoints {
 public:
  LinkPoints(const HandModel& hand, const std::vector<LinkPoint>& points);
  int count() const { return count_; }
  // The hand whose collision spheres are the points (for CudaKinematics).
  const Kinematics& kinematics() const { return *kinematics_; }
  // Object-frame positions [B][P][3] of the points for q [B][D].
  const std::vector<double>& forward(const double* q, int batch);
  // grad [B][T] += d_points [B][P][3] chained through the poses of the last forward.
  void add_backward(const double* d_points, double* grad);

 private:
  int count_ = 0, tangent_ = 0;
  std::unique_ptr<Kinematics> kinematics_;
  KinematicsState state_;
  std::vector<double> scratch_;
};

// "candidates": [{"link": NAME, "side": [x, y, z], "count": N}, ...]: N points per link on
// its collision spheres' surface facing `side` (link frame), spread along the sphere chain
// and alternately +-25 deg across it. Errors name `where`.
std::vector<LinkPoint> candidate_points(const HandModel& hand, const nlohmann::json& block, const std::string& where);
// "keypoints": {LINK: [[x, y, z], ...], ...} in link frames. Errors name `where`.
std::vector<LinkPoint> keypoints(const HandModel& hand, const nlohmann::json& block, const std::string& where);
// N points on the mesh surface: 100 N area-weighted samples thinned by farthest-point
// sampling (as DexGraspNet's object_model.py), seeded; [N][3].
std::vector<double> surface_samples(const TriangleMesh& mesh, int count, std::uint64_t seed);
// The indices of `count` points picked from points [N][3] by farthest-point sampling from
// point 0 (each pick the point farthest from those before, the first of equals); exposed for
// tests.
std::vector<std::int64_t> farthest_points(const double* points, std::int64_t N, int count);

}  // namespace dexwrench::dgn
