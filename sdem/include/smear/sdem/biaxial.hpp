// The biaxial compression test of docs/design/SDEM.md §4.3–4.4: the check that an assigned friction
// angle φ and cohesion c are what the assembly shows.
//
// Specimen: N discs (radii uniform in [r_min, r_max], seeded) placed at random in a box of
// aspect 1:2 and consolidated isotropically to the confining stress σ3 by frictionless
// platens and lateral walls (no gravity). Lateral boundary: per side a stack of short
// vertical wall segments (lateral_segment_diameters·d̄ each, overlapping slightly end to
// end); in line while consolidating, then each segment servo-controlled on its own in x
// to the force σ3 × its share of the height (a flexible, membrane-like boundary), its
// vertical speed the affine motion of the platens at its height. Shear: both platens move
// towards the centre at the axial strain rate ε̇ (quasi-static: ε̇ = I·√(σ3/ρ)/d̄, I the
// inertial number); local damping acts on the velocity relative to the affine field of
// the platens and the mean lateral motion.
//
// Measured (compression positive): σ1 = platen force / current width, σ3 = total lateral
// force / current height, sin φm = (σ1 − σ3)/(σ1 + σ3) at the peak and on the residual
// plateau (mean over the last third of the strain); with several confining stresses the
// envelope q = p sin φ + c cos φ is fitted to the peak (p, q) (least squares). The shear
// band angle: incremental displacements over the band window (from band_start_strain,
// default 2% axial strain, to the end) give a per-particle shear strain (least-squares
// displacement gradient over neighbours within 2.5 d̄, discs within 2 d̄ of a wall left
// out); a scan over orientations finds the line whose normal projection concentrates the
// most shear strain in one band 3 d̄ wide (relative to the band's share of the particles, so
// long diagonals are not favoured); its dip from the σ3 direction (horizontal) is
// reported, to compare with θ = 45° + φ/2 (paper Eq. 3). A second, diagnostic angle: the
// direction of the strongest correlation of the shear strain of 1% increments (microbands).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "smear/sdem/simulation.hpp"

namespace smear::sdem {

struct BiaxialOptions {
  double friction_angle_deg = 25.0;
  double cohesion_pa = 0.0;
  double confining_pa = 10e3;
  std::size_t particles = 1200;
  double radius_min_m = 0.0005;
  double radius_max_m = 0.001;
  double density_kg_m3 = 2650.0;
  /// kn relative to the confining stress (overlap ≈ 2σ3/kn·r).
  double stiffness_over_confining = 1000.0;
  double inertial_number = 1e-3;  ///< sets the axial strain rate (quasi-static ≤ 1e-3)
  double final_axial_strain = 0.12;
  double record_interval_strain = 0.0025;
  /// Band measurement window: from band_start_strain (< 0: the peak) over
  /// band_window_strain (0: to the end).
  double band_start_strain = 0.02;
  double band_window_strain = 0.0;
  /// Short increments (axial strain) over which the direction correlation of the shear
  /// strain is summed (the microband diagnostic, shear_strain_direction_correlation).
  double band_increment_strain = 0.01;
  /// Lateral boundary: a stack of short vertical wall segments per side, each about this
  /// many mean diameters long and servo-controlled on its own to σ3 (a flexible,
  /// membrane-like boundary that lets a shear band cross the specimen); 0 = one rigid
  /// servo wall per side.
  double lateral_segment_diameters = 4.0;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0 = 1 thread below 20,000 discs, else all
  /// Engine settings (regulation, damping). Defaults: regulation on, local_affine damping.
  SimulationOptions engine = default_engine();
  static SimulationOptions default_engine();
  void validate() const;
};

struct BiaxialPoint {
  double axial_strain = 0, volumetric_strain = 0;  ///< compression positive
  double sigma1_pa = 0, sigma3_pa = 0;             ///< compression positive
};

struct BiaxialResult {
  double confining_pa = 0;
  std::vector<BiaxialPoint> curve;
  double peak_stress_ratio = 0;  ///< σ1/σ3 at the peak of (σ1 − σ3)/(σ1 + σ3)
  double peak_axial_strain = 0;
  /// φm [deg] from sin φm = (σ1 − σ3)/(σ1 + σ3) (docs/design/SDEM.md §4.3): at the peak of
  /// the ratio smoothed over 3 records, and from its mean over the last third of the strain.
  double friction_angle_peak_deg = 0;
  double friction_angle_residual_deg = 0;
  double peak_p_pa = 0, peak_q_pa = 0;  ///< (σ1 + σ3)/2, (σ1 − σ3)/2 at the peak
  double shear_band_angle_deg = 0;  ///< band dip from σ3 (horizontal) [deg]; Eq. 3: 45° + φ/2
  /// Where the scan's strip lies (shear_band_strip over band_x, band_y): its direction and
  /// the offset of its centre line [m], for drawing it.
  double shear_band_theta_deg = 0, shear_band_offset_m = 0;
  /// Localisation: the band's share of the shear strain (above the median) minus its share
  /// of the particles; → 1 for a sharp band. Its floor without a band depends on the
  /// specimen (0.04–0.06 for white noise, more for small or patchy fields): compare it with
  /// shear_band_null_score, not with a fixed number.
  double shear_band_score = 0;
  /// The same scan with the non-affine displacements shuffled among the scanned particles
  /// (shear_band_null_scores, kShearBandNullDraws): their median and largest score, the permutation
  /// p-value of shear_band_score among them, and the verdict shear_band_is_localised
  /// (above every draw and ≥ 2× their median). "Localised" means strain concentrated along
  /// a line beyond shuffled noise, not by itself a through-going Coulomb band; without it
  /// shear_band_angle_deg is the scan's best line through noise. NaN / false when there was
  /// nothing to scan.
  double shear_band_null_score = 0;      ///< median of the draws
  double shear_band_null_score_max = 0;  ///< largest draw
  double shear_band_p_value = 0;
  bool shear_band_localised = false;
  /// Microband diagnostic: dip in [0, 90] deg of the strongest direction correlation of the
  /// shear strain of short increments (band_increment_strain) over the band window, and
  /// the summed correlation per 5° direction bin over [0, 180) deg.
  double shear_band_correlation_angle_deg = 0;
  std::vector<double> shear_band_correlation;
  double band_from_strain = 0, band_to_strain = 0;  ///< the band window actually used
  /// Incremental shear strain of the band window per particle (positions at the window's
  /// end; particles near the walls left out): the field the band angle is measured on.
  std::vector<double> band_x, band_y, band_shear_strain;
  std::size_t lateral_segments = 0;  ///< per side (1 = rigid walls)
  /// Lateral boundary at the end: segment centre heights and their left/right x.
  std::vector<double> lateral_profile_y, lateral_profile_left_x, lateral_profile_right_x;
  double porosity_initial = 0;
  std::size_t particles = 0;
  double dt_s = 0;
  std::uint64_t steps = 0;               ///< all steps (consolidation + compression)
  std::uint64_t consolidation_steps = 0;
  double strain_rate_per_s = 0;
  double wall_time_s = 0;
  double max_overlap_ratio = 0;
  /// False when the isotropic consolidation hit its cap (4,000 blocks of 50 steps) before
  /// both wall stresses were within 2 % of σ3: the test then starts from another state.
  bool consolidated = true;
  /// What makes this test's numbers doubtful: an unconsolidated specimen, a σ3 the lateral
  /// servo did not hold (mean beyond ±25 % of the target after 0.5 % strain), no peak
  /// before the final strain (the deviator still rising by > 5 % over the last third and
  /// below 0.9 of the assigned Mohr–Coulomb strength: φ is then a lower bound). Empty when
  /// none applies.
  std::vector<std::string> warnings;
  /// Dilatancy angle ψ [deg] over the last third of the strain (the residual window), from
  /// the volume curve (dilatancy_angle_deg); > 0 for a dilating specimen.
  double dilatancy_angle_deg = 0;
  /// What the numbers say about the material rather than about the test: a specimen that
  /// dilates faster than its residual friction allows (dilatancy_exceeds_friction_note).
  std::vector<std::string> notes;
  std::string summary;
};

/// What run_biaxial reports while it runs: every consolidation block (50 steps), then at
/// every record of the compression.
struct BiaxialProgressReport {
  enum class Phase { consolidation, compression };
  Phase phase = Phase::consolidation;
  /// Consolidation: blocks done and the most it may take (it stops earlier, once both wall
  /// stresses have been within 2 % of σ3 for 10 blocks).
  int consolidation_blocks = 0, consolidation_blocks_max = 0;
  /// Consolidation: lateral and axial wall stress over σ3 (the target is 1 ± 0.02).
  double lateral_stress_ratio = 0, axial_stress_ratio = 0;
  /// Compression: axial strain reached and the final one [-].
  double axial_strain = 0, final_axial_strain = 0;
};
using BiaxialProgress = std::function<void(const BiaxialProgressReport&)>;

/// Runs one biaxial test. Throws std::invalid_argument for bad options.
BiaxialResult run_biaxial(const BiaxialOptions& options, const BiaxialProgress& progress = {});

struct EnvelopeFit {
  double friction_angle_deg = 0;
  double cohesion_pa = 0;
  double r2 = 0;
};

/// The headline numbers of one or more biaxial tests of the same material (R.json's top
/// level), from the runs and, with several confining stresses, their envelope fit.
struct BiaxialSummary {
  /// The envelope's φ when there is one, else the mean of the runs' peak φ [deg].
  double friction_angle_measured_deg = 0;
  double friction_angle_peak_mean_deg = 0;  ///< mean of the runs' peak φ [deg]
  double friction_angle_residual_deg = 0;   ///< mean of the runs' residual φ [deg]
  double dilatancy_angle_deg = 0;           ///< mean ψ [deg]; NaN when a run had none
  /// Mean band angle [deg] over the runs whose field localised, or over all runs when none did.
  double shear_band_angle_deg = 0;
  std::size_t localised_runs = 0;  ///< runs whose band field stands out of its shuffled self
  bool all_localised = false;      ///< every run localised
  std::uint64_t steps = 0;         ///< time steps of all runs
};

/// Summarises `runs` (≥ 1, else std::invalid_argument); `envelope` may be null (one σ3).
BiaxialSummary summarise_biaxial_runs(const std::vector<BiaxialResult>& runs,
                                      const EnvelopeFit* envelope);

/// Deviator q = (σ1 − σ3)/2 [Pa] at failure in a biaxial test held at σ3 [Pa] (compression
/// positive), from the SDEM criterion q = p sin φ + c cos φ (docs/design/SDEM.md §1) with
/// p = σ3 + q: q_f = (σ3 sin φ + c cos φ)/(1 − sin φ); φ [deg], c [Pa]; +∞ at φ = 90°.
/// The stress ratio (σ1 − σ3)/(σ1 + σ3) at failure is q_f/(σ3 + q_f) (sin φ when c = 0).
double failure_deviator_pa(double sigma3_pa, double friction_angle_deg, double cohesion_pa);

/// Plane-strain dilatancy angle ψ [deg] (Vermeer & de Borst 1984, "Non-associated
/// plasticity for soils, concrete and rock", Heron 29(3); here compression positive):
/// sin ψ = −ε̇v/(ε̇1 − ε̇3) with ε̇3 = ε̇v − ε̇1, i.e. sin ψ = −s/(2 − s) for s = dLv/dL1 the
/// least-squares slope of the true volumetric against the true axial strain,
/// L = −ln(1 − ε) of the curve's engineering strains [-], over the records with axial strain
/// ≥ from_strain. ψ > 0 dilates; s ≥ 1 (the lateral strain not extending) gives −90°. NaN
/// with fewer than 3 such records, no spread in their axial strain, or a NaN among them.
double dilatancy_angle_deg(const std::vector<BiaxialPoint>& curve, double from_strain);

/// The energy bound of a frictional material in plane strain (Taylor 1948; Rowe 1962;
/// Bolton 1986): the boundaries' work rate σ1 ε̇1 + σ3 ε̇3 = σ3 ε̇1 (N_φ − N_ψ) is ≥ 0 only while
/// ψ ≤ φ, with φ the mobilised angle, sin φ = (σ1 − σ3)/(σ1 + σ3), and
/// N_x = (1 + sin x)/(1 − sin x). Returns a note when ψ exceeds φ by more than 1° (both [deg],
/// from the same strain window): the specimen then gives back more work at the lateral
/// boundary than the platens put in. The note names the regulation as the source when
/// `regulation` is on, otherwise stored elastic energy or the servo. Empty otherwise (and for
/// NaN ψ).
std::string dilatancy_exceeds_friction_note(double dilatancy_deg, double friction_deg,
                                            bool regulation = true);

/// Least-squares fit of q = p sin φ + c cos φ (the SDEM criterion, docs/design/SDEM.md §1)
/// to peak (p, q) pairs [Pa], compression positive (≥ 2 points, else std::invalid_argument):
/// an ordinary line q = a + b·p (Householder QR of the design matrix [1 p], Eigen), then
/// φ = asin(b) [deg] (b clamped to [−1, 1]), c = a / cos φ [Pa], r2 the line's R². All
/// three NaN when every p is equal (the line is not determined).
EnvelopeFit fit_mohr_coulomb_envelope(const std::vector<double>& p, const std::vector<double>& q);

/// Per-particle incremental shear strain γ = √((Fxx − Fyy)² + (Fxy + Fyx)²) [-]: the maximum
/// engineering shear strain 2√(((εxx − εyy)/2)² + εxy²) of ε = (F + Fᵀ)/2 (small-strain
/// kinematics; not an equation of the paper or SDEM.md, whose band measurement §4.4 only
/// asks for the band's orientation), with F the least-squares displacement gradient
/// (displacement b − a against relative position at a) over the neighbours within
/// `radius` [m] of each particle (positions a → b [m], same order); −1 where fewer than 4
/// neighbours.
std::vector<double> incremental_shear_strain(const std::vector<double>& xa, const std::vector<double>& ya,
                                             const std::vector<double>& xb, const std::vector<double>& yb,
                                             double radius);

/// Direction correlation of a per-particle field: for pairs 1.5–6 d̄ apart (r_lo, r_hi),
/// the mean of (γi − γ̄)(γj − γ̄)/var(γ) per direction bin of the separation over
/// [0, 180) deg (`bins` bins). Shear strain concentrated in bands gives the band's
/// direction the highest value.
std::vector<double> shear_strain_direction_correlation(const std::vector<double>& x,
                                                      const std::vector<double>& y,
                                                      const std::vector<double>& gamma, double r_lo,
                                                      double r_hi, int bins);

/// The strip the band scan picks: its direction θ in (0, 180) deg from the +x axis
/// (unfolded: 60° and 120° lean opposite ways), the offset of its centre line along the
/// normal (−sin θ, cos θ) [units of x, y], and its score (see file comment).
struct BandStrip {
  double theta_deg = 0, offset = 0, score = 0;
  /// The strip's dip from the horizontal in [0, 90] deg (θ folded with 180° − θ).
  double dip_deg() const { return theta_deg <= 90 ? theta_deg : 180.0 - theta_deg; }
};
BandStrip shear_band_strip(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& shear_strain, double band_width);

/// Band orientation from positions and a per-particle shear strain (see file comment):
/// returns {dip from horizontal in [0, 90] deg, score} of shear_band_strip.
std::pair<double, double> shear_band_orientation(const std::vector<double>& x,
                                                 const std::vector<double>& y,
                                                 const std::vector<double>& shear_strain,
                                                 double band_width);

/// The band scan's scores for the same specimen without a band (a null model): the
/// displacements xa → xb are split into the least-squares affine field u = A x + t and the
/// fluctuations about it; the fluctuations of the particles in `keep` (indices into xa) are
/// shuffled among those particles (Fisher–Yates, splitmix64 seeded by `seed`; the others
/// keep their own), the incremental shear strain is recomputed as incremental_shear_strain
/// does (neighbours within `radius` [m]), and the `keep` particles, at their real positions
/// xb, are scanned as shear_band_orientation does with `band_width` [m]. The same
/// non-affine displacements, without their spatial arrangement, through the same
/// measurement. Returns the `draws` scores, sorted. Empty when there is nothing to scan
/// (empty keep, no draws) or the affine fit fails (points on a line). Throws
/// std::invalid_argument for arrays of different lengths or a keep index out of range.
std::vector<double> shear_band_null_scores(const std::vector<double>& xa, const std::vector<double>& ya,
                                           const std::vector<double>& xb, const std::vector<double>& yb,
                                           const std::vector<std::size_t>& keep, double radius,
                                           double band_width, int draws, std::uint64_t seed);

/// Null draws run_biaxial scans per test (shear_band_null_scores): with 19 the permutation
/// p-value of a score above every draw is 1/20 = 0.05.
inline constexpr int kShearBandNullDraws = 19;

/// The localisation verdict on a band score against its null scores (sorted, as
/// shear_band_null_scores returns them): localised when the score exceeds every null score
/// (a permutation p-value (1 + #{null ≥ score})/(K + 1) at its smallest, 0.05 for K = 19)
/// and is at least twice their median. False for an empty null or a score ≤ 0.
bool shear_band_is_localised(double score, const std::vector<double>& null_scores);

}  // namespace smear::sdem
