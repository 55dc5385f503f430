// Physics checks of the SDEM engine core (docs/design/SDEM.md §4.1–4.2, §1): two-disc collision and
// static overlap, regulation primitives, settled box, thread-count independence,
// checkpoint/resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <unistd.h>

#include <Eigen/Dense>

#include "smear/sdem/checkpoint.hpp"
#include "smear/sdem/neighbour_list.hpp"
#include "smear/sdem/packing.hpp"
#include "smear/sdem/regulation.hpp"
#include "smear/sdem/simulation.hpp"
#include "support/fnv1a.hpp"
#include "support/sdem_box.hpp"

using namespace smear::sdem;

namespace {
constexpr double kPi = 3.14159265358979323846;

Material elastic(double kn = 1e6) {
  Material m;
  m.name = "elastic";
  m.density_kg_m3 = 2000;
  m.normal_stiffness_pa = kn;
  m.tangential_stiffness_ratio = 0.5;
  m.friction_angle_deg = 30;
  return m;
}

SimulationOptions no_damping() {
  SimulationOptions o;
  o.gravity_y = 0;
  o.damping = DampingMode::none;
  o.regulation = false;
  o.threads = 1;
  return o;
}
}  // namespace

TEST(SdemTwoDisc, UndampedHeadOnCollisionConservesEnergy) {
  ParticleState s;
  s.push_back(0.0, 0.0, 0.001, 0, 0);
  s.push_back(0.0025, 0.0, 0.001, 0, 0);
  s.vx = {0.1, -0.1};
  SimulationOptions o = no_damping();
  o.time_step_safety = 0.05;  // ~45 steps per collision: discretisation error < 0.1%
  Simulation sim(s, {elastic()}, {}, o);
  const double e0 = sim.kinetic_energy();
  // ½ m v² · 2 with m = ρ π r²
  EXPECT_NEAR(e0, 2 * 0.5 * 2000 * kPi * 1e-6 * 0.01, 1e-12);
  double min_gap = 1;
  for (int k = 0; k < 16000; ++k) {
    sim.step();
    const auto& st = sim.state();
    min_gap = std::min(min_gap, st.x[sim.index_of(1)] - st.x[sim.index_of(0)] - 0.002);
  }
  EXPECT_LT(min_gap, 0.0);  // they did collide
  const auto& st = sim.state();
  EXPECT_GT(st.x[sim.index_of(1)] - st.x[sim.index_of(0)], 0.0025);  // and separated
  EXPECT_NEAR(sim.kinetic_energy() / e0, 1.0, 1e-3);
  // velocities reversed (equal masses, elastic)
  EXPECT_NEAR(st.vx[sim.index_of(0)], -0.1, 1e-3);
  EXPECT_NEAR(st.vx[sim.index_of(1)], 0.1, 1e-3);
}

TEST(SdemTwoDisc, StaticLoadGivesOverlapForceOverStiffness) {
  // A disc resting on a fixed base wall under gravity: overlap = m g / kn.
  ParticleState s;
  s.push_back(0.01, 0.001, 0.001, 0, 0);
  SimulationOptions o;
  o.gravity_y = -9.81;
  o.damping = DampingMode::local_absolute;
  o.regulation = false;
  o.threads = 1;
  const double kn = 1e5;
  Simulation sim(s, {elastic(kn)}, {{0, 0, 0.02, 0, 0, 0, 0}}, o);
  sim.step(20000);
  const double m = 2000 * kPi * 1e-6;
  const double overlap = 0.001 - sim.state().y[0];
  EXPECT_NEAR(overlap, m * 9.81 / kn, 1e-3 * m * 9.81 / kn);
  EXPECT_NEAR(-sim.wall_force(0).fy, m * 9.81, 1e-6 * m * 9.81);
}

TEST(SdemRegulation, ExcessIsZeroInsideAndBringsStressOntoTheCone) {
  const double phi = 30 * kPi / 180;
  // p = 10 kPa, q = 2 kPa: inside (q_max = 5 kPa)
  Stress2 inside{-12e3, -8e3, 0};
  auto e = mohr_coulomb_excess(inside, std::sin(phi), std::cos(phi), 0);
  EXPECT_EQ(e.xx, 0);
  EXPECT_EQ(e.xy, 0);
  // p = 10 kPa, q = 8 kPa: outside, corrected q must be 5 kPa at the same p
  Stress2 out{-18e3, -2e3, 0};
  e = mohr_coulomb_excess(out, std::sin(phi), std::cos(phi), 0);
  const Stress2 c{out.xx - e.xx, out.yy - e.yy, out.xy - e.xy};
  EXPECT_NEAR(-(c.xx + c.yy) / 2, 10e3, 1e-9);
  EXPECT_NEAR(std::hypot((c.xx - c.yy) / 2, c.xy), 5e3, 1e-9);
  // tension beyond the apex (c = 1 kPa, apex at p = −c cot φ = −1732 Pa): to the apex
  Stress2 tens{3e3, 3e3, 0};
  e = mohr_coulomb_excess(tens, std::sin(phi), std::cos(phi), 1e3);
  EXPECT_NEAR(tens.xx - e.xx, 1e3 / std::tan(phi), 1e-9);
}

TEST(SdemRegulation, FabricSylvesterSolutionSatisfiesTheEquation) {
  const Stress2 g{3.0, 1.5, 0.7}, m{-2.0, 0.5, 1.2};
  const Stress2 l = solve_fabric_sylvester(g, m);
  // ½(GΛ + ΛG)
  const double xx = g.xx * l.xx + g.xy * l.xy;
  const double yy = g.xy * l.xy + g.yy * l.yy;
  const double xy = 0.5 * ((g.xx + g.yy) * l.xy + g.xy * (l.xx + l.yy));
  EXPECT_NEAR(xx, m.xx, 1e-12);
  EXPECT_NEAR(yy, m.yy, 1e-12);
  EXPECT_NEAR(xy, m.xy, 1e-12);
}

TEST(SdemRegulation, FabricSylvesterAgreesWithAGeneralLinearSolveOverManyFabrics) {
  // Independent reference: ½(GΛ + ΛG) = M written out as the 3×3 system in (Λxx, Λyy, Λxy)
  // and solved by Eigen's full-pivot LU, for 200 random symmetric positive-definite
  // fabrics (some strongly anisotropic, off-diagonal up to 0.99 √(gxx gyy)) and random M.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double gxx = std::pow(10.0, 3.0 * u(rng)), gyy = std::pow(10.0, 3.0 * u(rng));
    const Stress2 g{gxx, gyy, 0.99 * u(rng) * std::sqrt(gxx * gyy)};
    const Stress2 m{1e4 * u(rng), 1e4 * u(rng), 1e4 * u(rng)};
    Eigen::Matrix3d a;
    a << g.xx, 0.0, g.xy,  //
        0.0, g.yy, g.xy,   //
        0.5 * g.xy, 0.5 * g.xy, 0.5 * (g.xx + g.yy);
    const Eigen::Vector3d ref = a.fullPivLu().solve(Eigen::Vector3d(m.xx, m.yy, m.xy));
    const Stress2 l = solve_fabric_sylvester(g, m);
    const double scale = ref.cwiseAbs().maxCoeff();
    EXPECT_NEAR(l.xx, ref(0), 1e-9 * scale) << trial;
    EXPECT_NEAR(l.yy, ref(1), 1e-9 * scale) << trial;
    EXPECT_NEAR(l.xy, ref(2), 1e-9 * scale) << trial;
  }
}

TEST(SdemRobustness, ScatteredDiscsNeedNoGridOfTheirBoundingBoxAndNanVelocitiesAreRefused) {
  // Two discs 100 m apart (cells of 4 mm): the dense grid would have 10^10 cells (bad_alloc;
  // 10 m apart took 128 MB). The sparse grid finds the same pairs: a touching pair at one
  // end is found, the far disc has none.
  smear::sdem::ParticleState s;
  s.push_back(0.0, 0.0, 0.001, 0, 0);
  s.push_back(0.0019, 0.0, 0.001, 0, 0);
  s.push_back(100.0, 100.0, 0.001, 0, 0);
  smear::sdem::SimulationOptions opt;
  opt.gravity_y = 0;
  opt.threads = 1;
  smear::sdem::Simulation sim(s, {smear::sdem::Material{}}, {}, opt);
  sim.step(1);
  EXPECT_EQ(sim.summary().contacts, 1u);
  EXPECT_GT(sim.state().x[1] - sim.state().x[0], 0.0019);  // pushed apart
  // The sparse grid finds what the dense one finds: a jittered lattice of 1,600 discs (pairs
  // across cell borders in every direction) alone (dense grid) and with one far disc
  // (sparse grid) has the same contacts, pair for pair.
  smear::sdem::ParticleState lattice;
  std::uint64_t seed = 7;
  auto jitter = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  };
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i)
      lattice.push_back(i * 0.0019 + 0.0002 * jitter(), j * 0.0019 + 0.0002 * jitter(),
                        0.001 + 0.0001 * jitter(), 0, 0);
  smear::sdem::ParticleState scattered = lattice;
  scattered.push_back(500.0, -300.0, 0.001, 0, 0);
  smear::sdem::NeighbourList dense_list, sparse_list;
  dense_list.build(lattice.x, lattice.y, lattice.radius, 0.0001, 1);
  sparse_list.build(scattered.x, scattered.y, scattered.radius, 0.0001, 2);
  ASSERT_GT(dense_list.pairs(), 2000u);
  ASSERT_EQ(sparse_list.pairs(), dense_list.pairs());
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    ASSERT_EQ(sparse_list.row_start[i], dense_list.row_start[i]) << i;
  }
  EXPECT_TRUE(std::equal(dense_list.partner.begin(), dense_list.partner.end(), sparse_list.partner.begin()));
  smear::sdem::ParticleState bad = s;
  bad.vx[1] = std::nan("");
  EXPECT_THROW(smear::sdem::Simulation(bad, {smear::sdem::Material{}}, {}, opt), std::invalid_argument);
  EXPECT_THROW(sim.set_velocity(0, 0.0, std::nan("")), std::invalid_argument);
}

TEST(SdemOptions, ValidateNamesTheField) {
  SimulationOptions o;
  o.damping_coefficient = 1.5;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping_coefficient"), std::string::npos);
  }
  ParticleState s;
  s.push_back(0, 0, 0.001, 3, 0);
  EXPECT_THROW(Simulation(s, {elastic()}, {}, no_damping()), std::invalid_argument);
}

namespace {
/// A small box of discs settled under gravity (docs/design/SDEM.md §4.2), with regulation at φ = 5°.
Simulation settled_box(int threads, double max_time = 1.5) {
  const PackingOptions p = smear::test::small_box_packing(7);
  Material m = elastic(1e6);
  m.friction_angle_deg = 5;
  Material wall = m;
  wall.tangential_stiffness_ratio = 0;  // frictionless sides and base
  SimulationOptions o;
  o.threads = threads;
  Simulation sim(generate_packing(p), {m, wall}, box_walls(0.03, 0.1, 1), o);
  SettleOptions so;
  so.max_time_s = max_time;
  so.kinetic_ratio = 1e-7;
  settle(sim, so);
  return sim;
}
}  // namespace

TEST(SdemSettling, SettledBoxIsStaticAndTheBaseCarriesTheColumnWeight) {
  Simulation sim = settled_box(1);
  const auto& s = sim.state();
  double weight = 0, mgh = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double m = 2000 * kPi * s.radius[i] * s.radius[i];
    weight += m * 9.81;
    mgh += m * 9.81 * s.y[i];
  }
  EXPECT_LT(sim.kinetic_energy(), 1e-7 * mgh);
  // base wall (index 0): vertical force = weight of the column (side walls frictionless,
  // so they carry none of it); averaged over 1000 steps (φ = 5° material creeps slightly)
  double base = 0, side = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step(50);
    base += -sim.wall_force(0).fy / 20;
    side += std::fabs(sim.wall_force(1).fy) / 20;
  }
  EXPECT_NEAR(base / weight, 1.0, 0.02);
  EXPECT_LT(side, 1e-9 * weight);
  // and the mean particle stress σyy near the base is about ρ g h (1 − n)
  EXPECT_GT(sim.summary().contacts, s.size());
}

TEST(SdemSettling, ConsecutiveChecksDoNotStopARingingColumnAtATurningPoint) {
  // 8 discs of r = 9 mm in an 8 cm box: with one check the kinetic energy's first dip (a
  // turning point of the column's oscillation, t ≈ 0.16 s) read as static while the base
  // carried 0.68 of the weight (helper qa); three checks in a row wait for the real rest.
  // Too shallow for the interior porosity window, the porosity is the bulk value, not 0.
  auto run = [](int checks, double* base_over_weight) {
    smear::sdem::ParticleState s;
    for (int i = 0; i < 8; ++i) s.push_back(0.01 + 0.02 * (i % 4), 0.012 + 0.022 * (i / 4), 0.009, 0, 0);
    smear::sdem::SimulationOptions o;
    o.threads = 1;
    smear::sdem::Simulation sim(std::move(s), {smear::sdem::Material{}},
                                smear::sdem::box_walls(0.08, 0.1, 0, true), o);
    smear::sdem::SettleOptions so;
    so.consecutive_checks = checks;
    const auto r = smear::sdem::settle(sim, so);
    const double weight = 8 * 2650 * M_PI * 0.009 * 0.009 * 9.81;
    *base_over_weight = -sim.wall_force(0).fy / weight;
    return r;
  };
  double one = 0, three = 0;
  const auto r1 = run(1, &one);
  const auto r3 = run(3, &three);
  ASSERT_TRUE(r1.settled);
  ASSERT_TRUE(r3.settled);
  EXPECT_LT(one, 0.9);  // stopped while ringing
  EXPECT_NEAR(three, 1.0, 0.02);
  EXPECT_GT(r3.time_s, r1.time_s);
  // bulk porosity: 1 − 8 π r² / (width · surface height), between 0 and 1
  EXPECT_GT(r3.porosity, 0.1);
  EXPECT_LT(r3.porosity, 0.5);
}

TEST(SdemDeterminism, OneAndTwoThreadsGiveBitwiseIdenticalPositions) {
  Simulation a = settled_box(1, 0.05);
  Simulation b = settled_box(2, 0.05);
  ASSERT_EQ(a.state().size(), b.state().size());
  ASSERT_GT(a.step_count(), 100u);
  for (std::size_t i = 0; i < a.state().size(); ++i) {
    ASSERT_EQ(a.state().id[i], b.state().id[i]);
    ASSERT_EQ(a.state().x[i], b.state().x[i]) << i;
    ASSERT_EQ(a.state().y[i], b.state().y[i]) << i;
  }
}

TEST(SdemCheckpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
  Simulation a = settled_box(1, 0.02);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sdem_ckpt_test_" + std::to_string(::getpid()))).string();
  a.save_checkpoint(path);
  a.add_particle(0.015, 0.05, 0.0008, 0, 3);  // sedimentation-like change after the save
  a.step(300);
  Simulation b = load_checkpoint(path);
  b.add_particle(0.015, 0.05, 0.0008, 0, 3);
  b.step(300);
  std::filesystem::remove(path);
  ASSERT_EQ(a.state().size(), b.state().size());
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(a.time(), b.time());
  for (std::size_t i = 0; i < a.state().size(); ++i) {
    ASSERT_EQ(a.state().x[i], b.state().x[i]) << i;
    ASSERT_EQ(a.state().vy[i], b.state().vy[i]) << i;
  }
  EXPECT_EQ(a.random_uniform(), b.random_uniform());
}

TEST(SdemCheckpoint, LoadedStateHasTheSavedStressesAndAnyThreadCountContinuesIt) {
  Simulation a = settled_box(1, 0.02);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sdem_ckpt_stress_" + std::to_string(::getpid()))).string();
  a.save_checkpoint(path);
  Simulation b = load_checkpoint(path);
  Simulation c = load_checkpoint(path);
  std::filesystem::remove(path);
  // the stresses a reader sees right after loading are those of the saved step, not zeros
  double p_sum = 0;
  for (std::size_t i = 0; i < a.state().size(); ++i) {
    ASSERT_EQ(a.state().sxx[i], b.state().sxx[i]) << i;
    ASSERT_EQ(a.state().sxy[i], b.state().sxy[i]) << i;
    p_sum += b.state().mean_stress_pa(i);
  }
  EXPECT_GT(p_sum, 0.0);  // a settled column is in compression
  b.set_threads(1);
  c.set_threads(2);
  b.step(200);
  c.step(200);
  for (std::size_t i = 0; i < b.state().size(); ++i) {
    ASSERT_EQ(b.state().x[i], c.state().x[i]) << i;
    ASSERT_EQ(b.state().syy[i], c.state().syy[i]) << i;
  }
  EXPECT_THROW(b.set_threads(-1), std::invalid_argument);
}

TEST(SdemCheckpoint, SavedBetweenAnAdditionAndTheNextStepItResumesBitIdentically) {
  // A sandbox run adds sediment and removes escaped discs between steps; the neighbour
  // list is rebuilt at the next step. A checkpoint saved in between must load (it was
  // refused as "inconsistent": the list still has the old particle count) and go on as
  // the uninterrupted run does.
  for (const bool remove : {false, true}) {
    Simulation a = settled_box(1, 0.02);
    a.add_particle(0.01, 0.03, 0.0012, 0, 0);
    a.add_particle(0.012, 0.034, 0.001, 0, 0);
    if (remove) {
      const auto& st = a.state();
      double y_max = 0;
      for (std::size_t i = 0; i < st.size(); ++i) y_max = std::max(y_max, st.y[i]);
      ASSERT_GT(a.remove_outside(-1, 1, -1, 0.9 * y_max), 0u);
    }
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("sdem_ckpt_stale_" + std::to_string(::getpid()))).string();
    a.save_checkpoint(path);
    Simulation b = load_checkpoint(path);
    std::filesystem::remove(path);
    ASSERT_EQ(a.state().size(), b.state().size());
    a.step(300);
    b.step(300);
    for (std::size_t i = 0; i < a.state().size(); ++i) {
      ASSERT_EQ(a.state().x[i], b.state().x[i]) << i << (remove ? " (after a removal)" : "");
      ASSERT_EQ(a.state().vy[i], b.state().vy[i]) << i;
    }
  }
}

TEST(SdemCheckpoint, CorruptFileIsRejectedWithItsName) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sdem_bad_ckpt_" + std::to_string(::getpid()))).string();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("SDEMCKPTgarbage-garbage-garbage", f);
    std::fclose(f);
  }
  try {
    load_checkpoint(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(SdemParticles, AddAndRemoveKeepIdsAndContacts) {
  Simulation sim = settled_box(1, 0.02);
  const std::size_t n0 = sim.state().size();
  const auto id = sim.add_particle(0.015, 0.08, 0.0007, 0, 9);
  sim.step(10);
  ASSERT_EQ(sim.state().size(), n0 + 1);
  const std::size_t i = sim.index_of(id);
  ASSERT_NE(i, SIZE_MAX);
  EXPECT_EQ(sim.state().tag[i], 9);
  EXPECT_LT(sim.state().vy[i], 0.0);  // falling
  const std::size_t removed = sim.remove_outside(0, 0.03, -1, 0.07);
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(sim.index_of(id), SIZE_MAX);
  sim.step(10);
  EXPECT_EQ(sim.state().size(), n0);
}

TEST(SdemPacking, AFewDiscsArePlacedInsideTheBoxAboveTheFloor) {
  // 1, 2 or 10 discs made a column thinner than one disc: centres landed below their radius
  // or under the floor (y = -34 m after settling; helper qa).
  for (std::size_t n : {1u, 2u, 10u}) {
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
      PackingOptions p;
      p.box_width_m = 0.04;
      p.target_count = n;
      p.radius_min_m = 0.001;
      p.radius_max_m = 0.002;
      p.distribution = SizeDistribution::uniform;
      p.seed = seed;
      const ParticleState s = generate_packing(p);
      ASSERT_EQ(s.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_GE(s.y[i], s.radius[i]) << n << " discs, seed " << seed;
        EXPECT_GE(s.x[i], s.radius[i]);
        EXPECT_LE(s.x[i], p.box_width_m - s.radius[i]);
      }
    }
  }
}

TEST(SdemPacking, SolidAreaOnGridSplitsDiscsOverTheCellsTheyOverlap) {
  ParticleState s;
  s.push_back(0.5, 0.5, 0.2, 0, 0);  // inside cell (0, 0) of a unit grid
  s.push_back(2.0, 1.0, 0.4, 0, 0);  // centred on the corner of cells (1..2, 0..1)
  s.push_back(5.0, 0.5, 0.3, 0, 0);  // outside the 3 × 2 grid: dropped
  const auto a = solid_area_on_grid(s, 0.0, 0.0, 1.0, 3, 2);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_NEAR(a[0], kPi * 0.04, 1e-12);
  const double quarter = kPi * 0.16 / 4;
  for (int k : {1, 2, 4, 5}) EXPECT_NEAR(a[std::size_t(k)], quarter, 0.02 * quarter) << k;
  EXPECT_EQ(a[3], 0.0);
  // a square lattice of touching discs: every cell of 2×2 discs has porosity 1 − π/4
  ParticleState lattice;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) lattice.push_back(0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.05, 0, 0);
  const auto b = solid_area_on_grid(lattice, 0.0, 0.0, 0.2, 10, 10);
  for (double v : b) EXPECT_NEAR(1.0 - v / 0.04, 1.0 - kPi / 4, 1e-9);
}

TEST(SdemCheckpoint, AFlagOrDampingModeOutsideItsValuesIsRefused) {
  // A bool or an enum loaded from any other byte pattern is undefined behaviour (UBSan on
  // an edited checkpoint: "load of value 255, which is not a valid value for type 'bool'").
  // The byte of each is found as the one byte two checkpoints differing only there differ in.
  namespace fs = std::filesystem;
  const std::string path = (fs::temp_directory_path() / ("sdem_flag_" + std::to_string(::getpid()))).string();
  auto saved = [&](const SimulationOptions& o) {
    ParticleState s;
    s.push_back(0.010, 0.0010, 0.0010, 0, 0);
    s.push_back(0.012, 0.0010, 0.0010, 0, 1);
    Simulation sim(s, MaterialTable{elastic()}, {Wall{0, 0, 0.03, 0, 0, 0, 0}}, o);
    sim.save_checkpoint(path);
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  auto refused_with = [&](std::string bytes, std::size_t at, unsigned char value) -> std::string {
    bytes[at] = static_cast<char>(value);
    const std::uint64_t sum = smear::test::fnv1a(std::string_view(bytes).substr(0, bytes.size() - 8));
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    try {
      (void)load_checkpoint(path);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "loaded";
  };
  SimulationOptions a;
  a.threads = 1;
  a.damping = DampingMode::none;
  struct Edit {
    SimulationOptions b;
    unsigned char value;
    const char* expect;
  };
  SimulationOptions regulation_off = a, rotations_on = a, damping_mean = a;
  regulation_off.regulation = !a.regulation;
  rotations_on.rotations = !a.rotations;
  damping_mean.damping = DampingMode::local_mean;
  for (const Edit& e : {Edit{regulation_off, 0xFF, "a flag is not 0 or 1"},
                        Edit{rotations_on, 0x02, "a flag is not 0 or 1"},
                        Edit{damping_mean, 0x7F, "unknown damping mode 127"}}) {
    const std::string x = saved(a), y = saved(e.b);
    ASSERT_EQ(x.size(), y.size());
    std::vector<std::size_t> differ;
    for (std::size_t i = 0; i + 8 < x.size(); ++i)
      if (x[i] != y[i]) differ.push_back(i);
    ASSERT_EQ(differ.size(), 1u) << e.expect;
    const std::string what = refused_with(x, differ[0], e.value);
    EXPECT_NE(what.find(e.expect), std::string::npos) << what;
  }
  fs::remove(path);
}

TEST(SdemCheckpoint, EveryEditedByteWithARecomputedChecksumIsRefusedOrRunsWithoutCrashing) {
  // The checksum catches accidents; a file edited and re-summed (or written by a broken
  // build) passed it and crashed the engine on an index out of range, or made it loop
  // (helper qa). Every byte of a small state, set to 0x00, 0xFF and 0x7F in turn with the
  // FNV-1a checksum recomputed: load_checkpoint refuses it, or the state steps.
  namespace fs = std::filesystem;
  ParticleState s;
  s.push_back(0.010, 0.0010, 0.0010, 0, 0);
  s.push_back(0.012, 0.0010, 0.0010, 0, 1);
  s.push_back(0.011, 0.0027, 0.0010, 0, 2);
  MaterialTable materials{elastic()};
  SimulationOptions o;
  o.threads = 1;
  Simulation sim(s, materials, {Wall{0, 0, 0.03, 0, 0, 0, 0}}, o);
  sim.step(200);
  const std::string path = (fs::temp_directory_path() / ("sdem_edit_" + std::to_string(::getpid()))).string();
  sim.save_checkpoint(path);
  std::string good;
  {
    std::ifstream f(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(good.size(), 100u);
  std::size_t refused = 0, loaded = 0;
  for (std::size_t p = 0; p + 8 < good.size(); ++p) {
    for (unsigned char v : {0x00, 0xFF, 0x7F}) {
      if (static_cast<unsigned char>(good[p]) == v) continue;
      std::string bad = good;
      bad[p] = static_cast<char>(v);
      const std::uint64_t sum = smear::test::fnv1a(std::string_view(bad).substr(0, bad.size() - 8));
      std::memcpy(bad.data() + bad.size() - 8, &sum, 8);
      {
        std::ofstream f(path, std::ios::binary | std::ios::trunc);
        f.write(bad.data(), static_cast<std::streamsize>(bad.size()));
      }
      try {
        Simulation b = load_checkpoint(path);
        ++loaded;
        b.step(3);
      } catch (const std::exception&) {
        ++refused;
      }
    }
  }
  fs::remove(path);
  EXPECT_GT(refused, 0u);
  EXPECT_GT(loaded, 0u);  // e.g. a velocity's low byte: a valid, slightly different state
}
