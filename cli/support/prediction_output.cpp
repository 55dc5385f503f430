#include "support/prediction_output.hpp"
#include "support/json_input.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "smear/analytic/fault_seal_pressure.hpp"

namespace smear::cli {
nlohmann::ordered_json json_number(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 (e.g. an input "throw_m": -0.0) is written as 0.0
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json prediction_to_json(const analytic::Prediction& p,
                                          const analytic::Fault& fault) {
  nlohmann::ordered_json j;
  j["schema"] = "smear-prediction/1";
  j["calibrated"] = p.calibration.calibrated;
  j["k"] = json_number(p.calibration.k);
  nlohmann::ordered_json cal;
  cal["source"] = p.calibration.calibrated ? p.calibration.source : "none (k = 1)";
  if (p.calibration.k_ci95) {
    cal["k_ci95"] = {json_number((*p.calibration.k_ci95)[0]), json_number((*p.calibration.k_ci95)[1])};
  }
  if (p.calibration.r2) cal["r2"] = json_number(*p.calibration.r2);
  if (p.calibration.n_cases) cal["n_cases"] = *p.calibration.n_cases;
  if (p.calibration.r2 && *p.calibration.r2 < 0.5) {
    cal["warning"] = "the calibration fits its cases poorly (R2 < 0.5): treat k, and so "
                     "smear_thickness_mean_m, as provisional (docs/calibration.md)";
  }
  if (!p.calibration.method.empty()) cal["method"] = p.calibration.method;
  cal["csp_c"] = json_number(p.calibration.csp_c);
  j["calibration"] = std::move(cal);
  j["throw_m"] = json_number(fault.throw_m);
  j["dip_deg"] = json_number(p.dip_deg);
  j["dip_source"] = p.dip_from_sand ? "theta_sand (Eq. 3)" : "input";
  j["ssf_critical"] = json_number(fault.ssf_critical);
  // What afpd_bar and column_height_m were computed with, defaults included (helper qa: a
  // gas run could not be told from an oil run by its output).
  j["depth_top_m"] = json_number(fault.depth_top_m);
  j["max_burial_m"] = json_number(fault.max_burial_m);
  j["water_density_kg_m3"] = json_number(fault.water_density_kg_m3);
  j["hydrocarbon_density_kg_m3"] = json_number(fault.hydrocarbon_density_kg_m3);
  j["gravity_m_s2"] = json_number(analytic::standard_gravity_m_s2);

  auto beds = nlohmann::ordered_json::array();
  for (const auto& b : p.beds) {
    nlohmann::ordered_json o;
    o["name"] = b.name;
    o["theta_clay_deg"] = json_number(b.theta_clay_deg);
    o["theta_sand_deg"] = json_number(b.theta_sand_deg);
    o["unstable_volume_m2"] = json_number(b.unstable_volume_m2);
    o["fault_trace_length_m"] = json_number(b.fault_trace_length_m);
    o["smear_thickness_mean_m"] = json_number(b.smear_thickness_mean_m);
    o["ssf"] = json_number(b.ssf);
    o["continuous"] = b.continuous;
    o["phi_clay_deg"] = json_number(b.phi_clay_deg);
    o["phi_sand_deg"] = json_number(b.phi_sand_deg);
    o["clay_thickness_m"] = json_number(b.clay_thickness_m);
    o["bed_throw_m"] = json_number(b.throw_m);
    o["footwall_cutoff_top_m"] = json_number(b.footwall_cutoff_top_m);
    o["hanging_wall_cutoff_base_m"] = json_number(b.hanging_wall_cutoff_base_m);
    if (!b.note.empty()) o["note"] = b.note;
    beds.push_back(std::move(o));
  }
  j["beds"] = std::move(beds);

  auto stations = nlohmann::ordered_json::array();
  for (const auto& s : p.stations) {
    nlohmann::ordered_json o;
    o["depth_m"] = json_number(s.depth_m);
    o["distance_m"] = json_number(s.distance_m);
    o["sgr_pct"] = json_number(s.sgr_pct);
    o["csp"] = json_number(s.csp);
    o["smear_thickness_m"] = json_number(s.smear_thickness_m);
    o["juxtaposition"] = analytic::to_string(s.juxtaposition);
    o["afpd_bar"] = json_number(s.afpd_bar);
    o["column_height_m"] = json_number(s.column_height_m);
    stations.push_back(std::move(o));
  }
  j["stations"] = std::move(stations);
  j["notes"] = p.notes;
  return j;
}

std::string prediction_json_text(const analytic::Prediction& p, const analytic::Fault& fault) {
  return json_text(prediction_to_json(p, fault));
}

std::string stations_csv_text(const analytic::Prediction& p,
                              const analytic::PredictionDistribution* distribution) {
  if (distribution && distribution->stations.size() != p.stations.size()) {
    throw std::logic_error("stations_csv_text: the distribution's stations do not match");
  }
  std::string out =
      "depth_m,distance_m,sgr_pct,csp,smear_thickness_m,juxtaposition,afpd_bar,column_height_m";
  out += distribution ? ",p10_sgr_pct,p50_sgr_pct,p90_sgr_pct\n" : "\n";
  out.reserve(out.size() + p.stations.size() * (distribution ? 150 : 96));
  char line[320];
  // -0.0 is written as 0, as in the JSON (an SGR window of zero Vsh gave "-0"; helper qa)
  auto z = [](double v) { return v == 0.0 ? 0.0 : v; };
  for (std::size_t i = 0; i < p.stations.size(); ++i) {
    const auto& s = p.stations[i];
    std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.10g,%.10g,%s,%.10g,%.10g", z(s.depth_m),
                  z(s.distance_m), z(s.sgr_pct), z(s.csp), z(s.smear_thickness_m),
                  analytic::to_string(s.juxtaposition), z(s.afpd_bar), z(s.column_height_m));
    out += line;
    if (distribution) {
      const auto& q = distribution->stations[i].sgr_pct;
      std::snprintf(line, sizeof line, ",%.10g,%.10g,%.10g", z(q.p10), z(q.p50), z(q.p90));
      out += line;
    }
    out += '\n';
  }
  return out;
}

}  // namespace smear::cli
