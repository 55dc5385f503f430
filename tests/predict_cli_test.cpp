// `smear predict` through the real binary: the docs/design/MODELS.md example, outputs, --help, the
// calibration options, every class of bad input (exit 2, file + JSON path + range in the
// message, no output file left) and the no-smear cases (exit 0 with a reason).
#include <gtest/gtest.h>

#include "support/cli_fixture.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using smear::test::CliResult;
using smear::test::slurp;

class PredictCli : public smear::test::CliTest {};

const char* kStrat = R"({"layers":[
  {"name":"upper sand","thickness_m":20,"lithology":"sand","friction_angle_deg":35,"vshale":0.1},
  {"name":"clay A","thickness_m":10,"lithology":"clay","friction_angle_deg":12,"vshale":0.8},
  {"name":"lower sand","thickness_m":30,"lithology":"sand","friction_angle_deg":35,"vshale":0.15}]})";
const char* kFault = R"({"throw_m":50,"dip_deg":70,"depth_top_m":1200,"max_burial_m":2500})";

}  // namespace

TEST_F(PredictCli, ModelsExampleToStdout) {
  const auto r = run("predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                     example("fault.json") + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["calibrated"], false);
  EXPECT_EQ(j["k"], 1.0);
  ASSERT_EQ(j["beds"].size(), 1u);
  const auto& b = j["beds"][0];
  EXPECT_EQ(b["name"], "clay A");
  EXPECT_NEAR(b["theta_clay_deg"].get<double>(), 51.0, 1e-9);
  EXPECT_NEAR(b["theta_sand_deg"].get<double>(), 62.5, 1e-9);
  EXPECT_NEAR(b["unstable_volume_m2"].get<double>(), 28.92, 0.005);
  EXPECT_NEAR(b["fault_trace_length_m"].get<double>(), 63.85, 0.005);
  EXPECT_NEAR(b["smear_thickness_mean_m"].get<double>(), 0.4530, 0.00005);
  EXPECT_NEAR(b["ssf"].get<double>(), 5.0, 1e-12);
  EXPECT_EQ(b["continuous"], false);
  ASSERT_EQ(j["stations"].size(), 200u);
  for (const char* key : {"depth_m", "distance_m", "sgr_pct", "csp", "smear_thickness_m",
                          "juxtaposition", "afpd_bar", "column_height_m"}) {
    EXPECT_TRUE(j["stations"][0].contains(key)) << key;
  }
}

TEST_F(PredictCli, SeedAndThreadsNeedSamples) {
  // Alone they change nothing; they were accepted silently (helper qa).
  for (const char* extra : {" --seed 3", " --threads 2"}) {
    const auto r = run("predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                       example("fault.json") + "'" + extra);
    EXPECT_EQ(r.code, 2) << extra;
    EXPECT_NE(r.err.find("requires --samples"), std::string::npos) << r.err;
  }
}

TEST_F(PredictCli, TheResultSaysWhatTheColumnHeightsWereComputedWith) {
  // The densities, burial and g behind afpd_bar and column_height_m were not in the output,
  // so a gas run could not be told from an oil run (helper qa). Defaults are written too.
  const auto strat = example("stratigraphy.json");
  const auto f = dir_ / "gas.json";
  {
    std::ofstream(f) << R"({"throw_m": 50, "dip_deg": 70, "depth_top_m": 1200, "max_burial_m": 3100,
                          "water_density_kg_m3": 1100, "hydrocarbon_density_kg_m3": 250})";
  }
  auto r = run("predict --strat '" + strat + "' --fault '" + f.string() + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["depth_top_m"], 1200.0);
  EXPECT_EQ(j["max_burial_m"], 3100.0);
  EXPECT_EQ(j["water_density_kg_m3"], 1100.0);
  EXPECT_EQ(j["hydrocarbon_density_kg_m3"], 250.0);
  EXPECT_EQ(j["gravity_m_s2"], 9.81);
  // h = AFPD·1e5 / ((ρw − ρhc) g) at every station, from the written values alone
  for (const auto& st : j["stations"])
    EXPECT_NEAR(st["column_height_m"].get<double>(),
                st["afpd_bar"].get<double>() * 1e5 / ((1100.0 - 250.0) * 9.81),
                1e-9 * st["column_height_m"].get<double>());
  {
    std::ofstream(f) << R"({"throw_m": 50})";
  }
  r = run("predict --strat '" + strat + "' --fault '" + f.string() + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["depth_top_m"], 0.0);
  EXPECT_EQ(j["max_burial_m"], 0.0);
  EXPECT_EQ(j["water_density_kg_m3"], 1030.0);
  EXPECT_EQ(j["hydrocarbon_density_kg_m3"], 700.0);
}

TEST_F(PredictCli, NegativeZeroIsWrittenAsZeroInTheCsvToo) {
  // "vshale": -0.0 with throw 0 gave sgr_pct "-0" in the CSV (JSON already wrote 0; helper qa).
  const auto s = dir_ / "s.json", f = dir_ / "f.json", csv = dir_ / "t.csv";
  {
    std::ofstream(s) << R"({"layers": [
      {"name": "a", "thickness_m": 10, "lithology": "sand", "friction_angle_deg": 30, "vshale": -0.0},
      {"name": "c", "thickness_m": 5, "lithology": "clay", "friction_angle_deg": 10, "vshale": 0.9},
      {"name": "b", "thickness_m": 10, "lithology": "sand", "friction_angle_deg": 30, "vshale": -0.0}]})";
    std::ofstream(f) << R"({"throw_m": 0, "dip_deg": 60, "stations": 20})";
  }
  const auto r = run("predict --strat '" + s.string() + "' --fault '" + f.string() +
                     "' --uncalibrated --csv '" + csv.string() + "' --out '" + (dir_ / "r.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string table = slurp(csv);
  for (const char* minus_zero : {",-0,", "\n-0,", ",-0\n"})
    EXPECT_EQ(table.find(minus_zero), std::string::npos) << minus_zero << " in\n" << table;
  EXPECT_NE(table.find(",0,"), std::string::npos) << table;
}

TEST_F(PredictCli, OutAndCsvFiles) {
  const auto out = dir_ / "r.json", csv = dir_ / "s.csv";
  const auto r = run("predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                     example("fault.json") + "' --uncalibrated --out '" + out.string() +
                     "' --csv '" + csv.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(nlohmann::json::accept(slurp(out)));
  const std::string table = slurp(csv);
  EXPECT_EQ(table.rfind("depth_m,distance_m,sgr_pct,csp,smear_thickness_m,juxtaposition", 0), 0u);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 201);
  EXPECT_NE(table.find(",sand-clay,"), std::string::npos);
}

TEST_F(PredictCli, HelpShowsAnExample) {
  const auto r = run("predict --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Example:"), std::string::npos);
  EXPECT_NE(r.out.find("data/examples/stratigraphy.json"), std::string::npos);
}

TEST_F(PredictCli, CalibrationFileSetsK) {
  const auto cal = write("cal.json", R"({"schema":"smear-calibration/1","k":2,"k_ci95":[1.5,2.5],
      "r2":0.9,"n_cases":3,"method":"test","provenance":{"by":"test"}})");
  const auto r = run("predict --strat '" + write("s.json", kStrat) + "' --fault '" +
                     write("f.json", kFault) + "' --calibration '" + cal + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["calibrated"], true);
  EXPECT_EQ(j["k"], 2.0);
  EXPECT_EQ(j["calibration"]["source"], cal);
  EXPECT_NEAR(j["beds"][0]["smear_thickness_mean_m"].get<double>(), 2 * 0.452958, 1e-5);
  EXPECT_EQ(j["calibration"]["r2"], 0.9);
  EXPECT_EQ(j["calibration"]["n_cases"], 3);
  EXPECT_FALSE(j["calibration"].contains("warning"));
  // A poor fit is passed on to the user as a warning.
  const auto poor = write("poor.json", R"({"schema":"smear-calibration/1","k":2,"r2":0.09})");
  const auto rp = run("predict --strat '" + write("s.json", kStrat) + "' --fault '" +
                      write("f.json", kFault) + "' --calibration '" + poor + "'");
  ASSERT_EQ(rp.code, 0) << rp.err;
  const auto jp = nlohmann::json::parse(rp.out);
  EXPECT_NE(jp["calibration"]["warning"].get<std::string>().find("provisional"), std::string::npos);
  EXPECT_NE(rp.err.find("smear predict: warning: the calibration fits its cases poorly"), std::string::npos)
      << rp.err;  // on the terminal too
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  // --uncalibrated with --calibration is a usage error.
  const auto both = run("predict --strat '" + write("s.json", kStrat) + "' --fault '" +
                        write("f.json", kFault) + "' --calibration '" + cal + "' --uncalibrated");
  EXPECT_EQ(both.code, 2);
}

TEST_F(PredictCli, OtherExamplesRun) {
  for (const char* name : {"multibed", "growth"}) {
    const auto r =
        run("predict --strat '" + example(std::string(name) + "_stratigraphy.json") +
            "' --fault '" + example(std::string(name) + "_fault.json") + "' --uncalibrated");
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GE(j["beds"].size(), 1u);
    for (const auto& b : j["beds"]) EXPECT_GT(b["smear_thickness_mean_m"].get<double>(), 0.0);
  }
}

TEST_F(PredictCli, NoClayIsNotAnError) {
  const auto r =
      run("predict --strat '" + write("s.json", R"({"layers":[{"thickness_m":10,"lithology":"sand"},
                                                   {"thickness_m":5,"vshale":0.2}]})") +
          "' --fault '" + write("f.json", R"({"throw_m":3})") + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["beds"].empty());
  EXPECT_NE(j["notes"].dump().find("no clay source beds"), std::string::npos);
}

TEST_F(PredictCli, ClayNotWeakerIsNotAnError) {
  const auto r = run("predict --strat '" + write("s.json", R"({"layers":[
                        {"name":"s1","thickness_m":10,"lithology":"sand","friction_angle_deg":30},
                        {"name":"c","thickness_m":5,"lithology":"clay","friction_angle_deg":30},
                        {"name":"s2","thickness_m":10,"lithology":"sand","friction_angle_deg":30}]})") +
                     "' --fault '" + write("f.json", R"({"throw_m":3})") + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["beds"].size(), 1u);
  EXPECT_EQ(j["beds"][0]["smear_thickness_mean_m"], 0.0);
  EXPECT_EQ(j["beds"][0]["continuous"], false);
  EXPECT_NE(j["beds"][0]["note"].get<std::string>().find("not weaker"), std::string::npos);
}

struct BadCase {
  const char* label;
  const char* strat;                // nullptr: the good stratigraphy
  const char* fault;                // nullptr: the good fault
  const char* calibration;          // nullptr: --uncalibrated
  std::vector<std::string> expect;  // substrings of stderr; "@" is replaced by the bad file
};

TEST_F(PredictCli, EveryClassOfBadInputExits2WithFilePathAndRange) {
  const std::vector<BadCase> cases = {
      {"unknown layer key",
       R"({"layers":[{"thickness_m":1,"lithology":"sand","frction_angle_deg":3}]})",
       nullptr,
       nullptr,
       {"@: layers[0].frction_angle_deg: unknown key"}},
      {"unknown root key", R"({"layer":[]})", nullptr, nullptr, {"@: layer: unknown key"}},
      {"unknown fault key", nullptr, R"({"throw_m":5,"dip":70})", nullptr, {"@: dip: unknown key"}},
      {"wrong type",
       R"({"layers":[{"thickness_m":"ten","lithology":"sand"}]})",
       nullptr,
       nullptr,
       {"@: layers[0].thickness_m: expected a number, got a string"}},
      {"out of range friction",
       R"({"layers":[{"thickness_m":1,"lithology":"sand"},{"thickness_m":1,"lithology":"sand"},
                     {"thickness_m":1,"lithology":"clay","friction_angle_deg":95}]})",
       nullptr,
       nullptr,
       {"@: layers[2].friction_angle_deg: 95 is outside [0, 90)"}},
      {"out of range vshale",
       R"({"layers":[{"thickness_m":1,"vshale":1.5}]})",
       nullptr,
       nullptr,
       {"@: layers[0].vshale: 1.5 is outside [0, 1]"}},
      {"zero thickness",
       R"({"layers":[{"thickness_m":0,"lithology":"sand"}]})",
       nullptr,
       nullptr,
       {"@: layers[0].thickness_m: 0 is outside [1e-06, 100000]"}},
      {"negative throw",
       nullptr,
       R"({"throw_m":-1})",
       nullptr,
       {"@: throw_m: -1 is outside [0, 100000]"}},
      {"zero dip",
       nullptr,
       R"({"throw_m":1,"dip_deg":0})",
       nullptr,
       {"@: dip_deg: 0 is outside (0, 90]"}},
      {"dip so small that Lf overflows",
       nullptr,
       R"({"throw_m":1,"dip_deg":1e-300})",
       nullptr,
       {"@: dip_deg: 1e-300 is too small", "(0, 90]"}},
      {"stations",
       nullptr,
       R"({"throw_m":1,"stations":1})",
       nullptr,
       {"@: stations: 1 is outside [2, 100000]"}},
      {"densities",
       nullptr,
       R"({"throw_m":1,"hydrocarbon_density_kg_m3":1100})",
       nullptr,
       {"@: hydrocarbon_density_kg_m3:", "below the water density"}},
      {"water density below the default hydrocarbon density: the water key is named",
       nullptr,
       R"({"throw_m":1,"water_density_kg_m3":600})",
       nullptr,
       {"@: water_density_kg_m3: water density 600 kg/m3 must be above the hydrocarbon density, 700"}},
      {"water density in g/cm3 (an infinite column height with 1e-305)",
       nullptr,
       R"({"throw_m":1,"water_density_kg_m3":1.03,"hydrocarbon_density_kg_m3":0.7})",
       nullptr,
       {"@: water_density_kg_m3: 1.03 is outside [500, 2000]"}},
      {"missing thickness",
       R"({"layers":[{"lithology":"sand"}]})",
       nullptr,
       nullptr,
       {"@: layers[0].thickness_m: required key is missing"}},
      {"missing throw",
       nullptr,
       R"({"dip_deg":60})",
       nullptr,
       {"@: throw_m: required key is missing"}},
      {"missing layers", R"({})", nullptr, nullptr, {"@: layers: required key is missing"}},
      {"missing hanging wall",
       R"({"footwall":[{"thickness_m":1,"lithology":"sand"}]})",
       nullptr,
       nullptr,
       {"@: hanging_wall: required key is missing"}},
      {"empty layers",
       R"({"layers":[]})",
       nullptr,
       nullptr,
       {"@: layers: needs at least 1 entry, got 0"}},
      {"neither lithology nor vshale",
       R"({"layers":[{"thickness_m":1}]})",
       nullptr,
       nullptr,
       {"@: layers[0]: give \"lithology\""}},
      {"bad lithology",
       R"({"layers":[{"thickness_m":1,"lithology":"granite"}]})",
       nullptr,
       nullptr,
       {"@: layers[0].lithology: \"granite\" is not one of: sand, clay"}},
      {"duplicate clay name",
       R"({"layers":[{"name":"c","thickness_m":1,"lithology":"clay"},{"name":"c","thickness_m":1,"lithology":"clay"}]})",
       nullptr,
       nullptr,
       {"@: layers[1]: clay layer name 'c' is used twice"}},
      {"layers and both walls",
       R"({"layers":[{"thickness_m":1,"lithology":"sand"}],"footwall":[{"thickness_m":1,"lithology":"sand"}],
           "hanging_wall":[{"thickness_m":1,"lithology":"sand"}]})",
       nullptr,
       nullptr,
       {"@: layers: not used when both"}},
      {"root not an object",
       R"([1,2])",
       nullptr,
       nullptr,
       {"@: (root): expected an object, got an array"}},
      {"layer not an object",
       R"({"layers":[3]})",
       nullptr,
       nullptr,
       {"@: layers[0]: expected an object, got a number"}},
      {"not JSON", R"({"layers": [)", nullptr, nullptr, {"@: not valid JSON"}},
      {"not JSON fault", nullptr, "throw = 5", nullptr, {"@: not valid JSON"}},
      {"number overflow (fuzzer finding)",
       nullptr,
       R"({"throw_m":1e400})",
       nullptr,
       {"@: throw_m: not valid JSON: number overflow parsing '1e400'"}},
      {"number overflow in an array",
       R"({"layers":[{"thickness_m":5,"lithology":"sand"},{"thickness_m":-2e999,"lithology":"clay"}]})",
       nullptr,
       nullptr,
       {"@: layers[1].thickness_m: not valid JSON: number overflow"}},
      {"calibration schema",
       nullptr,
       nullptr,
       R"({"schema":"other/2","k":1})",
       {"@: schema: \"other/2\" is not \"smear-calibration/1\""}},
      {"calibration k",
       nullptr,
       nullptr,
       R"({"schema":"smear-calibration/1","k":0})",
       {"@: k: 0 is outside (0, 1000000]"}},
      {"calibration unknown key",
       nullptr,
       nullptr,
       R"({"schema":"smear-calibration/1","k":1,"kk":2})",
       {"@: kk: unknown key"}},
      {"calibration ci",
       nullptr,
       nullptr,
       R"({"schema":"smear-calibration/1","k":1,"k_ci95":[2,1]})",
       {"@: k_ci95: lo 2 is above hi 1"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.label);
    const std::string strat = write("strat.json", c.strat ? c.strat : kStrat);
    const std::string fault = write("fault.json", c.fault ? c.fault : kFault);
    std::string cal_arg = "--uncalibrated", bad = c.strat ? strat : fault;
    if (c.calibration) {
      bad = write("cal.json", c.calibration);
      cal_arg = "--calibration '" + bad + "'";
    }
    const auto out = dir_ / "out.json", csv = dir_ / "out.csv";
    const auto r = run("predict --strat '" + strat + "' --fault '" + fault + "' " + cal_arg +
                       " --out '" + out.string() + "' --csv '" + csv.string() + "'");
    EXPECT_EQ(r.code, 2) << r.err;
    for (std::string e : c.expect) {
      if (auto at = e.find('@'); at != std::string::npos) e.replace(at, 1, bad);
      EXPECT_NE(r.err.find(e), std::string::npos) << "stderr: " << r.err << "\nwanted: " << e;
    }
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(csv));
    for (const auto& entry : fs::directory_iterator(dir_)) {  // no temporary left behind
      EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos);
    }
  }
}

TEST_F(PredictCli, UnreadableFilesAndBadOutputDirectory) {
  auto r = run("predict --strat '" + (dir_ / "missing.json").string() + "' --fault '" +
               write("f.json", kFault) + "' --uncalibrated");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.json: cannot open file for reading"), std::string::npos) << r.err;
  r = run("predict --strat '" + write("s.json", kStrat) + "' --fault '" + write("f.json", kFault) +
          "' --uncalibrated --out '" + (dir_ / "no" / "such" / "r.json").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = run("predict --fault '" + write("f.json", kFault) + "'");  // --strat is required
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--strat"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(see `smear predict --help`)"), std::string::npos) << r.err;  // names the command
}

TEST_F(PredictCli, DipBelowOneDegreeIsAFault) {
  // docs/design/MODELS.md: 0 < dip <= 90. Lf = (throw + Tc)/sin(dip) = 60 / sin(0.5 deg) = 6875.58 m.
  const auto r = run("predict --strat '" + write("s.json", kStrat) + "' --fault '" +
                     write("f.json", R"({"throw_m":50,"dip_deg":0.5})") + "' --uncalibrated");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto b = nlohmann::json::parse(r.out)["beds"][0];
  EXPECT_NEAR(b["fault_trace_length_m"].get<double>(), 60.0 / std::sin(0.5 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(b["smear_thickness_mean_m"].get<double>(), 28.9217 / 6875.5808, 1e-6);
}

TEST_F(PredictCli, OutputThroughASymlinkAndIntoSpecialFiles) {
  // A symbolic link keeps pointing at its file, which gets the result; a special file is
  // written into, not replaced: a full device is a write error (exit 1), not a success.
  const std::string s = write("s.json", kStrat), f = write("f.json", kFault);
  const auto target = dir_ / "target.json", link = dir_ / "link.json";
  { std::ofstream(target) << "old"; }
  fs::create_symlink(target, link);
  auto r = run("predict --strat '" + s + "' --fault '" + f + "' --uncalibrated --out '" + link.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_TRUE(nlohmann::json::accept(slurp(target)));
  // a dangling link: its target is created and the link kept
  const auto dangling = dir_ / "dangling.json", missing = dir_ / "not-yet.json";
  fs::create_symlink(missing, dangling);
  r = run("predict --strat '" + s + "' --fault '" + f + "' --uncalibrated --out '" + dangling.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dangling)));
  EXPECT_TRUE(nlohmann::json::accept(slurp(missing)));
  if (fs::is_character_file("/dev/full")) {
    r = run("predict --strat '" + s + "' --fault '" + f + "' --uncalibrated --out /dev/full");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("smear: error: /dev/full: write failed"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
    // help and version texts that cannot be written are failures too (they exited 0)
    for (const char* args : {"--help", "predict --help", "--version"}) {
      const int status = std::system(
          ("'" + std::string(SMEAR_EXE) + "' " + args + " > /dev/full 2>/dev/null").c_str());
      EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << args;
    }
  }
}

TEST_F(PredictCli, ADirectoryAsInputIsNamedAsSuch) {
  const auto r = run("predict --strat '" + dir_.string() + "' --fault '" + write("f.json", kFault) + "' --uncalibrated");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is a directory, not a JSON file"), std::string::npos) << r.err;
}

TEST_F(PredictCli, EmptyOutputPathsAndBadSeedsAreRefused) {
  // An empty --out/--csv/--plot used to mean "standard output" or "no file", silently; a
  // negative or over-long seed wrapped round or saturated (found by helper qa).
  const std::string base =
      "predict --strat '" + example("stratigraphy.json") + "' --fault '" + example("fault.json") + "'";
  for (const char* opt : {"--out", "--csv", "--plot"}) {
    const auto r = run(base + " " + opt + " ''");
    EXPECT_EQ(r.code, 2) << opt << ": " << r.err;
    EXPECT_NE(r.err.find("the path is empty"), std::string::npos) << opt << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << opt;
  }
  // an empty --calibration silently meant "the default calibration", and an empty --strat
  // was reported without the option's name (helper qa)
  const auto cal = run(base + " --calibration ''");
  EXPECT_EQ(cal.code, 2) << cal.err;
  EXPECT_NE(cal.err.find("--calibration: the path is empty"), std::string::npos) << cal.err;
  const auto st = run("predict --strat '' --fault '" + example("fault.json") + "'");
  EXPECT_EQ(st.code, 2) << st.err;
  EXPECT_NE(st.err.find("--strat: the path is empty"), std::string::npos) << st.err;
  for (const char* seed : {"-1", "-5", "99999999999999999999999", "9007199254740992", "1.5", "x"}) {
    const auto r = run(base + " --samples 1 --seed " + seed);
    EXPECT_EQ(r.code, 2) << seed << ": " << r.err;
    EXPECT_NE(r.err.find("9007199254740991"), std::string::npos) << seed << ": " << r.err;
  }
  EXPECT_EQ(run(base + " --samples 1 --seed 9007199254740991").code, 0);
  EXPECT_EQ(run(base + " --samples 1 --seed 0").code, 0);
}

TEST_F(PredictCli, AnEndlessOrHugeInputIsRefusedNotReadUntilMemoryRunsOut) {
  // /dev/zero was read without a limit (2.5 GB after 20 s; helper qa): its first chunk holds
  // a NUL byte, so it is refused at once.
  const auto z = run("predict --strat /dev/zero --fault '" + example("fault.json") + "'");
  EXPECT_EQ(z.code, 2) << z.err;
  EXPECT_NE(z.err.find("/dev/zero: not valid JSON: a NUL byte at offset 0"), std::string::npos) << z.err;
}

TEST_F(PredictCli, FiguresComeFromTheFigureLibraryLoadedOnlyWhenOneIsDrawn) {
  // libsmear_figures.so (Cairo) is loaded on the first figure; an executable without it
  // still predicts, and a figure then fails as an incomplete installation (exit 1), with
  // nothing written.
  const auto lone = dir_ / "lone";
  fs::create_directories(lone);
  fs::copy_file(SMEAR_EXE, lone / "smear");
  const std::string args = " predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                           example("fault.json") + "' --uncalibrated --out '" + path("r.json") + "'";
  const std::string exe = "'" + (lone / "smear").string() + "'";
  EXPECT_EQ(std::system((exe + args + " 2>/dev/null").c_str()), 0);
  EXPECT_TRUE(fs::exists(path("r.json")));
  fs::remove(path("r.json"));
  const int status = std::system((exe + args + " --plot '" + path("p.png") + "' 2>'" + path("err.txt") + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp(path("err.txt")).find("smear: error: cannot load the figure library libsmear_figures.so"),
            std::string::npos)
      << slurp(path("err.txt"));
  EXPECT_NE(slurp(path("err.txt")).find("it must lie beside the smear executable"), std::string::npos)
      << slurp(path("err.txt"));
  EXPECT_EQ(slurp(path("err.txt")).find("internal error"), std::string::npos) << slurp(path("err.txt"));
  EXPECT_FALSE(fs::exists(path("r.json")));
  EXPECT_FALSE(fs::exists(path("p.png")));
  // the shipped executable draws it
  const auto drawn = run(args.substr(1) + " --plot '" + path("p.png") + "'");
  EXPECT_EQ(drawn.code, 0) << drawn.err;
  EXPECT_GT(fs::file_size(path("p.png")), 1000u);
}

TEST_F(PredictCli, UnknownCommandWordIsNamed) {
  auto r = run("figures");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown command 'figures'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("smear: error: smear: "), std::string::npos) << r.err;  // the prefix once
  EXPECT_NE(r.err.find("predict"), std::string::npos) << r.err;
  r = run("sdem foo");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("smear sdem: unknown command 'foo'"), std::string::npos) << r.err;
  // a command word that needs one of its own (helper qa: "A subcommand is required")
  r = run("calibrate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("smear calibrate: give one of its commands (plan, run, fit"), std::string::npos) << r.err;
  r = run("sdem");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("smear sdem: give one of its commands (settle, biaxial"), std::string::npos) << r.err;
  r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give a command (predict, triangle"), std::string::npos) << r.err;
}

TEST_F(PredictCli, StandardOutputThatFailsOrIsAPipeIsHandled) {
  // helper qa, 13 Dec: a result printed into a full disk exited 0; --out /dev/stdout on a
  // pipe was refused (the link ends in "pipe:[N]"); a failed --csv left --out's file behind.
  const std::string args = " predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                           example("fault.json") + "'";
  auto sh = [](const std::string& cmd) {
    const int status = std::system(("sh -c \"" + cmd + "\" 2>/dev/null").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  const std::string exe = std::string("'") + SMEAR_EXE + "'";
  EXPECT_EQ(sh(exe + args + " > /dev/full"), 1);
  EXPECT_EQ(sh(exe + args + " >&-"), 1);
  const std::string piped = path("piped.json");
  EXPECT_EQ(sh(exe + args + " --out /dev/stdout | cat > '" + piped + "'"), 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(piped))["beds"].size(), 1u);
  const auto r = run(args.substr(1) + " --out '" + path("r.json") + "' --csv /dev/full");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("r.json")));
}

TEST_F(PredictCli, SamplesWithoutAnUncertainInputSaySo) {
  const auto r = run("predict --strat '" + example("stratigraphy.json") + "' --fault '" +
                     example("fault.json") + "' --samples 10");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["uncertainty"]["notes"].size(), 1u);
  EXPECT_NE(j["uncertainty"]["notes"][0].get<std::string>().find("no input is uncertain"), std::string::npos);
}
