#include "fcl_penetration.h"

#include <algorithm>
#include <cmath>
#include <fcl/fcl.h>
#include <limits>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/math.h"

namespace dexwrench::geometry {
namespace {

using V3 = Vec3<double>;
constexpr double kPi = 3.14159265358979323846;

// Solid angle of triangle (a, b, c) seen from the origin, signed by its winding.
double solid_angle(V3 a, V3 b, V3 c) {
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double numerator = dot(a, cross(b, c));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
  return 2.0 * std::atan2(numerator, denominator);
}

double winding_of_corners(const std::vector<double>& corners, const double* xp) {
  const V3 x = load3(xp);
  double total = 0;
  for (std::size_t i = 0; i < corners.size(); i += 9) {
    total += solid_angle(load3(&corners[i]) - x, load3(&corners[i + 3]) - x,
                         load3(&corners[i + 6]) - x);
  }
  return total / (4.0 * kPi);
}

class FclObject final : public ObjectPenetration {
 public:
  FclObject(const TriangleMesh& mesh, const std::string& where) {
    check_mesh(mesh, where);
    require(is_watertight(mesh),
            where + ": not watertight (some edge is not shared by exactly two oppositely wound "
                    "triangles), so inside and outside are undefined");

    // Corners per triangle (winding number) and bounds (a quick outside test).
    std::fill(lower_, lower_ + 3, std::numeric_limits<double>::infinity());
    std::fill(upper_, upper_ + 3, -std::numeric_limits<double>::infinity());
    corners_.resize(mesh.triangles.size() * 3);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const double v = mesh.vertices[3 * mesh.triangles[i] + k];
        corners_[3 * i + k] = v;
        lower_[k] = std::min(lower_[k], v);
        upper_[k] = std::max(upper_[k], v);
      }
    }

    // The FCL BVH (OBB + RSS bounding volumes) of the triangles.
    std::vector<fcl::Vector3d> points(static_cast<std::size_t>(mesh.vertex_count()));
    for (std::size_t v = 0; v < points.size(); ++v) {
      points[v] = {mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]};
    }
    std::vector<fcl::Triangle> triangles(static_cast<std::size_t>(mesh.triangle_count()));
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      triangles[t] = fcl::Triangle(mesh.triangles[3 * t], mesh.triangles[3 * t + 1],
                                   mesh.triangles[3 * t + 2]);
    }
    model_ = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    const bool built = model_->beginModel(static_cast<int>(triangles.size()),
                                          static_cast<int>(points.size())) == fcl::BVH_OK &&
                       model_->addSubModel(points, triangles) == fcl::BVH_OK &&
                       model_->endModel() == fcl::BVH_OK;
    require(built, where + ": FCL could not build its BVH");
  }

  double max_depth(const double* centres, const double* radii, std::int64_t S,
                   double* per_sphere) const override {
    double deepest = 0;
    for (std::int64_t i = 0; i < S; ++i) {
      const double* c = centres + 3 * i;
      const double r = radii[i];
      require(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]),
              "penetration.fcl: sphere " + std::to_string(i) + ": centre is not finite");
      require(std::isfinite(r) && r >= 0, "penetration.fcl: sphere " + std::to_string(i) +
                                              ": radius must be >= 0, got " + std::to_string(r));
      const double depth = sphere_depth(c, r);
      if (per_sphere) per_sphere[i] = depth;
      deepest = std::max(deepest, depth);
    }
    return deepest;
  }

 private:
  double sphere_depth(const double* c, double r) const {
    // Distance from the centre to the surface: FCL's exact sphere-triangle distance
    // with a sphere of radius 0, through the BVH.
    const fcl::Sphered point(0.0);
    fcl::Transform3d at_centre = fcl::Transform3d::Identity();
    at_centre.translation() = fcl::Vector3d(c[0], c[1], c[2]);
    const fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance<double>(model_.get(), fcl::Transform3d::Identity(), &point, at_centre, request,
                          result);
    const double u = std::max(0.0, result.min_distance);  // FCL reports -1 on the surface

    // Inside or outside the solid: FCL's distance is unsigned, the winding number decides.
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && c[k] >= lower_[k] && c[k] <= upper_[k];
    inside = inside && std::abs(winding_of_corners(corners_, c)) > 0.5;
    return inside ? u + r : std::max(0.0, r - u);
  }

  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model_;
  std::vector<double> corners_;  // [T][3][3]
  double lower_[3], upper_[3];
};

}  // namespace

double winding_number(const TriangleMesh& mesh, const double* x) {
  std::vector<double> corners(mesh.triangles.size() * 3);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) corners[3 * i + k] = mesh.vertices[3 * mesh.triangles[i] + k];
  }
  return winding_of_corners(corners, x);
}

std::unique_ptr<ObjectPenetration> FclPenetrationMeter::build(const TriangleMesh& mesh) const {
  const std::string where =
      "penetration.fcl: mesh '" + (mesh.name.empty() ? std::string("(unnamed)") : mesh.name) + "'";
  return std::make_unique<FclObject>(mesh, where);
}

}  // namespace dexwrench::geometry
