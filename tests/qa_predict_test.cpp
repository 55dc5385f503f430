// Helper qa: regressions for what a demanding user found in `smear predict` / `smear triangle`
// (hand-checked numbers, hostile inputs, outputs), through the real binary.
#include <gtest/gtest.h>

#include "support/cli_fixture.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using smear::test::slurp;

class QaPredict : public smear::test::CliTest {
 protected:
  /// Exit code of `smear ARGS`; stderr into *err when given.
  int run(const std::string& args, std::string* err = nullptr) const {
    const auto r = CliTest::run(args);
    if (err) *err = r.err;
    return r.code;
  }
  /// Files in the test directory other than the ones the test wrote or the captured streams.
  int leftovers(int expected) const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) (void)e, ++n;
    return n - expected - 2;
  }
};

const char* kStrat = R"({"layers":[
  {"name":"upper sand","thickness_m":20,"lithology":"sand","friction_angle_deg":35,"vshale":0.1},
  {"name":"clay A","thickness_m":10,"lithology":"clay","friction_angle_deg":12,"vshale":0.8},
  {"name":"lower sand","thickness_m":30,"lithology":"sand","friction_angle_deg":35,"vshale":0.15}]})";

}  // namespace

// Stations every 10 m from 1200 to 1310: station 8 lies exactly at the base of the hanging-wall
// cutoff (1280 m). The profile's end value there, by hand: T̄ = 0.4529584 m, Lf = 60/sin 70°,
// a = 5 m, A = T̄·Lf/(2(1 + ln(Lf/a))), T = A(1/Lf + 1/a) = 0.879209 m (was 0: rounding).
// Station 3 (1230 m): SGR 24 % (both windows 12 m of shale in 50 m), CSP = 100/5 + 100/(40/sin 70°)
// = 22.3492, AFPD = 10^(24/27 − 0.5) = 2.44844 bar (burial 2500 m < 3 km).
TEST_F(QaPredict, HandCheckedStationsIncludingTheCutoffBase) {
  const auto s = write("s.json", kStrat);
  const auto f = write("f.json", R"({"throw_m":50,"dip_deg":70,"depth_top_m":1200,
                                     "max_burial_m":2500,"stations":12})");
  ASSERT_EQ(run("predict --uncalibrated --strat '" + s + "' --fault '" + f + "' --out '" +
                (dir_ / "r.json").string() + "'"),
            0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "r.json"));
  const double pi = std::acos(-1.0), lf = 60.0 / std::sin(70 * pi / 180), tm = 0.4529584407;
  const double amp = tm * lf / (2 * (1 + std::log(lf / 5)));
  EXPECT_DOUBLE_EQ(j["stations"][8]["depth_m"].get<double>(), 1280.0);
  EXPECT_NEAR(j["stations"][8]["smear_thickness_m"].get<double>(), amp * (1 / lf + 1 / 5.0), 1e-8);
  EXPECT_NEAR(j["stations"][3]["sgr_pct"].get<double>(), 24.0, 1e-9);
  EXPECT_NEAR(j["stations"][3]["csp"].get<double>(), 20 + 100 / (40 / std::sin(70 * pi / 180)),
              1e-9);
  EXPECT_NEAR(j["stations"][3]["afpd_bar"].get<double>(), std::pow(10.0, 24.0 / 27 - 0.5), 1e-9);
}

// Vcl-only layers, burial constant 0.25 (3100 m) and 0 (3660 m), by hand: sh1 (Vcl 0.6 -> φ 10°)
// between s1 (Vcl 0.1 -> 32°) and s2 (Vcl 0.3 -> 32 − 22·0.1/0.3 = 24.667°); the window holds
// 60 m of each: φs 28.333°, θs 59.1667°, V = (cot 50° − cot 59.1667°)·400 = 96.8765 m².
TEST_F(QaPredict, VshaleOnlyLayersAndBurialConstants) {
  const auto s = write("s.json", R"({"layers":[{"name":"s1","thickness_m":50,"vshale":0.1},
    {"name":"sh1","thickness_m":20,"vshale":0.6},{"name":"s2","thickness_m":100,"vshale":0.3},
    {"name":"sh2","thickness_m":30,"vshale":0.45},{"name":"s3","thickness_m":300,"vshale":0.05}]})");
  const auto f = write("f.json", R"({"throw_m":60,"dip_deg":60,"depth_top_m":3100,"stations":100,
    "water_density_kg_m3":1100,"hydrocarbon_density_kg_m3":250})");
  ASSERT_EQ(run("predict --uncalibrated --strat '" + s + "' --fault '" + f + "' --out '" +
                (dir_ / "r.json").string() + "'"),
            0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "r.json"));
  const auto& b = j["beds"][0];
  EXPECT_NEAR(b["theta_sand_deg"].get<double>(), 45 + 85.0 / 6, 1e-9);
  EXPECT_NEAR(b["unstable_volume_m2"].get<double>(), 96.8764805803, 1e-8);
  EXPECT_NEAR(j["beds"][1]["phi_clay_deg"].get<double>(), 32 - 22 * 0.25 / 0.3, 1e-9);
  EXPECT_NEAR(j["stations"][0]["afpd_bar"].get<double>(), std::pow(10.0, 10.0 / 27 - 0.25), 1e-9);
  EXPECT_NEAR(j["stations"][99]["afpd_bar"].get<double>(), std::pow(10.0, 5.0 / 27), 1e-9);
  EXPECT_NEAR(j["stations"][0]["column_height_m"].get<double>(),
              std::pow(10.0, 10.0 / 27 - 0.25) * 1e5 / (850 * 9.81), 1e-9);
}

TEST_F(QaPredict, DuplicateKeysAndDeepNestingAreErrorsNotCrashes) {
  const auto f = write("f.json", R"({"throw_m":10,"dip_deg":60})");
  std::string err;
  const auto dup = write("dup.json", R"({"layers":[{"name":"s","thickness_m":-5,"thickness_m":10,
                                         "lithology":"sand"}]})");
  EXPECT_EQ(run("predict --uncalibrated --strat '" + dup + "' --fault '" + f + "'", &err), 2);
  EXPECT_NE(err.find("dup.json: layers[0].thickness_m: duplicate key"), std::string::npos) << err;
  const auto deep = write("deep.json", "{\"layers\":" + std::string(100000, '[') +
                                           std::string(100000, ']') + "}");
  EXPECT_EQ(run("predict --uncalibrated --strat '" + deep + "' --fault '" + f + "'", &err), 2);
  EXPECT_NE(err.find("deep.json: layers[0][0]"), std::string::npos) << err.substr(0, 200);
  EXPECT_NE(err.find("nested deeper than 100 levels"), std::string::npos);
}

TEST_F(QaPredict, OutputsMustNotOverwriteInputsOrOutliveAFailedRun) {
  const auto s = write("s.json", kStrat);
  const auto f = write("f.json", R"({"throw_m":50,"dip_deg":70})");
  std::string err;
  EXPECT_EQ(run("predict --uncalibrated --strat '" + s + "' --fault '" + f + "' --out '" + s + "'",
                &err),
            2);
  EXPECT_NE(err.find("is also an input"), std::string::npos) << err;
  EXPECT_EQ(slurp(s), kStrat);
  // A figure that cannot be written is found before anything is written (exit 2), and no
  // --out/--csv file is left (before: exit 1 with r.json already in place).
  EXPECT_EQ(run("predict --uncalibrated --strat '" + s + "' --fault '" + f + "' --out '" +
                    (dir_ / "r.json").string() + "' --plot /proc/smear-qa.png",
                &err),
            2);
  EXPECT_NE(err.find("--plot /proc/smear-qa.png: cannot create"), std::string::npos) << err;
  EXPECT_EQ(run("predict --uncalibrated --strat '" + s + "' --fault '" + f +
                    "' --out /proc/smear-qa.json",
                &err),
            2);
  EXPECT_EQ(leftovers(2), 0);
}

TEST_F(QaPredict, CsvHasPercentileColumnsWithSamples) {
  const auto s = write("s.json", R"({"layers":[
    {"name":"upper sand","thickness_m":20,"lithology":"sand","friction_angle_deg":35,"vshale":0.1},
    {"name":"clay A","thickness_m":{"dist":"uniform","min":8,"max":12},"lithology":"clay",
     "friction_angle_deg":12,"vshale":0.8},
    {"name":"lower sand","thickness_m":30,"lithology":"sand","friction_angle_deg":35,"vshale":0.15}]})");
  const auto f = write("f.json", R"({"throw_m":50,"dip_deg":70,"stations":20})");
  const auto csv = dir_ / "st.csv", json = dir_ / "r.json";
  ASSERT_EQ(run("predict --uncalibrated --samples 300 --seed 3 --strat '" + s + "' --fault '" + f +
                "' --csv '" + csv.string() + "' --out '" + json.string() + "'"),
            0);
  std::istringstream lines(slurp(csv));
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "depth_m,distance_m,sgr_pct,csp,smear_thickness_m,juxtaposition,afpd_bar,"
            "column_height_m,p10_sgr_pct,p50_sgr_pct,p90_sgr_pct");
  const auto j = nlohmann::json::parse(slurp(json));
  int n = 0;
  while (std::getline(lines, row)) {
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 11u) << row;
    const auto& st = j["stations"][n];
    EXPECT_NEAR(std::stod(cells[8]), st["p10_sgr_pct"].get<double>(), 1e-8);
    EXPECT_NEAR(std::stod(cells[9]), st["p50_sgr_pct"].get<double>(), 1e-8);
    EXPECT_NEAR(std::stod(cells[10]), st["p90_sgr_pct"].get<double>(), 1e-8);
    EXPECT_LE(std::stod(cells[8]), std::stod(cells[10]));
    ++n;
  }
  EXPECT_EQ(n, 20);
  // Without --samples the table keeps its 8 columns.
  ASSERT_EQ(run("predict --uncalibrated --strat '" + write("s2.json", kStrat) + "' --fault '" + f +
                "' --csv '" + csv.string() + "' --out '" + json.string() + "'"),
            0);
  std::istringstream plain(slurp(csv));
  std::getline(plain, header);
  EXPECT_EQ(header,
            "depth_m,distance_m,sgr_pct,csp,smear_thickness_m,juxtaposition,afpd_bar,column_height_m");
}

TEST_F(QaPredict, TriangleRefusesHugeStratigraphiesAndInputsAsOutput) {
  std::string layers = "{\"layers\":[";
  for (int i = 0; i < 1001; ++i) {
    layers += std::string(i ? "," : "") + "{\"name\":\"l" + std::to_string(i) +
              "\",\"thickness_m\":1,\"lithology\":\"" + (i % 3 ? "sand" : "clay") + "\"}";
  }
  const auto big = write("big.json", layers + "]}");
  std::string err;
  EXPECT_EQ(run("triangle --uncalibrated --strat '" + big + "' --max-throw 10 --out '" +
                    (dir_ / "t.png").string() + "'",
                &err),
            2);
  EXPECT_NE(err.find("at most 1000"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "t.png"));
}

// A count option given text or a fraction names the option, the value and the allowed range
// (CLI11's Range said "Value abc not in range 1 to 100000000", for a fraction too).
TEST_F(QaPredict, CountOptionsSayTheyWantAWholeNumberInTheirRange) {
  const auto s = write("s.json", kStrat);
  const auto f = write("f.json", R"({"dip_deg":70,"throw_m":60})");
  struct Case {
    std::string args, expect;
  };
  const std::string predict = "predict --uncalibrated --strat '" + s + "' --fault '" + f + "' ";
  const Case cases[] = {
      {predict + "--samples abc", "--samples: value abc is not a whole number: give one in [1, 100000000]"},
      {predict + "--samples 2.5", "--samples: value 2.5 is not a whole number: give one in [1, 100000000]"},
      {predict + "--samples 0", "--samples: value 0 is outside [1, 100000000]"},
      // CLI11 reads a leading zero as octal: 010 ran 8 samples, seed 010 was seed 8
      {predict + "--samples 010",
       "--samples: value 010 has a leading zero: give a whole number in [1, 100000000] without one"},
      {predict + "--samples 10 --seed 010", "--seed: seed 010 is not an integer in [0, 9007199254740991]"},
      {predict + "--samples 10 --threads -1", "--threads: value -1 is outside [0, 1024]"},
      {"sdem biaxial --particles 1e4 --out '" + (dir_ / "r.json").string() + "'",
       "--particles: value 1e4 is not a whole number: give one in [100, 1000000]"},
      {"sdem biaxial --particles 99999999999999999999999 --out '" + (dir_ / "r.json").string() + "'",
       "--particles: value 99999999999999999999999 is outside [100, 1000000]"},
      // real-valued options say it the same way (CLI11's Range: "Value 100 not in range
      // 200.000000 to 4000.000000"; modeller review)
      {"sdem biaxial --strain 0.5 --out '" + (dir_ / "r.json").string() + "'",
       "--strain: value 0.5 is outside [0.01, 0.4]"},
      {"sdem run no-such-case.json --picture-width 100 --out '" + (dir_ / "r").string() + "'",
       "--picture-width: value 100 is outside [200, 4000]"},
      // one parser for every real-valued option (option fuzz): blanks, underflow, overflow,
      // an empty value, and triangle's --max-throw at parse time
      {"sdem run no-such-case.json --picture-width ' 300' --out '" + (dir_ / "r").string() + "'",
       "--picture-width: value  300 is not a number: give a number in [200, 4000]"},
      {"sdem run no-such-case.json --picture-width '' --out '" + (dir_ / "r").string() + "'",
       "--picture-width: the value is empty: give a number in [200, 4000]"},
      {"calibrate run no-such-batch --timeout 1e-400",
       "--timeout: value 1e-400 is too small to represent (it would read as 0)"},
      {"sdem biaxial --cohesion 1e400 --out '" + (dir_ / "r.json").string() + "'",
       "--cohesion: value 1e400 is too large in magnitude: give a number in [0, 1000000000]"},
      {"triangle --strat no-such.json --max-throw 1,5 --out '" + (dir_ / "t.png").string() + "'",
       "--max-throw: value 1,5 is not a number: give a number in (0, 100000]"},
      {"triangle --strat no-such.json --max-throw 0 --out '" + (dir_ / "t.png").string() + "'",
       "--max-throw: value 0 is outside (0, 100000]"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_EQ(run(c.args, &err), 2) << c.args;
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.args << "\n" << err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));
}
