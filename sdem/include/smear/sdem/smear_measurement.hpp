// Measuring a clay smear in a particle state (docs/design/SDEM.md §3; Egholm et al., Fig. 2D and
// Fig. 4C: the average smear thickness T̄cs along the fault trace of length Lf).
//
// Purpose: turn a particle state after a given throw into the numbers Eq. 5
//   T̄cs ∝ [cot θc − cot θs] Tc² / Lf
// is calibrated against: the fault trace, the clay cutoffs on it, Lf, the thickness
// profile vs d/Lf, its mean, its minimum and whether the smear is continuous.
//
// Inputs:
//   state        particle positions, radii and cumulative displacement (ux, uy) since
//                faulting began [m]
//   source_mask  per particle: 1 if it belongs to the source ("clay") bed, else 0
//   hint         the known basement-fault kinematics (hanging-wall displacement vector)
//                and the source bed's initial thickness [m]
//
// Method (numbered as in docs/design/SDEM.md §3):
//  1. Fault trace. Each particle's displacement is projected on the hanging-wall
//     displacement vector u_hw: f = (u · u_hw)/|u_hw|² (0 = footwall, 1 = hanging wall).
//     The particles are cut into horizontal rows (height `row_height_m`); in each row the
//     centre-line position x_c is the split that best separates f < ½ (left, footwall)
//     from f ≥ ½ (right), weighted by particle area. Rows without both sides are dropped;
//     x_c(y) is smoothed by a running median over `smoothing_rows` rows. The method is
//     validated on faults of about 65° (tests, docs/sdem-cases.md); below about 50° the
//     horizontal rows cut the fault too obliquely and Lf reads far too short.
//     Where the hint gives a rigid footwall face (the sandbox's basement block), rows wholly
//     below its top have no footwall particles: there the candidate is the split among the
//     particles within 2 Tc of the face if that lies right of the face, else the face; the
//     running median runs over all rows and clamps these rows to the face (option
//     trace_footwall_face), so the trace reaches cutoffs that lie on the face.
//  2. Cutoffs. Away from the fault (horizontal distance from the trace in
//     [far_min, far_max] · Tc) the footwall bed's base y_fb and the hanging-wall bed's top
//     y_ht are the 2% / 98% area quantiles of source particles' y, widened by one mean
//     particle radius; when the trace has points on the face, the hanging-wall window
//     counts below the face's top only particles with f ≥ 1 − f_edge (all of them if fewer
//     than 3 pass). The footwall cutoff is the trace point at y_fb, the hanging-wall
//     cutoff the one at y_ht; Lf is the trace arclength between them (0 while the beds
//     still touch across the fault, y_ht ≥ y_fb). A trace that ends between the cutoffs is
//     clamped at its end: Lf is then the traced part only (trace_coverage < 1).
//  3. Stations at d/Lf = (k + ½)/n, k = 0..n−1, d measured down the trace from the
//     footwall cutoff. At each, particles in a strip of length `strip_length_m` along the
//     trace are binned by their signed distance normal to the trace (bins of
//     `bin_width_m`, out to ±Tc). The fault zone is the run of bins around the trace
//     whose mean f lies in (f_edge, 1 − f_edge), widened by `zone_margin_bins` bins each
//     side (below the hint's face top, not past the face: the bins beyond it are basement). The
//     clay thickness is Σ over the zone's bins of (source area / particle area)
//     × bin width: the bulk thickness of clay crossed by the trace normal. A station is
//     "sealed" when at least one zone bin is mostly (≥ ½ by area) clay; the smear is
//     continuous when every station is sealed.
// Output: SmearMeasurement (status + message, the trace, cutoffs, Lf, profile, mean, min).
// Example: see tests/smear_measurement_test.cpp (an inclined band 1 cm thick reads
//   T̄cs ≈ 0.01 m, continuous).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "smear/sdem/state.hpp"

namespace smear::sdem {

/// What is known of the fault before measuring: the imposed kinematics and the bed.
struct FaultHint {
  double hanging_wall_ux_m = 0.0;  ///< displacement of the moving basement block [m]
  double hanging_wall_uy_m = 0.0;  ///< (negative: down) [m]
  double source_thickness_m = 0.1; ///< initial thickness Tc of the source bed [m]
  /// The fixed face of the footwall basement block, where it bounds the particles (the
  /// sandbox's, sandbox.hpp): from its top (face_top_x_m, face_top_y_m) down-dip, direction
  /// (cos face_dip_deg, −sin face_dip_deg), for face_length_m [m]. Below its top the
  /// footwall side of the fault is this face, not particles. face_length_m = 0 (the
  /// default): no face.
  double face_top_x_m = 0.0;
  double face_top_y_m = 0.0;
  double face_dip_deg = 90.0;
  double face_length_m = 0.0;
};

struct SmearMeasurementOptions {
  std::size_t stations = 20;       ///< number of stations between the cutoffs
  double row_height_m = 0.0;       ///< trace row height; 0 = 3 mean particle diameters
  std::size_t smoothing_rows = 5;  ///< running-median window of the trace (rows)
  double far_min = 0.75;           ///< far-field window, in units of Tc, from the trace
  double far_max = 2.0;
  double strip_length_m = 0.0;     ///< station strip length along the trace; 0 = 3 mean diameters
  double bin_width_m = 0.0;        ///< normal bin width; 0 = 1 mean diameter
  double f_edge = 0.05;            ///< fault zone: mean displacement fraction in (f_edge, 1−f_edge)
  int zone_margin_bins = 1;        ///< bins added on each side of the zone
  /// Continue the trace down the hint's footwall face (step 1): in a row wholly below the
  /// face's top the trace lies at the particle split near the face where that is right of
  /// it, else on the face; below the face's top the hanging-wall far-field window then
  /// counts only particles with f ≥ 1 − f_edge (step 2). false: such rows are ordinary rows
  /// (one without a split is dropped, so the trace ends at the lowest split row), as before
  /// 13 Dec 2026. (CASE.json: measurement.trace_basement_face.)
  bool trace_footwall_face = true;
};

struct TracePoint {
  double x_m = 0, y_m = 0;
  double s_m = 0;  ///< arclength from the top of the trace [m]
  /// The point lies on the hint's footwall face (step 1), whose dip is the boundary's, not
  /// the fault's: fault_dip_by_layer leaves it out.
  bool on_face = false;
};

struct SmearStation {
  double d_over_lf = 0;   ///< normalised distance from the footwall cutoff
  double x_m = 0, y_m = 0;
  double thickness_m = 0; ///< clay thickness across the fault zone, normal to the trace
  double zone_width_m = 0;
  bool sealed = false;    ///< some bin across the zone is mostly clay
};

enum class SmearStatus { ok, no_fault, no_source_bed, beds_in_contact };

struct SmearMeasurement {
  SmearStatus status = SmearStatus::no_fault;
  std::string message;
  std::vector<TracePoint> trace;  ///< fault-zone centre line, top to bottom
  double footwall_cutoff_x_m = 0, footwall_cutoff_y_m = 0;
  double hanging_wall_cutoff_x_m = 0, hanging_wall_cutoff_y_m = 0;
  double footwall_bed_top_m = 0, footwall_bed_base_m = 0;
  double hanging_wall_bed_top_m = 0, hanging_wall_bed_base_m = 0;
  double fault_trace_length_m = 0;  ///< Lf
  /// Share of the height between the cutoffs (hanging-wall top y_ht to footwall base y_fb)
  /// that the trace reaches [-]: 1 when it spans both cutoffs. Below 1 the trace ends short of
  /// a cutoff (e.g. where the moving basement, not particles, forms the footwall): the cutoff
  /// is then placed at the trace's end, and Lf and the stations cover only the traced part;
  /// `message` says so when the trace ends more than one row height short (its points are
  /// row centres). The status stays `ok`. (0 unless the status is `ok`.)
  double trace_coverage = 0;
  std::vector<SmearStation> profile;
  double thickness_mean_m = 0;      ///< T̄cs
  double thickness_min_m = 0;
  bool continuous = false;
};

const char* to_string(SmearStatus s);

/// Measures the smear (steps 1–3 above). Never throws for odd states: a state without a
/// fault or without source particles comes back with that status and a message.
/// Throws std::invalid_argument if source_mask.size() != state.size().
SmearMeasurement measure_smear(const ParticleState& state,
                               const std::vector<std::uint8_t>& source_mask,
                               const FaultHint& hint,
                               const SmearMeasurementOptions& options = {});

/// Fault-trace x at height y by linear interpolation of the trace (clamped at its ends).
double trace_x_at(const std::vector<TracePoint>& trace, double y_m);

/// Dip of the fault trace where it crosses one layer.
struct LayerFaultDip {
  int layer = -1;
  /// Dip [deg] from the horizontal, measured on the hanging-wall side (+x, the footwall on
  /// the left as in measure_smear): below 90° for a normal fault dipping toward the hanging
  /// wall, 90° vertical, above 90° where the trace leans back over the footwall; in (0, 180).
  /// 0 when not measured (rows < 3).
  double dip_deg = 0;
  std::size_t rows = 0;  ///< trace points the fit used
  /// Range of their heights [m] (0 when rows = 0).
  double y_top_m = 0, y_base_m = 0;
};

/// The fault's dip layer by layer: the refraction that Egholm et al. (Eq. 3, Fig. 2D) read
/// as θ = 45° + φ/2 of each layer (σ3 horizontal under gravity, so θ is the dip of a
/// normal fault; a clay layer weaker than the sand around it bends the fault to a lower
/// dip, the "contractional bend"). Each trace point is given the layer that holds most of
/// the particle area just on the footwall side of it (x in [x_trace − window, x_trace),
/// |y − y_trace| ≤ half the trace's row spacing; window 0 = 2 mean particle diameters), and
/// a least-squares line x = a + b·y through each layer's points gives
/// dip = atan2(1, −b) [deg]. Trace points on a footwall face (TracePoint::on_face) are left
/// out: their dip is the basement's. Inputs: the state, a trace from measure_smear (top to bottom),
/// layer_of[i] = the layer index of particle i (negative: none, e.g. sediment) and the
/// number of layers. Returns one entry per layer 0..layers−1, in order; a layer the trace
/// crosses at fewer than 3 points has rows < 3 and dip_deg 0. Throws std::invalid_argument
/// if layer_of.size() != state.size().
/// Example: tests/smear_measurement_test.cpp (a fault dipping 60° through sand and 45° in
/// the clay between reads 60 / 45 / 60 ± 2°).
std::vector<LayerFaultDip> fault_dip_by_layer(const ParticleState& state,
                                              const std::vector<TracePoint>& trace,
                                              const std::vector<int>& layer_of, int layers,
                                              double window_m = 0.0);

}  // namespace smear::sdem
