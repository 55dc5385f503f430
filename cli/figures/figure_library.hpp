// The figures as the command-line tool reaches them: a table of drawing functions in the
// shared library libsmear_figures.so, loaded on the first figure a run draws. Cairo and its
// twenty font and X11 libraries are then mapped only by runs that draw: mapping them at
// start-up was about 8 ms of the 13 ms that any `smear` process took on the development VM
// (docs/performance-predict.md). Everything here is free of Cairo.
#pragma once

#include <string>
#include <vector>

#include "figures/biaxial_band_plot.hpp"
#include "figures/calibration_plot.hpp"
#include "figures/particle_snapshot.hpp"
#include "figures/profile_plot.hpp"
#include "figures/triangle_plot.hpp"
#include "smear/sdem/sandbox.hpp"
#include "support/sdem_config.hpp"

namespace smear::cli::figures {

/// True when `path` ends in .png, .svg or .pdf (any case): the formats the figures write.
bool figure_format_supported(const std::string& path);
/// The check of a figure output before any work: InputError naming `option` and `path`
/// unless figure_format_supported(path); then figure_library(), so that a missing or foreign
/// figure library fails the run before its work rather than after it.
void check_figure_output(const std::string& option, const std::string& path);

/// The stress-ratio and volume-change curves of `sdem plot-biaxial`, one line per run of
/// every file, with each run's Mohr–Coulomb failure ratio dashed (SDEM.md §4.3).
void draw_biaxial_curves_plot(const std::string& path, const std::vector<BiaxialCurves>& files);
/// The smear-thickness profile (thickness vs d/Lf, SDEM.md §3) of one `sdem run`.
void draw_sandbox_profile_plot(const sdem::SandboxResult& result, const std::string& path);

/// The drawing functions of libsmear_figures.so (the declarations above and in the
/// headers included here), version 2 (version 1 had no build_id).
struct FigureLibrary {
  /// SMEAR_FIGURES_BUILD_ID of the build the library came from: figure_library() uses only
  /// a library of its own build (the argument types may differ between builds).
  const char* build_id;
  decltype(&draw_profile_plot) profile_plot;
  decltype(&draw_triangle_plot) triangle_plot;
  decltype(&draw_calibration_plot) calibration_plot;
  decltype(&draw_biaxial_band_plot) biaxial_band_plot;
  decltype(&draw_biaxial_curves_plot) biaxial_curves_plot;
  decltype(&draw_particle_snapshot) particle_snapshot;
  decltype(&draw_sandbox_profile_plot) sandbox_profile_plot;
};

/// libsmear_figures.so's table, loaded on the first call: from the directory of the running
/// executable (a build tree), then <exe dir>/<bindir-to-libdir>/smear (an installed tree,
/// wherever it was moved), then <install libdir>/smear. std::runtime_error naming every
/// place tried when none loads (an incomplete installation: exit 1).
const FigureLibrary& figure_library();

}  // namespace smear::cli::figures

/// The entry point libsmear_figures.so exports (figure_library() looks it up by this name).
extern "C" const smear::cli::figures::FigureLibrary* smear_figure_library_v2();
