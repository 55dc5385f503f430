#include "smear/sdem/regulation.hpp"

#include <cmath>

namespace smear::sdem {

Stress2 mohr_coulomb_excess(const Stress2& s, double sin_phi, double cos_phi, double cohesion) {
  const double p = -0.5 * (s.xx + s.yy);  // compression positive
  const double dxx = 0.5 * (s.xx - s.yy);
  const double q = std::sqrt(dxx * dxx + s.xy * s.xy);
  const double q_max = p * sin_phi + cohesion * cos_phi;
  if (q_max >= 0.0) {
    if (q <= q_max) return {};
    const double f = 1.0 - q_max / q;  // fraction of the deviator above the cone
    return {f * dxx, -f * dxx, f * s.xy};
  }
  // Beyond the apex p_apex = −c cot φ (for φ = 0 there is no apex in tension: q ≤ c
  // only, and q_max < 0 cannot happen).
  const double p_apex = sin_phi > 0.0 ? -cohesion * cos_phi / sin_phi : p;
  return {s.xx + p_apex, s.yy + p_apex, s.xy};
}

Stress2 solve_fabric_sylvester(const Stress2& g, const Stress2& m) {
  // Unknowns Λ = [a b; b d]. Symmetric part of GΛ:
  //   xx: g11 a + g12 b = m.xx
  //   yy: g12 b + g22 d = m.yy
  //   xy: ½[(g11 + g22) b + g12 (a + d)] = m.xy
  const double g11 = g.xx, g22 = g.yy, g12 = g.xy;
  // From xx and yy: a = (m.xx − g12 b)/g11, d = (m.yy − g12 b)/g22; into xy:
  //   (g11 + g22) b + g12 [(m.xx − g12 b)/g11 + (m.yy − g12 b)/g22] = 2 m.xy
  const double coef = (g11 + g22) - g12 * g12 * (1.0 / g11 + 1.0 / g22);
  const double rhs = 2.0 * m.xy - g12 * (m.xx / g11 + m.yy / g22);
  const double b = rhs / coef;
  return {(m.xx - g12 * b) / g11, (m.yy - g12 * b) / g22, b};
}

}  // namespace smear::sdem
