// The CUDA paths of DexGraspNet's energies against their CPU evaluate on the kit's setting,
// with the kit's sphere mesh behind geometry.bvh (which has a CUDA path): costs and the
// partials each energy writes (tangent, sphere centres) to 1e-3 of each buffer's largest
// magnitude, float against double at the same float-rounded q; the contact energy also after
// proposals and a settle have changed its indices, and on rows that repeat the batch
// (DevicePoseBatch::poses); the two object energies also with three objects in one launch
// (SynthesisSetup::objects), each row against its object's one-object CPU energy. The CPU half
// of each case (a non-zero cost, objects that give different costs, so that the comparison can
// fail) runs everywhere; the comparison skips without a CUDA device. Setups without any object
// are refused by the object's energies everywhere, and the kernels' shared per-pose code in
// float (what the GPU runs) agrees with the double on the host.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dexgraspnet_energies.h"
#include "dexgraspnet_kernels.cuh"
#include "dexwrench/random.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/geometry.h"
#include "in_tree_plugins.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_geometry_bvh(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench {
namespace {

constexpr double kTolerance = 1e-3;
constexpr std::int64_t kBatch = 24;

Registry dgn_registry() {
  return testing::registry_with(
      {plugins::register_energy_dexgraspnet, plugins::register_contact_pcf, plugins::register_geometry_bvh});
}

using testing::relative_difference;

// The kit's setting with the sphere's mesh behind geometry.bvh: a one-object setup.
struct BvhCase {
  Registry registry = dgn_registry();
  testing::EnergyCase kit{registry};
  std::unique_ptr<ObjectGeometry> geometry;
  std::unique_ptr<SynthesisSetup> setup;
  std::vector<double> q;  // [B][D], float-rounded

  BvhCase() {
    geometry = registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "test: geometry")
                   ->build(*kit.setup().object);
    setup = std::make_unique<SynthesisSetup>(kit.setup());
    setup->geometry = geometry.get();
    for (const double x : kit.poses(kBatch, 5)) q.push_back(static_cast<double>(static_cast<float>(x)));
  }

  std::unique_ptr<Energy> energy(const nlohmann::json& block) const {
    auto e = registry.create<Energy>(block, "test: energy");
    e->prepare(*setup);
    return e;
  }

  // CPU cost [B] and the partials of the energy (tangent [B][T], sphere centres [B][S][3]).
  struct Cpu {
    std::vector<double> cost, tangent, centres;
  };
  Cpu cpu(const Energy& e) const {
    const PoseBatch poses = kit.batch(q);
    Cpu out{std::vector<double>(kBatch), std::vector<double>(kBatch * poses.tangent, 0.0),
            std::vector<double>(3 * kBatch * poses.spheres, 0.0)};
    std::vector<double> x(3 * poses.contacts * kBatch), p(x.size()), n(x.size()), d(poses.contacts * kBatch),
        sd(poses.spheres * kBatch);
    PoseBatchGradient g{x.data(), p.data(), n.data(), d.data(), out.centres.data(), sd.data(), out.tangent.data()};
    e.evaluate(poses, out.cost.data(), &g);
    return out;
  }

  // The same on the device (the poses' sphere centres and radii rounded to float, as the
  // device batch of the synthesis problem has them); `gradient` false: the cost alone. With
  // `repeat` > 1 the rows repeat the batch (DevicePoseBatch::poses = B), and every repetition
  // must give the first's numbers exactly. With `evaluations` 2 the energy evaluates twice
  // into the same gradient buffers: energies add into them, so every partial must double
  // exactly (x + x is exact in float).
  struct Gpu {
    std::vector<float> cost, tangent, centres;
  };
  Gpu gpu(const Energy& e, bool gradient = true, int repeat = 1, int evaluations = 1) const {
    const PoseBatch poses = kit.batch(q);
    const int S = poses.spheres, T = poses.tangent, D = kit.kinematics().q_size(), m = poses.contacts;
    const std::int64_t R = repeat * kBatch;
    std::vector<float> fq, fc, fsd;
    for (int r = 0; r < repeat; ++r) {
      fq.insert(fq.end(), q.begin(), q.end());
      fc.insert(fc.end(), poses.sphere_centres, poses.sphere_centres + 3 * S * kBatch);
      fsd.insert(fsd.end(), poses.sphere_distance, poses.sphere_distance + S * kBatch);
    }
    const std::vector<float> fr(poses.sphere_radii, poses.sphere_radii + S);
    DeviceStream stream;
    DeviceArray<float> gq, gc, gr, gsd, cost(R), gt, gcentres, other(10 * m * R + S * R);
    gq.upload(fq), gc.upload(fc), gr.upload(fr), gsd.upload(fsd);
    gt.upload(std::vector<float>(T * R, 0.0f));
    gcentres.upload(std::vector<float>(3 * S * R, 0.0f));
    other.upload(std::vector<float>(other.size(), 0.0f));
    cost.upload(std::vector<float>(R, std::numeric_limits<float>::quiet_NaN()));
    DevicePoseBatch device{R, m, S, T, D, gq.data(), nullptr, nullptr, nullptr, nullptr, gc.data(), gr.data(), gsd.data()};
    device.poses = repeat > 1 ? kBatch : 0;
    float* o = other.data();
    DevicePoseBatchGradient g{o, o + 3 * m * R, o + 6 * m * R, o + 9 * m * R, gcentres.data(), o + 10 * m * R, gt.data()};
    for (int k = 0; k < evaluations; ++k) e.evaluate_cuda(device, cost.data(), gradient ? &g : nullptr, stream.get());
    stream.synchronize();
    // The buffers no energy of this plugin writes stay zero.
    for (const float v : other.download(other.size())) EXPECT_EQ(v, 0.0f);
    Gpu all{cost.download(R), gt.download(T * R), gcentres.download(3 * S * R)};
    Gpu first{std::vector<float>(all.cost.begin(), all.cost.begin() + kBatch),
              std::vector<float>(all.tangent.begin(), all.tangent.begin() + T * kBatch),
              std::vector<float>(all.centres.begin(), all.centres.begin() + 3 * S * kBatch)};
    for (int r = 1; r < repeat; ++r) {
      EXPECT_EQ(std::vector<float>(all.cost.begin() + r * kBatch, all.cost.begin() + (r + 1) * kBatch), first.cost);
      EXPECT_EQ(std::vector<float>(all.tangent.begin() + r * T * kBatch, all.tangent.begin() + (r + 1) * T * kBatch),
                first.tangent);
      EXPECT_EQ(std::vector<float>(all.centres.begin() + r * 3 * S * kBatch, all.centres.begin() + (r + 1) * 3 * S * kBatch),
                first.centres);
    }
    return first;
  }

  void expect_same(const Energy& e, const std::string& what, int repeat = 1) const {
    expect_close(cpu(e), e, what, repeat, {kBatch});
  }

  // The device's numbers of `e` against the CPU's `c` of the same rows, object by object:
  // `objects` [o] consecutive rows each (their sum kBatch), each block to kTolerance of its own
  // largest magnitude.
  void expect_close(const Cpu& c, const Energy& e, const std::string& what, int repeat,
                    const std::vector<std::int64_t>& objects) const {
    const Gpu g = gpu(e, true, repeat);
    std::int64_t first = 0;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      const std::string which = what + (objects.size() > 1 ? ", object " + std::to_string(o) : "");
      const std::int64_t n = objects[o];
      EXPECT_LE(relative_difference(rows(g.cost, first, n), rows(c.cost, first, n)), kTolerance) << which << ": costs";
      EXPECT_LE(relative_difference(rows(g.tangent, first, n), rows(c.tangent, first, n)), kTolerance)
          << which << ": tangent";
      EXPECT_LE(relative_difference(rows(g.centres, first, n), rows(c.centres, first, n)), kTolerance)
          << which << ": sphere centres";
      first += n;
    }
    EXPECT_EQ(first, kBatch) << what;
    const std::vector<float> alone = gpu(e, false, repeat).cost;
    EXPECT_LE(relative_difference(alone, std::vector<double>(g.cost.begin(), g.cost.end())), 1e-6)
        << what << ": the cost differs without the gradient";
    const Gpu twice = gpu(e, true, repeat, 2);
    const auto doubled = [](std::vector<float> v) {
      for (float& x : v) x *= 2;
      return v;
    };
    EXPECT_EQ(twice.tangent, doubled(g.tangent)) << what << ": the tangent partials are not added";
    EXPECT_EQ(twice.centres, doubled(g.centres)) << what << ": the sphere-centre partials are not added";
  }

  // Rows [first, first + n) of a buffer of kBatch rows.
  template <class T>
  static std::vector<T> rows(const std::vector<T>& v, std::int64_t first, std::int64_t n) {
    const std::int64_t width = static_cast<std::int64_t>(v.size()) / kBatch;
    return std::vector<T>(v.begin() + first * width, v.begin() + (first + n) * width);
  }
};

// CPU costs not all zero, so that a comparison of them can fail.
void expect_some_cost(const BvhCase& c, const Energy& e, const std::string& what) {
  const BvhCase::Cpu cpu = c.cpu(e);
  EXPECT_TRUE(std::any_of(cpu.cost.begin(), cpu.cost.end(), [](double x) { return x > 0; })) << what;
}

#define SKIP_WITHOUT_CUDA() \
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description()

TEST(DexGraspNetCuda, SetupsWithoutTheObjectStayOnTheCpu) {
  const Registry registry = dgn_registry();
  const testing::EnergyCase kit(registry);
  // No object at all (a setup made by hand, or a job's CPU prepare with several objects): no
  // object, no geometry, no launch objects.
  SynthesisSetup several = kit.setup();
  several.geometry = nullptr;
  several.object = nullptr;
  for (const char* type : {"energy.dgn_contact", "energy.dgn_penetration"}) {
    auto e = registry.create<Energy>(nlohmann::json{{"type", type}}, "test: energy");
    e->prepare(several);
    EXPECT_FALSE(e->prepare_cuda(several, 8)) << type;
  }
  // The self-penetration reads no object: it has its CUDA path wherever there is a device.
  auto self = registry.create<Energy>(nlohmann::json{{"type", "energy.dgn_self_penetration"}}, "test: energy");
  self->prepare(several);
  EXPECT_EQ(self->prepare_cuda(several, 8), cuda_available());
  // The kit's own sphere geometry has no CUDA path: the contact energy stays on the CPU.
  auto contact = registry.create<Energy>(nlohmann::json{{"type", "energy.dgn_contact"}}, "test: energy");
  contact->prepare(kit.setup());
  EXPECT_FALSE(contact->prepare_cuda(kit.setup(), 8));
}

// The per-pose templates in float against double at the same float inputs, on the host.
TEST(DexGraspNetCuda, TheFloatPerPoseCodeAgreesWithTheDouble) {
  Rng rng(3);
  const auto draw = [&](int n, double scale, std::vector<float>& f, std::vector<double>& d) {
    f.resize(n), d.resize(n);
    for (int i = 0; i < n; ++i) d[i] = f[i] = static_cast<float>(scale * rng.normal());
  };
  const auto close = [](const std::vector<float>& f, const std::vector<double>& d) {
    return relative_difference(f, d) <= 1e-4;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 1 + trial % 6, S = 7, N = 300, K = 12;
    std::vector<float> fx, fn, fdist, fJ, fs, fc, fr, fk;
    std::vector<double> dx, dn, ddist, dJ, ds, dc, dr, dk;
    draw(3 * k, 0.05, fx, dx), draw(3 * k, 1.0, fn, dn), draw(k, 0.01, fdist, ddist), draw(9 * k, 10.0, fJ, dJ);
    for (const bool normals : {true, false}) {
      std::vector<float> fg(3 * k);
      std::vector<double> dg(3 * k);
      const float fe = dgn::contact_cost(k, 100.0f, fx.data(), fn.data(), fdist.data(), normals ? fJ.data() : nullptr, fg.data());
      const double de = dgn::contact_cost(k, 100.0, dx.data(), dn.data(), ddist.data(), normals ? dJ.data() : nullptr, dg.data());
      EXPECT_NEAR(fe, de, 1e-5 * std::abs(de)) << "trial " << trial;
      EXPECT_TRUE(close(fg, dg)) << "trial " << trial;
    }
    draw(3 * N, 0.04, fs, ds), draw(3 * S, 0.03, fc, dc), draw(S, 0.01, fr, dr);
    for (int s = 0; s < S; ++s) dr[s] = fr[s] = std::abs(fr[s]) + 0.01f;
    std::vector<float> fgc(3 * S, 0.0f);
    std::vector<double> dgc(3 * S, 0.0);
    const double dp = dgn::surface_penetration_cost(S, N, ds.data(), dr.data(), dc.data(), dgc.data());
    EXPECT_GT(dp, 0) << "trial " << trial;
    EXPECT_NEAR(dgn::surface_penetration_cost(S, N, fs.data(), fr.data(), fc.data(), fgc.data()), dp, 1e-5 * dp);
    EXPECT_TRUE(close(fgc, dgc)) << "trial " << trial;
    draw(3 * K, 0.02, fk, dk);
    std::vector<float> fgk(3 * K, 0.0f);
    std::vector<double> dgk(3 * K, 0.0);
    const double ds_cost = dgn::self_penetration_cost(K, 0.05, static_cast<const int*>(nullptr), dk.data(), dgk.data());
    EXPECT_GT(ds_cost, 0) << "trial " << trial;
    EXPECT_NEAR(dgn::self_penetration_cost(K, 0.05f, static_cast<const int*>(nullptr), fk.data(), fgk.data()), ds_cost, 1e-5 * ds_cost);
    EXPECT_TRUE(close(fgk, dgk)) << "trial " << trial;
  }
}

TEST(DexGraspNetCuda, SelfPenetrationMatchesTheCpu) {
  const BvhCase c;
  const auto e = c.energy({{"type", "energy.dgn_self_penetration"}, {"threshold", 0.05}});
  expect_some_cost(c, *e, "self-penetration");
  SKIP_WITHOUT_CUDA();
  ASSERT_TRUE(e->prepare_cuda(*c.setup, kBatch));
  c.expect_same(*e, "self-penetration");
}

// 500 samples: one chunk of the block kernel; 1,500: two, the second partial.
TEST(DexGraspNetCuda, SurfacePenetrationMatchesTheCpu) {
  const BvhCase c;
  for (const int points : {500, 1500}) {
    const auto e = c.energy({{"type", "energy.dgn_penetration"}, {"points", points}});
    const std::string what = "surface penetration, " + std::to_string(points) + " samples";
    expect_some_cost(c, *e, what);
    if (!cuda_available()) continue;
    ASSERT_TRUE(e->prepare_cuda(*c.setup, 2 * kBatch));
    c.expect_same(*e, what);
    c.expect_same(*e, what + ", rows repeating the batch", 2);
  }
  SKIP_WITHOUT_CUDA();
}

TEST(DexGraspNetCuda, ContactEnergyMatchesTheCpuAlsoAfterProposals) {
  const BvhCase c;
  const nlohmann::json candidates = nlohmann::json::parse(
      R"([{"link": "l5", "side": [1, 0, 0], "count": 6}, {"link": "l3", "side": [0, 1, 0], "count": 4}])");
  for (const bool normal_gradient : {true, false})
    for (const nlohmann::json& block :
         {nlohmann::json{{"type", "energy.dgn_contact"}, {"normal_gradient", normal_gradient}},  // 2 candidates, 4 contacts
          nlohmann::json{{"type", "energy.dgn_contact"}, {"normal_gradient", normal_gradient}, {"candidates", candidates}}}) {
      const auto e = c.energy(block);
      expect_some_cost(c, *e, block.dump());
      if (!cuda_available()) continue;
      ASSERT_TRUE(e->prepare_cuda(*c.setup, kBatch)) << block.dump();
      c.expect_same(*e, block.dump());
      // Proposals redraw indices on the host; the next evaluation must see them.
      auto* sample = dynamic_cast<dgn::ContactSample*>(e->resampling());
      ASSERT_NE(sample, nullptr);
      const std::vector<int> before(sample->of(0), sample->of(0) + 4 * kBatch);
      sample->propose(7, kBatch);
      EXPECT_NE(std::vector<int>(sample->of(0), sample->of(0) + 4 * kBatch), before) << block.dump();
      c.expect_same(*e, block.dump() + " after a proposal");
      std::vector<unsigned char> keep(kBatch);
      for (std::int64_t b = 0; b < kBatch; ++b) keep[b] = b % 2;
      sample->settle(keep.data(), kBatch);
      sample->propose(8, kBatch);
      c.expect_same(*e, block.dump() + " after a settle and a proposal");
      // Rows that repeat the batch (a line search's candidates): row b + B is pose b.
      ASSERT_TRUE(e->prepare_cuda(*c.setup, 2 * kBatch));
      c.expect_same(*e, block.dump() + " on rows repeating the batch", 2);
      c.expect_same(*e, block.dump() + " back on one batch");
    }
  SKIP_WITHOUT_CUDA();
}

// Three objects in one launch (SynthesisSetup::objects): the kit's sphere and two other
// spheres behind geometry.bvh, rows [0, 8), [8, 18), [18, 24) of the batch on each. The launch's
// energy (prepared with no object, as a job's energies are) must give each row what the
// one-object CPU energy of that row's object gives.
struct SeveralObjects {
  BvhCase c;
  std::vector<std::int64_t> counts = {8, 10, 6};
  std::vector<std::unique_ptr<testing::EnergyCase>> others;  // the other objects' meshes
  std::vector<const TriangleMesh*> meshes;
  std::vector<std::unique_ptr<ObjectGeometry>> geometries;
  std::unique_ptr<SynthesisSetup> none, launch;  // no object; the launch's objects
  std::vector<std::unique_ptr<SynthesisSetup>> alone;  // each object's one-object setup

  SeveralObjects() {
    meshes.push_back(c.kit.setup().object);
    for (const auto& [centre, radius] : std::vector<std::pair<std::array<double, 3>, double>>{
             {{0.004, -0.003, 0.002}, 0.026}, {{-0.002, 0.003, 0.0}, 0.034}}) {
      testing::EnergyCaseOptions options;
      options.sphere_centre = centre;
      options.sphere_radius = radius;
      others.push_back(std::make_unique<testing::EnergyCase>(c.registry, testing::test_hand(), options));
      meshes.push_back(others.back()->setup().object);
    }
    const auto builder = c.registry.create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}}, "test: geometry");
    none = std::make_unique<SynthesisSetup>(*c.setup);
    none->object = nullptr;
    none->geometry = nullptr;
    launch = std::make_unique<SynthesisSetup>(*none);
    for (std::size_t o = 0; o < meshes.size(); ++o) {
      geometries.push_back(builder->build(*meshes[o]));
      launch->objects.push_back({meshes[o], geometries.back().get(), counts[o]});
      alone.push_back(std::make_unique<SynthesisSetup>(*none));
      alone.back()->object = meshes[o];
      alone.back()->geometry = geometries.back().get();
    }
  }

  // The launch's energy (prepared with no object) and each object's (prepared with it).
  std::unique_ptr<Energy> launch_energy(const nlohmann::json& block) const {
    auto e = c.registry.create<Energy>(block, "test: energy");
    e->prepare(*none);
    return e;
  }
  std::vector<std::unique_ptr<Energy>> energies_alone(const nlohmann::json& block) const {
    std::vector<std::unique_ptr<Energy>> out;
    for (const auto& setup : alone) {
      out.push_back(c.registry.create<Energy>(block, "test: energy"));
      out.back()->prepare(*setup);
    }
    return out;
  }

  // The CPU numbers of each row by its object's own energy.
  BvhCase::Cpu cpu(const std::vector<std::unique_ptr<Energy>>& each) const {
    std::vector<const Energy*> in;
    for (const auto& e : each) in.push_back(e.get());
    return cpu(in);
  }
  BvhCase::Cpu cpu(const std::vector<const Energy*>& each) const {
    BvhCase::Cpu out{{}, {}, {}};
    std::int64_t first = 0;
    for (std::size_t o = 0; o < each.size(); ++o) {
      const BvhCase::Cpu all = c.cpu(*each[o]);
      const auto take = [&](std::vector<double>& to, const std::vector<double>& from) {
        const std::vector<double> part = BvhCase::rows(from, first, counts[o]);
        to.insert(to.end(), part.begin(), part.end());
      };
      take(out.cost, all.cost), take(out.tangent, all.tangent), take(out.centres, all.centres);
      first += counts[o];
    }
    return out;
  }

  // The objects differ where it matters: some row's cost on another object is not object 0's
  // (else a launch that queried one object for every row would pass).
  void expect_objects_differ(const std::vector<std::unique_ptr<Energy>>& each, const std::string& what) const {
    const BvhCase::Cpu first = c.cpu(*each[0]);
    for (std::size_t o = 1; o < each.size(); ++o) {
      const BvhCase::Cpu other = c.cpu(*each[o]);
      EXPECT_GT(relative_difference(std::vector<float>(other.cost.begin(), other.cost.end()), first.cost), 0.05)
          << what << ": object " << o << " gives object 0's costs";
    }
  }
};

TEST(DexGraspNetCuda, SurfacePenetrationOfSeveralObjectsInOneLaunch) {
  const SeveralObjects s;
  const nlohmann::json block{{"type", "energy.dgn_penetration"}, {"points", 500}};
  const auto each = s.energies_alone(block);
  for (const auto& e : each) expect_some_cost(s.c, *e, "surface penetration");
  s.expect_objects_differ(each, "surface penetration");
  const auto e = s.launch_energy(block);
  // Without its object on the CPU, refused; a launch's object without a mesh: no CUDA path.
  const PoseBatch poses = s.c.kit.batch(s.c.q);
  std::vector<double> cost(kBatch);
  EXPECT_THROW(e->evaluate(poses, cost.data(), nullptr), Error);
  SynthesisSetup no_mesh = *s.launch;
  no_mesh.objects[1].mesh = nullptr;
  EXPECT_FALSE(e->prepare_cuda(no_mesh, kBatch));
  SKIP_WITHOUT_CUDA();
  ASSERT_TRUE(e->prepare_cuda(*s.launch, 2 * kBatch));
  const BvhCase::Cpu cpu = s.cpu(each);
  s.c.expect_close(cpu, *e, "three objects", 1, s.counts);
  s.c.expect_close(cpu, *e, "three objects, rows repeating the batch", 2, s.counts);
  // A later launch keeps the samples of its objects that the last one had (by content) and
  // draws the others: object 1's rows now on object 0, object 0's on object 2.
  SynthesisSetup next = *s.launch;
  next.objects[0].mesh = s.meshes[2];
  next.objects[1].mesh = s.meshes[0];
  ASSERT_TRUE(e->prepare_cuda(next, 2 * kBatch));
  const BvhCase::Cpu moved = s.cpu(std::vector<const Energy*>{each[2].get(), each[0].get(), each[2].get()});
  s.c.expect_close(moved, *e, "the objects moved", 2, s.counts);
}

TEST(DexGraspNetCuda, ContactEnergyOfSeveralObjectsInOneLaunch) {
  const SeveralObjects s;
  const nlohmann::json candidates = nlohmann::json::parse(
      R"([{"link": "l5", "side": [1, 0, 0], "count": 6}, {"link": "l3", "side": [0, 1, 0], "count": 4}])");
  for (const bool normal_gradient : {true, false}) {
    const nlohmann::json block{{"type", "energy.dgn_contact"}, {"normal_gradient", normal_gradient}, {"candidates", candidates}};
    const auto each = s.energies_alone(block);
    for (const auto& e : each) expect_some_cost(s.c, *e, block.dump());
    s.expect_objects_differ(each, block.dump());
    const auto e = s.launch_energy(block);
    // The kit's own sphere geometry has no CUDA path (nor a set query).
    SynthesisSetup no_cuda = *s.launch;
    no_cuda.objects[0].geometry = s.c.kit.setup().geometry;
    EXPECT_FALSE(e->prepare_cuda(no_cuda, kBatch)) << block.dump();
    if (!cuda_available()) continue;
    // Reserved once for the repeated rows (a launch of several objects starts its indices over).
    ASSERT_TRUE(e->prepare_cuda(*s.launch, 2 * kBatch)) << block.dump();
    const auto expect = [&](const std::string& what) {
      const BvhCase::Cpu cpu = s.cpu(each);
      s.c.expect_close(cpu, *e, block.dump() + ": " + what, 1, s.counts);
      s.c.expect_close(cpu, *e, block.dump() + ": " + what + ", rows repeating the batch", 2, s.counts);
    };
    expect("three objects");
    // The same proposals and settles on the launch's indices and on each object's: row b of
    // the launch is pose b of every object's energy (evaluated on all rows, its own kept).
    std::vector<Resampling*> samples{e->resampling()};
    for (const auto& o : each) samples.push_back(o->resampling());
    for (Resampling* r : samples) r->propose(7, kBatch);
    expect("after a proposal");
    std::vector<unsigned char> keep(kBatch);
    for (std::int64_t b = 0; b < kBatch; ++b) keep[b] = b % 3 != 0;
    for (Resampling* r : samples) r->settle(keep.data(), kBatch), r->propose(8, kBatch);
    expect("after a settle and a proposal");
  }
  SKIP_WITHOUT_CUDA();
}

}  // namespace
}  // namespace dexwrench
