// Notes `smear sdem biaxial` prints before a run whose settings change what its numbers mean.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "smear/sdem/simulation.hpp"

#include "support/cli_fixture.hpp"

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
// R.json without the fields that hold wall-clock times.
nlohmann::json without_wall_times(nlohmann::json j) {
  j.erase("wall_time_s");
  for (auto& r : j["runs"]) r.erase("wall_time_s");
  return j;
}
}  // namespace

TEST_F(SdemBiaxialNotes, AStoppedRunOfSeveralConfiningStressesGoesOnWithResume) {
  // helper qa: a stopped multi-sigma3 run lost every finished test. Each is now kept in
  // R.json.partial/ and --resume takes it from there: the same R.json as an unbroken run.
  const std::string args = " --phi 25 --particles 100 --strain 0.02 --threads 1 --confining 5000"
                           " --confining 10000 --confining 20000 --out ";
  const CliResult whole = run("sdem biaxial" + args + path("whole.json"));
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_FALSE(std::filesystem::exists(path("whole.json.partial")));
  // stop a second run as soon as its first test is kept
  const std::string cmd = "'" + std::string(SMEAR_EXE) + "' sdem biaxial" + args + "'" + path("cut.json") +
                          "' 2>/dev/null & pid=$!; i=0; while [ ! -f '" + path("cut.json.partial/test-1.json") +
                          "' ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i+1)); done; kill -TERM $pid; wait $pid";
  std::system(cmd.c_str());
  if (std::filesystem::exists(path("cut.json"))) GTEST_SKIP() << "the run finished before it was stopped";
  ASSERT_TRUE(std::filesystem::exists(path("cut.json.partial/test-1.json")));
  const CliResult resumed = run("sdem biaxial --resume" + args + path("cut.json"));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("taken from"), std::string::npos) << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(path("cut.json.partial")));
  EXPECT_EQ(without_wall_times(nlohmann::json::parse(smear::test::slurp(path("cut.json")))),
            without_wall_times(nlohmann::json::parse(smear::test::slurp(path("whole.json")))));
}
