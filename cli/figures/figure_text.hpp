// Small text and legend helpers shared by the fault-seal figures (profile_plot,
// triangle_plot).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "figures/canvas.hpp"

namespace smear::cli::figures {

/// A tick label for value v on an axis with tick spacing `step` (as Panel::draw_axes does);
/// its minus signs (of the value and of an exponent) are typographic (U+2212).
std::string format_tick(double v, double step);
/// A number for a label: 3–4 significant digits, no exponent for ordinary magnitudes.
std::string format_value(double v);

/// A probability for a label: 3 decimals, and "> 0.999" / "< 0.001" near the ends, so that
/// 0.99995 does not print as a certain "1" (found by helper qa).
std::string format_probability(double p);
/// `s` (made valid UTF-8, valid_utf8()) shortened with "…" until it is at most
/// `max_width_pt` wide at font size `size` (in bold when `bold`); "" when not even "…" fits.
std::string fit_text(Canvas& canvas, const std::string& s, double size, double max_width_pt,
                     bool bold = false);
/// Width of `s` at font size `size` [pt], in bold when `bold`.
double text_width(Canvas& canvas, const std::string& s, double size, bool bold = false);
/// A horizontal row of colour boxes with labels starting at (x, y) (y = text baseline).
void legend_row(Canvas& canvas, double x, double y,
                const std::vector<std::pair<std::string, Color>>& entries, double size = 9);

}  // namespace smear::cli::figures
