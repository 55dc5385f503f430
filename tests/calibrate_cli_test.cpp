// `smear calibrate plan|run|fit` through the real binary: CSV errors (exit 2 naming file,
// row and column), a table fit whose calibration.json `smear predict` accepts, planning from
// the paper preset, and `run` after a simulated crash doing only the missing cases (with a
// fake runner script in place of `smear sdem run`); outputs checked before any work, stop
// signals passed on to the running cases, degenerate fits without R² or interval, and the
// shipped default calibration reproduced from its tables.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "smear/calibrate/case.hpp"
#include "support/cli_fixture.hpp"

namespace fs = std::filesystem;
extern char** environ;

namespace {

using smear::test::CliResult;
using smear::test::slurp;

class CalibrateCli : public smear::test::CliTest {
 protected:
  /// Plans a 4-case sweep (φc 5, 15, 25° at Tc 0.1 m and Tc 0.05 m at 5°) into path("batch")
  /// and returns its manifest.
  nlohmann::json plan_four_case_batch() {
    const std::string sweep = write("sweep.json", R"({"name": "t", "preset": "paper",
        "phi_clay_deg": [5, 15, 25], "clay_thickness_m": [0.05, 0.1]})");
    EXPECT_EQ(run("calibrate plan '" + sweep + "' --out '" + path("batch") + "'").code, 0);
    return nlohmann::json::parse(slurp(path("batch") + "/manifest.json"));
  }

  static constexpr const char* kHeader =
      "phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,smear_thickness_mean_m\n";
};

/// Rows with T̄cs = k·V/Lf exactly.
std::string exact_rows(double k) {
  std::ostringstream os;
  os.precision(12);
  for (double phi : {5.0, 10.0, 15.0, 20.0, 25.0}) {
    for (double tc : {0.05, 0.1}) {
      smear::calibrate::SmearCase c{phi, 35.0, tc, (0.42 + tc) / std::sin(65 * std::numbers::pi / 180), 0, ""};
      os << phi << ",35," << tc << "," << c.fault_trace_length_m << ","
         << k * smear::calibrate::eq5_regressor_m(c) << "\n";
    }
  }
  return os.str();
}

}  // namespace

TEST_F(CalibrateCli, CsvErrorsNameFileRowAndColumn) {
  struct Bad {
    std::string text, expect;
  };
  const std::vector<Bad> bad = {
      {"phi_clay_deg,phi_sand_deg,clay_thickness_m,smear_thickness_mean_m\n5,35,0.1,0.01\n",
       "missing column(s) fault_trace_length_m"},
      {std::string(kHeader) + "5,35,0.1,0.5,0.01\n5,35,0.1,0.5,nan\n",
       "row 2 (line 3), column smear_thickness_mean_m: \"nan\" is not a finite number"},
      {std::string(kHeader) + "5,35,0.1,0.5,-0.01\n",
       "row 1 (line 2), column smear_thickness_mean_m: -0.01 is outside [0, 100000] m"},
      {std::string(kHeader) + "5,35,0.1,abc,0.01\n", "column fault_trace_length_m: \"abc\" is not a number"},
      // decimal only: std::stod took hexadecimal and called a subnormal "not a number"
      {std::string(kHeader) + "5,35,0x1p-4,0.5,0.01\n", "column clay_thickness_m: \"0x1p-4\" is not a number"},
      {std::string(kHeader) + "5,35,5e-324,0.5,0.01\n", "column clay_thickness_m: 5e-324 is outside [1e-06"},
      {std::string(kHeader) + "5,35,1e-400,0.5,0.01\n", "column clay_thickness_m: \"1e-400\" is out of the range of a double"},
      {std::string(kHeader) + "5,35,0.1,0,0.01\n", "column fault_trace_length_m: 0 is outside [1e-06, 1000000] m"},
      {std::string(kHeader) + "5,35,0.1,0.5\n", "row 1 (line 2): 4 fields, the header has 5"},
      {std::string(kHeader) + "5,35,,0.5,0.01\n", "column clay_thickness_m: empty"},
      // a line break inside a quoted field is named as such, not as a short row
      {std::string(kHeader) + "5,35,0.1,\"0.5\n\",0.01\n",
       "row 1 (line 2): a quoted field is not closed on this line"},
      {"phi_clay_deg,\"phi_sand_deg\n\",clay_thickness_m\n", "line 1: a quoted field is not closed"},
      {std::string(kHeader) + "95,35,0.1,0.5,0.01\n", "column phi_clay_deg: 95 is outside [0, 90)"},
      {std::string(kHeader), "no data rows"},
      {"", "empty file"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string csv = write("bad" + std::to_string(i) + ".csv", bad[i].text);
    const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "'");
    EXPECT_EQ(r.code, 2) << bad[i].text << r.err;
    EXPECT_NE(r.err.find(csv), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad[i].expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("cal.json")));
  }
  const auto r = run("calibrate fit --table '" + path("nope.csv") + "' --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.csv: cannot open file for reading"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, DegenerateTablesExitTwo) {
  auto r = run("calibrate fit --table '" + write("one.csv", std::string(kHeader) + "5,35,0.1,0.5,0.01\n") +
               "' --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("too_few_cases"), std::string::npos) << r.err;
  r = run("calibrate fit --table '" +
          write("zero.csv", std::string(kHeader) + "35,35,0.1,0.5,0.01\n40,35,0.1,0.5,0.0\n") +
          "' --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("V = 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("cal.json")));
  r = run("calibrate fit --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
}

TEST_F(CalibrateCli, BytesThatAreNotUtf8InAnIdOrANoteAreReplacedNotAnInternalError) {
  // fuzz review: a Latin-1 id (or --note) failed the JSON write after the whole fit with
  // "internal error ... invalid UTF-8 byte" (exit 1); now the bytes become U+FFFD
  std::string rows = exact_rows(1.3), csv_text = "id," + std::string(kHeader);
  std::istringstream in(rows);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    csv_text += (n++ == 0 ? std::string("caf\xe9\xff") : "c" + std::to_string(n)) + "," + line + "\n";
  const std::string csv = write("latin1.csv", csv_text);
  const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --note 'd\xe9j\xe0' --bootstrap 0");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_EQ(j["cases"][0]["id"], "caf\xef\xbf\xbd\xef\xbf\xbd");  // two U+FFFD
  EXPECT_EQ(j["provenance"]["user_notes"][0], "d\xef\xbf\xbdj\xef\xbf\xbd");
}

TEST_F(CalibrateCli, ARepeatedCaseIdIsWarnedAbout) {
  // a row pasted twice fitted as two cases without a word (fuzz review)
  std::string rows = exact_rows(1.3), text = "id," + std::string(kHeader);
  std::istringstream in(rows);
  int n = 0;
  std::string last;
  for (std::string line; std::getline(in, line);) text += (last = "c" + std::to_string(n++) + "," + line) + "\n";
  const auto clean = run("calibrate fit --table '" + write("clean.csv", text) + "' --out '" + path("a.json") +
                         "' --bootstrap 0");
  ASSERT_EQ(clean.code, 0) << clean.err;
  EXPECT_EQ(clean.err.find("appears more than once"), std::string::npos) << clean.err;
  const auto twice = run("calibrate fit --table '" + write("twice.csv", text + last + "\n") + "' --out '" +
                         path("b.json") + "' --bootstrap 0");
  ASSERT_EQ(twice.code, 0) << twice.err;
  EXPECT_NE(twice.err.find("warning: 1 case id appears more than once, first \"c9\" (2 times)"), std::string::npos)
      << twice.err;
}

TEST_F(CalibrateCli, TableFitWritesACalibrationThatPredictReads) {
  const std::string csv = write("cases.csv", std::string("# exact Eq. 5 data, k = 1.3\n") +
                                                 kHeader + exact_rows(1.3));
  const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --plot '" +
                     path("fig4.png") + "' --bootstrap 1000");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_EQ(j["schema"], "smear-calibration/1");
  EXPECT_NEAR(j["k"].get<double>(), 1.3, 1e-8);
  EXPECT_EQ(j["n_cases"], 10);
  EXPECT_EQ(j["cases"].size(), 10u);
  EXPECT_NEAR(j["r2"].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(j["cases"][0].contains("residual_m"));
  EXPECT_EQ(j["provenance"]["source"], "table");
  EXPECT_TRUE(j["provenance"].contains("date"));
  EXPECT_TRUE(j["provenance"].contains("smear_version"));
  EXPECT_GT(fs::file_size(path("fig4.png")), 1000u);

  // The contract with `smear predict` (docs/calibration.md, the calibration file): the file is accepted as is.
  const std::string ex = std::string(SMEAR_SOURCE_DIR) + "/data/examples/";
  const auto p = run("predict --strat '" + ex + "stratigraphy.json' --fault '" + ex +
                     "fault.json' --calibration '" + path("cal.json") + "'");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto pj = nlohmann::json::parse(p.out);
  EXPECT_EQ(pj["calibrated"], true);
  EXPECT_NEAR(pj["k"].get<double>(), 1.3, 1e-8);
}

TEST_F(CalibrateCli, PlanWritesCasesManifestAndSbatch) {
  const std::string sweep = write("sweep.json", R"({"name": "fig4", "preset": "paper"})");
  const std::string batch = path("batch");
  auto r = run("calibrate plan '" + sweep + "' --out '" + batch + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("upper sand"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  EXPECT_EQ(m["schema"], "smear-calibration-batch/1");
  EXPECT_EQ(m["preset"], "paper");
  ASSERT_EQ(m["cases"].size(), 10u);
  std::set<std::string> ids;
  for (const auto& c : m["cases"]) {
    const std::string id = c["id"];
    ids.insert(id);
    const auto doc = nlohmann::json::parse(slurp(batch + "/cases/" + id + ".json"));
    double sum = 0;
    for (const auto& l : doc["layers"]) sum += l["thickness_m"].get<double>();
    EXPECT_NEAR(sum, 0.3, 1e-12) << id;  // the box height is kept
    EXPECT_EQ(doc["layers"][1]["friction_angle_deg"].get<double>(), c["phi_clay_deg"].get<double>());
    EXPECT_EQ(doc["layers"][1]["thickness_m"].get<double>(), c["clay_thickness_m"].get<double>());
    EXPECT_EQ(doc["box"]["height_m"].get<double>(), 0.3);
  }
  EXPECT_EQ(ids.size(), 10u);
  const std::string sb = slurp(batch + "/submit.sbatch");
  EXPECT_NE(sb.find("#SBATCH --array=0-9"), std::string::npos) << sb;
  EXPECT_NE(sb.find("sdem run"), std::string::npos);
  EXPECT_NE(sb.find("SLURM_ARRAY_TASK_ID"), std::string::npos);

  r = run("calibrate plan '" + sweep + "' --out '" + batch + "'");  // never over a planned batch
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("already holds a planned batch"), std::string::npos) << r.err;
  // --out with a trailing separator: no "//" in the script's paths (new-user review)
  r = run("calibrate plan '" + sweep + "' --out '" + path("slash") + "/'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("slash") + "/submit.sbatch").find("//"), std::string::npos);

  const std::string bad = write("bad.json", R"({"preset": "paper", "clay_thickness_m": [0.1, 0.3]})");
  r = run("calibrate plan '" + bad + "' --out '" + path("b2") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("clay_thickness_m[1]: 0.3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("b2/manifest.json")));
  const std::string typo = write("typo.json", R"({"preset": "paper", "phi_clay": [5]})");
  r = run("calibrate plan '" + typo + "' --out '" + path("b3") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("phi_clay"), std::string::npos) << r.err;
  const std::string nopreset = write("np.json", R"({"preset": "nosuchpreset"})");
  r = run("calibrate plan '" + nopreset + "' --out '" + path("b4") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("available: "), std::string::npos) << r.err;
  // a Slurm time limit sbatch would refuse is refused at planning, with its path
  for (const char* t : {"forever", "1:2:3:4", "-1", "", "4h", "25:99:99", "10:60", "1-24:00", "2-23:60:00"}) {
    const std::string st =
        write("st.json", std::string(R"({"preset": "paper", "slurm": {"time": ")") + t + R"("}})");
    r = run("calibrate plan '" + st + "' --out '" + path("b5") + "'");
    EXPECT_EQ(r.code, 2) << t;
    EXPECT_NE(r.err.find("slurm.time"), std::string::npos) << t << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("b5/manifest.json"))) << t;
  }
  {
    // 10^5 digits: std::regex recursed per character and crashed (review)
    const std::string st = write("st.json", R"({"preset": "paper", "slurm": {"time": ")" +
                                                std::string(100000, '1') + R"("}})");
    r = run("calibrate plan '" + st + "' --out '" + path("b6") + "'");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("slurm.time"), std::string::npos);
  }
  for (const char* t : {"90", "30:00", "04:00:00", "2-12", "1-00:30", "1-00:00:00", "UNLIMITED",
                        "36:00:00", "1-23:59:59", "1000000", "100000000-00"}) {
    const std::string st =
        write("st.json", std::string(R"({"preset": "paper", "slurm": {"time": ")") + t + R"("}})");
    const std::string out = path(std::string("ok-") + std::to_string(std::hash<std::string>{}(t)));
    r = run("calibrate plan '" + st + "' --out '" + out + "'");
    EXPECT_EQ(r.code, 0) << t << ": " << r.err;
    EXPECT_NE(slurp(out + "/submit.sbatch").find(std::string("--time=") + t), std::string::npos) << t;
  }
}

TEST_F(CalibrateCli, RunAfterCrashDoesOnlyTheMissingCasesThenFits) {
  const std::string batch = path("batch");
  const auto m = plan_four_case_batch();
  ASSERT_EQ(m["cases"].size(), 4u);  // φc 5, 15, 25 at 0.1 m + Tc 0.05 m at 5°
  // A fake result for every case (T̄cs = 1.5·V/Lf), and a runner that copies it unless the
  // case is listed in crash.txt (then it dies like a killed run, leaving no result).
  for (const auto& c : m["cases"]) {
    smear::calibrate::SmearCase sc{c["phi_clay_deg"], c["phi_sand_deg"], c["clay_thickness_m"], 0.6, 0, ""};
    sc.smear_thickness_mean_m = 1.5 * smear::calibrate::eq5_regressor_m(sc);
    nlohmann::json res = {{"throw_m", 0.42}, {"fault_trace_length_m", 0.6},
                          {"smear_thickness_mean_m", sc.smear_thickness_mean_m},
                          {"clay_thickness_m", sc.clay_thickness_m}, {"phi_clay_deg", sc.phi_clay_deg},
                          {"phi_sand_deg", sc.phi_sand_deg}, {"continuous", true},
                          {"profile", {{{"d_over_lf", 0.25}, {"thickness_m", 0.004}},
                                       {{"d_over_lf", 0.5}, {"thickness_m", 0.003}},
                                       {{"d_over_lf", 0.75}, {"thickness_m", 0.004}}}}};
    write("fake/" + c["id"].get<std::string>() + ".json", res.dump());
  }
  const std::string runner = write("runner.sh",
      "#!/bin/sh\n# fake `smear sdem run CASE --out DIR`\n"
      "id=$(basename \"$1\" .json)\n"
      "echo \"$id\" >> '" + path("ran.txt") + "'\n"
      "if grep -qx \"$id\" '" + path("crash.txt") + "' 2>/dev/null; then printf 'dying \\377\\n' >&2; kill -9 $$; fi\n"
      "mkdir -p \"$3\" && cp '" + path("fake") + "'/\"$id\".json \"$3/result.json\"\n");
  fs::permissions(runner, fs::perms::owner_all);
  const std::string id1 = m["cases"][1]["id"], id3 = m["cases"][3]["id"];
  write("crash.txt", id1 + "\n" + id3 + "\n");

  auto r = run("calibrate run '" + batch + "' --jobs 2 --runner '" + runner + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("2 done, 2 failed"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(batch + "/failed/" + id1 + ".json"));
  const auto failure = nlohmann::json::parse(slurp(batch + "/failed/" + id1 + ".json"));
  EXPECT_NE(failure["error"].get<std::string>().find("signal 9"), std::string::npos);
  EXPECT_NE(failure["log_tail"].get<std::string>().find("dying"), std::string::npos);
  // the runner's invalid UTF-8 (byte 0xFF) is replaced, not a lost record (option fuzz)
  EXPECT_NE(failure["log_tail"].get<std::string>().find("dying \xEF\xBF\xBD"), std::string::npos)
      << failure["log_tail"];

  r = run("calibrate run '" + batch + "' --dry-run");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, id1 + "\n" + id3 + "\n");

  // A fit now uses the 2 results it has and says what is missing.
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("partial.json") + "' --bootstrap 100");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 of 4 cases have no result"), std::string::npos) << r.err;

  fs::remove(path("crash.txt"));
  fs::remove(path("ran.txt"));
  r = run("calibrate run '" + batch + "' --runner '" + runner + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(path("ran.txt")), id1 + "\n" + id3 + "\n");  // only what was missing
  EXPECT_FALSE(fs::exists(batch + "/failed/" + id1 + ".json"));

  fs::remove(path("ran.txt"));
  r = run("calibrate run '" + batch + "' --runner '" + runner + "'");
  EXPECT_EQ(r.code, 0);
  EXPECT_FALSE(fs::exists(path("ran.txt")));  // nothing left to do

  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("cal.json") + "' --plot '" + path("f.svg") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 1.5, 1e-8);
  EXPECT_EQ(j["n_cases"], 4);
  EXPECT_EQ(j["provenance"]["preset"], "paper");
  EXPECT_EQ(j["provenance"]["missing_cases"].size(), 0u);
  EXPECT_TRUE(j.contains("csp_c"));
  EXPECT_TRUE(fs::exists(path("f.svg")));

  // Shards: 1/2 and 2/2 list disjoint halves.
  r = run("calibrate run '" + batch + "' --shard 3/2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("I must be in [1, N]"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, BadResultFileIsNamed) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15],
      "clay_thickness_m": [0.1]})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  const std::string id = m["cases"][0]["id"];
  write("batch/runs/" + id + "/result.json",
        R"({"phi_clay_deg": 5, "phi_sand_deg": 35, "clay_thickness_m": 0.1,
            "fault_trace_length_m": 0.6, "smear_thickness_mean_m": -0.002})");
  const auto r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(id + "/result.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("smear_thickness_mean_m"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, MeasuredFrictionMapIsUsedAndRecorded) {
  const std::string csv = write("cases.csv", std::string(kHeader) + exact_rows(1.3));
  const std::string identity = write("id.json", R"({"source": "identity", "points": [
      {"assigned_deg": 0, "measured_deg": 0}, {"assigned_deg": 40, "measured_deg": 40}]})");
  auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") +
               "' --bootstrap 100 --measured-friction '" + identity + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 1.3, 1e-8);
  EXPECT_EQ(j["provenance"]["friction_angles"]["source"], "identity");
  EXPECT_TRUE(j["cases"][0].contains("phi_clay_assigned_deg"));
  // Stronger measured clay (every φc + 2°) means smaller V, so a larger k.
  const std::string shifted = write("sh.json", R"({"points": [
      {"assigned_deg": 0, "measured_deg": 2}, {"assigned_deg": 30, "measured_deg": 32},
      {"assigned_deg": 35, "measured_deg": 35}]})");
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal2.json") +
          "' --bootstrap 100 --measured-friction '" + shifted + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(slurp(path("cal2.json")));
  EXPECT_GT(j["k"].get<double>(), 1.35);
  const std::string narrow = write("narrow.json", R"({"points": [
      {"assigned_deg": 10, "measured_deg": 10}, {"assigned_deg": 40, "measured_deg": 40}]})");
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal3.json") +
          "' --measured-friction '" + narrow + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("phi_clay_deg 5 is outside the measured range"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, RunsWithNoSmearMeasuredAreLeftOutAndListed) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15, 25],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  ASSERT_EQ(m["cases"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const double phi = m["cases"][i]["phi_clay_deg"];
    smear::calibrate::SmearCase sc{phi, 35, 0.1, 0.6, 0, ""};
    nlohmann::json res = {{"phi_clay_deg", phi}, {"phi_sand_deg", 35}, {"clay_thickness_m", 0.1},
                          {"fault_trace_length_m", 0.6},
                          {"smear_thickness_mean_m", 2.0 * smear::calibrate::eq5_regressor_m(sc)},
                          {"smear_status", "ok"}};
    if (i == 1) res["fault_trace_coverage"] = 0.43;  // run 0: a result from before the key
    if (i == 2) {
      res["smear_status"] = "beds_in_contact";
      res["smear_message"] = "throw < Tc";
      res["fault_trace_length_m"] = 0.0;
      res["smear_thickness_mean_m"] = 0.0;
    }
    write("batch/runs/" + m["cases"][i]["id"].get<std::string>() + "/result.json", res.dump());
  }
  const auto r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("cal.json") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("left out: no smear measured (beds_in_contact"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_EQ(j["n_cases"], 2);
  EXPECT_NEAR(j["k"].get<double>(), 2.0, 1e-8);
  ASSERT_EQ(j["provenance"]["excluded_cases"].size(), 1u);
  EXPECT_EQ(j["provenance"]["excluded_cases"][0]["smear_status"], "beds_in_contact");
  // the fitted runs' trace coverage (docs/sdem-cases.md, step 2): one run has it, and it is short
  const auto& cov = j["provenance"]["fault_trace_coverage"];
  EXPECT_EQ(cov["runs"], 1);
  EXPECT_DOUBLE_EQ(cov["min"].get<double>(), 0.43);
  EXPECT_EQ(cov["runs_below_0.9"], 1);
  EXPECT_NE(r.err.find("in 1 of 1 runs the fault trace reaches less than 90 %"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, ModelLfUsesThrowClayThicknessAndDip) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 20],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  const double lf_model = (0.42 + 0.1) / std::sin(65 * std::numbers::pi / 180);
  for (int i = 0; i < 2; ++i) {
    const double phi = m["cases"][i]["phi_clay_deg"];
    smear::calibrate::SmearCase sc{phi, 35, 0.1, lf_model, 0, ""};
    nlohmann::json res = {{"phi_clay_deg", phi}, {"phi_sand_deg", 35}, {"clay_thickness_m", 0.1},
                          {"fault_trace_length_m", 0.2}, {"throw_m", 0.42},
                          {"smear_thickness_mean_m", 0.7 * smear::calibrate::eq5_regressor_m(sc)},
                          {"input", {{"fault", {{"dip_deg", 65}}}}}};
    write("batch/runs/" + m["cases"][i]["id"].get<std::string>() + "/result.json", res.dump());
  }
  auto r = run("calibrate fit '" + batch + "' --lf model --out '" + path("cal.json") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 0.7, 1e-8);
  EXPECT_NEAR(j["cases"][0]["fault_trace_length_m"].get<double>(), lf_model, 1e-12);
  EXPECT_EQ(j["cases"][0]["fault_trace_length_measured_m"].get<double>(), 0.2);
  // the model Lf is the default for a batch (it is the Lf predict divides by)
  r = run("calibrate fit '" + batch + "' --out '" + path("cal1.json") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(slurp(path("cal1.json")))["k"].get<double>(), 0.7, 1e-8);
  EXPECT_EQ(r.err.find("--lf measured"), std::string::npos) << r.err;
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("cal2.json") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("smear predict divides by (throw + Tc)/sin dip"), std::string::npos) << r.err;
  j = nlohmann::json::parse(slurp(path("cal2.json")));
  EXPECT_NEAR(j["k"].get<double>(), 0.7 * 0.2 / lf_model, 1e-8);  // measured Lf = 0.2 m
  r = run("calibrate fit --table '" + write("t.csv", std::string(kHeader) + exact_rows(1)) +
          "' --lf model --out '" + path("cal3.json") + "'");
  EXPECT_EQ(r.code, 2);
  // --lf measured on a table was accepted and changed nothing: refused too, naming the column
  r = run("calibrate fit --table '" + path("t.csv") + "' --lf measured --out '" + path("cal3.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("fault_trace_length_m"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("cal3.json")));
  r = run("calibrate fit '" + batch + "' --lf modelled --out '" + path("cal3.json") + "'");
  EXPECT_EQ(r.code, 2);
  r = run("calibrate fit --table '" + path("t.csv") + "' --lf '' --out '" + path("cal3.json") + "'");
  EXPECT_EQ(r.code, 2);  // an empty --lf was taken as "not given"
  EXPECT_NE(r.err.find("must be \"measured\" or \"model\""), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, RealRunnerRunsSmearSdemRunForACase) {
  // One tiny case (1,500 discs, 5 cm of throw; ~10 s) through the default runner
  // `smear sdem run --resume --threads 1 CASE --out BATCH/runs/<id>`.
  const std::string sweep = write("sweep.json", R"({"preset": "tiny", "phi_clay_deg": [5],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  ASSERT_EQ(m["cases"].size(), 1u);
  const std::string id = m["cases"][0]["id"];
  auto r = run("calibrate run '" + batch + "' --threads 1");
  ASSERT_EQ(r.code, 0) << r.err << slurp(batch + "/logs/" + id + ".log");
  EXPECT_NE(r.err.find("1 done, 0 failed"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(batch + "/runs/" + id + "/result.json"));
  EXPECT_NE(slurp(batch + "/logs/" + id + ".log").find("smear sdem run"), std::string::npos);
  // 5 cm of throw < Tc: the beds still touch, so the fit has nothing to use.
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no case has a usable result"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, GrainFloorFitOverTwoTablesWritesKAndFloorThatPredictIgnores) {
  // Two resolutions, T̄cs = 1.2·V/Lf + 1.5·d̄ exactly (d̄ = 9 mm and 6 mm).
  auto table = [&](const std::string& name, double d) {
    std::ostringstream os;
    os.precision(12);
    os << "id,phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,"
          "smear_thickness_mean_m,grain_diameter_m\n";
    int i = 0;
    for (double phi : {5.0, 15.0, 25.0})
      for (double tc : {0.05, 0.1}) {
        smear::calibrate::SmearCase c{phi, 35.0, tc, (0.42 + tc) / std::sin(65 * std::numbers::pi / 180), 0, ""};
        os << name << i++ << "," << phi << ",35," << tc << "," << c.fault_trace_length_m << ","
           << 1.2 * smear::calibrate::eq5_regressor_m(c) + 1.5 * d << "," << d << "\n";
      }
    return write(name + ".csv", os.str());
  };
  const std::string a = table("coarse", 0.009), b = table("fine", 0.006);
  auto r = run("calibrate fit --table '" + a + "' --table '" + b + "' --grain-floor --out '" +
               path("cal.json") + "' --plot '" + path("fig.png") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("f = 1.5"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 1.2, 1e-6);
  EXPECT_NEAR(j["grain_floor_diameters"].get<double>(), 1.5, 1e-6);
  EXPECT_EQ(j["n_cases"], 12);
  EXPECT_EQ(j["provenance"]["source"], "tables");
  EXPECT_EQ(j["provenance"]["inputs"].size(), 2u);
  EXPECT_NEAR(j["cases"][0]["grain_floor_m"].get<double>(), 1.5 * 0.009, 1e-12);
  EXPECT_NE(j["method"].get<std::string>().find("grain floor"), std::string::npos);
  EXPECT_GT(fs::file_size(path("fig.png")), 1000u);
  // smear predict reads k and leaves the floor (a property of the simulations) out.
  const std::string ex = std::string(SMEAR_SOURCE_DIR) + "/data/examples/";
  const auto p = run("predict --strat '" + ex + "stratigraphy.json' --fault '" + ex +
                     "fault.json' --calibration '" + path("cal.json") + "'");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto pj = nlohmann::json::parse(p.out);
  EXPECT_NEAR(pj["beds"][0]["smear_thickness_mean_m"].get<double>(), 1.2 * 0.452958, 1e-5);
  // Without grain diameters the floor cannot be fitted: exit 2, naming the column.
  const std::string plain = write("plain.csv", std::string(kHeader) + exact_rows(1));
  r = run("calibrate fit --table '" + plain + "' --grain-floor --out '" + path("x.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(plain + ": line 1: missing column grain_diameter_m"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("x.json")));
  // Second of two tables: the message names the one without the column.
  r = run("calibrate fit --table '" + a + "' --table '" + plain + "' --grain-floor --out '" +
          path("x.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(plain + ": line 1: missing column grain_diameter_m"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find(a + ":"), std::string::npos) << r.err;
  // A negative diameter is named with its row and column.
  const std::string bad = write("bad.csv", "phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,"
                                           "smear_thickness_mean_m,grain_diameter_m\n5,35,0.1,0.5,0.01,-0.002\n");
  r = run("calibrate fit --table '" + bad + "' --grain-floor --out '" + path("x.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("column grain_diameter_m"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, GrainFloorOfABatchTakesEachRunsMeanParticleDiameter) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15, 25, 30],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  ASSERT_EQ(m["cases"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const double phi = m["cases"][i]["phi_clay_deg"];
    // two resolutions: uniform radii 2–4 mm (d̄ = 6 mm) and 3–5 mm (d̄ = 8 mm)
    const double rmin = i % 2 ? 0.003 : 0.002, rmax = rmin + 0.002, d = rmin + rmax;
    smear::calibrate::SmearCase sc{phi, 35, 0.1, 0.3, 0, ""};
    nlohmann::json res = {
        {"phi_clay_deg", phi}, {"phi_sand_deg", 35}, {"clay_thickness_m", 0.1},
        {"fault_trace_length_m", 0.3}, {"throw_m", 0.42},
        {"smear_thickness_mean_m", 0.9 * smear::calibrate::eq5_regressor_m(sc) + 2.0 * d},
        {"input", {{"particles", {{"radius_min_m", rmin}, {"radius_max_m", rmax},
                                  {"size_distribution", "uniform"}}}}}};
    write("batch/runs/" + m["cases"][i]["id"].get<std::string>() + "/result.json", res.dump());
  }
  auto r = run("calibrate fit '" + batch + "' --lf measured --grain-floor --out '" + path("cal.json") + "' --bootstrap 100");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 0.9, 1e-6);
  EXPECT_NEAR(j["grain_floor_diameters"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(j["cases"][1]["grain_diameter_m"].get<double>(), 0.008, 1e-12);
}

namespace {

/// The lines of a file (none when it does not exist).
std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// The same measurement as the result.json of every case of a planned batch.
void write_identical_results(const std::string& batch, const nlohmann::json& m) {
  for (const auto& c : m["cases"]) {
    const fs::path p = fs::path(batch) / "runs" / c["id"].get<std::string>() / "result.json";
    fs::create_directories(p.parent_path());
    std::ofstream(p) << R"({"phi_clay_deg": 5, "phi_sand_deg": 35, "clay_thickness_m": 0.1,
        "fault_trace_length_m": 0.6, "smear_thickness_mean_m": 0.1})";
  }
}

}  // namespace

TEST_F(CalibrateCli, OutputsThatAreInputsAreRefusedBeforeAnyWork) {
  const std::string text = std::string(kHeader) + exact_rows(1.3);
  const std::string csv = write("sc2.csv", text);
  auto r = run("calibrate fit --table '" + csv + "' --out '" + csv + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + csv + ": is also an input of this run (--table " + csv),
            std::string::npos) << r.err;
  EXPECT_EQ(slurp(csv), text);  // the input is untouched
  // The same table twice would count its cases twice.
  r = run("calibrate fit --table '" + csv + "' --table '" + csv + "' --out '" + path("twice.json") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is given twice"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("twice.json")));
  // The same file by another spelling, and --plot over the table.
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --plot '" +
          path(".") + "/./sc2.csv'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(csv), text);
  EXPECT_FALSE(fs::exists(path("cal.json")));
  // --out and --plot the same file: both named, nothing written.
  r = run("calibrate fit --table '" + csv + "' --out '" + path("same.png") + "' --plot '" +
          path("same.png") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + path("same.png") + " and --plot " + path("same.png")),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("same.png")));
  // The friction map is an input too.
  const std::string map = write("map.json", R"({"points": [{"assigned_deg": 0, "measured_deg": 0},
      {"assigned_deg": 40, "measured_deg": 40}]})");
  r = run("calibrate fit --table '" + csv + "' --measured-friction '" + map + "' --out '" + map + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--measured-friction " + map), std::string::npos) << r.err;
  // A batch: its manifest and every result file are inputs.
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15, 25],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  const auto m = nlohmann::json::parse(slurp(batch + "/manifest.json"));
  write_identical_results(batch, m);
  const std::string result = batch + "/runs/" + m["cases"][1]["id"].get<std::string>() + "/result.json";
  const std::string before = slurp(result);
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + result + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is also an input of this run (result of case"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(result), before);
  const std::string manifest_text = slurp(batch + "/manifest.json");
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("c.json") + "' --plot '" + batch + "/manifest.json'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(batch + "/manifest.json"), manifest_text);
  EXPECT_FALSE(fs::exists(path("c.json")));
}

TEST_F(CalibrateCli, BadOutputsAreFoundBeforeTheFitAndNothingIsWritten) {
  const std::string csv = write("cases.csv", std::string(kHeader) + exact_rows(1.3));
  fs::create_directories(path("odir"));
  auto r = run("calibrate fit --table '" + csv + "' --out '" + path("odir") + "' --plot '" +
               path("p.png") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + path("odir") + ": is a directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("p.png")));
  EXPECT_EQ(r.err.find("Fit of"), std::string::npos) << "refused before the fit: " << r.err;
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --plot '" +
          path("nodir/p.png") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--plot " + path("nodir/p.png") + ": directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("cal.json")));
  r = run("calibrate fit --table '" + csv + "' --out ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out: the output path is empty"), std::string::npos) << r.err;
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --plot ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--plot: the output path is empty"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("cal.json")));
  // A directory given as the table is named as one.
  r = run("calibrate fit --table '" + path("odir") + "' --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(path("odir") + ": is a directory, not a CSV file"), std::string::npos) << r.err;
}

TEST_F(CalibrateCli, PlanRefusesAnEmptyOrExistingFileOut) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5],
      "clay_thickness_m": []})");
  const std::string text = slurp(sweep);
  const bool root_cases = fs::exists("/cases");
  auto r = run("calibrate plan '" + sweep + "' --out ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out: the batch directory path is empty"), std::string::npos) << r.err;
  EXPECT_EQ(fs::exists("/cases"), root_cases);
  r = run("calibrate plan '" + sweep + "' --out '" + sweep + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("exists and is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(sweep), text);
  r = run("calibrate plan '" + sweep + "' --out '" + sweep + "/batch'");  // under a file
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is not a directory"), std::string::npos) << r.err;
  // Empty batch paths for run and fit, too.
  EXPECT_EQ(run("calibrate run ''").code, 2);
}

TEST_F(CalibrateCli, PlanErrorsInTheBaseCaseOrALongListNameTheSweepKey) {
  // fuzz review: "base_case": "" read ": cannot open file for reading", a missing base case
  // named only that file, and 10,001 values "a sweep list"
  struct Bad {
    std::string sweep, expect;
  };
  std::string many = "[";
  for (int i = 0; i <= 10000; ++i) many += (i ? "," : "") + std::to_string(1 + 1e-4 * i);
  many += "]";
  for (const Bad& b : std::vector<Bad>{
           {R"({"base_case": "", "phi_clay_deg": [5]})", "sweep.json: base_case: is empty"},
           {R"({"base_case": "nope.json", "phi_clay_deg": [5]})", "sweep.json: base_case: "},
           {R"({"preset": "paper", "phi_clay_deg": )" + many + "}", "phi_clay_deg: 10001 values: at most 10000 per list"}}) {
    const std::string sweep = write("sweep.json", b.sweep);
    const auto r = run("calibrate plan '" + sweep + "' --out '" + path("b") + "'");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("b"))) << b.expect;
  }
}

TEST_F(CalibrateCli, RunChecksTimeoutAndRunnerUpFront) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  auto r = run("calibrate run '" + batch + "' --timeout nan");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--timeout: value nan is not a finite number: give a number in [0, 10000000]"), std::string::npos)
      << r.err;
  EXPECT_EQ(run("calibrate run '" + batch + "' --timeout -1").code, 2);
  r = run("calibrate run '" + batch + "' --runner /nonexistent/runner");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--runner /nonexistent/runner: no such file"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(batch + "/logs"));  // nothing was run
  const std::string plain = write("plain.sh", "#!/bin/sh\nexit 0\n");
  fs::permissions(plain, fs::perms::owner_read | fs::perms::owner_write);
  r = run("calibrate run '" + batch + "' --runner '" + plain + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not executable"), std::string::npos) << r.err;
  r = run("calibrate run '" + batch + "' --runner '" + path(".") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(batch + "/failed"));
}

TEST_F(CalibrateCli, StopSignalsArePassedOnToTheRunningCasesWhichAreWaitedFor) {
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15, 25],
      "clay_thickness_m": []})");
  // A runner that runs until it is signalled, then records that and exits (as a case that
  // checkpoints would); started.txt tells the test that the runs are under way.
  const std::string runner = write("runner.sh",
      "#!/bin/sh\nid=$(basename \"$1\" .json)\n"
      "trap 'echo \"$id\" >> \"" + path("stopped.txt") + "\"; exit 3' INT TERM\n"
      "echo \"$id\" >> \"" + path("started.txt") + "\"\n"
      "while :; do sleep 0.05; done\n");
  fs::permissions(runner, fs::perms::owner_all);
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    const std::string batch = path("batch" + std::to_string(sig));
    ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
    fs::remove(path("started.txt"));
    fs::remove(path("stopped.txt"));
    const std::string err_file = path("run_err.txt");
    std::vector<std::string> args{SMEAR_EXE, "calibrate", "run", batch, "--jobs", "2", "--runner", runner};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, SMEAR_EXE, &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    // Wait (up to a minute, no timing is asserted) until both parallel cases run.
    for (int i = 0; i < 1200 && lines_of(path("started.txt")).size() < 2; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_EQ(lines_of(path("started.txt")).size(), 2u);
    ASSERT_EQ(kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << slurp(err_file);
    // Both children got the signal and had finished before the parent exited; the third
    // case was not started, and nothing is recorded as failed.
    EXPECT_EQ(lines_of(path("stopped.txt")).size(), 2u) << slurp(err_file);
    EXPECT_EQ(lines_of(path("started.txt")).size(), 2u);
    EXPECT_FALSE(fs::exists(batch + "/failed")) << slurp(err_file);
    const std::string err = slurp(err_file);
    EXPECT_NE(err.find(std::string("stopped by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM")),
              std::string::npos) << err;
    EXPECT_NE(err.find("1 not started"), std::string::npos) << err;
    // Running again does the three cases without a result.
    const std::string todo = run("calibrate run '" + batch + "' --dry-run").out;
    EXPECT_EQ(std::count(todo.begin(), todo.end(), '\n'), 3) << todo;
  }
}

TEST_F(CalibrateCli, OneValueOfVOverLfGivesNoRSquaredAndNoInterval) {
  // Three identical rows: k is only a ratio; no R², no interval, said on stderr and in the file.
  const std::string csv = write("same.csv", std::string(kHeader) + "5,35,0.1,0.6,0.004\n"
                                                                   "5,35,0.1,0.6,0.004\n"
                                                                   "5,35,0.1,0.6,0.004\n");
  auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(no interval)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("R² undefined"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("warning: every case has the same V/Lf"), std::string::npos) << r.err;
  auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_FALSE(j.contains("r2"));
  EXPECT_FALSE(j.contains("k_ci95"));
  ASSERT_TRUE(j["provenance"]["fit"].contains("warnings"));
  EXPECT_NE(j["provenance"]["fit"]["warnings"][0].get<std::string>().find("R² is undefined"),
            std::string::npos);
  EXPECT_NE(j["method"].get<std::string>().find("no confidence interval"), std::string::npos);
  // smear predict still reads it (k_ci95 and r2 are optional there).
  const auto p = run("predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                     example("fault.json") + "' --calibration '" + path("cal.json") + "'");
  EXPECT_EQ(p.code, 0) << p.err;
  // A figure would show an R² and an interval that do not exist: refused, nothing written.
  fs::remove(path("cal.json"));
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --plot '" + path("f.png") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--plot " + path("f.png") + ": the figure needs R²"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("cal.json")));
  EXPECT_FALSE(fs::exists(path("f.png")));

  // The same from a batch (identical runs: the mean of y is off by a rounding error, which
  // gave R² = -1.1e4 before).
  const std::string sweep = write("sweep.json", R"({"preset": "paper", "phi_clay_deg": [5, 15, 25],
      "clay_thickness_m": []})");
  const std::string batch = path("batch");
  ASSERT_EQ(run("calibrate plan '" + sweep + "' --out '" + batch + "'").code, 0);
  write_identical_results(batch, nlohmann::json::parse(slurp(batch + "/manifest.json")));
  r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("b.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("R² undefined"), std::string::npos) << r.out;
  j = nlohmann::json::parse(slurp(path("b.json")));
  EXPECT_FALSE(j.contains("r2"));
  EXPECT_FALSE(j.contains("k_ci95"));
}

TEST_F(CalibrateCli, BootstrapIsZeroForNoIntervalOrAtLeastAHundred) {
  const std::string csv = write("cases.csv", std::string(kHeader) + exact_rows(1.3));
  for (const char* n : {"1", "2", "99"}) {
    const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --bootstrap " + n);
    EXPECT_EQ(r.code, 2) << n << r.err;
    EXPECT_NE(r.err.find(std::string("--bootstrap ") + n + ": give 0 (no interval) or at least 100"),
              std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("cal.json")));
  }
  EXPECT_EQ(run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --bootstrap -5").code, 2);
  auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --bootstrap 0 --plot '" +
               path("f.png") + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(path("f.png")));
  r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --bootstrap 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("k = 1.3 (no interval)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(path("cal.json")));
  EXPECT_NEAR(j["k"].get<double>(), 1.3, 1e-8);
  EXPECT_FALSE(j.contains("k_ci95"));
  EXPECT_NEAR(j["r2"].get<double>(), 1.0, 1e-9);
  EXPECT_NE(j["method"].get<std::string>().find("no confidence interval (--bootstrap 0)"), std::string::npos);
}

TEST_F(CalibrateCli, BootstrapSeedHasTheSameRangeAsEveryOtherSeed) {
  // calibrate fit took --seed up to 2^62, every other command 2^53 - 1 (the largest
  // integer a JSON number keeps exactly); a seed of 2^53 would not survive the round trip.
  const std::string csv = write("cases.csv", std::string(kHeader) + exact_rows(1.3));
  const std::string base = "calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "' --bootstrap 100";
  for (const char* seed : {"-1", "9007199254740992", "4611686018427387904", "1.5", "x"}) {
    const auto r = run(base + " --seed " + seed);
    EXPECT_EQ(r.code, 2) << seed << ": " << r.err;
    EXPECT_NE(r.err.find("9007199254740991"), std::string::npos) << seed << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("cal.json")));
  }
  const auto r = run(base + " --seed 9007199254740991");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(slurp(path("cal.json")))["k"].get<double>(), 1.3, 1e-8);
}

TEST_F(CalibrateCli, EveryCsvColumnHasAPhysicalRange) {
  struct Bad {
    std::string row, expect;
  };
  const std::vector<Bad> bad = {
      {"5,35,1e300,0.6,0.01", "row 1 (line 2), column clay_thickness_m: 1e300 is outside [1e-06, 100000] m"},
      {"5,35,1e-300,0.6,0.01", "column clay_thickness_m: 1e-300 is outside [1e-06, 100000] m"},
      {"5,35,0.1,1e-300,0.01", "column fault_trace_length_m: 1e-300 is outside [1e-06, 1000000] m"},
      {"5,35,0.1,1e7,0.01", "column fault_trace_length_m: 1e7 is outside [1e-06, 1000000] m"},
      // the cell as written, not rounded to 6 digits (1e+06 looked inside the range)
      {"5,35,0.1,1000001,0.01", "column fault_trace_length_m: 1000001 is outside [1e-06, 1000000] m"},
      {"5,35,0.1,0.6,1e300", "column smear_thickness_mean_m: 1e300 is outside [0, 100000] m"},
      {"5,35,0.1,0.6,inf", "column smear_thickness_mean_m: \"inf\" is not a finite number"},
      {"5,35,0.1,0.6,1e-300", "column smear_thickness_mean_m: 1e-300 m is below 1e-09 m (1 nm): give 0"},
      {"5,90,0.1,0.6,0.01", "column phi_sand_deg: 90 is outside [0, 90) deg"},
      {"-1,35,0.1,0.6,0.01", "column phi_clay_deg: -1 is outside [0, 90) deg"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string csv = write("r" + std::to_string(i) + ".csv",
                                  std::string(kHeader) + bad[i].row + "\n5,35,0.1,0.6,0.01\n");
    const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("cal.json") + "'");
    EXPECT_EQ(r.code, 2) << bad[i].row << r.err;
    EXPECT_NE(r.err.find(csv + ": row 1 (line 2), column "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad[i].expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("cal.json")));
  }
  const std::string gd = write("gd.csv", "phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,"
                                         "smear_thickness_mean_m,grain_diameter_m\n5,35,0.1,0.6,0.01,5\n");
  const auto r = run("calibrate fit --table '" + gd + "' --grain-floor --out '" + path("cal.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("column grain_diameter_m: 5 is outside (0, 1] m"), std::string::npos) << r.err;
  // --grain-floor needs a grain in every row: 0 is refused where it is read (helper qa)
  const std::string gd0 = write("gd0.csv", "phi_clay_deg,phi_sand_deg,clay_thickness_m,fault_trace_length_m,"
                                           "smear_thickness_mean_m,grain_diameter_m\n5,35,0.1,0.6,0.01,0.01\n"
                                           "10,35,0.1,0.6,0.01,0\n");
  const auto r0 = run("calibrate fit --table '" + gd0 + "' --grain-floor --out '" + path("cal.json") + "'");
  EXPECT_EQ(r0.code, 2);
  EXPECT_NE(r0.err.find(gd0 + ": row 2 (line 3), column grain_diameter_m: 0 is outside (0, 1] m"),
            std::string::npos) << r0.err;
  EXPECT_EQ(r0.err.find("closed form"), std::string::npos) << r0.err;  // no report of a fit not made
  // without --grain-floor the column may say 0 (not known)
  EXPECT_EQ(run("calibrate fit --table '" + gd0 + "' --bootstrap 0 --out '" + path("cal.json") + "'").code, 0);
}

TEST_F(CalibrateCli, ExtremeValidTablesNeverReachAnNloptFailure) {
  // The corners of the ranges: huge and tiny V/Lf, thick smears on thin beds. Each fits or
  // is refused with its reason (exit 2); never "internal error".
  const std::vector<std::string> tables = {
      "5,35,100000,0.000001,100000\n30,35,100000,0.000001,0\n",
      "5,35,0.000001,1000000,100000\n20,35,0.000001,1000000,100000\n",
      "5,35,0.000001,1000000,0\n5,35,100000,0.000001,100000\n34.999,35,0.000001,1000000,100000\n",
      "0,89.99,100000,0.000001,0.000001\n89.99,0,1,1,1\n",
      "5,35,1,1,1e-9\n10,35,1,1,1e-9\n",
      "35,35,1,1,1\n5,35,1,1,0\n",
      "5,35,0.000001,1000000,1e-9\n5,35,100000,0.000001,0\n",
  };
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const std::string csv = write("x" + std::to_string(i) + ".csv", std::string(kHeader) + tables[i]);
    const auto r = run("calibrate fit --table '" + csv + "' --out '" + path("x.json") + "' --bootstrap 100");
    EXPECT_TRUE(r.code == 0 || r.code == 2) << tables[i] << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << tables[i] << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
    fs::remove(path("x.json"));
  }
}

TEST_F(CalibrateCli, TheShippedCalibrationIsReproducedFromItsTables) {
  // data/calibration/default.json: the grain-floor fit of the two shipped re-run tables, the
  // 30 tiny and the 30 small runs measured down the basement face, with c of Eq. 1 from their
  // profiles (2000 resamples, seed 1, LD_LBFGS; its provenance).
  const std::string d = std::string(SMEAR_SOURCE_DIR) + "/data/calibration/";
  const auto r = run("calibrate fit --table '" + d + "default-rerun-cases.csv' --table '" + d +
                     "small-rerun-cases.csv' --profiles '" + d + "default-rerun-profiles.csv' --profiles '" + d +
                     "small-rerun-profiles.csv' --grain-floor --out '" + path("cal.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto got = nlohmann::json::parse(slurp(path("cal.json")));
  const auto shipped = nlohmann::json::parse(slurp(d + "default.json"));
  EXPECT_EQ(got["n_cases"], shipped["n_cases"]);
  // c of Eq. 1 too, from the shipped profile table (it was carried over by hand; helper qa)
  for (const char* key : {"k", "r2", "rmse", "grain_floor_diameters", "csp_c"})
    EXPECT_NEAR(got[key].get<double>(), shipped[key].get<double>(), 1e-9 * std::abs(shipped[key].get<double>()))
        << key;
  for (const char* key : {"k_ci95", "grain_floor_diameters_ci95", "csp_c_ci95"})
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(got[key][i].get<double>(), shipped[key][i].get<double>(), 1e-9) << key;
  // the same files (the test names them by absolute path, the shipped file as given)
  for (const char* key : {"inputs", "profile_inputs"}) {
    ASSERT_EQ(got["provenance"][key].size(), shipped["provenance"][key].size()) << key;
    for (std::size_t i = 0; i < got["provenance"][key].size(); ++i)
      EXPECT_EQ(fs::path(got["provenance"][key][i].get<std::string>()).filename(),
                fs::path(shipped["provenance"][key][i].get<std::string>()).filename());
  }
}

TEST_F(CalibrateCli, BatchFitWritesCasesAndProfilesThatATableFitReadsBack) {
  // A batch of fake results with profiles; its fit writes CASES.csv and PROFILES.csv, and a
  // table fit of those two files gives the same k and the same c of Eq. 1, bit for bit.
  const std::string batch = path("batch");
  const auto m = plan_four_case_batch();
  int n = 0;
  for (const auto& c : m["cases"]) {
    smear::calibrate::SmearCase sc{c["phi_clay_deg"], c["phi_sand_deg"], c["clay_thickness_m"], 0.6, 0, ""};
    sc.smear_thickness_mean_m = (1.5 + 0.1 * n) * smear::calibrate::eq5_regressor_m(sc);
    const double t = 0.003 + 0.001 * n++;
    nlohmann::json res = {{"throw_m", 0.42}, {"fault_trace_length_m", 0.6},
                          {"smear_thickness_mean_m", sc.smear_thickness_mean_m},
                          {"clay_thickness_m", sc.clay_thickness_m}, {"phi_clay_deg", sc.phi_clay_deg},
                          {"phi_sand_deg", sc.phi_sand_deg}, {"continuous", true},
                          {"profile", {{{"d_over_lf", 0.25}, {"thickness_m", t + 0.001}},
                                       {{"d_over_lf", 0.5}, {"thickness_m", t}},
                                       {{"d_over_lf", 0.75}, {"thickness_m", t + 0.0015}}}}};
    fs::create_directories(batch + "/runs/" + c["id"].get<std::string>());
    write("batch/runs/" + c["id"].get<std::string>() + "/result.json", res.dump());
  }
  const std::string cases = path("cases.csv"), profiles = path("profiles.csv");
  auto r = run("calibrate fit '" + batch + "' --lf measured --out '" + path("a.json") +
               "' --write-cases '" + cases + "' --write-profiles '" + profiles + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("cases.csv"), std::string::npos) << r.out;
  const std::string ptext = slurp(profiles);
  EXPECT_NE(ptext.find("id,clay_thickness_m,fault_trace_length_m,d_over_lf,thickness_m\n"), std::string::npos);
  EXPECT_EQ(std::count(ptext.begin(), ptext.end(), '\n'), 3 + 1 + 4 * 3);  // comments, header, stations
  r = run("calibrate fit --table '" + cases + "' --profiles '" + profiles + "' --out '" + path("b.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(path("a.json")));
  const auto b = nlohmann::json::parse(slurp(path("b.json")));
  for (const char* key : {"k", "r2", "rmse", "csp_c"}) EXPECT_EQ(a[key], b[key]) << key;
  EXPECT_EQ(a["k_ci95"], b["k_ci95"]);
  EXPECT_EQ(a["csp_c_ci95"], b["csp_c_ci95"]);
  EXPECT_EQ(b["provenance"]["profile_inputs"][0], fs::path(profiles).lexically_normal().string());

  // --profiles belongs to --table; a fit with no profiles has none to write
  r = run("calibrate fit '" + batch + "' --profiles '" + profiles + "' --out '" + path("c.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--profiles goes with --table"), std::string::npos) << r.err;
  r = run("calibrate fit --table '" + cases + "' --out '" + path("c.json") + "' --write-profiles '" +
          path("p2.csv") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hold no smear profiles"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("c.json")));
  EXPECT_FALSE(fs::exists(path("p2.csv")));
  // an output over an input, or two outputs on one file, are refused before any work
  r = run("calibrate fit --table '" + cases + "' --profiles '" + profiles + "' --out '" + path("c.json") +
          "' --write-cases '" + profiles + "'");
  EXPECT_EQ(r.code, 2);
  r = run("calibrate fit --table '" + cases + "' --out '" + path("c.json") + "' --write-cases '" +
          path("c.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(profiles), ptext);
  EXPECT_FALSE(fs::exists(path("c.json")));
}

TEST_F(CalibrateCli, ProfileTableErrorsNameFileRowAndColumn) {
  const std::string cases = write("cases.csv", std::string(kHeader) + exact_rows(2.0));
  const std::string head = "id,clay_thickness_m,fault_trace_length_m,d_over_lf,thickness_m\n";
  struct Bad {
    std::string body, expect;
  };
  for (const Bad& b : std::vector<Bad>{
           {"a,0.1,0.6,0.5,0.01\na,0.1,0.6,1.5,0.01\n", "row 2 (line 3), column d_over_lf: 1.5 is outside [0, 1]"},
           {"a,0.1,0.6,0.5,0.01\na,0.2,0.6,0.25,0.01\n", "row 2 (line 3): profile \"a\" has clay_thickness_m 0.2"},
           {",0.1,0.6,0.5,0.01\n", "row 1 (line 2), column id: empty"},
           {"a,0.1,0.6,0.5,-1\n", "column thickness_m: -1 is outside"},
           {"", "no data rows after the header"}}) {
    const std::string p = write("p.csv", head + b.body);
    const auto r = run("calibrate fit --table '" + cases + "' --profiles '" + p + "' --out '" + path("o.json") + "'");
    EXPECT_EQ(r.code, 2) << b.body;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("o.json")));
  }
  const std::string p = write("p.csv", "id,d_over_lf\na,0.5\n");
  const auto r = run("calibrate fit --table '" + cases + "' --profiles '" + p + "' --out '" + path("o.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing column(s) clay_thickness_m, fault_trace_length_m, thickness_m"), std::string::npos)
      << r.err;
}

TEST_F(CalibrateCli, WrittenTablesSurviveOddIdsNotesAndFailedRuns) {
  // review, 13 Dec: ids starting with '#' came back as comments, a --note with a line break
  // started a record, a dangling link let two outputs share one file, a failed print left
  // the files in place, and a failed fit unlinked a symbolic link given as an output.
  const std::string cases = write("odd.csv", "id," + std::string(kHeader) +
                                                 "\"#1\",5,35,0.1,0.6,0.02\n\" b \",15,35,0.1,0.6,0.015\n"
                                                 "c3,25,35,0.1,0.6,0.012\n");
  auto r = run("calibrate fit --table '" + cases + "' --bootstrap 0 --out '" + path("a.json") +
               "' --write-cases '" + path("copy.csv") + "' --note $'first line\\nid,bogus'");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("calibrate fit --table '" + path("copy.csv") + "' --bootstrap 0 --out '" + path("b.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(path("a.json")));
  const auto b = nlohmann::json::parse(slurp(path("b.json")));
  EXPECT_EQ(b["n_cases"], 3);
  EXPECT_EQ(a["k"], b["k"]);
  EXPECT_EQ(b["cases"][0]["id"], "#1");

  EXPECT_EQ(run("calibrate fit --table '" + cases + "' --out '" + path("c.json") + "' --write-cases ''").code, 2);
  // a dangling link and the name it points to are one output
  fs::create_symlink("d.json", path("link.csv"));
  r = run("calibrate fit --table '" + cases + "' --bootstrap 0 --out '" + path("d.json") +
          "' --write-cases '" + path("link.csv") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
  // a print that fails leaves no output; a link given as an output is kept
  fs::create_symlink("target.csv", path("keep.csv"));
  const int status = std::system(("'" + std::string(SMEAR_EXE) + "' calibrate fit --table '" + cases +
                                   "' --bootstrap 0 --out '" + path("e.json") + "' --write-cases '" +
                                   path("keep.csv") + "' > /dev/full 2>/dev/null").c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1);
  EXPECT_FALSE(fs::exists(path("e.json")));
  EXPECT_TRUE(fs::is_symlink(path("keep.csv")));
  EXPECT_FALSE(fs::exists(path("target.csv")));

  // profiles: one id in two files is refused; asked-for c that cannot be fitted is an error
  const std::string head = "id,clay_thickness_m,fault_trace_length_m,d_over_lf,thickness_m\n";
  const std::string p1 = write("p1.csv", head + "a,0.1,0.6,0.25,0.01\na,0.1,0.6,0.5,0.008\n");
  const std::string p2 = write("p2.csv", head + "a,0.1,0.6,0.25,0.01\n");
  r = run("calibrate fit --table '" + cases + "' --profiles '" + p1 + "' --profiles '" + p2 +
          "' --out '" + path("f.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("profile id \"a\" is also in"), std::string::npos) << r.err;
  const std::string p0 = write("p0.csv", head + "a,0.1,0.6,0.5,0\n");
  r = run("calibrate fit --table '" + cases + "' --profiles '" + p0 + "' --out '" + path("f.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--profiles: cannot fit c of Eq. 1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("f.json")));
}
