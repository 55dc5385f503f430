// Low-resolution biaxial tests (docs/design/SDEM.md §4.3): the regulation makes the assembly show the
// assigned friction angle; without it the same specimen is far stronger. Plus the
// envelope fit and band-orientation primitives on hand-made data, and CLI error paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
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

TEST(SdemBiaxial, FailureDeviatorByHand) {
  // q_f = (σ3 sin φ + c cos φ)/(1 − sin φ): φ 30°, σ3 10 kPa: 5000/0.5 = 10 kPa, ratio
  // q/(σ3 + q) = 0.5 = sin 30°; with c = 2 kPa: (5000 + 1732.0508)/0.5 = 13464.1016 Pa.
  EXPECT_NEAR(smear::sdem::failure_deviator_pa(1e4, 30, 0), 1e4, 1e-8);
  EXPECT_NEAR(smear::sdem::failure_deviator_pa(1e4, 30, 2000), 13464.1016, 1e-4);
  EXPECT_TRUE(std::isinf(smear::sdem::failure_deviator_pa(1e4, 90, 0)));
}

TEST(SdemBiaxial, DoubtfulTestsCarryWarnings) {
  // helper qa: --cohesion 1e9 never failed and read 79°, --inertial-number 0.1 let σ3 reach
  // 24× its target and read 64.8°; both were reported without a word.
  BiaxialOptions o = small(25);
  o.particles = 100;
  const BiaxialResult plain = run_biaxial(o);
  EXPECT_TRUE(plain.warnings.empty()) << plain.warnings.front();
  EXPECT_TRUE(plain.consolidated);
  BiaxialOptions strong = o;
  strong.cohesion_pa = 1e9;
  const BiaxialResult s = run_biaxial(strong);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("no peak"), std::string::npos) << s.warnings[0];
  BiaxialOptions fast = o;
  fast.inertial_number = 0.1;
  const BiaxialResult f = run_biaxial(fast);
  ASSERT_FALSE(f.warnings.empty());
  EXPECT_NE(f.warnings[0].find("did not hold sigma3"), std::string::npos) << f.warnings[0];
}

TEST(SdemBiaxial, ProgressReportsConsolidationThenCompression) {
  // Consolidation can be most of a run (75 % of the steps at 5,000 discs), so it reports
  // too: blocks counting up to the cap and the wall stresses reaching σ3, then the
  // compression's strain up to the final one.
  std::vector<BiaxialProgressReport> reports;
  const BiaxialResult r = run_biaxial(small(25), [&](const BiaxialProgressReport& p) { reports.push_back(p); });
  ASSERT_GT(reports.size(), 10u);
  using Phase = BiaxialProgressReport::Phase;
  std::size_t k = 0;
  for (; k < reports.size() && reports[k].phase == Phase::consolidation; ++k) {
    EXPECT_EQ(reports[k].consolidation_blocks, static_cast<int>(k) + 1);
    EXPECT_EQ(reports[k].consolidation_blocks_max, 4000);
  }
  ASSERT_GT(k, 5u);
  EXPECT_LT(static_cast<std::uint64_t>(reports[k - 1].consolidation_blocks) * 50, r.consolidation_steps);
  EXPECT_NEAR(reports[k - 1].lateral_stress_ratio, 1.0, 0.02);
  EXPECT_NEAR(reports[k - 1].axial_stress_ratio, 1.0, 0.02);
  double last = 0;
  std::size_t compression = 0;
  for (; k < reports.size(); ++k, ++compression) {
    ASSERT_EQ(reports[k].phase, Phase::compression) << "phases do not interleave";
    EXPECT_GT(reports[k].axial_strain, last);
    EXPECT_EQ(reports[k].final_axial_strain, 0.06);
    last = reports[k].axial_strain;
  }
  EXPECT_EQ(compression + 1, r.curve.size());  // one per record after the first
  EXPECT_GE(last, 0.06 - 0.005);
}

TEST(SdemBiaxial, FlexibleLateralBoundaryHoldsTheConfiningStress) {
  // The segmented lateral boundary: each segment on its own servo; σ3 (total lateral force
  // over the height) stays at the target once shearing (the rigid-wall servo of the first
  // version let it run to +85% in the first 1% of strain), and the stack follows the
  // specimen (segments at different x at the end: the boundary is flexible).
  BiaxialOptions o = small(25);
  const BiaxialResult r = run_biaxial(o);
  EXPECT_GE(r.lateral_segments, 5u);
  ASSERT_EQ(r.lateral_profile_y.size(), r.lateral_segments);
  for (const auto& c : r.curve) {
    if (c.axial_strain < 0.005) continue;
    EXPECT_NEAR(c.sigma3_pa, o.confining_pa, 0.25 * o.confining_pa) << "at strain " << c.axial_strain;
  }
  double lo = 1e9, hi = -1e9;
  for (double x : r.lateral_profile_right_x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GT(hi - lo, 1e-6) << "segments moved as one rigid wall";
  // the specimen widens (dilates) against σ3 while shortening
  const double w_end = r.lateral_profile_right_x[0] - r.lateral_profile_left_x[0];
  EXPECT_GT(w_end, 0.0);
  EXPECT_LT(r.curve.back().volumetric_strain, 0.0) << r.summary;
  EXPECT_NEAR(r.friction_angle_peak_deg, 25.0, 4.0) << r.summary;
}

TEST(SdemBiaxial, BadLateralSegmentLengthIsRejected) {
  BiaxialOptions o = small(25);
  o.lateral_segment_diameters = 1.0;  // a disc could touch more than three walls
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.lateral_segment_diameters = 0.0;  // rigid walls: allowed
  EXPECT_NO_THROW(o.validate());
}

TEST(SdemBiaxial, IncrementalShearStrainOfAHomogeneousFieldIsExact) {
  // u = (γ0/2)·(y, x) on a grid: pure shear with engineering shear strain γ0 everywhere;
  // u = (e, −e)·(x, y): γ = 2e. Worked out by hand from γ = √((Fxx − Fyy)² + (Fxy + Fyx)²).
  std::vector<double> xa, ya, xb, yb, xc, yc;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double x = i * 1e-3, y = j * 1e-3;
      xa.push_back(x);
      ya.push_back(y);
      xb.push_back(x + 0.5 * 0.02 * y);
      yb.push_back(y + 0.5 * 0.02 * x);
      xc.push_back(x + 0.01 * x);
      yc.push_back(y - 0.01 * y);
    }
  const auto g = incremental_shear_strain(xa, ya, xb, yb, 2.5e-3);
  const auto h = incremental_shear_strain(xa, ya, xc, yc, 2.5e-3);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g[i], 0.02, 1e-12);
    EXPECT_NEAR(h[i], 0.02, 1e-12);
  }
}

TEST(SdemBiaxial, DirectionCorrelationFindsTheBandDirection) {
  // shear strain high in stripes along 62.5° (period 6 units): the [60°, 65°) bin is the largest
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 40);
  std::vector<double> x, y, g;
  const double nx = -std::sin(62.5 * M_PI / 180), ny = std::cos(62.5 * M_PI / 180);
  for (int i = 0; i < 3000; ++i) {
    x.push_back(u(rng));
    y.push_back(u(rng));
    const double d = std::fmod(std::fabs(x.back() * nx + y.back() * ny), 6.0);
    g.push_back(d < 1.5 ? 1.0 : 0.0);
  }
  const auto c = shear_strain_direction_correlation(x, y, g, 1.0, 4.0, 36);
  const auto best = std::max_element(c.begin(), c.end()) - c.begin();
  EXPECT_EQ(best, 12);  // bin [60°, 65°)
  EXPECT_LT(c[30], c[12]);  // across the stripes (152.5°): weaker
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

TEST(SdemBiaxial, EnvelopeFitIsExactForCloseLargeConfiningStressesAndUndefinedForEqualOnes) {
  // p = 100 MPa + 1.2 / 3.5 / 9.9 kPa on the line of φ = 30°, c = 2 kPa: the normal
  // equations' n Σp² − (Σp)² cancels to a few digits here and read c = 2015 Pa (worked out
  // in double precision); the QR of [1 p] keeps c to a millipascal.
  const double phi = 30 * M_PI / 180, c = 2000;
  std::vector<double> p{1e8 + 1234.5, 1e8 + 3456.7, 1e8 + 9876.1}, q;
  for (double pp : p) q.push_back(pp * std::sin(phi) + c * std::cos(phi));
  const EnvelopeFit f = fit_mohr_coulomb_envelope(p, q);
  EXPECT_NEAR(f.friction_angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(f.cohesion_pa, 2000.0, 1e-3);
  EXPECT_NEAR(f.r2, 1.0, 1e-9);
  // every p equal: no line through the points, so no φ and no c
  const EnvelopeFit same = fit_mohr_coulomb_envelope({1e4, 1e4, 1e4}, {6e3, 7e3, 8e3});
  EXPECT_TRUE(std::isnan(same.friction_angle_deg));
  EXPECT_TRUE(std::isnan(same.cohesion_pa));
  EXPECT_TRUE(std::isnan(same.r2));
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

TEST(SdemBiaxial, BandScoreOfAFieldWithoutBandIsLowAndABandInATallBoxIsFound) {
  // 1:2 box like the specimen: uniform random shear strain has no band (score near 0,
  // whatever orientation the scan returns); a band at 50° (a short line across the
  // width, not the long diagonal) is found.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, 34), uy(0, 66), ug(0, 1);
  std::vector<double> x, y, g, gb;
  const double t = std::tan(50 * M_PI / 180);
  for (int i = 0; i < 1000; ++i) {
    x.push_back(ux(rng));
    y.push_back(uy(rng));
    g.push_back(ug(rng));
    const double dist = std::fabs((y.back() - 33) - t * (x.back() - 17)) / std::sqrt(1 + t * t);
    gb.push_back(dist < 2.0 ? 1.0 + ug(rng) : ug(rng));
  }
  const auto [dip0, score0] = shear_band_orientation(x, y, g, 4.5);
  EXPECT_LT(score0, 0.12) << "dip " << dip0;
  const auto [dip1, score1] = shear_band_orientation(x, y, gb, 4.5);
  EXPECT_NEAR(dip1, 50.0, 3.0);
  EXPECT_GT(score1, 0.3);
}

TEST(SdemBiaxialCli, BadInputExitsWithCode2) {
  const std::string exe = SMEAR_EXE;
  EXPECT_EQ(std::system((exe + " sdem biaxial --phi 95 --out /tmp/x.json 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_EQ(std::system((exe + " sdem biaxial --phi 20 --out /nonexistent-dir/x.json 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_EQ(std::system((exe + " sdem biaxial --phi 20 --lateral-segment-diameters 1 --out /tmp/x.json 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_EQ(std::system((exe + " sdem settle /nonexistent.json --out /tmp/xx 2>/dev/null").c_str()) >> 8, 2);
  // found by helper qa: NaN options meant the defaults, a negative seed wrapped, and bad
  // output paths failed (exit 1) only after the whole test
  const std::string dir = std::string(SMEAR_BINARY_DIR) + "/sdem_biaxial_cli_bad";
  std::filesystem::create_directories(dir);
  for (const std::string& args : std::vector<std::string>
       {"--strain nan --out " + dir + "/r.json", "--inertial-number nan --out " + dir + "/r.json",
        "--phi 1e400 --out " + dir + "/r.json", "--seed -1 --out " + dir + "/r.json",
        "--out " + dir, std::string("--out ''"), "--out " + dir + "/same.png --band-figure " + dir + "/same.png",
        // the classic contact laws of control runs: rolling resistance needs rotations
        "--rolling-resistance 0.1 --out " + dir + "/r.json", "--contact-friction -1 --out " + dir + "/r.json",
        "--contact-friction nan --out " + dir + "/r.json", "--damping 1 --out " + dir + "/r.json",
        "--band-start 0.2 --strain 0.1 --out " + dir + "/r.json", "--band-window -0.1 --out " + dir + "/r.json"}) {
    EXPECT_EQ(std::system((exe + " sdem biaxial --threads 1 " + args + " 2>/dev/null").c_str()) >> 8, 2) << args;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  // The messages name the flags and the strain they are measured against (they named the
  // library's band_start_strain and final_axial_strain; helper qa).
  const std::string err = dir + "-err.txt";
  for (const auto& [args, expect] : std::vector<std::pair<std::string, std::string>>{
           {"--band-start 0.2", "--band-start 0.2: must be below the final axial strain, --strain 0.12 (the default)"},
           {"--band-window 0.2 --strain 0.15", "--band-window 0.2: must be at most the final axial strain, --strain 0.15"},
           {"--lateral-segment-diameters 1", "--lateral-segment-diameters 1: must be 0 (one rigid wall per side) or in [2.5, 1e6]"},
           {"--confining 5000 --confining 5000", "--confining 5000 given 2 times: the envelope fit needs at least two different"}}) {
    EXPECT_EQ(std::system((exe + " sdem biaxial --threads 1 " + args + " --out " + dir + "/r.json 2>" + err).c_str()) >> 8, 2) << args;
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(expect), std::string::npos) << text;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  EXPECT_EQ(std::system((exe + " sdem plot-biaxial " + exe + " --out " + dir + "/no/p.png 2>/dev/null").c_str()) >> 8, 2);
  // an R.json with an absurd strain drew an empty figure (exit 0)
  const std::string rj = dir + "-absurd.json";
  {
    std::FILE* f = std::fopen(rj.c_str(), "w");
    std::fputs(R"({"friction_angle_assigned_deg": 25, "runs": [{"confining_pa": 1e4, "stress_strain": [
      {"axial_strain": 0, "volumetric_strain": 0, "sigma1_pa": 1e4, "sigma3_pa": 1e4},
      {"axial_strain": 1e308, "volumetric_strain": 0, "sigma1_pa": 2e4, "sigma3_pa": 1e4}]}]})", f);
    std::fclose(f);
  }
  EXPECT_EQ(std::system((exe + " sdem plot-biaxial " + rj + " --out " + dir + "-absurd.png 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "-absurd.png"));
  // another smear file (here a prediction) is named as not a biaxial result (it read
  // "friction_angle_assigned_deg: required key is missing"; new-user review)
  const std::string other = dir + "-prediction.json";
  {
    std::FILE* f = std::fopen(other.c_str(), "w");
    std::fputs(R"({"schema": "smear-prediction/1", "beds": []})", f);
    std::fclose(f);
  }
  EXPECT_EQ(std::system((exe + " sdem plot-biaxial " + other + " --out " + dir + "-other.png 2>" + err).c_str()) >> 8, 2);
  {
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"smear-prediction/1\" is not \"smear-biaxial/1\""), std::string::npos) << text;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "-other.png"));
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
  // another settle starts from the saved state: same discs, later time, its settle.json
  // names the state; a file that is not a checkpoint is refused before anything is made
  {
    const std::string dir2 = dir + "-from";
    std::filesystem::remove_all(dir2);
    ASSERT_EQ(std::system((exe + " sdem settle " + cfg + " --from " + dir + "/state.ckpt --out " +
                           dir2 + " 2>/dev/null").c_str()),
              0);
    const auto first = smear::sdem::Simulation::load_checkpoint(dir + "/state.ckpt");
    const auto next = smear::sdem::Simulation::load_checkpoint(dir2 + "/state.ckpt");
    EXPECT_EQ(next.state().size(), first.state().size());
    EXPECT_EQ(next.state().id, first.state().id);
    EXPECT_GT(next.time(), first.time());
    std::ifstream js(dir2 + "/settle.json");
    const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"from\": \"" + dir + "/state.ckpt\""), std::string::npos) << text;
    // With --from only the settling block is read: a config holding nothing else will do.
    const std::string only = dir + "-settling-only.json";
    {
      std::ofstream(only) << R"({"settling": {"max_time_s": 0.01}})";
    }
    const std::string dir4 = dir + "-from-settling-only";
    std::filesystem::remove_all(dir4);
    EXPECT_EQ(std::system((exe + " sdem settle " + only + " --from " + dir + "/state.ckpt --out " +
                           dir4 + " 2>/dev/null").c_str()),
              0);
    EXPECT_EQ(smear::sdem::Simulation::load_checkpoint(dir4 + "/state.ckpt").state().size(),
              first.state().size());
    // without --from the same file lacks its box
    EXPECT_EQ(std::system((exe + " sdem settle " + only + " --out " + dir4 + "-new 2>/dev/null").c_str()) >> 8, 2);
    const std::string dir3 = dir + "-badfrom";
    std::filesystem::remove_all(dir3);
    EXPECT_EQ(std::system((exe + " sdem settle " + cfg + " --from " + cfg + " --out " + dir3 +
                           " 2>/dev/null").c_str()) >> 8,
              2);
    EXPECT_FALSE(std::filesystem::exists(dir3));
  }
  // the config as one of the outputs is refused, not overwritten
  std::filesystem::copy_file(cfg, dir + "/settle.json", std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(std::system((exe + " sdem settle " + dir + "/settle.json --out " + dir + " 2>/dev/null").c_str()) >> 8, 2);
  // unknown key -> exit code 2
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs(R"({"box": {"width_m": 0.03, "height_m": 0.01, "depth_m": 1},
      "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001}})", f);
    std::fclose(f);
  }
  EXPECT_EQ(std::system((exe + " sdem settle " + cfg + " --out " + dir + " 2>/dev/null").c_str()) >> 8, 2);
  // a fill height that implies ~2.6e9 discs is refused up front (it ran out of memory)
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs(R"({"box": {"width_m": 100, "height_m": 100},
      "particles": {"radius_min_m": 0.001, "radius_max_m": 0.001, "size_distribution": "uniform"}})", f);
    std::fclose(f);
  }
  const std::string big = dir + "-big";
  EXPECT_EQ(std::system((exe + " sdem settle " + cfg + " --out " + big + " 2>/dev/null").c_str()) >> 8, 2);
  EXPECT_FALSE(std::filesystem::exists(big));
  // the classic contact laws: rolling resistance without rotations is named with its path
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs(R"({"box": {"width_m": 0.03, "height_m": 0.01},
      "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001, "size_distribution": "uniform"},
      "engine": {"contact_friction": 0.5, "rolling_resistance": 0.2}})", f);
    std::fclose(f);
  }
  const std::string log = dir + "-rolling.log";
  EXPECT_EQ(std::system((exe + " sdem settle " + cfg + " --out " + big + " 2>" + log).c_str()) >> 8, 2);
  std::ifstream in(log);
  const std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(msg.find("engine.rolling_resistance: needs \"rotations\": true"), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(big));
}

TEST(SdemBiaxial, DilatancyAngleByHand) {
  // A curve built in true strains, L = −ln(1 − ε): L1 = 0.01 k, Lv = 0.01 + s L1 from
  // L1 = 0.06 on (a different slope before, left out by from_strain), stored as the
  // engineering strains ε = 1 − exp(−L) the test records.
  // s = −0.875: sin ψ = 0.875/2.875 = 0.304348, ψ = 17.7189°. s = 0: 0°.
  // Compaction at s = 0.5: sin ψ = −0.5/1.5, ψ = −19.4712°. s ≥ 1 (1.5; 3, where −s/(2 − s)
  // would be +3 and read +90° unguarded): −90°.
  auto curve = [](double slope) {
    std::vector<smear::sdem::BiaxialPoint> c;
    for (int k = 0; k <= 12; ++k) {
      const double l1 = 0.01 * k;
      const double lv = k < 6 ? 0.3 * l1 : 0.01 + slope * l1;
      c.push_back({-std::expm1(-l1), -std::expm1(-lv), 2e4, 1e4});
    }
    return c;
  };
  using smear::sdem::dilatancy_angle_deg;
  const double from = -std::expm1(-0.06) - 1e-12;
  EXPECT_NEAR(dilatancy_angle_deg(curve(-0.875), from), 17.7189, 1e-4);
  EXPECT_NEAR(dilatancy_angle_deg(curve(0.0), from), 0.0, 1e-9);
  EXPECT_NEAR(dilatancy_angle_deg(curve(0.5), from), -19.4712, 1e-4);
  EXPECT_DOUBLE_EQ(dilatancy_angle_deg(curve(1.5), from), -90.0);
  EXPECT_DOUBLE_EQ(dilatancy_angle_deg(curve(3.0), from), -90.0);
  // The engineering strains themselves, fitted as if they were rates, would read ≈ 2° more.
  {
    auto c = curve(-0.875);
    double s = 0;
    for (int k = 6; k < 12; ++k)
      s += (c[k + 1].volumetric_strain - c[k].volumetric_strain) / (c[k + 1].axial_strain - c[k].axial_strain);
    s /= 6;
    EXPECT_GT(std::asin(-s / (2 - s)) * 180 / M_PI - 17.7189, 1.0);
  }
  // NaN: 2 records, 1 record, no spread in the axial strain, a NaN record.
  EXPECT_TRUE(std::isnan(dilatancy_angle_deg(curve(-0.875), -std::expm1(-0.11) - 1e-12)));
  EXPECT_TRUE(std::isnan(dilatancy_angle_deg(curve(-0.875), -std::expm1(-0.12) - 1e-12)));
  std::vector<smear::sdem::BiaxialPoint> flat(5, {0.1, -0.05, 2e4, 1e4});
  for (std::size_t k = 0; k < flat.size(); ++k) flat[k].volumetric_strain = -0.01 * k;
  EXPECT_TRUE(std::isnan(dilatancy_angle_deg(flat, 0.0)));
  auto with_nan = curve(-0.875);
  with_nan[9].volumetric_strain = std::nan("");
  EXPECT_TRUE(std::isnan(dilatancy_angle_deg(with_nan, from)));
  // The energy bound: ψ 17.7° against φ 4.1° breaks it, against 25° or 17.0° (within 1°)
  // not; the note names the regulation only when it is on.
  using smear::sdem::dilatancy_exceeds_friction_note;
  const std::string on = dilatancy_exceeds_friction_note(17.7, 4.1, true);
  EXPECT_NE(on.find("psi = 17.7 deg"), std::string::npos) << on;
  EXPECT_NE(on.find("the regulation"), std::string::npos) << on;
  const std::string off = dilatancy_exceeds_friction_note(17.7, 4.1, false);
  EXPECT_EQ(off.find("regulation"), std::string::npos) << off;
  EXPECT_NE(off.find("stored elastic energy"), std::string::npos) << off;
  EXPECT_TRUE(dilatancy_exceeds_friction_note(17.7, 25.0).empty());
  EXPECT_TRUE(dilatancy_exceeds_friction_note(17.7, 17.0).empty());
  EXPECT_TRUE(dilatancy_exceeds_friction_note(std::nan(""), 4.0).empty());
}

TEST(SdemBiaxial, DilatancyIsMeasuredOverTheResidualWindow) {
  // ψ comes from the last third of the strain, the window of the residual φ it is compared
  // with, and the run's note is the bound applied to those two.
  for (double phi : {5.0, 35.0}) {
    BiaxialOptions o = small(phi);
    o.particles = 100;
    const BiaxialResult r = run_biaxial(o);
    ASSERT_TRUE(std::isfinite(r.dilatancy_angle_deg));
    EXPECT_DOUBLE_EQ(r.dilatancy_angle_deg,
                     smear::sdem::dilatancy_angle_deg(r.curve, o.final_axial_strain * 2.0 / 3.0));
    EXPECT_EQ(r.notes.empty(),
              smear::sdem::dilatancy_exceeds_friction_note(r.dilatancy_angle_deg,
                                                            r.friction_angle_residual_deg, true)
                  .empty());
    EXPECT_NE(r.summary.find("dilatancy"), std::string::npos) << r.summary;
  }
}

TEST(SdemBiaxial, ANullModelTellsABandFromAShuffledField) {
  // 2,000 points in a 1:2 box (unit spacing ≈ 1), an affine compression (1 % axially, 1 %
  // laterally out) plus small random fluctuations. Without a band the measured score lies
  // among those of the same fluctuations shuffled; with a slip of 0.3 along a 60° line
  // through the middle (the upper-left block moves down-left along it) it stands far out
  // of them. A smooth, band-free pattern (two long-wave modes) is patchier than its
  // shuffled self but not localised.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0, 32), uy(0, 64), un(-0.01, 0.01);
  std::vector<double> xa, ya, xh, yh, xs, ys, xw, yw;
  const double t = std::tan(60 * M_PI / 180), c = 1 / std::sqrt(1 + t * t), sn = t * c;
  for (int i = 0; i < 2000; ++i) {
    const double x = ux(rng), y = uy(rng);
    xa.push_back(x);
    ya.push_back(y);
    const double ax = 0.01 * (x - 16) + un(rng), ay = -0.01 * (y - 32) + un(rng);
    xh.push_back(x + ax);
    yh.push_back(y + ay);
    const bool above = (y - 32) - t * (x - 16) > 0;  // left of / above the 60° line
    xs.push_back(x + ax - (above ? 0.3 * c : 0.0));
    ys.push_back(y + ay - (above ? 0.3 * sn : 0.0));
    xw.push_back(x + ax + 0.05 * std::sin(2 * M_PI * x / 16) * std::cos(2 * M_PI * y / 20));
    yw.push_back(y + ay + 0.05 * std::cos(2 * M_PI * x / 12) * std::sin(2 * M_PI * y / 24));
  }
  auto measure = [&](const std::vector<double>& xb, const std::vector<double>& yb) {
    const std::vector<double> g = incremental_shear_strain(xa, ya, xb, yb, 2.5);
    std::vector<double> gx, gy, gg;
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g[i] < 0 || xa[i] < 2 || xa[i] > 30 || ya[i] < 2 || ya[i] > 62) continue;
      gx.push_back(xb[i]);
      gy.push_back(yb[i]);
      gg.push_back(g[i]);
      keep.push_back(i);
    }
    const auto [dip, score] = shear_band_orientation(gx, gy, gg, 3.0);
    const std::vector<double> null = shear_band_null_scores(xa, ya, xb, yb, keep, 2.5, 3.0, 19, 42);
    return std::make_tuple(dip, score, null);
  };
  const auto [dip0, score0, null0] = measure(xh, yh);
  ASSERT_EQ(null0.size(), 19u);
  EXPECT_TRUE(std::is_sorted(null0.begin(), null0.end()));
  EXPECT_GT(null0.front(), 0.0);
  EXPECT_LT(score0, null0.back()) << "score " << score0 << " dip " << dip0;
  EXPECT_FALSE(shear_band_is_localised(score0, null0));
  const auto [dip1, score1, null1] = measure(xs, ys);
  EXPECT_NEAR(dip1, 60.0, 3.0);
  EXPECT_GT(score1, 0.3);
  EXPECT_GT(score1, 4 * null1.back()) << "score " << score1 << " null " << null1.back();
  EXPECT_TRUE(shear_band_is_localised(score1, null1));
  const auto [dip2, score2, null2] = measure(xw, yw);
  EXPECT_FALSE(shear_band_is_localised(score2, null2)) << "score " << score2 << " median " << null2[9];
  // the same seed draws the same shuffles
  EXPECT_EQ(std::get<2>(measure(xs, ys)), null1);
  // the verdict: above every draw and at least twice their median
  EXPECT_TRUE(shear_band_is_localised(0.3, {0.1, 0.12, 0.15}));
  EXPECT_FALSE(shear_band_is_localised(0.2, {0.1, 0.12, 0.15}));   // < 2 × median 0.12
  EXPECT_FALSE(shear_band_is_localised(0.3, {0.1, 0.12, 0.35}));   // not above the largest
  EXPECT_FALSE(shear_band_is_localised(0.3, {}));
  EXPECT_FALSE(shear_band_is_localised(0.0, {0.0, 0.0}));
  // nothing to scan, no draws, points on a line, mismatched input
  EXPECT_TRUE(shear_band_null_scores(xa, ya, xs, ys, {}, 2.5, 3.0, 19, 1).empty());
  EXPECT_TRUE(shear_band_null_scores(xa, ya, xs, ys, {0, 1, 2}, 2.5, 3.0, 0, 1).empty());
  const std::vector<double> line_x = {0, 1, 2, 3}, line_y = {0, 0, 0, 0};
  EXPECT_TRUE(shear_band_null_scores(line_x, line_y, line_x, line_y, {0, 1}, 2.5, 3.0, 5, 1).empty());
  EXPECT_THROW(shear_band_null_scores(xa, ya, xs, yh, {static_cast<std::size_t>(xa.size())}, 2.5, 3.0, 5, 1),
               std::invalid_argument);
  std::vector<double> short_y(ya.begin(), ya.end() - 1);
  EXPECT_THROW(shear_band_null_scores(xa, short_y, xs, ys, {0}, 2.5, 3.0, 5, 1), std::invalid_argument);
}

TEST(SdemBiaxial, BandStripIsFoundWhereItLiesAndWhichWayItLeans) {
  // A strip 2 wide along θ = 60° through (3, −2), and its mirror image along 120° through
  // (−3, −2): the scan returns the unfolded direction and the offset of the centre line
  // along the normal (−sin θ, cos θ), so the figure can draw the strip where it is.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10, 10), ug(0, 0.05);
  for (const double theta : {60.0, 120.0}) {
    const double th = theta * M_PI / 180, nx = -std::sin(th), ny = std::cos(th);
    const double px = theta < 90 ? 3.0 : -3.0, py = -2.0;
    const double offset = px * nx + py * ny;
    std::vector<double> x, y, g;
    for (int i = 0; i < 4000; ++i) {
      x.push_back(u(rng));
      y.push_back(u(rng));
      const double d = x.back() * nx + y.back() * ny - offset;
      g.push_back(std::fabs(d) < 1.0 ? 1.0 : ug(rng));
    }
    const BandStrip b = shear_band_strip(x, y, g, 2.0);
    EXPECT_NEAR(b.theta_deg, theta, 1.0);
    EXPECT_NEAR(b.offset, offset, 0.3);
    EXPECT_GT(b.score, 0.8);
    const auto [dip, score] = shear_band_orientation(x, y, g, 2.0);
    EXPECT_NEAR(dip, 60.0, 1.0);
    EXPECT_EQ(score, b.score);
  }
}

// R.json's headline numbers by hand: two runs, peak 20 / 30°, residual 18 / 22°, ψ 5 / 7°,
// bands 50° (localised) / 60° (not), 100 + 200 steps.
TEST(SdemBiaxial, SummaryOfRunsByHand) {
  using namespace smear::sdem;
  std::vector<BiaxialResult> runs(2);
  runs[0].friction_angle_peak_deg = 20;
  runs[1].friction_angle_peak_deg = 30;
  runs[0].friction_angle_residual_deg = 18;
  runs[1].friction_angle_residual_deg = 22;
  runs[0].dilatancy_angle_deg = 5;
  runs[1].dilatancy_angle_deg = 7;
  runs[0].shear_band_angle_deg = 50;
  runs[1].shear_band_angle_deg = 60;
  runs[0].shear_band_localised = true;
  runs[0].steps = 100;
  runs[1].steps = 200;
  BiaxialSummary s = summarise_biaxial_runs(runs, nullptr);
  EXPECT_DOUBLE_EQ(s.friction_angle_measured_deg, 25);
  EXPECT_DOUBLE_EQ(s.friction_angle_peak_mean_deg, 25);
  EXPECT_DOUBLE_EQ(s.friction_angle_residual_deg, 20);
  EXPECT_DOUBLE_EQ(s.dilatancy_angle_deg, 6);
  EXPECT_DOUBLE_EQ(s.shear_band_angle_deg, 50);  // the localised run only
  EXPECT_EQ(s.localised_runs, 1u);
  EXPECT_FALSE(s.all_localised);
  EXPECT_EQ(s.steps, 300u);
  const EnvelopeFit env{27.0, 1500.0, 0.99};
  s = summarise_biaxial_runs(runs, &env);
  EXPECT_DOUBLE_EQ(s.friction_angle_measured_deg, 27);  // the envelope's
  EXPECT_DOUBLE_EQ(s.friction_angle_peak_mean_deg, 25);
  runs[0].shear_band_localised = false;
  s = summarise_biaxial_runs(runs, nullptr);
  EXPECT_DOUBLE_EQ(s.shear_band_angle_deg, 55);  // none localised: all runs
  EXPECT_EQ(s.localised_runs, 0u);
  runs[0].shear_band_localised = runs[1].shear_band_localised = true;
  EXPECT_TRUE(summarise_biaxial_runs(runs, nullptr).all_localised);
  runs[1].dilatancy_angle_deg = std::nan("");
  EXPECT_TRUE(std::isnan(summarise_biaxial_runs(runs, nullptr).dilatancy_angle_deg));
  EXPECT_THROW(summarise_biaxial_runs({}, nullptr), std::invalid_argument);
}
