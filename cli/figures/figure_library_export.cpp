// The table of drawing functions libsmear_figures.so gives the command-line tool
// (figure_library.hpp).
#include "figures/figure_library.hpp"

extern "C" __attribute__((visibility("default"))) const smear::cli::figures::FigureLibrary*
smear_figure_library_v2() {
  using namespace smear::cli::figures;
  static const FigureLibrary library{SMEAR_FIGURES_BUILD_ID,
                                     &draw_profile_plot,        &draw_triangle_plot,
                                     &draw_calibration_plot,    &draw_biaxial_band_plot,
                                     &draw_biaxial_curves_plot, &draw_particle_snapshot,
                                     &draw_sandbox_profile_plot};
  return &library;
}
