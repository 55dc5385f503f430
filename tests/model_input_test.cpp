// The stratigraphy/fault/calibration loaders: defaults, the NumberReader hook used by the
// probabilistic mode, wall selection and the default-calibration lookup.
#include "support/model_input.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace smear;
using cli::JsonNode;

TEST(ModelInput, DefaultsFromVshaleAreAppliedAndNoted) {
  const auto s = cli::load_stratigraphy(JsonNode::parse(
      R"({"layers":[{"thickness_m":5,"vshale":0.1},{"name":"mud","thickness_m":2,"vshale":0.45},
                    {"thickness_m":3,"lithology":"clay"}]})",
      "s.json"));
  ASSERT_EQ(s.footwall.size(), 3u);
  EXPECT_EQ(s.footwall[0].name, "layer 1");
  EXPECT_EQ(s.footwall[0].lithology, analytic::Lithology::sand);
  EXPECT_DOUBLE_EQ(s.footwall[0].friction_angle_deg, 32.0);
  EXPECT_EQ(s.footwall[1].lithology, analytic::Lithology::clay);  // 0.45 >= 0.4
  EXPECT_NEAR(s.footwall[1].friction_angle_deg, 32.0 - 22.0 * 0.25 / 0.30, 1e-12);
  EXPECT_EQ(s.footwall[2].vshale, 1.0);
  EXPECT_DOUBLE_EQ(s.footwall[2].friction_angle_deg, 10.0);
  EXPECT_EQ(s.footwall[2].cohesion_pa, 0.0);
  EXPECT_EQ(s.hanging_wall.size(), 3u);  // same sequence on both sides
  EXPECT_GE(s.input_notes.size(), 4u);
}

TEST(ModelInput, ClayCutoffIsConfigurable) {
  const auto s = cli::load_stratigraphy(JsonNode::parse(
      R"({"clay_cutoff_vshale":0.5,"layers":[{"thickness_m":2,"vshale":0.45}]})", "s.json"));
  EXPECT_EQ(s.footwall[0].lithology, analytic::Lithology::sand);
}

TEST(ModelInput, SeparateWallsAndOneOverride) {
  const auto both = cli::load_stratigraphy(JsonNode::parse(
      R"({"footwall":[{"thickness_m":1,"lithology":"sand"}],
          "hanging_wall":[{"thickness_m":2,"lithology":"sand"},{"thickness_m":3,"lithology":"clay"}]})",
      "s.json"));
  EXPECT_EQ(both.footwall.size(), 1u);
  EXPECT_EQ(both.hanging_wall.size(), 2u);
  const auto one = cli::load_stratigraphy(JsonNode::parse(
      R"({"layers":[{"thickness_m":1,"lithology":"sand"}],
          "hanging_wall":[{"thickness_m":2,"lithology":"sand"}]})",
      "s.json"));
  EXPECT_DOUBLE_EQ(one.footwall[0].thickness_m, 1.0);
  EXPECT_DOUBLE_EQ(one.hanging_wall[0].thickness_m, 2.0);
}

TEST(ModelInput, FaultDefaults) {
  const auto f = cli::load_fault(JsonNode::parse(R"({"throw_m":12})", "f.json"));
  EXPECT_DOUBLE_EQ(f.throw_m, 12.0);
  EXPECT_FALSE(f.dip_deg.has_value());
  EXPECT_EQ(f.stations, 200);
  EXPECT_DOUBLE_EQ(f.ssf_critical, 4.0);
  EXPECT_DOUBLE_EQ(f.water_density_kg_m3, 1030.0);
  EXPECT_DOUBLE_EQ(f.hydrocarbon_density_kg_m3, 700.0);
}

TEST(ModelInput, NumberReaderSeesEveryUncertainField) {
  // A reader that accepts {"dist": x} objects (as the probabilistic mode does) and records
  // which paths it was asked for.
  std::set<std::string> paths;
  const cli::NumberReader reader = [&](const JsonNode& node, const cli::Range& range) {
    paths.insert(node.path());
    if (node.is_object()) return node.number("dist", range) * 2.0;
    return node.as_number(range);
  };
  const auto s = cli::load_stratigraphy(
      JsonNode::parse(R"({"layers":[{"thickness_m":{"dist":5},"lithology":"clay",
          "friction_angle_deg":{"dist":6},"cohesion_pa":1,"vshale":0.7}]})",
                      "s.json"),
      reader);
  EXPECT_DOUBLE_EQ(s.footwall[0].thickness_m, 10.0);
  EXPECT_DOUBLE_EQ(s.footwall[0].friction_angle_deg, 12.0);
  const auto f =
      cli::load_fault(JsonNode::parse(R"({"throw_m":{"dist":20},"dip_deg":60,"depth_top_m":100,
          "max_burial_m":3000,"ssf_critical":{"dist":3}})",
                                      "f.json"),
                      reader);
  EXPECT_DOUBLE_EQ(f.throw_m, 40.0);
  EXPECT_DOUBLE_EQ(f.ssf_critical, 6.0);
  for (const char* p :
       {"layers[0].thickness_m", "layers[0].friction_angle_deg", "layers[0].cohesion_pa",
        "layers[0].vshale", "throw_m", "dip_deg", "depth_top_m", "max_burial_m", "ssf_critical"}) {
    EXPECT_TRUE(paths.count(p)) << p;
  }
  // The plain reader rejects the object form with the path named.
  try {
    cli::load_fault(JsonNode::parse(R"({"throw_m":{"dist":20}})", "f.json"));
    FAIL() << "expected InputError";
  } catch (const cli::InputError& e) {
    EXPECT_STREQ(e.what(), "f.json: throw_m: expected a number, got an object");
  }
}

TEST(ModelInput, CalibrationFields) {
  const auto c = cli::load_calibration(
      JsonNode::parse(R"({"schema":"smear-calibration/1","k":1.7,"k_ci95":[1.2,2.1],
          "csp_c":0.5,"method":"nlopt","cases":[{"a":1}],"provenance":{}})",
                      "c.json"),
      "c.json");
  EXPECT_TRUE(c.calibrated);
  EXPECT_DOUBLE_EQ(c.k, 1.7);
  ASSERT_TRUE(c.k_ci95.has_value());
  EXPECT_DOUBLE_EQ((*c.k_ci95)[1], 2.1);
  EXPECT_DOUBLE_EQ(c.csp_c, 0.5);
  EXPECT_EQ(c.method, "nlopt");
  EXPECT_EQ(c.source, "c.json");
  EXPECT_THROW(cli::load_calibration(JsonNode::parse(R"({"k":1})", "c.json"), "c.json"),
               cli::InputError);  // schema is required
  EXPECT_THROW(
      cli::load_calibration(
          JsonNode::parse(R"({"schema":"smear-calibration/1","k":1,"cases":[1]})", "c.json"),
          "c.json"),
      cli::InputError);  // cases are objects
  // an interval's ends lie in [0, 1e6] (helper qa: k_ci95 [-5, 2] loaded); 0 is allowed, as
  // a grain-floor fit's bootstrap reaches k's bound 0 (review)
  EXPECT_NO_THROW(cli::load_calibration(
      JsonNode::parse(R"({"schema":"smear-calibration/1","k":0.03,"k_ci95":[0,0.38]})", "c.json"), "c.json"));
  const std::pair<const char*, const char*> bad[] = {
      {R"("k":1.5,"k_ci95":[-5,2])", "k_ci95[0]: -5 is outside [0, 1000000]"},
      {R"("k":1.5,"k_ci95":[3,2])", "k_ci95: lo 3 is above hi 2"},
      {R"("k":1.5,"csp_c":0.07,"csp_c_ci95":[0.08,1e7])", "csp_c_ci95[1]: 10000000.0 is outside"},
      {R"("k":1.5,"grain_floor_diameters":1.7,"grain_floor_diameters_ci95":[-1,2])",
       "grain_floor_diameters_ci95[0]: -1 is outside"}};
  for (const auto& [fields, message] : bad) {
    try {
      cli::load_calibration(
          JsonNode::parse(std::string(R"({"schema":"smear-calibration/1",)") + fields + "}", "c.json"),
          "c.json");
      ADD_FAILURE() << fields << " loaded";
    } catch (const cli::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(ModelInput, DefaultCalibrationLookupOrder) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("smear_lookup_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "installed" / "calibration");
  fs::create_directories(root / "source" / "calibration");
  EXPECT_FALSE(
      cli::find_default_calibration((root / "installed").string(), (root / "source").string()));
  std::ofstream(root / "source" / "calibration" / "default.json") << "{}";
  EXPECT_EQ(
      *cli::find_default_calibration((root / "installed").string(), (root / "source").string()),
      (root / "source" / "calibration" / "default.json").string());
  std::ofstream(root / "installed" / "calibration" / "default.json") << "{}";
  EXPECT_EQ(
      *cli::find_default_calibration((root / "installed").string(), (root / "source").string()),
      (root / "installed" / "calibration" / "default.json").string());
  EXPECT_FALSE(cli::find_default_calibration("", ""));
  fs::remove_all(root);
}
