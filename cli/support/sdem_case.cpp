// CASE.json loader (docs/sdem-cases.md). See sdem_case.hpp.
#include "support/sdem_case.hpp"

#include "support/sdem_config.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace smear::cli {
namespace {

using sdem::SandboxCase;

constexpr long long kMaxSeed = 9007199254740991LL;  // 2^53 − 1: exact in JSON numbers

void read_engine(const JsonNode& e, SandboxCase& c) {
  e.require_object();
  e.allow_only({"time_step_safety", "time_step_s", "density_scaling", "normal_stiffness_pa",
                "tangential_stiffness_ratio", "damping", "damping_coefficient",
                "contact_damping_ratio", "regulation", "regulation_smoothing_passes",
                "regulation_correction_passes", "regulation_interval", "plastic_overlap_cap",
                "porosity_n0", "control_throw_m", "rotations", "contact_friction",
                "rolling_resistance"});
  auto& o = c.engine;
  o.time_step_safety = e.number_or("time_step_safety", o.time_step_safety, Range::open_closed(0, 1));
  // a negative step said "outside [0, inf]"; its real range (against the stability limit)
  // is checked once the whole case is read (fuzz review)
  if (e.has("time_step_s") && e.at("time_step_s").raw().is_number() && e.at("time_step_s").raw().get<double>() < 0)
    e.at("time_step_s").fail(format_value(e.at("time_step_s").raw().get<double>()) +
                             " s is negative: give 0 to derive the step (time_step_safety · sqrt(m_min/kn)) "
                             "or a step in [1e-4, 1] · sqrt(m_min/kn) of the lightest disc");
  o.time_step_s = e.number_or("time_step_s", o.time_step_s, Range::non_negative());
  o.density_scaling = e.number_or("density_scaling", o.density_scaling, Range::closed(1, 1e6));
  c.normal_stiffness_pa =
      e.number_or("normal_stiffness_pa", c.normal_stiffness_pa, Range::open_closed(0, 1e12));
  c.tangential_stiffness_ratio =
      e.number_or("tangential_stiffness_ratio", c.tangential_stiffness_ratio, Range::closed(0, 1));
  std::string damping = e.choice_or("damping", sdem::to_string(o.damping),
                                    {"none", "local_absolute", "local_affine", "local_mean"});
  o.damping = sdem::damping_mode_from_string(damping);
  o.damping_coefficient =
      e.number_or("damping_coefficient", o.damping_coefficient, Range::half_open(0, 1));
  o.contact_damping_ratio =
      e.number_or("contact_damping_ratio", o.contact_damping_ratio, Range::closed(0, 1));
  o.regulation = e.boolean_or("regulation", o.regulation);
  // The ranges are SimulationOptions::validate()'s, so a bad value is refused here, by its
  // JSON path, before anything is deposited or written.
  using O = sdem::SimulationOptions;
  o.regulation_smoothing_passes = int(e.integer_or(
      "regulation_smoothing_passes", o.regulation_smoothing_passes, 0, O::kMaxSmoothingPasses));
  o.regulation_correction_passes = int(e.integer_or(
      "regulation_correction_passes", o.regulation_correction_passes, 1, O::kMaxCorrectionPasses));
  o.regulation_interval =
      int(e.integer_or("regulation_interval", o.regulation_interval, 1, O::kMaxRegulationInterval));
  o.plastic_overlap_cap = e.number_or("plastic_overlap_cap", o.plastic_overlap_cap,
                                      Range::closed(0, O::kMaxPlasticOverlapCap));
  o.porosity_n0 = e.number_or("porosity_n0", o.porosity_n0, Range::half_open(0, 0.9));
  c.control_throw_m = e.number_or("control_throw_m", c.control_throw_m, Range::open_closed(0, 1));
  // The classic DEM contact laws (off by default), as `smear sdem biaxial` has them, so a
  // sandbox can be run with a plain DEM for comparison (docs/sdem-cases.md).
  read_contact_laws(e, o);
}

}  // namespace

/// Most layers and snapshots a case may list (the paper's experiment has 3 layers and 4
/// snapshots; a run writes 7 files per snapshot).
constexpr std::size_t kMaxSandboxLayers = 100;
constexpr std::size_t kMaxSnapshots = 1000;

LoadedSdemCase load_sdem_case(const JsonNode& root) {
  LoadedSdemCase out;
  SandboxCase& c = out.config;
  out.input = root.raw();
  root.require_object();
  root.allow_only({"name", "box", "particles", "settling", "layers", "streaks", "fault",
                   "sedimentation", "snapshot_throws_m", "checkpoint_interval_s",
                   "base_friction_deg", "engine", "measurement"});
  c.name = root.string_or("name", std::filesystem::path(root.file()).stem().string());
  if (c.name.empty()) root.at("name").fail("must not be empty");

  auto box = root.at("box");
  box.require_object();
  box.allow_only({"width_m", "height_m"});
  c.box_width_m = box.number("width_m", Range::open_closed(0, 10));
  c.box_height_m = box.number("height_m", Range::open_closed(0, 10));

  auto p = root.at("particles");
  p.require_object();
  p.allow_only({"radius_min_m", "radius_max_m", "size_distribution", "target_count",
                "density_kg_m3", "seed"});
  c.radius_min_m = p.number("radius_min_m", Range::open(0, 1));
  c.radius_max_m = p.number("radius_max_m", Range::closed(c.radius_min_m, 1));
  c.size_distribution = sdem::size_distribution_from_string(
      p.choice_or("size_distribution", "inverse_square", {"inverse_square", "uniform"}));
  c.target_count = std::size_t(p.integer("target_count", 10, 10000000));
  c.density_kg_m3 = p.number("density_kg_m3", Range::open_closed(0, 1e5));
  c.seed = std::uint64_t(p.integer_or("seed", 1, 0, kMaxSeed));
  if (c.radius_max_m > 0.25 * std::min(c.box_width_m, c.box_height_m))
    p.at("radius_max_m").fail(format_value(c.radius_max_m) + " m must be at most a quarter of the box size, " +
                              format_value(0.25 * std::min(c.box_width_m, c.box_height_m)) +
                              " m (allowed [radius_min_m, min(box.width_m, box.height_m)/4])");
  {
    // The count decides the settled column, and the layers are rescaled to it: 20,000 discs
    // of the tiny preset's radii made a 4 m column in a 0.3 m box (layers x13, no source bed
    // found) and 10^7 sat in deposition for minutes (modeller review). Up to twice the box
    // height is allowed (the presets fill 1.02-1.03 of it).
    const double disc_area = c.mean_disc_area_m2();
    const double column_m = sdem::settled_column_height_m(static_cast<double>(c.target_count), disc_area, c.box_width_m);
    if (column_m > 2.0 * c.box_height_m) {
      const double fits = sdem::settled_disc_count(2.0 * c.box_height_m, disc_area, c.box_width_m);
      const std::string allowed =
          fits >= 10.0 ? "i.e. at most " + std::to_string(static_cast<long long>(fits)) +
                             " discs (the layers are rescaled to the settled column)"
                       : "which not even the minimum of 10 discs meets: give smaller radii or a taller box";
      p.at("target_count")
          .fail(std::to_string(c.target_count) + " discs of these radii settle to a column about " +
                format_value(column_m, 3) + " m high (solid fraction " +
                format_value(sdem::kSettledSolidFraction) + "), " + format_value(column_m / c.box_height_m, 3) +
                " times box.height_m = " + format_value(c.box_height_m) +
                " m: allowed up to twice the box height, " + allowed);
    }
  }

  if (auto s = root.find("settling")) {
    s->require_object();
    s->allow_only({"friction_angle_deg", "cohesion_pa", "min_time_s", "max_time_s", "kinetic_ratio"});
    c.settling_min_time_s = s->number_or("min_time_s", 0.0, Range::closed(0, 1000));
    c.settling_friction_deg = s->number_or("friction_angle_deg", 5.0, Range::closed(0, 89));
    c.settling_cohesion_pa = s->number_or("cohesion_pa", 0.0, Range::closed(0, 1e9));
    c.settling_max_time_s = s->number_or("max_time_s", c.settling_max_time_s, Range::open_closed(0, 1000));
    c.settling_kinetic_ratio =
        s->number_or("kinetic_ratio", c.settling_kinetic_ratio, Range::open(0, 1));
    // a minimum above the cap used to be cut to the cap without a word
    if (c.settling_min_time_s > c.settling_max_time_s)
      s->at("min_time_s").fail(format_value(c.settling_min_time_s) + " s is above settling.max_time_s = " +
                               format_value(c.settling_max_time_s) + " s: allowed [0, " +
                               format_value(c.settling_max_time_s) + "]");
  }

  auto layers = root.array("layers", 1);
  if (layers.size() > kMaxSandboxLayers) {
    // 100,000 thin layers ran out of memory after writing DIR/checkpoint (found by helper qa)
    root.at("layers").fail(std::to_string(layers.size()) + " layers: allowed 1 to " +
                           std::to_string(kMaxSandboxLayers));
  }
  c.layers.clear();
  int markers = 0;
  for (const auto& l : layers) {
    l.require_object();
    l.allow_only({"name", "lithology", "thickness_m", "friction_angle_deg", "cohesion_pa",
                  "marker"});
    sdem::SandboxLayer layer;
    layer.name = l.string_or("name", "layer " + std::to_string(c.layers.size() + 1));
    layer.lithology =
        l.choice("lithology", {"sand", "clay"}) == "clay" ? sdem::Lithology::clay : sdem::Lithology::sand;
    layer.thickness_m = l.number("thickness_m", Range::open_closed(0, 10));
    layer.friction_angle_deg = l.number("friction_angle_deg", Range::closed(0, 89));
    layer.cohesion_pa = l.number_or("cohesion_pa", 0.0, Range::closed(0, 1e9));
    layer.marker = l.boolean_or("marker", layer.lithology == sdem::Lithology::clay);
    if (layer.marker) ++markers;
    c.layers.push_back(layer);
  }
  if (markers > 1)
    root.at("layers").fail("at most one layer may be the source bed (clay or \"marker\": true)");
  // a run without a source bed measures no smear: say so before it runs, not only in its
  // smear_status at the end (fuzz review)
  if (markers == 0)
    out.notes.push_back("no layer is clay or \"marker\": true, so the run has no source bed and "
                        "measures no smear (smear_status no_source_bed); mark the layer to follow "
                        "with \"marker\": true");
  const double sum = c.layers_thickness_m();
  if (std::abs(sum - c.box_height_m) > 0.01 * c.box_height_m) {
    std::ostringstream msg;
    msg << "layers: thicknesses sum to " << sum << " m, box.height_m is " << c.box_height_m
        << " m; they are rescaled to the settled height";
    out.notes.push_back(msg.str());
  }

  if (auto s = root.find("streaks")) {
    s->require_object();
    s->allow_only({"spacing_m", "thickness_m"});
    // each key on its own default (a block with only spacing_m was refused: helper qa)
    c.streak_spacing_m = s->number_or("spacing_m", c.streak_spacing_m, Range::open_closed(0, 10));
    c.streak_thickness_m = s->number_or("thickness_m", std::min(c.streak_thickness_m, 0.5 * c.streak_spacing_m),
                                        Range::half_open(0, c.streak_spacing_m));
  }

  auto f = root.at("fault");
  f.require_object();
  f.allow_only({"x_m", "dip_deg", "speed_m_s", "throw_m"});
  c.fault_x_m = f.number("x_m", Range::open(0, c.box_width_m));
  c.fault_dip_deg = f.number("dip_deg", Range::closed(20, 90));
  if (c.fault_dip_deg < 50) {
    out.notes.push_back("fault.dip_deg = " + format_value(c.fault_dip_deg) +
                        ": the smear measurement was validated at the paper's 65 deg; below 50 deg "
                        "its traced Lf comes out well below (throw - Tc)/sin(dip) and the close-up "
                        "pictures miss the fault (docs/sdem-cases.md): treat the smear figures as "
                        "unvalidated");
  }
  // Below 1e-6 m/s the basement's step (speed × dt) vanishes beside its position in floating
  // point: 1e-20 m/s "finished" at throw 0 (found by helper qa).
  c.fault_speed_m_s = f.number("speed_m_s", Range::closed(1e-6, 10));
  c.target_throw_m = f.number("throw_m", Range::open_closed(0, 10));
  // The paper drives 0.42 m of throw under a 0.3 m column (1.4×), the sediment filling the
  // hanging wall; far beyond that the run grows sediment for hours on a geometry no longer
  // the experiment's (helper qa: 10 m in a 0.3 m box, accepted silently).
  if (c.target_throw_m > 3.0 * c.box_height_m)
    out.notes.push_back("fault.throw_m = " + format_value(c.target_throw_m) + " m is " +
                        format_value(c.target_throw_m / c.box_height_m, 3) +
                        " times box.height_m = " + format_value(c.box_height_m) +
                        " m (the paper: 0.42 m under 0.3 m, 1.4 times): the sediment on the "
                        "hanging wall will outgrow the column many times over");

  c.sedimentation = root.boolean_or("sedimentation", true);
  c.base_friction_deg = root.number_or("base_friction_deg", c.layers.back().friction_angle_deg,
                                       Range::closed(0, 89));
  if (root.has("snapshot_throws_m")) {
    c.snapshot_throws_m.clear();
    double prev = -1;
    const auto throws = root.array("snapshot_throws_m");
    if (throws.size() > kMaxSnapshots) {
      // each snapshot writes a picture and VTK files: a million of them were taken
      root.at("snapshot_throws_m").fail(std::to_string(throws.size()) + " snapshots: allowed 0 to " +
                                        std::to_string(kMaxSnapshots));
    }
    for (const auto& v : throws) {
      double t = v.as_number(Range::closed(0, c.target_throw_m));
      if (t <= prev) v.fail("snapshot throws must be increasing");
      prev = t;
      c.snapshot_throws_m.push_back(t);
    }
  } else {
    c.snapshot_throws_m = {0.0, c.target_throw_m};
  }
  c.checkpoint_interval_s =
      root.number_or("checkpoint_interval_s", 60.0, Range::open_closed(0, 1e6));
  if (auto e = root.find("engine")) read_engine(*e, c);
  if (c.engine.time_step_s > 0) {
    // Explicit integration is stable only below √(m/kn) for the lightest disc: a larger
    // step explodes the packing.
    const double limit = sdem::stability_time_step_limit_s(c);
    if (c.engine.time_step_s < 1e-4 * limit) {
      // more than 10,000 steps per contact period: the run would barely advance (1e-300
      // ran forever, found by helper qa)
      root.at("engine").at("time_step_s").fail(
          format_value(c.engine.time_step_s) + " s is below 1e-4 of the stability limit " +
          format_value(limit) + " s: allowed [" + format_value(1e-4 * limit) + ", " +
          format_value(limit) + "], or 0 to derive it");
    }
    if (c.engine.time_step_s > limit) {
      root.at("engine").at("time_step_s").fail(
          format_value(c.engine.time_step_s) + " s is above the stability limit " +
          format_value(limit) + " s = sqrt(m_min/kn) of the lightest disc (radius " +
          format_value(c.radius_min_m) + " m): allowed (0, " + format_value(limit) +
          "], or 0 to derive it");
    }
  }
  // The column's weight must not squeeze the discs through each other (as for sdem settle):
  // kn = 1 Pa ran to the end with exit 0 and a throw of 1,584 m for 5 cm, 1e-300 wrote null
  // numbers (fuzz review). The sandbox runs at g = 9.81 m/s² (sandbox.cpp).
  {
    const bool given = root.has("engine") && root.at("engine").has("normal_stiffness_pa");
    require_column_stiffness(given ? root.at("engine").at("normal_stiffness_pa") : root.at("particles").at("density_kg_m3"),
                             given ? "" : "the default engine.normal_stiffness_pa ", c.normal_stiffness_pa,
                             c.density_kg_m3, 9.81, c.box_height_m,
                             "box.height_m " + format_value(c.box_height_m, 3) + " m");
  }
  // A run of absurdly many steps (density 1e-300: a time step of 1e-150 s, "settling: 0.000 s
  // simulated" forever, deaf to a stop; fuzz review) is refused up front, as sdem settle's.
  {
    constexpr double kMaxRunSteps = 1e10;
    const double dt = c.engine.time_step_s > 0 ? c.engine.time_step_s
                                               : c.engine.time_step_safety * sdem::stability_time_step_limit_s(c);
    const double fault_time_s =
        c.target_throw_m / std::sin(c.fault_dip_deg * 3.14159265358979323846 / 180.0) / c.fault_speed_m_s;
    const double steps = (c.settling_max_time_s + fault_time_s) / dt;
    if (!(steps <= kMaxRunSteps))
      root.at("particles").at("density_kg_m3")
          .fail("with these discs the time step is " + format_value(dt) + " s, and settling.max_time_s " +
                format_value(c.settling_max_time_s) + " s plus the faulting (" + format_value(fault_time_s) +
                " s) take " + format_value(steps, 3) +
                " steps, more than 1e10: use a larger density_kg_m3, engine.density_scaling or radius_min_m, "
                "or a smaller engine.normal_stiffness_pa");
  }
  // A settling cap below the time the column needs is honoured, but said (the tiny preset's
  // 1 s cut its 1.97 s: at throw 0 the clay carried 0.2–0.3 of lithostatic; found by helper qa).
  if (const double needed = sdem::settling_time_needed_s(c); needed > c.settling_max_time_s) {
    out.notes.push_back("settling.max_time_s = " + format_value(c.settling_max_time_s) +
                        " s is shorter than the " + format_value(needed) +
                        " s the column needs (12 H/c, six compressional-wave round trips): "
                        "faulting may start before gravity has loaded the whole column; give "
                        "settling.max_time_s >= " + format_value(needed) + " for a fully loaded start");
  }
  if (auto m = root.find("measurement")) {
    m->require_object();
    m->allow_only({"stations", "far_min", "far_max", "trace_basement_face"});
    c.measurement.stations =
        std::size_t(m->integer_or("stations", static_cast<long long>(c.measurement.stations), 1, 1000));
    c.measurement.far_min = m->number_or("far_min", c.measurement.far_min, Range::closed(0, 10));
    // far_min must stay below the default far_max too (checked only when far_max was given;
    // far_min 2 ran with an empty far field; fuzz review)
    if (!m->has("far_max") && !(c.measurement.far_min < c.measurement.far_max))
      m->at("far_min").fail(format_value(c.measurement.far_min) + " is not below the default far_max " +
                            format_value(c.measurement.far_max) + ": allowed [0, " +
                            format_value(c.measurement.far_max) + "), or give far_max as well");
    c.measurement.far_max =
        m->number_or("far_max", c.measurement.far_max, Range::open_closed(c.measurement.far_min, 20));
    c.measurement.trace_footwall_face =
        m->boolean_or("trace_basement_face", c.measurement.trace_footwall_face);
  }
  return out;
}

LoadedSdemCase load_sdem_case_file(const std::string& path) {
  return load_sdem_case(JsonNode::load_file(path));
}

}  // namespace smear::cli
