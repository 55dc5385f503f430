// Mohr–Coulomb failure (Egholm et al., "The mechanics of clay smearing along faults",
// Eqs. 2 and 3; Mandl 2000).
// Every function throws std::invalid_argument for an argument outside its stated range.
#pragma once

namespace smear::analytic {

/// Shear stress at failure on a plane, Egholm et al., Eq. 2 (Mohr–Coulomb): σs = tan(φ)·σn + c.
/// Purpose: the strength of sand and clay in the paper's model; a plane fails when its shear
///   stress reaches σs.
/// Reference: Egholm et al., "The mechanics of clay smearing along faults", Eq. 2.
/// Example: mohr_coulomb_shear_strength(1e6, 30, 2e4) = 597,350.27 Pa (tan 30° · 1 MPa + 20 kPa).
/// @param normal_stress_pa σn [Pa], compression positive, finite
/// @param friction_angle_deg φ [deg], in [0, 90)
/// @param cohesion_pa c [Pa], finite and >= 0
/// @return σs [Pa] (negative when σn < −c·cot φ, i.e. beyond the tension apex)
double mohr_coulomb_shear_strength(double normal_stress_pa, double friction_angle_deg,
                                   double cohesion_pa);

/// Failure plane angle to σ3, Egholm et al., Eq. 3: θ = 45° + φ/2 [deg]. For normal faults (σ3 horizontal)
/// this is the dip of the failure plane.
/// Purpose: the dip of the clay (θc) and sand (θs) failure planes that bound the unstable clay
///   of Eq. 4 (Fig. 2D).
/// Reference: Egholm et al., Eq. 3 (Mandl 2000).
/// Example: failure_plane_angle_deg(12) = 51, failure_plane_angle_deg(35) = 62.5.
/// @param friction_angle_deg φ [deg], in [0, 90)
/// @return θ [deg], in [45, 90)
double failure_plane_angle_deg(double friction_angle_deg);

}  // namespace smear::analytic
