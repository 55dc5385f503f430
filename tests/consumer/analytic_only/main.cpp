// Eq. 3, 4 and 5 of Egholm et al. on docs/design/MODELS.md's example, through smear::analytic alone.
#include <cmath>
#include <cstdio>
#include <smear/analytic/mohr_coulomb.hpp>
#include <smear/analytic/smear_thickness.hpp>
#include <smear/analytic/unstable_clay.hpp>

int main() {
  using namespace smear::analytic;
  const double v = unstable_clay_volume_m2(failure_plane_angle_deg(12), failure_plane_angle_deg(35), 10);
  const double t = mean_smear_thickness_m(1, v, fault_trace_length_m(50, 10, 70));
  std::printf("V = %.4f m2, T = %.4f m\n", v, t);
  return std::abs(v - 28.9217) < 1e-3 && std::abs(t - 0.45296) < 1e-4 ? 0 : 1;
}
