#include "support/sdem_config.hpp"

#include <cmath>
#include <utility>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include "smear/analytic/mohr_coulomb.hpp"

namespace smear::cli {

using O = sdem::SimulationOptions;

void read_engine_options(const JsonNode& e, sdem::SimulationOptions& o) {
  e.require_object();
  e.allow_only({"time_step_safety", "damping", "damping_coefficient", "contact_damping_ratio",
                "density_scaling", "regulation", "smoothing_passes", "correction_passes",
                "regulation_interval", "plastic_overlap_cap", "rotations", "contact_friction",
                "rolling_resistance", "threads"});
  o.time_step_safety = e.number_or("time_step_safety", o.time_step_safety, Range::open_closed(0, 1));
  o.damping = sdem::damping_mode_from_string(e.choice_or(
      "damping", sdem::to_string(o.damping), {"none", "local_absolute", "local_affine", "local_mean"}));
  o.damping_coefficient = e.number_or("damping_coefficient", o.damping_coefficient, Range::half_open(0, 1));
  o.contact_damping_ratio = e.number_or("contact_damping_ratio", o.contact_damping_ratio, Range::closed(0, 1));
  o.density_scaling = e.number_or("density_scaling", o.density_scaling, Range::closed(1, 1e8));
  o.regulation = e.boolean_or("regulation", o.regulation);
  o.regulation_smoothing_passes =
      static_cast<int>(e.integer_or("smoothing_passes", o.regulation_smoothing_passes, 0, O::kMaxSmoothingPasses));
  o.regulation_correction_passes =
      static_cast<int>(e.integer_or("correction_passes", o.regulation_correction_passes, 1, O::kMaxCorrectionPasses));
  o.regulation_interval = static_cast<int>(e.integer_or("regulation_interval", o.regulation_interval, 1, O::kMaxRegulationInterval));
  o.plastic_overlap_cap = e.number_or("plastic_overlap_cap", o.plastic_overlap_cap, Range::closed(0, O::kMaxPlasticOverlapCap));
  read_contact_laws(e, o);
  o.threads = static_cast<int>(e.integer_or("threads", o.threads, 0, 256));
}

void read_contact_laws(const JsonNode& e, sdem::SimulationOptions& o) {
  o.rotations = e.boolean_or("rotations", o.rotations);
  o.contact_friction = e.number_or("contact_friction", o.contact_friction, Range::closed(0, O::kMaxContactFriction));
  o.rolling_resistance = e.number_or("rolling_resistance", o.rolling_resistance,
                                     Range::closed(0, O::kMaxRollingResistance));
  if (o.rolling_resistance > 0 && !o.rotations)
    e.at("rolling_resistance").fail("needs \"rotations\": true (it resists disc rotations)");
}

namespace {

const std::vector<std::string> kSettleConfigKeys{"box", "particles", "material", "settling",
                                                 "engine"};

/// The "settling" block (absent: the defaults, with 3 consecutive quiet checks).
sdem::SettleOptions read_settling_block(const JsonNode& root) {
  sdem::SettleOptions o;
  o.consecutive_checks = 3;  // a single low reading can be a turning point of a ringing column
  if (auto s = root.find("settling")) {
    s->require_object();
    s->allow_only({"max_time_s", "kinetic_ratio", "consecutive_checks"});
    o.max_time_s = s->number_or("max_time_s", o.max_time_s, Range::open_closed(0, 1000));
    o.kinetic_ratio = s->number_or("kinetic_ratio", o.kinetic_ratio, Range::open_closed(0, 1));
    o.consecutive_checks =
        static_cast<int>(s->integer_or("consecutive_checks", o.consecutive_checks, 1, 1000));
  }
  return o;
}

}  // namespace

sdem::SettleOptions load_settling_block(const std::string& path) {
  const JsonNode root = JsonNode::load_file(path);
  root.require_object();
  root.allow_only(kSettleConfigKeys);
  return read_settling_block(root);
}

SettleConfig load_settle_config(const std::string& path) {
  return load_settle_config(JsonNode::load_file(path));
}

SettleConfig load_settle_config(const JsonNode& root) {
  root.require_object();
  root.allow_only(kSettleConfigKeys);
  SettleConfig c;
  const JsonNode box = root.at("box");
  box.require_object();
  box.allow_only({"width_m", "height_m"});
  c.packing.box_width_m = box.number("width_m", Range::open_closed(0, 100));
  c.packing.fill_height_m = box.number("height_m", Range::open_closed(0, 100));
  const JsonNode p = root.at("particles");
  p.require_object();
  p.allow_only({"radius_min_m", "radius_max_m", "size_distribution", "target_count", "density_kg_m3", "seed"});
  c.packing.radius_min_m = p.number("radius_min_m", Range::open_closed(0, 1));
  c.packing.radius_max_m = p.number("radius_max_m", Range::closed(c.packing.radius_min_m, 1));
  if (c.packing.radius_max_m * 4 > c.packing.box_width_m)
    p.at("radius_max_m").fail(format_value(c.packing.radius_max_m) + " m must be at most box.width_m / 4 = " +
                              format_value(0.25 * c.packing.box_width_m) + " m");
  c.packing.distribution = sdem::size_distribution_from_string(
      p.choice_or("size_distribution", "inverse_square", {"uniform", "inverse_square"}));
  c.packing.target_count = static_cast<std::size_t>(p.integer_or("target_count", 0, 0, 5'000'000));
  const double disc_area =
      sdem::mean_disc_area_m2(c.packing.distribution, c.packing.radius_min_m, c.packing.radius_max_m);
  // The settled column's height: box.height_m, or what target_count discs fill at the
  // settled solid fraction (the count then decides it; the stiffness check below needs it).
  const double column_height_m =
      c.packing.target_count > 0
          ? sdem::settled_column_height_m(static_cast<double>(c.packing.target_count), disc_area,
                                          c.packing.box_width_m)
          : c.packing.fill_height_m;
  if (c.packing.target_count == 0) {
    // The count the fill height implies (PackingOptions: ~0.82 solid fraction), held to the
    // same 5,000,000 as target_count: a 100 m box of 1 mm discs would be 2.6e9 discs.
    const double implied = sdem::settled_disc_count(c.packing.fill_height_m, disc_area, c.packing.box_width_m);
    if (implied > 5e6) {
      box.fail("width_m × height_m filled with these radii at 0.82 solid fraction is about " +
               format_value(implied, 3) +
               " discs, more than 5,000,000: give particles.target_count, a smaller box or "
               "larger radii");
    }
  }
  c.material.density_kg_m3 = p.number_or("density_kg_m3", 3000.0, Range::closed(1, 1e5));
  c.packing.seed = static_cast<std::uint64_t>(p.integer_or("seed", 1, 0, 9'007'199'254'740'991LL));
  c.material.name = "settling";
  c.material.friction_angle_deg = 5;
  c.material.cohesion_pa = 0;
  c.material.normal_stiffness_pa = 1e7;
  if (auto m = root.find("material")) {
    m->require_object();
    m->allow_only({"friction_angle_deg", "cohesion_pa", "normal_stiffness_pa", "tangential_stiffness_ratio"});
    c.material.friction_angle_deg = m->number_or("friction_angle_deg", 5.0, Range::closed(0, 89));
    c.material.cohesion_pa = m->number_or("cohesion_pa", 0.0, Range::closed(0, 1e9));
    c.material.normal_stiffness_pa = m->number_or("normal_stiffness_pa", 1e7, Range::closed(1, 1e13));
    c.material.tangential_stiffness_ratio =
        m->number_or("tangential_stiffness_ratio", 0.5, Range::closed(0, 2));
  }
  c.settling = read_settling_block(root);
  if (auto e = root.find("engine")) read_engine_options(*e, c.engine);
  // The column's own weight must not squeeze the discs through each other. With kn = 1 Pa
  // every disc fell through the floor (y ≈ −20 m, reported as porosity 0; helper qa).
  const bool given = root.has("material") && root.at("material").has("normal_stiffness_pa");
  require_column_stiffness(given ? root.at("material").at("normal_stiffness_pa")
                           : c.packing.target_count > 0 ? root.at("particles").at("target_count")
                                                        : root.at("box").at("height_m"),
                           given ? "" : "the default material.normal_stiffness_pa ",
                           c.material.normal_stiffness_pa, c.material.density_kg_m3,
                           std::hypot(c.engine.gravity_x, c.engine.gravity_y), column_height_m,
                           "column height " + format_value(column_height_m, 3) + " m" +
                               (c.packing.target_count > 0 ? ", from particles.target_count" : ""));
  return c;
}

void require_column_stiffness(const JsonNode& at, const std::string& default_name, double kn_pa,
                              double density_kg_m3, double g, double column_height_m,
                              const std::string& height_source) {
  const double kn_min = 20.0 * density_kg_m3 * g * column_height_m;
  if (!(kn_pa < kn_min)) return;
  at.fail(default_name + format_value(kn_pa) + " Pa is too soft for the column: its weight would press the discs " +
          format_value(0.1 * kn_min / kn_pa, 3) +
          " radii into each other at the base; it must be at least 20·density·g·height = " +
          format_value(kn_min) + " Pa (" + height_source + ")");
}

nlohmann::json biaxial_settings_json(const sdem::BiaxialOptions& o) {
  return nlohmann::json({{"particles", o.particles}, {"radius_min_m", o.radius_min_m},
                     {"radius_max_m", o.radius_max_m}, {"density_kg_m3", o.density_kg_m3},
                     {"stiffness_over_confining", o.stiffness_over_confining},
                     {"inertial_number", o.inertial_number},
                     {"final_axial_strain", o.final_axial_strain}, {"seed", o.seed},
                     {"lateral_segment_diameters", o.lateral_segment_diameters},
                     {"regulation", o.engine.regulation},
                     {"smoothing_passes", o.engine.regulation_smoothing_passes},
                     {"correction_passes", o.engine.regulation_correction_passes},
                     {"regulation_interval", o.engine.regulation_interval},
                     {"damping", sdem::to_string(o.engine.damping)},
                     {"damping_coefficient", o.engine.damping_coefficient},
                     {"density_scaling", o.engine.density_scaling},
                     {"rotations", o.engine.rotations},
                     {"contact_friction", o.engine.contact_friction},
                     {"rolling_resistance", o.engine.rolling_resistance},
                     {"band_start_strain", o.band_start_strain},
                     {"band_window_strain", o.band_window_strain}, {"threads", o.threads}});
}

namespace {
// A run's state file holds every field of a BiaxialResult; NaN and ±inf, which JSON cannot
// hold, are written as null and "inf"/"-inf" and read back as they were.
nlohmann::json number_or_null(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
double number_of(const nlohmann::json& v) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (v.is_string()) {
    // only the two words the writer uses; any other string was read as +inf (helper qa)
    const auto& w = v.get_ref<const std::string&>();
    if (w == "inf") return HUGE_VAL;
    if (w == "-inf") return -HUGE_VAL;
    throw std::invalid_argument("\"" + w + "\" is not a number");
  }
  if (!v.is_number()) throw std::invalid_argument(v.dump() + " is not a number");
  return v.get<double>();
}
double number_from(const nlohmann::json& j, const char* key) { return number_of(j.at(key)); }

// The fields of a BiaxialResult by name, for its state file in both directions.
using Result = sdem::BiaxialResult;
constexpr std::pair<const char*, double Result::*> kResultNumbers[] = {
    {"confining_pa", &Result::confining_pa}, {"peak_stress_ratio", &Result::peak_stress_ratio},
    {"peak_axial_strain", &Result::peak_axial_strain},
    {"friction_angle_peak_deg", &Result::friction_angle_peak_deg},
    {"friction_angle_residual_deg", &Result::friction_angle_residual_deg},
    {"peak_p_pa", &Result::peak_p_pa}, {"peak_q_pa", &Result::peak_q_pa},
    {"shear_band_angle_deg", &Result::shear_band_angle_deg},
    {"shear_band_theta_deg", &Result::shear_band_theta_deg},
    {"shear_band_offset_m", &Result::shear_band_offset_m},
    {"shear_band_score", &Result::shear_band_score},
    {"shear_band_null_score", &Result::shear_band_null_score},
    {"shear_band_null_score_max", &Result::shear_band_null_score_max},
    {"shear_band_p_value", &Result::shear_band_p_value},
    {"shear_band_correlation_angle_deg", &Result::shear_band_correlation_angle_deg},
    {"band_from_strain", &Result::band_from_strain}, {"band_to_strain", &Result::band_to_strain},
    {"porosity_initial", &Result::porosity_initial}, {"dt_s", &Result::dt_s},
    {"strain_rate_per_s", &Result::strain_rate_per_s}, {"wall_time_s", &Result::wall_time_s},
    {"max_overlap_ratio", &Result::max_overlap_ratio},
    {"dilatancy_angle_deg", &Result::dilatancy_angle_deg}};
constexpr std::pair<const char*, std::vector<double> Result::*> kResultSeries[] = {
    {"shear_band_correlation", &Result::shear_band_correlation}, {"band_x", &Result::band_x},
    {"band_y", &Result::band_y}, {"band_shear_strain", &Result::band_shear_strain},
    {"lateral_profile_y", &Result::lateral_profile_y},
    {"lateral_profile_left_x", &Result::lateral_profile_left_x},
    {"lateral_profile_right_x", &Result::lateral_profile_right_x}};
}  // namespace

nlohmann::json biaxial_run_state(const sdem::BiaxialResult& r) {
  nlohmann::json j;
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& c : r.curve)
    curve.push_back({number_or_null(c.axial_strain), number_or_null(c.volumetric_strain),
                     number_or_null(c.sigma1_pa), number_or_null(c.sigma3_pa)});
  j["curve"] = curve;
  for (const auto& [key, field] : kResultNumbers) j[key] = number_or_null(r.*field);
  for (const auto& [key, field] : kResultSeries) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : r.*field) a.push_back(number_or_null(x));
    j[key] = a;
  }
  j["shear_band_localised"] = r.shear_band_localised;
  j["consolidated"] = r.consolidated;
  j["lateral_segments"] = r.lateral_segments;
  j["particles"] = r.particles;
  j["steps"] = r.steps;
  j["consolidation_steps"] = r.consolidation_steps;
  j["warnings"] = r.warnings;
  j["notes"] = r.notes;
  j["summary"] = r.summary;
  return j;
}

sdem::BiaxialResult biaxial_run_from_state(const nlohmann::json& j) {
  sdem::BiaxialResult r;
  for (const auto& c : j.at("curve"))
    r.curve.push_back({number_of(c.at(0)), number_of(c.at(1)), number_of(c.at(2)), number_of(c.at(3))});
  for (const auto& [key, field] : kResultNumbers) r.*field = number_from(j, key);
  for (const auto& [key, field] : kResultSeries)
    for (const auto& x : j.at(key))
      (r.*field).push_back(number_of(x));
  r.shear_band_localised = j.at("shear_band_localised").get<bool>();
  r.consolidated = j.at("consolidated").get<bool>();
  r.lateral_segments = j.at("lateral_segments").get<std::size_t>();
  r.particles = j.at("particles").get<std::size_t>();
  r.steps = j.at("steps").get<std::uint64_t>();
  r.consolidation_steps = j.at("consolidation_steps").get<std::uint64_t>();
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  r.notes = j.at("notes").get<std::vector<std::string>>();
  r.summary = j.at("summary").get<std::string>();
  return r;
}

/// Smallest ratio of the largest to the smallest σ3 for an envelope worth its c.
constexpr double kMinConfiningRatio = 1.5;

std::vector<std::string> envelope_warnings(const std::vector<sdem::BiaxialResult>& runs) {
  std::vector<std::string> out;
  if (runs.size() < 2) return out;
  double lo = runs.front().confining_pa, hi = lo;
  for (const auto& r : runs) {
    lo = std::min(lo, r.confining_pa);
    hi = std::max(hi, r.confining_pa);
  }
  if (hi < kMinConfiningRatio * lo)
    out.push_back("envelope: the confining stresses span a factor of " + format_value(hi / lo, 5) +
                  " only (less than " + format_value(kMinConfiningRatio) +
                  "), so its cohesion and friction angle are ill-determined: run sigma3 a factor "
                  "of 2 or more apart (docs/design/SDEM.md: 5, 10 and 20 kPa)");
  if (runs.size() == 2)
    out.push_back("envelope: a line through two points fits exactly, so its r2 (1) says "
                  "nothing about the fit: run three confining stresses or more to test it");
  return out;
}

std::vector<std::string> biaxial_summary_notes(const std::vector<sdem::BiaxialResult>& runs) {
  std::vector<std::string> out;
  if (runs.empty()) return out;
  if (runs.size() == 1) {
    // one σ3: the top-level angle is this run's; say so when its field did not localise
    // (new-user review: a bare 82.5 read as a band angle)
    if (!runs.front().shear_band_localised)
      out.push_back("shear_band_angle_deg is the scan of a field that did not localise (" +
                    format_value(runs.front().shear_band_angle_deg, 3) +
                    " deg): not a band angle");
    return out;
  }
  std::string angles;
  std::size_t localised = 0;
  for (const auto& r : runs) {
    angles += (angles.empty() ? "" : ", ") + format_value(r.shear_band_angle_deg, 3);
    localised += r.shear_band_localised ? 1 : 0;
  }
  out.push_back(localised == 0
                    ? "shear_band_angle_deg is the mean of scans of fields none of which "
                      "localised (" + angles + " deg): not a band angle"
                    : "shear_band_angle_deg is the mean over the " + std::to_string(localised) +
                          " localised run(s) only (all runs: " + angles + " deg)");
  out.push_back("peak_stress_ratio, particles and dt_s are those of the first run (sigma3 " +
                format_value(runs.front().confining_pa) + " Pa); runs[] has each run's");
  return out;
}

std::string biaxial_result_json(const sdem::BiaxialOptions& o,
                                const std::vector<sdem::BiaxialResult>& runs,
                                const sdem::EnvelopeFit* env, double wall_time_s,
                                std::size_t resumed_tests) {
  using nlohmann::json;
  json out;
  out["schema"] = "smear-biaxial/1";
  out["friction_angle_assigned_deg"] = o.friction_angle_deg;
  out["cohesion_assigned_pa"] = o.cohesion_pa;
  // headline numbers: the envelope when several σ3 were run, else the single test
  const auto& first = runs.front();
  const sdem::BiaxialSummary sum = sdem::summarise_biaxial_runs(runs, env);
  out["friction_angle_measured_deg"] = sum.friction_angle_measured_deg;
  out["friction_angle_peak_mean_deg"] = sum.friction_angle_peak_mean_deg;
  out["friction_angle_residual_deg"] = sum.friction_angle_residual_deg;
  out["dilatancy_angle_deg"] = sum.dilatancy_angle_deg;  // NaN (null) when a run had none
  if (env) {
    out["cohesion_measured_pa"] = env->cohesion_pa;
    // r² of a two-point line is 1 whatever the points: null (envelope_warnings says why)
    out["envelope"] = {{"friction_angle_deg", env->friction_angle_deg},
                       {"cohesion_pa", env->cohesion_pa},
                       {"r2", runs.size() > 2 ? json(env->r2) : json(nullptr)},
                       {"method", "least squares q = p sin(phi) + c cos(phi) on peak (p, q)"}};
  }
  // the mean over the localised runs when there are any (notes say which)
  out["shear_band_angle_deg"] = sum.shear_band_angle_deg;
  out["shear_band_expected_deg"] = analytic::failure_plane_angle_deg(o.friction_angle_deg);
  // with several sigma3: true only when every run's field stands out of its shuffled self
  out["shear_band_localised"] = sum.all_localised;
  out["shear_band_localised_runs"] = sum.localised_runs;
  out["shear_band_method"] =
      "per-particle shear strain from the least-squares displacement gradient (band window, "
      "neighbours within 2.5 mean diameters); orientation scan for the 3-diameter strip whose "
      "share of the shear strain above the median most exceeds its share of the particles "
      "(shear_band_score, 1 for a sharp band); dip from the sigma3 (horizontal) direction "
      "(shear_band_angle_deg, here the mean over the localised runs, else over all, see notes); "
      + std::to_string(sdem::kShearBandNullDraws) +
      " scans of the same field with its non-affine displacements shuffled among the scanned "
      "particles give shear_band_null_score (their median), shear_band_null_score_max and "
      "shear_band_p_value = (1 + draws >= score)/" + std::to_string(sdem::kShearBandNullDraws + 1) +
      " (" + format_value(1.0 / (sdem::kShearBandNullDraws + 1), 3) +
      " at least: necessary, not sufficient); "
      "localised when the score exceeds every draw and is at least twice their median: strain "
      "concentrated along a line beyond shuffled noise, not by itself a through-going band; at "
      "the top level, true when every run is";
  out["peak_stress_ratio"] = first.peak_stress_ratio;
  out["particles"] = first.particles;
  out["dt_s"] = first.dt_s;
  out["steps"] = sum.steps;
  out["wall_time_s"] = wall_time_s;
  out["settings"] = biaxial_settings_json(o);
  json arr = json::array();
  for (const auto& r : runs) {
    json j;
    j["confining_pa"] = r.confining_pa;
    j["friction_angle_peak_deg"] = r.friction_angle_peak_deg;
    j["friction_angle_residual_deg"] = r.friction_angle_residual_deg;
    j["peak_stress_ratio"] = r.peak_stress_ratio;
    j["peak_axial_strain"] = r.peak_axial_strain;
    j["peak_p_pa"] = r.peak_p_pa;
    j["peak_q_pa"] = r.peak_q_pa;
    j["shear_band_angle_deg"] = r.shear_band_angle_deg;
    j["shear_band_score"] = r.shear_band_score;
    j["shear_band_null_score"] = r.shear_band_null_score;  // NaN (null) when nothing was scanned
    j["shear_band_null_score_max"] = r.shear_band_null_score_max;
    j["shear_band_p_value"] = r.shear_band_p_value;
    j["shear_band_localised"] = r.shear_band_localised;
    j["shear_band_correlation_angle_deg"] = r.shear_band_correlation_angle_deg;
    j["band_window_strain"] = {r.band_from_strain, r.band_to_strain};
    j["lateral_segments"] = r.lateral_segments;
    j["porosity_initial"] = r.porosity_initial;
    j["dt_s"] = r.dt_s;
    j["steps"] = r.steps;
    j["consolidation_steps"] = r.consolidation_steps;
    j["strain_rate_per_s"] = r.strain_rate_per_s;
    j["max_overlap_ratio"] = r.max_overlap_ratio;
    j["consolidated"] = r.consolidated;
    j["warnings"] = r.warnings;
    j["dilatancy_angle_deg"] = r.dilatancy_angle_deg;  // NaN is written as null
    j["notes"] = r.notes;
    j["wall_time_s"] = r.wall_time_s;
    json curve = json::array();
    for (const auto& c : r.curve)
      curve.push_back({{"axial_strain", c.axial_strain}, {"volumetric_strain", c.volumetric_strain},
                       {"sigma1_pa", c.sigma1_pa}, {"sigma3_pa", c.sigma3_pa}});
    j["stress_strain"] = curve;
    arr.push_back(j);
  }
  out["runs"] = arr;
  // every run's warnings in one place, each once, prefixed with its σ3
  json all = json::array();
  for (const auto& r : runs)
    for (const auto& w : r.warnings) all.push_back("sigma3 " + format_value(r.confining_pa) + " Pa: " + w);
  for (const auto& w : envelope_warnings(runs)) all.push_back(w);
  out["warnings"] = all;
  std::vector<std::string> notes = biaxial_summary_notes(runs);
  if (resumed_tests > 0)
    notes.push_back(std::to_string(resumed_tests) + " of the " + std::to_string(runs.size()) +
                    " tests were taken from a stopped run (--resume): wall_time_s is this run's, "
                    "each run's own is in runs[]");
  out["notes"] = notes;
  out["resumed_tests"] = resumed_tests;
  return json_text(out);
}

BiaxialCurves load_biaxial_curves(const std::string& path) {
  const JsonNode root = JsonNode::load_file(path);
  root.require_object();
  // another of smear's files (a prediction, a result.json) read "friction_angle_assigned_deg:
  // required key is missing" (new-user review): say what the file is not
  if (root.has("schema") && root.string("schema") != "smear-biaxial/1")
    root.at("schema").fail("\"" + root.string("schema") +
                           "\" is not \"smear-biaxial/1\": plot-biaxial draws the R.json files "
                           "that `smear sdem biaxial --out` writes");
  if (!root.has("schema") && !root.has("friction_angle_assigned_deg") && !root.has("runs"))
    root.fail("is not a biaxial result (no schema, friction_angle_assigned_deg or runs): "
              "plot-biaxial draws the R.json files that `smear sdem biaxial --out` writes");
  BiaxialCurves c;
  c.friction_angle_assigned_deg = root.number("friction_angle_assigned_deg", Range::closed(0, 90));
  c.cohesion_assigned_pa = root.number_or("cohesion_assigned_pa", 0.0, Range::closed(0, 1e9));
  // Ranges of what `smear sdem biaxial` writes (strains ≤ 0.4 by its options; |εv| < 1):
  // absurd values made an empty figure (found by helper qa). At most 12 curves: the legend
  // must fit the panel.
  const auto runs = root.array("runs", 1);
  if (runs.size() > 12) root.at("runs").fail("has " + std::to_string(runs.size()) + " runs; the figure draws at most 12");
  for (const JsonNode& run : runs) {
    c.confining_pa.push_back(run.number("confining_pa", Range::open_closed(0, 1e9)));
    std::vector<double> e, r, v;
    for (const JsonNode& pt : run.array("stress_strain", 2)) {
      const double s1 = pt.number("sigma1_pa", Range::closed(-1e12, 1e12));
      const double s3 = pt.number("sigma3_pa", Range::closed(-1e12, 1e12));
      e.push_back(pt.number("axial_strain", Range::closed(-1, 1)));
      v.push_back(pt.number("volumetric_strain", Range::closed(-1, 1)));
      r.push_back(s1 + s3 != 0 ? (s1 - s3) / (s1 + s3) : 0.0);
    }
    c.strain.push_back(std::move(e));
    c.ratio.push_back(std::move(r));
    c.volumetric.push_back(std::move(v));
  }
  return c;
}

}  // namespace smear::cli
