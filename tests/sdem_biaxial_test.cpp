// Low-resolution biaxial tests (SDEM.md §4.3): the regulation makes the assembly show the
// assigned friction angle; without it the same specimen is far stronger. Plus the
// envelope fit and band-orientation primitives on hand-made data, and CLI error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "smear/sdem/biaxial.hpp"

using namespace smear::sdem;

namespace {
BiaxialOptions small(double phi) {
  BiaxialOptions o;
  o.friction_angle_deg = phi;
  o.particles = 400;
  o.final_axial_strain = 0.06;
  o.threads = 1;
  return o;
}
}  // namespace

TEST(SdemBiaxial, RegulatedAssemblyShowsTheAssignedAngleAndUnregulatedDoesNot) {
  const BiaxialResult on = run_biaxial(small(25));
  EXPECT_NEAR(on.friction_angle_peak_deg, 25.0, 4.0) << on.summary;
  BiaxialOptions off_opt = small(25);
  off_opt.engine.regulation = false;
  const BiaxialResult off = run_biaxial(off_opt);
  EXPECT_GT(off.friction_angle_peak_deg, 45.0) << off.summary;
  ASSERT_GT(on.curve.size(), 10u);
  EXPECT_NEAR(on.curve.back().axial_strain, 0.06, 0.005);
}

TEST(SdemBiaxial, EnvelopeFitRecoversPhiAndCohesion) {
  const double phi = 30 * M_PI / 180, c = 2000;
  std::vector<double> p{5e3, 10e3, 20e3}, q;
  for (double pp : p) q.push_back(pp * std::sin(phi) + c * std::cos(phi));
  const EnvelopeFit f = fit_mohr_coulomb_envelope(p, q);
  EXPECT_NEAR(f.friction_angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.cohesion_pa, 2000.0, 1e-6);
  EXPECT_THROW(fit_mohr_coulomb_envelope({1.0}, {1.0}), std::invalid_argument);
}

TEST(SdemBiaxial, BandOrientationFindsAStraightBand) {
  // random points, shear strain high within 1 unit of the line y = tan(60°) x
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<double> x, y, g;
  const double t = std::tan(60 * M_PI / 180);
  for (int i = 0; i < 4000; ++i) {
    x.push_back(u(rng));
    y.push_back(u(rng));
    const double dist = std::fabs(y.back() - t * x.back()) / std::sqrt(1 + t * t);
    g.push_back(dist < 1.0 ? 1.0 : 0.05 * std::fabs(u(rng)) / 10);
  }
  const auto [dip, score] = shear_band_orientation(x, y, g, 2.0);
  EXPECT_NEAR(dip, 60.0, 1.0);
  EXPECT_GT(score, 0.8);
}

TEST(SdemBiaxialCli, BadInputExitsWithCode2) {
  const std::string exe = SMEAR_EXE;
  EXPECT_EQ(std::system((exe + " sdem biaxial --phi 95 --out /tmp/x.json 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_EQ(std::system((exe + " sdem biaxial --phi 20 --out /nonexistent-dir/x.json 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_EQ(std::system((exe + " sdem settle /nonexistent.json --out /tmp/xx 2>/dev/null").c_str()) >> 8, 2);
}

TEST(SdemSettleCli, WritesStateVtpAndSummary) {
  const std::string exe = SMEAR_EXE;
  const std::string dir = std::string(SMEAR_BINARY_DIR) + "/sdem_settle_cli_test";
  const std::string cfg = dir + ".json";
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs(R"({"box": {"width_m": 0.03, "height_m": 0.01},
      "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001, "size_distribution": "uniform", "seed": 2},
      "material": {"friction_angle_deg": 5, "normal_stiffness_pa": 1e6},
      "settling": {"max_time_s": 0.5}, "engine": {"threads": 1}})", f);
    std::fclose(f);
  }
  ASSERT_EQ(std::system((exe + " sdem settle " + cfg + " --out " + dir + " 2>/dev/null").c_str()), 0);
  for (const char* name : {"/state.ckpt", "/state.vtp", "/walls.vtp", "/settle.json"}) {
    std::FILE* f = std::fopen((dir + name).c_str(), "r");
    EXPECT_NE(f, nullptr) << name;
    if (f) std::fclose(f);
  }
  // unknown key -> exit code 2
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs(R"({"box": {"width_m": 0.03, "height_m": 0.01, "depth_m": 1},
      "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001}})", f);
    std::fclose(f);
  }
  EXPECT_EQ(std::system((exe + " sdem settle " + cfg + " --out " + dir + " 2>/dev/null").c_str()) >> 8, 2);
}
