// Notes `smear sdem biaxial` prints before a run whose settings change what its numbers mean.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "smear/sdem/simulation.hpp"

#include "support/cli_fixture.hpp"
#include "support/sdem_config.hpp"

namespace {
using smear::test::CliResult;
class SdemBiaxialNotes : public smear::test::CliTest {};

TEST_F(SdemBiaxialNotes, NoRegulationSaysTheAssignedAnglesAreNotApplied) {
  // helper qa: --no-regulation printed "phi 30.0" and an expected band angle as if the
  // assigned φ applied; the contacts alone set the strength then (φm ≈ 78° for 25°)
  const std::string args = " --phi 30 --particles 100 --strain 0.02 --threads 1 --out ";
  const CliResult off = run("sdem biaxial --no-regulation" + args + path("off.json"));
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(off.err.find("--no-regulation: the assigned --phi and --cohesion are not applied"),
            std::string::npos)
      << off.err;
  EXPECT_NE(off.err.find("no friction limit"), std::string::npos) << off.err;
  const CliResult mu = run("sdem biaxial --no-regulation --contact-friction 0.5" + args + path("mu.json"));
  ASSERT_EQ(mu.code, 0) << mu.err;
  EXPECT_NE(mu.err.find("Coulomb friction --contact-friction 0.5"), std::string::npos) << mu.err;
  const CliResult on = run("sdem biaxial" + args + path("on.json"));
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_EQ(on.err.find("--no-regulation"), std::string::npos) << on.err;
  // one sigma3: a field that did not localise gets the top-level "not a band angle" note too
  // (new-user review: docs/sdem.md promised it, R.json had none with a single run)
  const auto j = nlohmann::json::parse(smear::test::slurp(path("on.json")));
  const bool localised = j["shear_band_localised"].get<bool>();
  bool noted = false;
  for (const auto& note : j["notes"])
    noted = noted || note.get<std::string>().find("did not localise") != std::string::npos;
  EXPECT_EQ(noted, !localised) << j["notes"];
}

TEST_F(SdemBiaxialNotes, AnEnvelopeOfNearlyEqualOrTwoConfiningStressesIsFlagged) {
  // helper qa: sigma3 10,000 and 10,001 Pa fitted c = 2106 Pa (assigned 0) with "r2 1.0000"
  const std::string args = " --phi 25 --particles 100 --strain 0.02 --threads 1 --out ";
  const CliResult near = run("sdem biaxial --confining 10000 --confining 10001" + args + path("near.json"));
  ASSERT_EQ(near.code, 0) << near.err;
  EXPECT_NE(near.err.find("span a factor of 1.0001 only"), std::string::npos) << near.err;
  EXPECT_NE(near.err.find("(two points)"), std::string::npos) << near.err;
  const auto j = nlohmann::json::parse(smear::test::slurp(path("near.json")));
  EXPECT_TRUE(j["envelope"]["r2"].is_null());
  ASSERT_EQ(j["warnings"].size(), 2u) << j["warnings"];
  EXPECT_NE(j["notes"][0].get<std::string>().find("none of which localised"), std::string::npos);
  EXPECT_NE(j["notes"][1].get<std::string>().find("those of the first run (sigma3 10000 Pa)"),
            std::string::npos);
  // a factor of 2 apart, three of them: no warning, r2 reported
  const CliResult wide =
      run("sdem biaxial --confining 5000 --confining 10000 --confining 20000" + args + path("wide.json"));
  ASSERT_EQ(wide.code, 0) << wide.err;
  EXPECT_EQ(wide.err.find("envelope: "), std::string::npos) << wide.err;
  const auto w = nlohmann::json::parse(smear::test::slurp(path("wide.json")));
  EXPECT_TRUE(w["envelope"]["r2"].is_number());
  for (const auto& warning : w["warnings"])
    EXPECT_EQ(warning.get<std::string>().find("envelope"), std::string::npos) << warning;
}

TEST_F(SdemBiaxialNotes, ASettleOfAbsurdlyManyStepsIsRefusedUpFront) {
  // radii of 1e-8 m in a 2e-7 m box: every value in range, but a time step of ~1e-11 s makes
  // 2 s of settling 1e11 steps (helper qa: it ran until killed, "4.4e+12 s left")
  const std::string cfg = write("tiny.json", R"({"box": {"width_m": 2e-7, "height_m": 1e-7},
      "particles": {"radius_min_m": 1e-8, "radius_max_m": 1e-8, "size_distribution": "uniform", "seed": 1},
      "material": {"friction_angle_deg": 30, "normal_stiffness_pa": 1e7}, "settling": {"max_time_s": 2}})");
  const CliResult r = run("sdem settle '" + cfg + "' --out '" + path("tiny") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("steps, more than 1e10"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("tiny/state.ckpt")));
  // the directories the refused run made are gone (an empty one was left); one that was
  // there before stays
  EXPECT_FALSE(std::filesystem::exists(path("tiny")));
  const CliResult nested = run("sdem settle '" + cfg + "' --out '" + path("a/b/c") + "'");
  EXPECT_EQ(nested.code, 2) << nested.err;
  EXPECT_FALSE(std::filesystem::exists(path("a")));
  std::filesystem::create_directory(path("mine"));
  EXPECT_EQ(run("sdem settle '" + cfg + "' --out '" + path("mine") + "'").code, 2);
  EXPECT_TRUE(std::filesystem::is_directory(path("mine")));
  // a dangling link given as --out is the user's: it stays (it was taken as made, and removed)
  std::filesystem::create_symlink(path("nowhere"), path("dangling"));
  EXPECT_EQ(run("sdem settle '" + cfg + "' --out '" + path("dangling") + "'").code, 2);
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(path("dangling"))));
  // "x/../y": both made, both removed (normalising the path hid x)
  EXPECT_EQ(run("sdem settle '" + cfg + "' --out '" + path("x") + "/../y'").code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("x")));
  EXPECT_FALSE(std::filesystem::exists(path("y")));
  // what existed is never removed, whatever the path's detours: a file named through
  // "new/../", the config itself, an empty directory (review: all three were deleted)
  { std::ofstream(path("important.txt")) << "x"; }
  std::filesystem::create_directories(path("deep/empty"));
  for (const std::string& out : {path("n") + "/../important.txt", path("n") + "/../tiny.json",
                                path("n1") + "/n2/../../deep/empty"}) {
    EXPECT_EQ(run("sdem settle '" + cfg + "' --out '" + out + "'").code, 2) << out;
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(path("important.txt")));
  EXPECT_TRUE(std::filesystem::is_regular_file(path("tiny.json")));
  EXPECT_TRUE(std::filesystem::is_directory(path("deep/empty")));
  EXPECT_FALSE(std::filesystem::exists(path("n")));
  EXPECT_FALSE(std::filesystem::exists(path("n1")));
}

TEST_F(SdemBiaxialNotes, SettleTakesThreadsAndGivesTheSameStateOnEach) {
  // helper qa: settle ran on every core by default (272 s against 6 s for 948 discs on a
  // shared machine) and had no --threads
  const std::string cfg = write("settle.json", R"({"box": {"width_m": 0.03, "height_m": 0.01},
      "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001, "size_distribution": "uniform", "seed": 2},
      "material": {"friction_angle_deg": 5, "normal_stiffness_pa": 1e6}, "settling": {"max_time_s": 0.05}})");
  for (const char* t : {"1", "2"}) {
    const CliResult r = run("sdem settle '" + cfg + "' --threads " + t + " --out '" + path(std::string("t") + t) + "'");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(smear::test::slurp(path("t1/state.vtp")), smear::test::slurp(path("t2/state.vtp")));
  EXPECT_EQ(run("sdem settle '" + cfg + "' --threads 300 --out '" + path("t3") + "'").code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("t3")));
  // a settle saves its state as it goes (here every 0.01 s of wall time), so that a stopped
  // one can go on with --from; the finished directory is the same as without
  const CliResult saving = run("sdem settle '" + cfg + "' --threads 1 --checkpoint-every 0.01 --out '" +
                               path("t4") + "'");
  ASSERT_EQ(saving.code, 0) << saving.err;
  EXPECT_NE(saving.err.find("if stopped, go on with: smear sdem settle"), std::string::npos) << saving.err;
  EXPECT_EQ(smear::test::slurp(path("t4/state.vtp")), smear::test::slurp(path("t1/state.vtp")));
  EXPECT_TRUE(std::filesystem::exists(path("t4/settle.json")));
  EXPECT_EQ(smear::sdem::default_threads(19999), 1);
  EXPECT_EQ(smear::sdem::default_threads(20000), 0);
}
}  // namespace

namespace {
// R.json without what says how it was run: wall-clock times, and whether tests were resumed.
nlohmann::json without_run_details(nlohmann::json j) {
  j.erase("wall_time_s");
  for (auto& r : j["runs"]) r.erase("wall_time_s");
  if (j["resumed_tests"].get<std::size_t>() > 0) j["notes"].erase(j["notes"].size() - 1);
  j.erase("resumed_tests");
  return j;
}
}  // namespace

TEST_F(SdemBiaxialNotes, AStoppedRunOfSeveralConfiningStressesGoesOnWithResume) {
  // helper qa: a stopped multi-sigma3 run lost every finished test. Each is now kept in
  // R.json.partial/ and --resume takes it from there: the same R.json as an unbroken run.
  const std::string opts = " --phi 25 --particles 100 --strain 0.02 --threads 1 --out ";
  const std::string sigmas = " --confining 5000 --confining 10000 --confining 20000";
  const CliResult whole = run("sdem biaxial" + sigmas + opts + path("whole.json"));
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_FALSE(std::filesystem::exists(path("whole.json.partial")));
  // stop a second run as soon as its first test is kept
  const std::string dir = path("cut.json.partial");
  const std::string cmd = "'" + std::string(SMEAR_EXE) + "' sdem biaxial" + sigmas + opts + "'" + path("cut.json") +
                          "' 2>/dev/null & pid=$!; i=0; while [ -z \"$(ls '" + dir +
                          "'/test-*.json 2>/dev/null)\" ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i+1)); done; "
                          "kill -TERM $pid; wait $pid";
  std::system(cmd.c_str());
  if (std::filesystem::exists(path("cut.json"))) GTEST_SKIP() << "the run finished before it was stopped";
  ASSERT_TRUE(std::filesystem::exists(dir + "/.smear-biaxial-tests"));
  // resumed with the sigma3 in another order: each finds its own kept test
  const CliResult resumed =
      run("sdem biaxial --resume --confining 20000 --confining 5000 --confining 10000" + opts + path("cut.json"));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("(kept) phi 25.0 c 0 s3 5000"), std::string::npos) << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(dir));
  auto reordered = nlohmann::json::parse(smear::test::slurp(path("cut.json")));
  EXPECT_GE(reordered["resumed_tests"].get<int>(), 1);
  // the same tests, listed in another order
  const CliResult again = run("sdem biaxial --confining 20000 --confining 5000 --confining 10000" + opts +
                              path("again.json"));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(without_run_details(reordered),
            without_run_details(nlohmann::json::parse(smear::test::slurp(path("again.json")))));

  // a directory of that name that smear did not make is left alone, even its test-*.json,
  // and nothing is kept
  std::filesystem::create_directories(path("mine.json.partial"));
  write("mine.json.partial/test-1.json", "precious");
  const CliResult mine = run("sdem biaxial" + sigmas + opts + path("mine.json"));
  ASSERT_EQ(mine.code, 0) << mine.err;
  EXPECT_NE(mine.err.find("was not made by smear"), std::string::npos) << mine.err;
  EXPECT_EQ(smear::test::slurp(path("mine.json.partial/test-1.json")), "precious");
  // smear's own directory with a temporary a killed write left: cleared all the same
  std::filesystem::create_directories(path("k.json.partial"));
  write("k.json.partial/.smear-biaxial-tests", "marker");
  write("k.json.partial/.test-0123456789abcdef.json.tmp-99999", "cut short");
  const CliResult k = run("sdem biaxial --resume" + sigmas + opts + path("k.json"));
  ASSERT_EQ(k.code, 0) << k.err;
  EXPECT_FALSE(std::filesystem::exists(path("k.json.partial")));
  // a single test keeps nothing and says nothing of keeping
  const CliResult one = run("sdem biaxial --confining 5000" + opts + path("one.json"));
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(one.err.find("is kept in"), std::string::npos) << one.err;
  EXPECT_FALSE(std::filesystem::exists(path("one.json.partial")));
}

TEST(BiaxialRunState, EveryFieldComesBackAsItWas) {
  // review: the resume test compares R.json, which leaves out the band field and the
  // lateral profile that --band-figure draws; here every field differs and must return.
  smear::sdem::BiaxialResult r;
  double v = 1.0;
  auto next = [&v] { return v += 0.125; };
  r.confining_pa = next();
  r.curve = {{next(), next(), next(), next()}, {next(), -0.0, HUGE_VAL, next()}};
  using R = smear::sdem::BiaxialResult;
  const std::vector<double R::*> numbers = {
      &R::peak_stress_ratio, &R::peak_axial_strain, &R::friction_angle_peak_deg,
      &R::friction_angle_residual_deg, &R::peak_p_pa, &R::peak_q_pa, &R::shear_band_angle_deg,
      &R::shear_band_theta_deg, &R::shear_band_offset_m, &R::shear_band_score,
      &R::shear_band_null_score_max, &R::shear_band_p_value, &R::shear_band_correlation_angle_deg,
      &R::band_from_strain, &R::band_to_strain, &R::porosity_initial, &R::dt_s,
      &R::strain_rate_per_s, &R::wall_time_s, &R::max_overlap_ratio};
  for (auto f : numbers) r.*f = next();
  r.shear_band_null_score = std::numeric_limits<double>::quiet_NaN();
  r.dilatancy_angle_deg = -HUGE_VAL;
  const std::vector<std::vector<double> R::*> series = {
      &R::shear_band_correlation, &R::band_x, &R::band_y, &R::band_shear_strain,
      &R::lateral_profile_y, &R::lateral_profile_left_x, &R::lateral_profile_right_x};
  for (auto f : series) r.*f = {next(), next(), 5e-324};
  r.shear_band_localised = true;
  r.consolidated = false;
  r.lateral_segments = 7;
  r.particles = 1234;
  r.steps = (1ull << 60) + 3;
  r.consolidation_steps = 99;
  r.warnings = {"w \"1\"\n", "w2"};
  r.notes = {"n"};
  r.summary = "phi 25 \u00b0";
  const auto text = smear::cli::biaxial_run_state(r).dump();
  const auto b = smear::cli::biaxial_run_from_state(nlohmann::json::parse(text));
  // the same state again, bit for bit (NaN, -0 and ±inf included)
  EXPECT_EQ(smear::cli::biaxial_run_state(b).dump(), text);
  // an altered kept test is refused (so it runs again), not read as +inf (helper qa)
  for (const char* bad : {R"("x")", "true", "[1]"}) {
    auto altered = nlohmann::json::parse(text);
    altered["friction_angle_peak_deg"] = nlohmann::json::parse(bad);
    EXPECT_THROW(smear::cli::biaxial_run_from_state(altered), std::exception) << bad;
  }
  EXPECT_TRUE(std::isnan(b.shear_band_null_score));
  EXPECT_EQ(b.dilatancy_angle_deg, -HUGE_VAL);
  EXPECT_EQ(b.curve[1].sigma1_pa, HUGE_VAL);
  EXPECT_TRUE(std::signbit(b.curve[1].volumetric_strain));
  // every field set above, one by one (a field the state left out would come back as 0)
  EXPECT_EQ(b.confining_pa, r.confining_pa);
  for (std::size_t k = 0; k < numbers.size(); ++k) EXPECT_EQ(b.*numbers[k], r.*numbers[k]) << k;
  for (std::size_t k = 0; k < series.size(); ++k) EXPECT_EQ(b.*series[k], r.*series[k]) << k;
  EXPECT_EQ(b.curve.size(), 2u);
  EXPECT_EQ(b.curve[0].axial_strain, r.curve[0].axial_strain);
  EXPECT_EQ(b.curve[1].sigma3_pa, r.curve[1].sigma3_pa);
  EXPECT_TRUE(b.shear_band_localised);
  EXPECT_EQ(b.lateral_segments, 7u);
  EXPECT_EQ(b.particles, 1234u);
  EXPECT_EQ(b.consolidation_steps, 99u);
  EXPECT_EQ(b.notes, r.notes);
  EXPECT_EQ(b.steps, r.steps);
  EXPECT_EQ(b.summary, r.summary);
  EXPECT_EQ(b.warnings, r.warnings);
  EXPECT_EQ(b.shear_band_offset_m, r.shear_band_offset_m);
  EXPECT_FALSE(b.consolidated);
}
