// result.json writer of `smear sdem run` (sdem_result.hpp).
#include "support/sdem_result.hpp"
#include "smear/analytic/mohr_coulomb.hpp"

namespace smear::cli {

nlohmann::json sdem_snapshot_json(const sdem::SandboxSnapshotStats& s, const sdem::SandboxCase& c) {
  // per layer: Eq. 3's dip beside the dips along the displacement and the velocity traces
  nlohmann::json dips = nlohmann::json::array();
  for (std::size_t l = 0; l < s.fault_dips.size() && l < c.layers.size(); ++l) {
    const auto& layer = c.layers[l];
    nlohmann::json e = {{"layer", layer.name},
                        {"lithology", layer.lithology == sdem::Lithology::clay ? "clay" : "sand"},
                        {"friction_angle_deg", layer.friction_angle_deg},
                        {"eq3_dip_deg", analytic::failure_plane_angle_deg(layer.friction_angle_deg)}};
    auto put = [&](const sdem::LayerFaultDip& d, const std::string& prefix) {
      e[prefix + "dip_deg"] = d.rows >= 3 ? nlohmann::json(d.dip_deg) : nlohmann::json(nullptr);
      e[prefix + "rows"] = d.rows;
    };
    put(s.fault_dips[l], "");
    if (l < s.active_fault_dips.size()) put(s.active_fault_dips[l], "active_");
    dips.push_back(e);
  }
  return {{"throw_m", s.throw_m},
          {"particles", s.particles},
          {"smear_status", sdem::to_string(s.smear.status)},
          {"fault_trace_length_m", s.smear.fault_trace_length_m},
          {"fault_trace_coverage", s.smear.trace_coverage},
          {"smear_thickness_mean_m", s.smear.thickness_mean_m},
          {"smear_thickness_min_m", s.smear.thickness_min_m},
          {"continuous", s.smear.continuous},
          {"clay_fault_zone_p_pa", s.clay_fault_zone_p_pa},
          {"clay_far_p_pa", s.clay_far_p_pa},
          {"sand_fault_zone_p_pa", s.sand_fault_zone_p_pa},
          {"sand_far_p_pa", s.sand_far_p_pa},
          {"clay_fault_zone_p_over_lithostatic", s.clay_fault_zone_p_norm},
          {"clay_far_p_over_lithostatic", s.clay_far_p_norm},
          {"sand_fault_zone_p_over_lithostatic", s.sand_fault_zone_p_norm},
          {"sand_far_p_over_lithostatic", s.sand_far_p_norm},
          {"sand_fault_zone_porosity", s.sand_fault_zone_porosity},
          {"sand_far_porosity", s.sand_far_porosity},
          {"footwall_bed_near_thickness_m", s.footwall_bed_near_thickness_m},
          {"footwall_bed_far_thickness_m", s.footwall_bed_far_thickness_m},
          {"fault_dip_by_layer", dips}};
}

nlohmann::json sdem_smear_json(const sdem::SmearMeasurement& m) {
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& s : m.profile)
    profile.push_back({{"d_over_lf", s.d_over_lf},
                       {"thickness_m", s.thickness_m},
                       {"x_m", s.x_m},
                       {"y_m", s.y_m},
                       {"zone_width_m", s.zone_width_m},
                       {"sealed", s.sealed}});
  nlohmann::json trace = nlohmann::json::array(), on_face = nlohmann::json::array();
  for (const auto& p : m.trace) {
    trace.push_back({p.x_m, p.y_m});
    on_face.push_back(p.on_face);
  }
  return {{"fault_trace_length_m", m.fault_trace_length_m},
          {"fault_trace_coverage", m.trace_coverage},
          {"smear_thickness_mean_m", m.thickness_mean_m},
          {"smear_thickness_min_m", m.thickness_min_m},
          {"continuous", m.continuous},
          {"smear_status", sdem::to_string(m.status)},
          {"smear_message", m.message},
          {"profile", profile},
          {"cutoffs",
           {{"footwall", {m.footwall_cutoff_x_m, m.footwall_cutoff_y_m}},
            {"hanging_wall", {m.hanging_wall_cutoff_x_m, m.hanging_wall_cutoff_y_m}}}},
          {"fault_trace", trace},
          {"fault_trace_on_face", on_face}};
}

nlohmann::json sdem_measurement_options_json(const sdem::SmearMeasurementOptions& o) {
  return {{"stations", o.stations},
          {"far_min", o.far_min},
          {"far_max", o.far_max},
          {"trace_basement_face", o.trace_footwall_face}};
}

nlohmann::json sdem_result_json(const sdem::SandboxResult& r, const sdem::SandboxCase& c,
                                const nlohmann::json& input) {
  nlohmann::json snaps = nlohmann::json::array();
  for (const auto& s : r.snapshots) snaps.push_back(sdem_snapshot_json(s, c));
  nlohmann::json doc = {
      {"schema", "smear-sdem-result/1"},
      {"name", c.name},
      {"throw_m", r.throw_m},
      {"clay_thickness_m", r.clay_thickness_m},
      {"phi_clay_deg", r.phi_clay_deg},
      {"phi_sand_deg", r.phi_sand_deg},
      {"particles", r.particles},
      {"particles_initial", r.particles_initial},
      {"dt_s", r.dt_s},
      {"steps", r.steps},
      {"settling_steps", r.settling_steps},
      {"wall_time_s", r.wall_time_s},
      {"resumes", r.resumes},
      {"settled_porosity", r.settled_porosity},
      {"settled_height_m", r.settled_height_m},
      {"layer_scale", r.layer_scale},
      {"density_scaling", c.engine.density_scaling},
      {"inertial_number", r.inertial_number},
      {"measurement", sdem_measurement_options_json(c.measurement)},
      {"snapshots", snaps},
      {"final", sdem_snapshot_json(r.final_stats, c)},
      {"input", input}};
  doc.update(sdem_smear_json(r.smear));
  return doc;
}

namespace {
constexpr const char* kPartialTraceStart = "the fault trace reaches only ";
}

std::string partial_trace_note(const sdem::SmearMeasurement& m) {
  if (m.status != sdem::SmearStatus::ok || !(m.trace_coverage < 0.9)) return "";
  return kPartialTraceStart + std::to_string(static_cast<int>(std::floor(100.0 * m.trace_coverage))) +
         " % of the height between the cutoffs, so Lf and the mean smear thickness describe the "
         "traced part (fault_trace_coverage in result.json)";
}

bool is_partial_trace_note(const std::string& note) { return note.rfind(kPartialTraceStart, 0) == 0; }

}  // namespace smear::cli
