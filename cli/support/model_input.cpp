#include "support/model_input.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "smear/analytic/material_defaults.hpp"

namespace smear::cli {
namespace {

using analytic::Layer;
using analytic::Lithology;


double read_required(const JsonNode& parent, const std::string& key, const Range& range,
                     const NumberReader& read) {
  return read(parent.at(key), range);
}

std::optional<double> read_optional(const JsonNode& parent, const std::string& key,
                                    const Range& range, const NumberReader& read) {
  auto node = parent.find(key);
  if (!node) return std::nullopt;
  return read(*node, range);
}

Layer load_layer(const JsonNode& node, std::size_t index, double clay_cutoff,
                 const NumberReader& read, const std::string& wall,
                 std::vector<std::string>& notes) {
  node.require_object();
  node.allow_only(
      {"name", "thickness_m", "lithology", "friction_angle_deg", "cohesion_pa", "vshale"});
  Layer layer;
  layer.name = node.string_or("name", "layer " + std::to_string(index + 1));
  layer.thickness_m = read_required(node, "thickness_m", input_range::thickness_m(), read);
  const bool has_lithology = node.find("lithology").has_value();
  const auto vshale = read_optional(node, "vshale", input_range::vshale(), read);
  if (!has_lithology && !vshale) {
    node.fail(
        "give \"lithology\" (sand or clay) or \"vshale\" in [0, 1]: one is needed to "
        "decide whether the layer is a clay smear source");
  }
  const std::string where =
      (wall == "layers" ? std::string("layer '") : wall + " layer '") + layer.name + "'";
  if (has_lithology) {
    layer.lithology =
        node.choice("lithology", {"sand", "clay"}) == "clay" ? Lithology::clay : Lithology::sand;
  } else {
    layer.lithology =
        analytic::is_clay_by_vshale(*vshale, clay_cutoff) ? Lithology::clay : Lithology::sand;
    notes.push_back(where + ": lithology " + to_string(layer.lithology) + " from vshale " +
                    format_value(*vshale) + " (clay when vshale >= " + format_value(clay_cutoff) + ")");
  }
  if (vshale && has_lithology &&
      analytic::is_clay_by_vshale(*vshale, clay_cutoff) != (layer.lithology == Lithology::clay))
    // both given and on opposite sides of the cutoff: the lithology rules, but say so (helper qa)
    notes.push_back(where + ": lithology " + to_string(layer.lithology) + " with vshale " +
                    format_value(*vshale) + ", on the " +
                    (layer.lithology == Lithology::clay ? "sand" : "clay") +
                    " side of the clay cutoff " + format_value(clay_cutoff) +
                    ": the lithology decides whether the bed is a smear source; a default "
                    "friction angle still follows vshale");
  if (vshale) {
    layer.vshale = *vshale;
  } else {
    layer.vshale = analytic::default_vshale(layer.lithology == Lithology::clay);
    notes.push_back(where + ": vshale not given, taken as " + format_value(layer.vshale) + " for " +
                    to_string(layer.lithology));
  }
  if (auto phi =
          read_optional(node, "friction_angle_deg", input_range::friction_angle_deg(), read)) {
    layer.friction_angle_deg = *phi;
  } else {
    layer.friction_angle_deg = analytic::friction_angle_from_vshale_deg(layer.vshale);
    notes.push_back(where + ": friction_angle_deg not given, " + format_value(layer.friction_angle_deg) +
                    " deg from vshale " + format_value(layer.vshale) + " (docs/models.md)");
  }
  layer.cohesion_pa =
      read_optional(node, "cohesion_pa", input_range::cohesion_pa(), read).value_or(0.0);
  return layer;
}

std::vector<Layer> load_wall(const JsonNode& root, const std::string& key, double clay_cutoff,
                             const NumberReader& read, const std::string& wall,
                             std::vector<std::string>& notes) {
  const auto nodes = root.array(key, 1);
  std::vector<Layer> layers;
  layers.reserve(nodes.size());
  std::set<std::string> clay_names;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    layers.push_back(load_layer(nodes[i], i, clay_cutoff, read, wall, notes));
    if (layers.back().lithology == Lithology::clay &&
        !clay_names.insert(layers.back().name).second) {
      nodes[i].fail("clay layer name '" + layers.back().name +
                    "' is used twice: clay beds are matched across the fault by name, so "
                    "their names must be unique");
    }
  }
  return layers;
}

}  // namespace

const NumberReader& plain_number_reader() {
  static const NumberReader reader = [](const JsonNode& node, const Range& range) {
    return node.as_number(range);
  };
  return reader;
}

analytic::Stratigraphy load_stratigraphy(const JsonNode& root, const NumberReader& read) {
  root.require_object();
  root.allow_only(
      {"name", "description", "layers", "footwall", "hanging_wall", "clay_cutoff_vshale"});
  if (root.find("name")) root.string("name");
  if (root.find("description")) root.string("description");
  const double clay_cutoff = root.number_or(
      "clay_cutoff_vshale", analytic::default_clay_cutoff_vshale, Range::open_closed(0.0, 1.0));
  const bool has_layers = root.has("layers"), has_fw = root.has("footwall"),
             has_hw = root.has("hanging_wall");
  if (!has_layers && !(has_fw && has_hw)) {
    if (has_fw || has_hw) {
      root.at(has_fw ? "hanging_wall" : "footwall");  // names the missing list
    }
    root.at("layers");  // "layers: required key is missing"
  }
  if (has_layers && has_fw && has_hw) {
    root.at("layers").fail(
        "not used when both \"footwall\" and \"hanging_wall\" are given: "
        "remove it or one of them");
  }
  analytic::Stratigraphy strat;
  std::vector<Layer> common;
  if (has_layers)
    common = load_wall(root, "layers", clay_cutoff, read, "layers", strat.input_notes);
  strat.footwall =
      has_fw ? load_wall(root, "footwall", clay_cutoff, read, "footwall", strat.input_notes)
             : common;
  strat.hanging_wall =
      has_hw ? load_wall(root, "hanging_wall", clay_cutoff, read, "hanging_wall", strat.input_notes)
             : common;
  return strat;
}

analytic::Fault load_fault(const JsonNode& root, const NumberReader& read) {
  root.require_object();
  root.allow_only({"name", "description", "throw_m", "dip_deg", "depth_top_m", "max_burial_m",
                   "ssf_critical", "stations", "water_density_kg_m3", "hydrocarbon_density_kg_m3"});
  if (root.find("name")) root.string("name");
  if (root.find("description")) root.string("description");
  analytic::Fault f;
  f.throw_m = read_required(root, "throw_m", input_range::throw_m(), read);
  f.dip_deg = read_optional(root, "dip_deg", input_range::dip_deg(), read);
  // (0, 90] as docs/design/MODELS.md has it, but Lf = (throw + Tc)/sin(dip) must stay a finite number.
  if (f.dip_deg && !(std::sin(*f.dip_deg * std::numbers::pi / 180.0) >= 1e-290)) {
    root.at("dip_deg").fail(format_value(*f.dip_deg) +
                            " is too small: the fault trace length (throw + Tc)/sin(dip) overflows "
                            "(allowed: (0, 90] with sin(dip) >= 1e-290, i.e. dip >= 5.73e-289 deg)");
  }
  // The defaults are analytic::Fault's own (one place: prediction.hpp).
  const analytic::Fault defaults;
  f.depth_top_m = read_optional(root, "depth_top_m", input_range::depth_m(), read)
                      .value_or(defaults.depth_top_m);
  f.max_burial_m = read_optional(root, "max_burial_m", input_range::depth_m(), read)
                       .value_or(defaults.max_burial_m);
  f.ssf_critical = read_optional(root, "ssf_critical", input_range::ssf_critical(), read)
                       .value_or(defaults.ssf_critical);
  f.stations = static_cast<int>(root.integer_or("stations", defaults.stations,
                                                input_range::stations_min, input_range::stations_max));
  f.water_density_kg_m3 =
      read_optional(root, "water_density_kg_m3", input_range::water_density_kg_m3(), read)
          .value_or(defaults.water_density_kg_m3);
  f.hydrocarbon_density_kg_m3 =
      read_optional(root, "hydrocarbon_density_kg_m3", input_range::hydrocarbon_density_kg_m3(), read)
          .value_or(defaults.hydrocarbon_density_kg_m3);
  if (!(f.hydrocarbon_density_kg_m3 < f.water_density_kg_m3)) {
    // the message names a key of the file: the hydrocarbon density's when given, else the
    // water density's against the default (it said "(root)"; contract audit)
    if (const auto node = root.find("hydrocarbon_density_kg_m3"))
      node->fail("hydrocarbon density " + format_value(f.hydrocarbon_density_kg_m3) +
                 " must be below the water density " + format_value(f.water_density_kg_m3) +
                 " kg/m3 (a column needs buoyancy)");
    root.at("water_density_kg_m3")
        .fail("water density " + format_value(f.water_density_kg_m3) +
              " kg/m3 must be above the hydrocarbon density, " +
              format_value(f.hydrocarbon_density_kg_m3) +
              " kg/m3 by default (give hydrocarbon_density_kg_m3; a column needs buoyancy)");
  }
  return f;
}

analytic::Calibration load_calibration(const JsonNode& root, const std::string& source) {
  root.require_object();
  root.allow_only({"schema", "k", "k_ci95", "r2", "rmse", "n_cases", "cases", "csp_c", "csp_c_ci95",
                   "grain_floor_diameters", "grain_floor_diameters_ci95", "method", "provenance"});
  const std::string schema = root.string("schema");
  if (schema != "smear-calibration/1") {
    root.at("schema").fail("\"" + schema + "\" is not \"smear-calibration/1\"");
  }
  analytic::Calibration c;
  c.k = root.number("k", Range::open_closed(0.0, 1.0e6));
  c.calibrated = true;
  c.source = source;
  // An interval [lo, hi]: lo ≤ hi, both in [0, 1e6] (k_ci95 [-5, 2] used to load; helper
  // qa). Its ends may be 0 (a grain-floor fit's bootstrap reaches k's bound 0), and a
  // percentile interval need not hold the estimate, so neither is refused.
  auto read_interval = [&](const std::string& key) -> std::optional<std::array<double, 2>> {
    auto node = root.find(key);
    if (!node) return std::nullopt;
    const auto e = node->elements(2);
    if (e.size() != 2)
      node->fail("expected [lo, hi], got " + std::to_string(e.size()) + " entries");
    const Range ends = Range::closed(0.0, 1.0e6);
    const double lo = e[0].as_number(ends), hi = e[1].as_number(ends);
    if (!(lo <= hi)) node->fail("lo " + format_value(lo) + " is above hi " + format_value(hi));
    return std::array<double, 2>{lo, hi};
  };
  c.k_ci95 = read_interval("k_ci95");
  c.csp_c = root.number_or("csp_c", 1.0, Range::open_closed(0.0, 1.0e6));
  read_interval("csp_c_ci95");
  // The grain floor of an SDEM calibration (f mean particle diameters) is a property of the
  // simulations, not of a field fault: checked, not used.
  root.number_or("grain_floor_diameters", 0.0, Range::non_negative());
  read_interval("grain_floor_diameters_ci95");
  if (root.find("r2")) c.r2 = root.number("r2", Range::closed(-1.0e308, 1.0));
  root.number_or("rmse", 0.0, Range::non_negative());
  if (root.find("n_cases")) c.n_cases = root.integer("n_cases", 0, 1000000000LL);
  if (auto cases = root.find("cases")) {
    for (const auto& e : cases->elements()) e.require_object();
  }
  c.method = root.string_or("method", "");
  if (auto p = root.find("provenance")) p->require_object();
  return c;
}

analytic::Calibration load_calibration_file(const std::string& path) {
  return load_calibration(JsonNode::load_file(path), path);
}

std::optional<std::string> find_default_calibration(const std::string& installed_data_dir,
                                                    const std::string& source_data_dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    candidates.push_back(exe.parent_path().parent_path() / "share" / "smear" / "calibration" /
                         "default.json");
  }
  if (!installed_data_dir.empty()) {
    candidates.push_back(fs::path(installed_data_dir) / "calibration" / "default.json");
  }
  if (!source_data_dir.empty()) {
    candidates.push_back(fs::path(source_data_dir) / "calibration" / "default.json");
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.string();
  }
  return std::nullopt;
}

analytic::Calibration choose_calibration(const std::string& explicit_path, bool uncalibrated,
                                         const std::string& installed_data_dir,
                                         const std::string& source_data_dir) {
  if (uncalibrated) return {};
  if (!explicit_path.empty()) return load_calibration_file(explicit_path);
  if (auto path = find_default_calibration(installed_data_dir, source_data_dir)) {
    return load_calibration_file(*path);
  }
  return {};
}

}  // namespace smear::cli
