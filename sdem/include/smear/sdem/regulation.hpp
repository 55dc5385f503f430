// The Mohr–Coulomb particle-stress regulation, the SDEM step (SDEM.md §1 and its starting
// recipe; Egholm 2007, JGR 112 B05203). Pure functions used by the Simulation; the pass
// structure (smoothing, Jacobi passes) lives in simulation.cpp.
//
// Criterion (compression-positive p, tension-positive stress components):
//   p = −(σxx + σyy)/2,   q = √(((σxx − σyy)/2)² + σxy²),   q ≤ p sin φ + c cos φ.
#pragma once

namespace smear::sdem {

struct Stress2 {
  double xx = 0, yy = 0, xy = 0;
};

/// The part of `s` outside the Mohr–Coulomb cone [Pa]: zero inside; above the cone at
/// fixed p the deviator in excess, E = (1 − q_max/q) dev(s); beyond the apex (p below
/// −c cot φ, or q_max < 0) everything beyond the apex stress, E = s − s_apex.
/// φ in radians, c in Pa.
Stress2 mohr_coulomb_excess(const Stress2& s, double sin_phi, double cos_phi, double cohesion);

/// The symmetric Λ solving ½(GΛ + ΛG) = M for a symmetric positive-definite fabric G
/// (2×2, symmetric). Used for the minimum-norm contact-force correction δf_c = Λ l_c,
/// which changes Σ sym(l_c ⊗ δf_c) by exactly M.
Stress2 solve_fabric_sylvester(const Stress2& g, const Stress2& m);

}  // namespace smear::sdem
