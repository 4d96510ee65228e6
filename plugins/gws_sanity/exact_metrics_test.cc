#include "exact_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/random.h"
#include "dexwrench/task.h"
#include "pcf.h"
#include "sfc.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using Vec6d = Eigen::Matrix<double, 6, 1>;

// m contacts (p, n [m][3]) in the frame the metrics see.
struct Contacts {
  int m = 0;
  std::vector<double> p, n;
};

double length6(const double* w) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += w[j] * w[j];
  return std::sqrt(s);
}

// Random contacts near a unit sphere with normals tilted from the inward radius
// (so that no line-of-action structure hides faces), normalized as the estimators do.
Contacts random_contacts(int m, Rng& rng) {
  Contacts c;
  c.m = m;
  std::vector<double> p;
  for (int i = 0; i < m; ++i) {
    double x[3], len = 0, nn[3], nlen = 0;
    for (double& v : x) {
      v = rng.normal();
      len += v * v;
    }
    len = std::sqrt(len);
    for (int k = 0; k < 3; ++k) {
      nn[k] = -x[k] / len + 0.6 * rng.normal();
      nlen += nn[k] * nn[k];
    }
    for (int k = 0; k < 3; ++k) {
      p.push_back(x[k] / len * (1 + 0.3 * rng.uniform()));
      c.n.push_back(nn[k] / std::sqrt(nlen));
    }
  }
  const Normalization frame = normalization_of(p.data(), m, true);
  c.p.resize(3 * m);
  apply_normalization(frame, p.data(), m, c.p.data());
  return c;
}

// A force-closure case drawn from the stream.
Contacts force_closure_contacts(int m, const ContactModel& model, const Friction& f, Rng& rng) {
  for (;;) {
    Contacts c = random_contacts(m, rng);
    if (is_force_closure(model, f, c.p.data(), c.n.data(), m)) return c;
  }
}

// A unit tangent basis of n (any one).
void tangents(const double* n, double* d, double* e) {
  double a[3] = {0, 0, 0};
  a[std::abs(n[0]) < 0.6 ? 0 : (std::abs(n[1]) < 0.6 ? 1 : 2)] = 1;
  Eigen::Vector3d N(n[0], n[1], n[2]), D = Eigen::Vector3d(a[0], a[1], a[2]).cross(N).normalized();
  Eigen::Vector3d E = N.cross(D);
  for (int k = 0; k < 3; ++k) {
    d[k] = D[k];
    e[k] = E[k];
  }
}

// Wrench [F; p x F] of a force F at p.
Vec6d wrench_of(const double* p, const Eigen::Vector3d& F) {
  Vec6d w;
  w.head<3>() = F;
  w.tail<3>() = Eigen::Vector3d(p[0], p[1], p[2]).cross(F);
  return w;
}

// The row r with r . u = c . z_i, z_i = u_f + u_tau x p_i (PCF: G_i^T u in direction c).
Eigen::Matrix<double, 1, 6> z_row(const double* p, const double* c) {
  return wrench_of(p, Eigen::Vector3d(c[0], c[1], c[2])).transpose();
}

// The u nearest to u0 with no tangential part at contacts 0..disks-1 and n.z_0 = 1
// (R = 2 disks + 1 linear conditions; fixed sizes keep Eigen on its small-matrix path).
template <int R>
Vec6d onto_disks(const Contacts& c, const Vec6d& u0, int disks) {
  Eigen::Matrix<double, R, 6> A;
  Eigen::Matrix<double, R, 1> b = Eigen::Matrix<double, R, 1>::Zero();
  for (int i = 0; i < disks; ++i) {
    double d[3], e[3];
    tangents(&c.n[3 * i], d, e);
    A.row(2 * i) = z_row(&c.p[3 * i], d);
    A.row(2 * i + 1) = z_row(&c.p[3 * i], e);
  }
  A.row(2 * disks) = z_row(&c.p[0], &c.n[0]);
  b[2 * disks] = 1;
  const Eigen::Matrix<double, R, R> AAt = A * A.transpose();
  return u0 + A.transpose() * AAt.ldlt().solve(b - A * u0);
}

// Kinds of boundary faces, by what the optimal u does to one or two contacts.
enum class Face { kGeneric, kDisk, kTwoDisks, kSegment };

// A point w on the boundary of W_g with a known ray length |w|, on a face of the given
// kind: w = sum_i w_i with w_i in the face of W_i in direction u, so w . u = h(u).
// Returns false if the draw did not give such a face (then draw again).
bool boundary_point(const ContactModel& model, const Friction& f, const Contacts& c, Face face,
                    Rng& rng, Vec6d* w) {
  Vec6d u;
  for (int j = 0; j < 6; ++j) u[j] = rng.normal();
  const int disks = face == Face::kDisk ? 1 : (face == Face::kTwoDisks ? 2 : 0);
  if (disks == 1) u = onto_disks<3>(c, u, 1);
  if (disks == 2) u = onto_disks<5>(c, u, 2);
  for (int i = 0; i < disks; ++i)
    if (model.face_support(f, &c.p[3 * i], &c.n[3 * i], u.data(), nullptr) < 0.1) return false;
  if (face == Face::kSegment) {
    // Shift u_f along n_0 so that g_0(u) = 0: contact 0's face is the segment [0, v].
    const double g0 = model.face_support(f, &c.p[0], &c.n[0], u.data(), nullptr);
    for (int k = 0; k < 3; ++k) u[k] -= g0 * c.n[k];
  }
  w->setZero();
  for (int i = 0; i < c.m; ++i) {
    Vec6d grad;
    const double g = model.face_support(f, &c.p[3 * i], &c.n[3 * i], u.data(), grad.data());
    if (i < disks) {
      // Any point of the top disk, here inside it.
      double d[3], e[3];
      tangents(&c.n[3 * i], d, e);
      const double r = 0.8 * f.mu * std::sqrt(rng.uniform()), a = 2 * M_PI * rng.uniform();
      Eigen::Vector3d F;
      for (int k = 0; k < 3; ++k) F[k] = c.n[3 * i + k] + r * (std::cos(a) * d[k] + std::sin(a) * e[k]);
      *w += wrench_of(&c.p[3 * i], F);
    } else if (face == Face::kSegment && i == 0) {
      *w += (0.1 + 0.8 * rng.uniform()) * grad;
    } else if (g > 0) {
      *w += grad;
    }
  }
  return w->norm() > 1e-3;
}

TEST(ExactRayLength, SingleContactKnownValues) {
  // One contact at the origin pushing along +x: W is the finite cone itself.
  PcfModel model(0);
  const Friction f{0.5};
  const double p[3] = {0, 0, 0}, n[3] = {1, 0, 0};
  const double along_normal[6] = {1, 0, 0, 0, 0, 0};
  EXPECT_NEAR(exact_ray_length(model, f, p, n, 1, along_normal), 1.0, 1e-9);
  const double s = std::sqrt(1 + f.mu * f.mu);
  const double along_rim[6] = {1 / s, f.mu / s, 0, 0, 0, 0};
  EXPECT_NEAR(exact_ray_length(model, f, p, n, 1, along_rim), s, 1e-9);
  const double backwards[6] = {-1, 0, 0, 0, 0, 0};
  EXPECT_NEAR(exact_ray_length(model, f, p, n, 1, backwards), 0.0, 1e-9);
  const double torque[6] = {0, 0, 0, 0, 1, 0};
  EXPECT_NEAR(exact_ray_length(model, f, p, n, 1, torque), 0.0, 1e-9);
}

TEST(ExactRayLength, OpposingPairKnownValues) {
  // Two contacts at (-1, 0, 0) and (1, 0, 0) squeezing along x. Pure forces along y or
  // z need both tangential forces (2 mu), a pure x force only the one pushing (1),
  // a torque about y two opposite tangential forces (2 mu), about x nothing (0).
  PcfModel model(0);
  const Friction f{0.5};
  const double p[6] = {-1, 0, 0, 1, 0, 0}, n[6] = {1, 0, 0, -1, 0, 0};
  const double r = 1 / std::sqrt(2.0);
  struct Case {
    double dir[6];
    double rho;
  } cases[] = {{{1, 0, 0, 0, 0, 0}, 1.0},
               {{0, 1, 0, 0, 0, 0}, 2 * f.mu},
               {{0, r, r, 0, 0, 0}, 2 * f.mu},
               {{0, 0, 0, 0, 1, 0}, 2 * f.mu},
               {{0, 0, 0, 1, 0, 0}, 0.0}};
  for (const Case& c : cases) EXPECT_NEAR(exact_ray_length(model, f, p, n, 2, c.dir), c.rho, 1e-9);
}

TEST(ExactRayLength, AgreesWithPrimalLowerBounds) {
  // Random feasible wrenches (random forces in each finite cone, often on its rim):
  // none lies beyond the ray length of its own direction, and the best come close.
  PcfModel model(0);
  Rng rng(7);
  const Friction f{0.5};
  const Contacts c = force_closure_contacts(5, model, f, rng);
  double best_ratio = 0;
  for (int k = 0; k < 150; ++k) {
    Vec6d w = Vec6d::Zero();
    for (int i = 0; i < c.m; ++i) {
      double d[3], e[3];
      tangents(&c.n[3 * i], d, e);
      const double f1 = rng.uniform() < 0.8 ? 1.0 : rng.uniform();
      const double r = f.mu * f1 * (rng.uniform() < 0.7 ? 1.0 : std::sqrt(rng.uniform()));
      const double a = 2 * M_PI * rng.uniform();
      Eigen::Vector3d F;
      for (int j = 0; j < 3; ++j) F[j] = f1 * c.n[3 * i + j] + r * (std::cos(a) * d[j] + std::sin(a) * e[j]);
      w += wrench_of(&c.p[3 * i], F);
    }
    const Vec6d t = w.normalized();
    const double rho = exact_ray_length(model, f, c.p.data(), c.n.data(), c.m, t.data());
    EXPECT_GE(rho, w.norm() * (1 - 1e-9));
    best_ratio = std::max(best_ratio, w.norm() / rho);
  }
  EXPECT_GT(best_ratio, 0.97);
}

TEST(ExactRayLength, MatchesBoundaryPointsOnEveryKindOfFace) {
  // Where the optimal dual direction sits on a kink of some g_i (a whole top disk is
  // optimal) SLSQP alone stalls; the polishing must still give the exact length.
  PcfModel model(0);
  Rng rng(11);
  const double mus[] = {0.2, 0.5, 1.0};
  const Face faces[] = {Face::kGeneric, Face::kDisk, Face::kTwoDisks, Face::kSegment};
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Friction f{mus[trial % 3]};
    const Contacts c = force_closure_contacts(5, model, f, rng);
    for (Face face : faces) {
      for (int k = 0; k < 3; ++k) {
        Vec6d w;
        if (!boundary_point(model, f, c, face, rng, &w)) continue;
        const Vec6d t = w.normalized();
        RayLengthStats stats;
        const double rho = exact_ray_length(model, f, c.p.data(), c.n.data(), c.m, t.data(), &stats);
        EXPECT_NEAR(rho / w.norm(), 1.0, 1e-8)
            << "face " << static_cast<int>(face) << " first run " << stats.first / w.norm()
            << " runs " << stats.runs << " status " << stats.status;
        EXPECT_GE(stats.first, rho);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(ExactRayLength, MatchesTheExactEstimatorsPoints) {
  // With delta = 0 our estimator maps directions onto the boundary itself.
  PcfModel model(0);
  Rng rng(5);
  const Friction f{0.3};
  const Contacts c = force_closure_contacts(5, model, f, rng);
  const Directions u = sample_directions(60, 3);
  // The contacts are normalized already: the estimator's frame is the identity here.
  const GwsSamples s = estimate_gws(model, f, u, c.p.data(), c.n.data(), c.m, false);
  for (std::int64_t k = 0; k < u.count; ++k) {
    double w[6];
    for (int j = 0; j < 6; ++j) w[j] = s.points[j * u.count + k];
    const double len = length6(w);
    ASSERT_GT(len, 0);
    EXPECT_NEAR(relative_length_error(model, f, c.p.data(), c.n.data(), c.m, w), 0.0, 1e-6);
  }
}

TEST(ExactRayLength, WorksForTheSoftContact) {
  // Only face_support is used, so the soft contact (Appendix B) works as well: a known
  // value (two opposing contacts twist about their axis with 2 torsional) and the
  // exact estimator's points.
  SfcModel model(0);
  const Friction f{0.5, 0.2};
  const double p[6] = {-1, 0, 0, 1, 0, 0}, n[6] = {1, 0, 0, -1, 0, 0};
  const double twist[6] = {0, 0, 0, 1, 0, 0};
  EXPECT_NEAR(exact_ray_length(model, f, p, n, 2, twist), 2 * f.torsional, 1e-9);

  Rng rng(8);
  const Contacts c = force_closure_contacts(4, model, f, rng);
  const Directions u = sample_directions(30, 4);
  const GwsSamples s = estimate_gws(model, f, u, c.p.data(), c.n.data(), c.m, false);
  for (std::int64_t k = 0; k < u.count; ++k) {
    double w[6];
    for (int j = 0; j < 6; ++j) w[j] = s.points[j * u.count + k];
    EXPECT_NEAR(relative_length_error(model, f, c.p.data(), c.n.data(), c.m, w), 0.0, 1e-6);
  }
}

TEST(ExactRayLength, RejectsBadInput) {
  PcfModel model(0);
  const double p[3] = {0, 0, 0}, n[3] = {1, 0, 0};
  const double not_unit[6] = {2, 0, 0, 0, 0, 0};
  EXPECT_THAT([&] { exact_ray_length(model, {0.5}, p, n, 1, not_unit); },
              ::testing::ThrowsMessage<Error>(HasSubstr("unit direction")));
  const double dir[6] = {1, 0, 0, 0, 0, 0};
  EXPECT_THAT([&] { exact_ray_length(model, {0.0}, p, n, 1, dir); },
              ::testing::ThrowsMessage<Error>(HasSubstr("mu")));
  const double bad_normal[3] = {2, 0, 0};
  EXPECT_THAT([&] { exact_ray_length(model, {0.5}, p, bad_normal, 1, dir); },
              ::testing::ThrowsMessage<Error>(HasSubstr("unit normal")));
}

TEST(ExactRelativeLengthError, SignTellsInsideFromOutside) {
  // On the boundary 0; halfway in (q = 2) 1/2; twice out (q = 1/2) -1.
  PcfModel model(0);
  const Friction f{0.5};
  const double p[6] = {-1, 0, 0, 1, 0, 0}, n[6] = {1, 0, 0, -1, 0, 0};
  const double on[6] = {0, 2 * f.mu, 0, 0, 0, 0}, in[6] = {0, f.mu, 0, 0, 0, 0},
               out[6] = {0, 4 * f.mu, 0, 0, 0, 0}, zero[6] = {0, 0, 0, 0, 0, 0};
  EXPECT_NEAR(relative_length_error(model, f, p, n, 2, on), 0.0, 1e-9);
  EXPECT_NEAR(relative_length_error(model, f, p, n, 2, in), 0.5, 1e-9);
  EXPECT_NEAR(relative_length_error(model, f, p, n, 2, out), -1.0, 1e-9);
  EXPECT_THAT([&] { relative_length_error(model, f, p, n, 2, zero); },
              ::testing::ThrowsMessage<Error>(HasSubstr("nonzero")));
}

// Contacts on the unit sphere at the given points, normals pointing to its centre.
Contacts on_sphere(const std::vector<std::array<double, 3>>& points) {
  Contacts c;
  c.m = static_cast<int>(points.size());
  for (const auto& q : points) {
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (int k = 0; k < 3; ++k) {
      c.p.push_back(q[k] / len);
      c.n.push_back(-q[k] / len);
    }
  }
  return c;
}

TEST(ForceClosure, WellSpreadSphereGraspIs) {
  PcfModel model(0);
  const double s = std::sqrt(3.0) / 2;
  const Contacts c = on_sphere({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}, {0, 0, 1}, {0, 0, -1}});
  EXPECT_TRUE(is_force_closure(model, {0.5}, c.p.data(), c.n.data(), c.m));
}

TEST(ForceClosure, ContactsOnOneSideAreNot) {
  // All within 45 degrees of the north pole: no friction cone reaches upwards.
  PcfModel model(0);
  const Contacts c = on_sphere({{0, 0, 1}, {0.5, 0, 1}, {-0.5, 0, 1}, {0, 0.5, 1}, {0, -0.5, 1}});
  EXPECT_FALSE(is_force_closure(model, {0.5}, c.p.data(), c.n.data(), c.m));
}

TEST(ForceClosure, OpposingPairIsNot) {
  // Nothing resists a torque about the line through two point contacts.
  PcfModel model(0);
  const double p[6] = {-1, 0, 0, 1, 0, 0}, n[6] = {1, 0, 0, -1, 0, 0};
  EXPECT_FALSE(is_force_closure(model, {1.0}, p, n, 2));
}

// Uniform points on S^5 as rows [N][6].
std::vector<double> uniform_points(std::int64_t N, std::uint64_t seed) {
  const Directions u = sample_directions(N, seed);
  std::vector<double> rows(6 * N);
  for (std::int64_t k = 0; k < N; ++k)
    for (int j = 0; j < 6; ++j) rows[6 * k + j] = u.values[j * N + k];
  return rows;
}

// E[min angle from a fixed direction to K independent uniform points on S^5]
// = integral over [0, pi] of (1 - F(theta))^K, F the cap fraction:
// F = (3t/8 - sin(2t)/4 + sin(4t)/32) / (3 pi / 8).
double expected_min_angle(std::int64_t K) {
  const int steps = 20000;
  double sum = 0;
  for (int i = 0; i <= steps; ++i) {
    const double t = M_PI * i / steps;
    const double F = (3 * t / 8 - std::sin(2 * t) / 4 + std::sin(4 * t) / 32) / (3 * M_PI / 8);
    const double weight = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
    sum += weight * std::pow(std::max(0.0, 1 - F), static_cast<double>(K));
  }
  return sum * (M_PI / steps) / 3;
}

TEST(Sparsity, MatchesTheExpectationForUniformPoints) {
  // About K^(-1/5): 0.33 rad for K = 1e3, 0.21 for 1e4.
  const double sp3 = sparsity(uniform_points(1000, 1).data(), 1000, 3000, 9);
  const double sp4 = sparsity(uniform_points(10000, 2).data(), 10000, 3000, 9);
  EXPECT_NEAR(sp3 / expected_min_angle(1000), 1.0, 0.03);
  EXPECT_NEAR(sp4 / expected_min_angle(10000), 1.0, 0.03);
  EXPECT_NEAR(sp4 / sp3, std::pow(10.0, -0.2), 0.05);
}

TEST(Sparsity, SkipsZeroPointsAndIgnoresScale) {
  std::vector<double> points = uniform_points(500, 4);
  const double base = sparsity(points.data(), 500, 400, 1);
  EXPECT_EQ(sparsity(points.data(), 500, 400, 1), base);  // same seed, same value
  std::vector<double> more = points;
  for (double& x : more) x *= 3.5;
  more.insert(more.end(), 6 * 20, 0.0);
  EXPECT_NEAR(sparsity(more.data(), 520, 400, 1), base, 1e-6);
  EXPECT_NE(sparsity(points.data(), 500, 400, 2), base);  // other probes
}

TEST(Sparsity, RejectsEmptyInput) {
  const std::vector<double> zeros(60, 0.0);
  EXPECT_THAT([&] { sparsity(zeros.data(), 10, 100, 0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("zero")));
  EXPECT_THAT([&] { sparsity(zeros.data(), 10, 0, 0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("probes")));
}

// Eq. 3's epsilon by the support function (gws.h support_epsilon): where it stops, the ray
// along its direction leaves W exactly at its value (the walk ended at a stationary point of
// h on the sphere, where the ball touches the boundary); it is never above the sampled
// support values nor the paper's smallest |w_k|, and a walk from 2,000 samples and one from
// 100,000 find the same value. Contacts on one side give 0.
TEST(SupportEpsilon, TheBallTouchesTheBoundaryAlongItsDirection) {
  using Clock = std::chrono::steady_clock;
  Rng rng(21);
  const Directions few = sample_directions(2000, 4), many = sample_directions(100000, 5);
  double seconds = 0, largest_gap = 0, largest_stop = 0;
  int cases = 0;
  for (const double delta_deg : {0.0, 15.0}) {
    const PcfModel model(delta_deg * M_PI / 180);
    const PcfModel exact(0);
    for (const double mu : {0.3, 0.5, 1.0}) {
      const Friction f{mu};
      const Contacts c = force_closure_contacts(3 + cases % 3, exact, f, rng);
      const GwsSamples s = estimate_gws(model, f, many, c.p.data(), c.n.data(), c.m, false);
      const auto start = Clock::now();
      const SupportEpsilon e = support_epsilon(model, f, c.p.data(), c.n.data(), c.m, many, s.points.data());
      seconds += std::chrono::duration<double>(Clock::now() - start).count();
      ASSERT_GT(e.value, 0);
      const double rho = exact_ray_length(exact, f, c.p.data(), c.n.data(), c.m, e.direction);
      // The walk stops near, not at, the stationary point where the minimum sits on a kink of
      // h (a face of W): within 0.2 % there, 1e-5 elsewhere (2026-12-22); 1 % is the bound.
      EXPECT_NEAR(rho / e.value, 1.0, 1e-2) << "delta " << delta_deg << ", mu " << mu;
      largest_stop = std::max(largest_stop, 1 - rho / e.value);
      if (delta_deg == 0) {  // the exact mapping: u_k . w_k is h(u_k)
        double lowest = std::numeric_limits<double>::infinity();
        for (std::int64_t k = 0; k < many.count; ++k) {
          double dot = 0;
          for (int j = 0; j < 6; ++j) dot += double(many.values[j * many.count + k]) * s.points[j * many.count + k];
          lowest = std::min(lowest, dot);
        }
        EXPECT_LE(e.value, lowest * (1 + 1e-9));
        EXPECT_LT(e.value, s.epsilon);
      }
      const GwsSamples s_few = estimate_gws(model, f, few, c.p.data(), c.n.data(), c.m, false);
      const double from_few = support_epsilon(model, f, c.p.data(), c.n.data(), c.m, few, s_few.points.data()).value;
      largest_gap = std::max(largest_gap, std::abs(from_few / e.value - 1));
      ++cases;
    }
  }
  EXPECT_LT(largest_gap, 5e-2);
  std::printf("support_epsilon: %.1f ms a case (K = 100,000, m = 3-5); the ray along its direction within %.1e of "
              "it; from 2,000 samples within %.1e\n", 1e3 * seconds / cases, largest_stop, largest_gap);
  // Every contact on one side: some wrench direction has no support.
  const PcfModel model(0);
  const Friction f{0.5};
  const double p[6] = {0.5, 0.0, 0.0, 0.6, 0.1, 0.0}, n[6] = {-1, 0, 0, -1, 0, 0};
  const Directions u = sample_directions(500, 1);
  const GwsSamples s = estimate_gws(model, f, u, p, n, 2, false);
  EXPECT_EQ(support_epsilon(model, f, p, n, 2, u, s.points.data()).value, 0.0);
}

// Eq. 3's eps_t by the support function (task.h support_epsilon_t): along the TWS direction
// where it stops, t* = tws_support(direction), the exact ray leaves W at its value (at the
// joint minimum over u and t, rho(t*) = h(u*)/(u*.t*)); it is never above epsilon_t from the
// same samples nor, beyond the walk's 1 %, above the exact rho of 60 directions sampled in
// the cap; gamma = pi gives support_epsilon's value; an uncovered TWS gives 0. PCF and SFC.
TEST(SupportEpsilonT, TheRayAlongItsTaskDirectionLeavesTheGwsAtItsValue) {
  Rng rng(31);
  const Directions u = sample_directions(20000, 6);
  double largest_stop = 0, largest_below_sampled = 0, largest_gain = 0;
  int cases = 0;
  for (const bool soft : {false, true}) {
    const PcfModel pcf(0);
    const SfcModel sfc(0);
    const ContactModel& model = soft ? static_cast<const ContactModel&>(sfc) : pcf;
    const Friction f{0.5, soft ? 0.2 : 0.0};
    for (const double gamma : {10.0, 60.0, 180.0}) {
      const Contacts c = force_closure_contacts(3 + cases % 3, model, f, rng);
      const TaskWrenchSpace tws = make_tws({rng.normal(), rng.normal(), rng.normal(), rng.normal(), rng.normal(),
                                            rng.normal()}, gamma);
      const GwsSamples s = estimate_gws(model, f, u, c.p.data(), c.n.data(), c.m, false);
      const SupportEpsilon e = support_epsilon_t(model, f, c.p.data(), c.n.data(), c.m, u, s.points.data(), tws);
      ASSERT_GT(e.value, 0) << "soft " << soft << " gamma " << gamma;
      double t[6];
      tws_support(tws, e.direction, t);
      const double rho = exact_ray_length(model, f, c.p.data(), c.n.data(), c.m, t);
      EXPECT_NEAR(rho / e.value, 1.0, 1e-2) << "soft " << soft << " gamma " << gamma;
      largest_stop = std::max(largest_stop, std::abs(1 - rho / e.value));
      const double sampled = epsilon_t(s.points.data(), u, tws);
      EXPECT_LE(e.value, sampled * (1 + 1e-9));
      largest_gain = std::max(largest_gain, sampled / e.value - 1);
      double lowest_rho = std::numeric_limits<double>::infinity();
      const std::vector<double> cap = sample_cap(tws, 60, cases);
      for (int k = 0; k < 60; ++k)
        lowest_rho = std::min(lowest_rho, exact_ray_length(model, f, c.p.data(), c.n.data(), c.m, &cap[6 * k]));
      EXPECT_LE(e.value, lowest_rho * 1.01) << "soft " << soft << " gamma " << gamma;
      largest_below_sampled = std::max(largest_below_sampled, 1 - e.value / lowest_rho);
      if (gamma == 180.0)
        EXPECT_EQ(e.value, support_epsilon(model, f, c.p.data(), c.n.data(), c.m, u, s.points.data()).value);
      ++cases;
    }
  }
  std::printf("support_epsilon_t: the ray along its task direction within %.1e of it; epsilon_t from the same 20,000 "
              "samples up to %.1f %% above it; it up to %.1f %% below the smallest exact ray of 60 sampled task "
              "directions\n",
              largest_stop, 100 * largest_gain, 100 * largest_below_sampled);
  // Two fingers pushing +x: a TWS around -x is not covered.
  const PcfModel model(0);
  const Friction f{0.5};
  const double p[6] = {0.5, 0.0, 0.0, 0.6, 0.1, 0.0}, n[6] = {1, 0, 0, 1, 0, 0};
  const GwsSamples s = estimate_gws(model, f, u, p, n, 2, false);
  EXPECT_EQ(support_epsilon_t(model, f, p, n, 2, u, s.points.data(), make_tws({-1, 0, 0, 0, 0, 0}, 10)).value, 0.0);
}

// Timings for the record (run with --gtest_also_run_disabled_tests).
TEST(ExactMetrics, DISABLED_Timings) {
  using Clock = std::chrono::steady_clock;
  PcfModel model(0);
  Rng rng(1);
  const Friction f{0.5};
  const Contacts c = force_closure_contacts(5, model, f, rng);
  const Directions u = sample_directions(200, 8);
  const GwsSamples s = estimate_gws(model, f, u, c.p.data(), c.n.data(), c.m, false);
  auto start = Clock::now();
  for (std::int64_t k = 0; k < u.count; ++k) {
    double w[6];
    for (int j = 0; j < 6; ++j) w[j] = s.points[j * u.count + k];
    relative_length_error(model, f, c.p.data(), c.n.data(), c.m, w);
  }
  const double ray_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count() / u.count;
  const std::vector<double> points = uniform_points(1000000, 3);
  start = Clock::now();
  const double sp = sparsity(points.data(), 1000000, 1000, 0);
  const double sp_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("exact_ray_length: %.3f ms per solve (m = 5, exact boundary points)\n", ray_ms);
  std::printf("sparsity: %.3f s for N = 1e6, 1000 probes (SP = %.4f)\n", sp_s, sp);
}

}  // namespace
}  // namespace dexwrench
