// CASE.json loader (docs/sdem-cases.md): the presets load, defaults are filled in, and bad
// input names the file, the JSON path and the allowed range.
#include "support/sdem_case.hpp"
#include "support/sdem_config.hpp"

#include "smear/sdem/packing.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using smear::cli::InputError;
using smear::cli::JsonNode;
using smear::cli::load_sdem_case;
using smear::cli::load_sdem_case_file;

namespace {

const std::string kCases = std::string(SMEAR_SOURCE_DIR) + "/data/cases/";

const char* kMinimal = R"({
  "box": {"width_m": 0.6, "height_m": 0.3},
  "particles": {"radius_min_m": 0.002, "radius_max_m": 0.02, "target_count": 1000,
                "density_kg_m3": 3000},
  "layers": [
    {"lithology": "sand", "thickness_m": 0.1, "friction_angle_deg": 35, "cohesion_pa": 100},
    {"lithology": "clay", "thickness_m": 0.1, "friction_angle_deg": 5, "cohesion_pa": 100},
    {"lithology": "sand", "thickness_m": 0.1, "friction_angle_deg": 30}],
  "fault": {"x_m": 0.3, "dip_deg": 65, "speed_m_s": 0.01, "throw_m": 0.2}
})";

std::string error_of(const std::string& text) {
  try {
    load_sdem_case(JsonNode::parse(text, "c.json"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(SdemCase, EveryPresetLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kCases)) {
    if (e.path().extension() != ".json") continue;
    auto c = load_sdem_case_file(e.path().string());
    EXPECT_EQ(c.config.name, e.path().stem().string());
    EXPECT_EQ(c.config.source_layer(), 1) << e.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(SdemCase, PaperPresetHasThePapersNumbers) {
  auto c = load_sdem_case_file(kCases + "paper.json").config;
  EXPECT_EQ(c.target_count, 120000u);
  EXPECT_DOUBLE_EQ(c.radius_min_m, 0.0002);
  EXPECT_DOUBLE_EQ(c.radius_max_m, 0.002);
  EXPECT_DOUBLE_EQ(c.density_kg_m3, 3000);
  EXPECT_DOUBLE_EQ(c.settling_friction_deg, 5);
  EXPECT_DOUBLE_EQ(c.settling_cohesion_pa, 0);
  EXPECT_DOUBLE_EQ(c.layers[1].friction_angle_deg, 5);
  EXPECT_EQ(c.layers[1].lithology, smear::sdem::Lithology::clay);
  EXPECT_DOUBLE_EQ(c.fault_dip_deg, 65);
  EXPECT_DOUBLE_EQ(c.fault_speed_m_s, 0.01);
  EXPECT_DOUBLE_EQ(c.target_throw_m, 0.42);
  EXPECT_EQ(c.snapshot_throws_m, (std::vector<double>{0, 0.05, 0.20, 0.42}));
  // n(r) ∝ r⁻²: <π r²> = π a b, so 120,000 discs fill 0.6 × 0.3 m at ~82% solid fraction
  EXPECT_NEAR(120000 * c.mean_disc_area_m2() / (0.6 * 0.3), 0.84, 0.01);
  auto sand = load_sdem_case_file(kCases + "paper-sand.json").config;
  EXPECT_EQ(sand.layers[1].lithology, smear::sdem::Lithology::sand);
  EXPECT_TRUE(sand.layers[1].marker);
  EXPECT_DOUBLE_EQ(sand.layers[1].friction_angle_deg, 35);
}

TEST(SdemCase, DefaultsAndRescaleNote) {
  auto l = load_sdem_case(JsonNode::parse(kMinimal, "min.json"));
  EXPECT_EQ(l.config.name, "min");
  EXPECT_DOUBLE_EQ(l.config.base_friction_deg, 30);  // bottom layer's φ
  EXPECT_EQ(l.config.snapshot_throws_m, (std::vector<double>{0, 0.2}));
  EXPECT_TRUE(l.config.sedimentation);
  EXPECT_TRUE(l.notes.empty());
  auto r = load_sdem_case(JsonNode::parse(replaced(kMinimal, "\"thickness_m\": 0.1, \"friction_angle_deg\": 30",
                                                   "\"thickness_m\": 0.2, \"friction_angle_deg\": 30"),
                                          "min.json"));
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("rescaled"), std::string::npos);
}

TEST(SdemSettleConfig, AStiffnessTooSoftForTheColumnIsRefused) {
  // kn = 1 Pa let every disc fall through the floor (y = -20 m, porosity 0; helper qa).
  // Limit 20·ρ·g·H: 20 × 2650 × 9.81 × 0.02 = 10,398.6 Pa.
  auto config = [](const std::string& kn) {
    return R"({"box": {"width_m": 0.04, "height_m": 0.02},
               "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001, "density_kg_m3": 2650},
               "material": {"normal_stiffness_pa": )" + kn + "}}";
  };
  auto error = [&](const std::string& kn) -> std::string {
    try {
      (void)smear::cli::load_settle_config(JsonNode::parse(config(kn), "settle.json"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string m = error("1");
  EXPECT_NE(m.find("settle.json: material.normal_stiffness_pa"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 20·density·g·height = 10398.6 Pa"), std::string::npos) << m;
  EXPECT_NE(error("10398"), "");
  EXPECT_EQ(error("10399"), "");
  EXPECT_EQ(error("1e7"), "");
  // With target_count the count decides the column, not box.height_m (helper review: 50
  // discs under a 20 m box were refused, 20,000 discs under a 1 mm box accepted at 1 kPa).
  auto counted = [&](const std::string& height, const std::string& count, const std::string& kn) -> std::string {
    const std::string text = R"({"box": {"width_m": 0.04, "height_m": )" + height + R"(},
        "particles": {"radius_min_m": 0.0005, "radius_max_m": 0.001, "density_kg_m3": 2650,
                      "size_distribution": "uniform", "target_count": )" + count + R"(},
        "material": {"normal_stiffness_pa": )" + kn + "}}";
    try {
      (void)smear::cli::load_settle_config(JsonNode::parse(text, "settle.json"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(counted("20", "50", "1e7"), "");
  const std::string soft = counted("0.001", "20000", "1000");
  EXPECT_NE(soft.find("from particles.target_count"), std::string::npos) << soft;
}

TEST(SdemCase, AThrowFarBeyondTheColumnIsNoted) {
  // kMinimal: box 0.3 m tall. 0.2 m (and the paper's 1.4×) pass quietly; 1 m is 3.33×.
  EXPECT_TRUE(load_sdem_case(JsonNode::parse(kMinimal, "c.json")).notes.empty());
  const auto l = load_sdem_case(JsonNode::parse(replaced(kMinimal, "\"throw_m\": 0.2", "\"throw_m\": 1"), "c.json"));
  ASSERT_EQ(l.notes.size(), 1u);
  EXPECT_NE(l.notes[0].find("fault.throw_m = 1 m is 3.33 times box.height_m = 0.3 m"), std::string::npos) << l.notes[0];
}

TEST(SdemCase, ACaseWithoutASourceBedIsNoted) {
  // all sand, no marker: the run measures no smear, said before it runs (fuzz review)
  const auto l = load_sdem_case(JsonNode::parse(
      replaced(kMinimal, R"("lithology": "clay", "thickness_m": 0.1, "friction_angle_deg": 5)",
               R"("lithology": "sand", "thickness_m": 0.1, "friction_angle_deg": 5)"),
      "c.json"));
  ASSERT_EQ(l.notes.size(), 1u);
  EXPECT_NE(l.notes[0].find("no layer is clay or \"marker\": true, so the run has no source bed"), std::string::npos)
      << l.notes[0];
}

TEST(SdemCase, EachStreakKeyHasItsOwnDefault) {
  // A block with only spacing_m was refused ("streaks.thickness_m: required key is missing").
  const std::string base = replaced(kMinimal, "\"fault\":", "\"streaks\": STREAKS, \"fault\":");
  auto streaks = [&](const std::string& block) {
    return load_sdem_case(JsonNode::parse(replaced(base, "STREAKS", block), "s.json")).config;
  };
  auto c = streaks(R"({"spacing_m": 0.03})");
  EXPECT_DOUBLE_EQ(c.streak_spacing_m, 0.03);
  EXPECT_DOUBLE_EQ(c.streak_thickness_m, 0.004);
  c = streaks(R"({"spacing_m": 0.005})");  // the default 4 mm would not fit: half the spacing
  EXPECT_DOUBLE_EQ(c.streak_thickness_m, 0.0025);
  c = streaks(R"({"thickness_m": 0.001})");
  EXPECT_DOUBLE_EQ(c.streak_spacing_m, 0.02);
  EXPECT_DOUBLE_EQ(c.streak_thickness_m, 0.001);
  EXPECT_NE(error_of(replaced(base, "STREAKS", R"({"spacing_m": 0.01, "thickness_m": 0.01})"))
                .find("streaks.thickness_m"),
            std::string::npos);
}

TEST(SdemCase, BadInputNamesPathAndRange) {
  EXPECT_EQ(error_of(replaced(kMinimal, "\"friction_angle_deg\": 5", "\"friction_angle_deg\": 95")),
            "c.json: layers[1].friction_angle_deg: 95 is outside [0, 89]");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"dip_deg\": 65", "\"dip_deg\": 65, \"dipp\": 1")).rfind(
                "c.json: fault.dipp: unknown key", 0),
            0u);
  EXPECT_EQ(error_of(replaced(kMinimal, "\"x_m\": 0.3", "\"x_m\": 0.7")),
            "c.json: fault.x_m: 0.7 is outside (0, 0.6)");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"lithology\": \"clay\"", "\"lithology\": \"shale\"")),
            "c.json: layers[1].lithology: \"shale\" is not one of: sand, clay");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"target_count\": 1000", "\"target_count\": 1000.5")),
            "c.json: particles.target_count: 1000.5 is not an integer");
  // a count whose settled column is far above the box (0.255 m for 1,000 of these discs in
  // 0.6 m: 2,349 fit in twice the 0.3 m height; modeller review)
  EXPECT_NE(error_of(replaced(kMinimal, "\"target_count\": 1000", "\"target_count\": 2400"))
                .find("particles.target_count: 2400 discs of these radii settle to a column about 0.613 m high"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kMinimal, "\"target_count\": 1000", "\"target_count\": 2400")).find("at most 2349 discs"),
            std::string::npos)
      << error_of(replaced(kMinimal, "\"target_count\": 1000", "\"target_count\": 2400"));
  EXPECT_EQ(error_of(replaced(kMinimal, "\"target_count\": 1000", "\"target_count\": 2300")), "");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"throw_m\": 0.2}", "\"throw_m\": 0.2}, \"snapshot_throws_m\": [0.1, 0.05]")),
            "c.json: snapshot_throws_m[1]: snapshot throws must be increasing");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"radius_max_m\": 0.02", "\"radius_max_m\": 0.001")),
            "c.json: particles.radius_max_m: 0.001 is outside [0.002, 1]");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"speed_m_s\": 0.01", "\"speed_m_s\": \"fast\"")),
            "c.json: fault.speed_m_s: expected a number, got a string");
  EXPECT_NE(error_of("[1, 2]").find("expected an object"), std::string::npos);
}

TEST(SdemCase, LayerAndSnapshotCountsAndTheFaultSpeedHaveLimits) {
  // 100,000 layers ran out of memory after the checkpoint folder was made, a million
  // snapshots started writing 7 files each, and 1e-20 m/s "finished" at throw 0 (helper qa).
  std::string layers = "\"layers\": [";
  for (int i = 0; i < 101; ++i)
    layers += std::string(i ? ", " : "") +
              "{\"lithology\": \"sand\", \"thickness_m\": 0.003, \"friction_angle_deg\": 30}";
  layers += "]";
  const std::string many_layers =
      std::string(kMinimal).substr(0, std::string(kMinimal).find("\"layers\"")) + layers +
      std::string(kMinimal).substr(std::string(kMinimal).find("\"fault\"") - 4);
  EXPECT_EQ(error_of(many_layers), "c.json: layers: 101 layers: allowed 1 to 100");
  std::string snaps;
  for (int i = 0; i < 1001; ++i) snaps += std::string(i ? ", " : "") + std::to_string(i * 1e-4);
  EXPECT_EQ(error_of(replaced(kMinimal, "\"throw_m\": 0.2}",
                              "\"throw_m\": 0.2}, \"snapshot_throws_m\": [" + snaps + "]")),
            "c.json: snapshot_throws_m: 1001 snapshots: allowed 0 to 1000");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"speed_m_s\": 0.01", "\"speed_m_s\": 1e-20")),
            "c.json: fault.speed_m_s: 1e-20 is outside [1e-06, 10]");
  EXPECT_EQ(error_of(replaced(kMinimal, "\"speed_m_s\": 0.01", "\"speed_m_s\": 1e-6")), "");
  // a minimum settling time above the cap is refused (it was cut to the cap silently)
  EXPECT_EQ(error_of(replaced(kMinimal, "\"fault\":",
                              "\"settling\": {\"min_time_s\": 3, \"max_time_s\": 2}, \"fault\":")),
            "c.json: settling.min_time_s: 3 s is above settling.max_time_s = 2 s: allowed [0, 2]");
}

TEST(SdemCase, ASettlingCapBelowTheTimeTheColumnNeedsIsNoted) {
  // tiny: H = 0.3 m, kn = 1e6 Pa, ρ = 3000 kg/m³, density scaling 100: c = √(kn/(ρ·S)) =
  // √3.3333 = 1.825742 m/s, 12 H/c = 3.6/1.825742 = 1.971801 s; the cap is 1 s.
  const auto tiny = load_sdem_case_file(kCases + "tiny.json");
  const double needed = smear::sdem::settling_time_needed_s(tiny.config);
  EXPECT_NEAR(needed, 1.971801, 1e-6);
  EXPECT_EQ(tiny.config.settling_max_time_s, 1.0);
  bool noted = false;
  for (const auto& n : tiny.notes) noted = noted || n.find("settling.max_time_s = 1 s is shorter") == 0;
  EXPECT_TRUE(noted);
  // the presets the validation uses settle long enough: no such note
  for (const char* name : {"small.json", "medium.json", "paper.json"}) {
    const auto c = load_sdem_case_file(kCases + name);
    for (const auto& n : c.notes) EXPECT_EQ(n.find("settling.max_time_s"), std::string::npos) << name << ": " << n;
  }
}

TEST(SdemCase, AFaultDipBelowTheValidatedRangeIsNoted) {
  auto notes_of = [](const std::string& text) {
    return load_sdem_case(JsonNode::parse(text, "c.json")).notes;
  };
  auto has = [](const std::vector<std::string>& notes, const std::string& what) {
    for (const auto& n : notes)
      if (n.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has(notes_of(replaced(kMinimal, "\"dip_deg\": 65", "\"dip_deg\": 30")),
                  "fault.dip_deg = 30: the smear measurement was validated at the paper's 65 deg"));
  EXPECT_FALSE(has(notes_of(replaced(kMinimal, "\"dip_deg\": 65", "\"dip_deg\": 50")), "fault.dip_deg"));
  EXPECT_FALSE(has(notes_of(kMinimal), "fault.dip_deg"));
}

TEST(SdemCase, EngineRangesAreTheEnginesAndTheContactLawsLoad) {
  const std::string fault = "\"throw_m\": 0.2}";
  auto with_engine = [&](const std::string& keys) {
    return replaced(kMinimal, fault, fault + ", \"engine\": {" + keys + "}");
  };
  // refused by the loader with the engine's own ranges (they used to pass it and stop the
  // run only after the packing was deposited and the checkpoint folder made)
  EXPECT_EQ(error_of(with_engine("\"regulation_interval\": 500")),
            "c.json: engine.regulation_interval: 500 is outside [1, 100]");
  EXPECT_EQ(error_of(with_engine("\"regulation_smoothing_passes\": 17")),
            "c.json: engine.regulation_smoothing_passes: 17 is outside [0, 16]");
  EXPECT_EQ(error_of(with_engine("\"regulation_correction_passes\": 17")),
            "c.json: engine.regulation_correction_passes: 17 is outside [1, 16]");
  EXPECT_EQ(error_of(with_engine("\"plastic_overlap_cap\": 0.6")),
            "c.json: engine.plastic_overlap_cap: 0.6 is outside [0, 0.5]");
  EXPECT_EQ(error_of(with_engine("\"contact_friction\": -0.1")),
            "c.json: engine.contact_friction: -0.1 is outside [0, 10]");
  EXPECT_EQ(error_of(with_engine("\"rolling_resistance\": 0.5")),
            "c.json: engine.rolling_resistance: needs \"rotations\": true (it resists disc rotations)");
  // the edges of the ranges load, and so do the contact laws, into the engine options
  EXPECT_EQ(error_of(with_engine("\"regulation_interval\": 100, \"regulation_smoothing_passes\": 16, "
                                 "\"regulation_correction_passes\": 16, \"plastic_overlap_cap\": 0.5")),
            "");
  const auto c = load_sdem_case(JsonNode::parse(
                                    with_engine("\"rotations\": true, \"contact_friction\": 0.5, "
                                                "\"rolling_resistance\": 0.1"),
                                    "c.json"))
                     .config;
  EXPECT_TRUE(c.engine.rotations);
  EXPECT_DOUBLE_EQ(c.engine.contact_friction, 0.5);
  EXPECT_DOUBLE_EQ(c.engine.rolling_resistance, 0.1);
  const auto d = load_sdem_case(JsonNode::parse(kMinimal, "c.json")).config;
  EXPECT_FALSE(d.engine.rotations);
  EXPECT_EQ(d.engine.contact_friction, 0.0);
  EXPECT_EQ(d.engine.rolling_resistance, 0.0);
}

TEST(SdemCase, TheBasementFaceTracingIsOnByDefaultAndABooleanSwitchesItOff) {
  const std::string fault = "\"throw_m\": 0.2}";
  auto with_measurement = [&](const std::string& keys) {
    return replaced(kMinimal, fault, fault + ", \"measurement\": {" + keys + "}");
  };
  EXPECT_TRUE(load_sdem_case(JsonNode::parse(kMinimal, "c.json")).config.measurement.trace_footwall_face);
  EXPECT_FALSE(load_sdem_case(JsonNode::parse(with_measurement("\"trace_basement_face\": false"), "c.json"))
                   .config.measurement.trace_footwall_face);
  const std::string msg = error_of(with_measurement("\"trace_basement_face\": 1"));
  EXPECT_EQ(msg.rfind("c.json: measurement.trace_basement_face: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("true or false"), std::string::npos) << msg;
  // the sandbox tells the measurement where its footwall face is: from (fault.x_m, 0) at
  // fault.dip_deg, as far as the slip has uncovered it
  const auto c = load_sdem_case(JsonNode::parse(replaced(kMinimal, "\"dip_deg\": 65", "\"dip_deg\": 70"), "c.json")).config;
  const auto h = smear::sdem::basement_fault_hint(c, 0.1, -0.2, 0.05, 0.3);
  EXPECT_EQ(h.hanging_wall_ux_m, 0.1);
  EXPECT_EQ(h.hanging_wall_uy_m, -0.2);
  EXPECT_EQ(h.source_thickness_m, 0.05);
  EXPECT_EQ(h.face_top_x_m, 0.3);
  EXPECT_EQ(h.face_top_y_m, 0.0);
  EXPECT_EQ(h.face_dip_deg, 70.0);
  EXPECT_EQ(h.face_length_m, 0.3);
  EXPECT_EQ(smear::sdem::basement_fault_hint(c, 0, 0, 0.05, 0).face_length_m, 0.0);
}

TEST(SdemCase, TimeStepAboveTheStabilityLimitIsRefused) {
  // Lightest disc: r = 2 mm, rho = 3000 kg/m3: m = 3000·π·(0.002)² = 0.0376991 kg per m;
  // kn = 1e7 Pa: sqrt(m/kn) = 6.13996e-5 s. 1e-4 s explodes the packing (the auditor's
  // 2e-3 s ran to exit 0 with porosity 0.42); 5e-5 s is accepted.
  const std::string fault = "\"throw_m\": 0.2}";
  auto with_step = [&](const char* dt) {
    return replaced(kMinimal, fault,
                    fault + ", \"engine\": {\"normal_stiffness_pa\": 1e7, \"time_step_s\": " + dt + "}");
  };
  const std::string msg = error_of(with_step("1e-4"));
  EXPECT_EQ(msg.rfind("c.json: engine.time_step_s: 0.0001 s is above the stability limit 6.13996e-05 s", 0), 0u)
      << msg;
  EXPECT_EQ(error_of(with_step("5e-5")), "");
  // and more than 10,000 steps per contact period (1e-300 s never advanced) is refused too
  EXPECT_NE(error_of(with_step("1e-300")).find("is below 1e-4 of the stability limit"), std::string::npos);
  EXPECT_EQ(error_of(with_step("6.2e-9")), "");
}

}  // namespace

TEST(SdemCase, MeanGrainDiameterOfThePresetsByHand) {
  using smear::sdem::SizeDistribution;
  // uniform: the midpoint; number density ∝ r⁻² on [a, b]: ln(b/a) / (1/a − 1/b)
  EXPECT_DOUBLE_EQ(smear::sdem::mean_radius_m(SizeDistribution::uniform, 0.5e-3, 1.0e-3), 0.75e-3);
  // tiny preset, radii 1.8–18 mm: ln 10 / (0.9/1.8 mm) = 4.60517 mm, d̄ = 9.21 mm
  EXPECT_NEAR(smear::sdem::mean_radius_m(SizeDistribution::inverse_square, 1.8e-3, 18e-3),
              4.605170e-3, 1e-8);
  // small preset, radii 1.265–12.65 mm: d̄ = 6.47 mm
  EXPECT_NEAR(2 * smear::sdem::mean_radius_m(SizeDistribution::inverse_square, 1.265e-3, 12.65e-3),
              6.472823e-3, 1e-8);
  // one radius
  EXPECT_DOUBLE_EQ(smear::sdem::mean_radius_m(SizeDistribution::inverse_square, 2e-3, 2e-3), 2e-3);
}
