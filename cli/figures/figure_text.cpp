#include "figures/figure_text.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace smear::cli::figures {

namespace {
/// A typographic minus (U+2212) for every '-' (sign and exponent), as the axis titles use (new-user review:
/// the volume-change ticks of plot-biaxial read "-0.5" beside "σ1 − σ3").
std::string with_minus_sign(const std::string& s) {
  std::string out;
  for (const char ch : s) out += ch == '-' ? std::string("\u2212") : std::string(1, ch);  // "−2e−09"
  return out;
}
}  // namespace

std::string format_tick(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0.0;
  // Steps below 10^-4 (or from 10^7 up) in significant digits: fixed decimals stop at 6, so
  // every tick of a 1e-9 m axis read "0" (helper qa).
  if (step > 0 && (step < 1e-4 || step >= 1e7)) {
    if (v == 0.0) return "0";
    // enough significant digits to tell ticks a step apart: 1000.00001 on a 1e-5 step
    // (review: a fixed 3 read "1e+03" at every tick of a deep, thin column)
    const int digits =
        std::clamp(static_cast<int>(std::ceil(std::log10(std::abs(v) / step))) + 2, 3, 15);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return with_minus_sign(buf);
  }
  std::ostringstream os;
  // Enough decimals to show the step exactly (a step of 0.25 needs 2, not 1).
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                  std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  os.setf(std::ios::fixed);
  os.precision(decimals);
  os << v;
  return with_minus_sign(os.str());
}

std::string format_value(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  const double a = std::abs(v);
  if (a == 0) return "0";
  if (a >= 1000) std::snprintf(buf, sizeof buf, "%.0f", v);
  else if (a >= 100) std::snprintf(buf, sizeof buf, "%.1f", v);
  else if (a >= 1e-3) std::snprintf(buf, sizeof buf, "%.3g", v);
  else std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

std::string format_probability(double p) {
  if (!std::isfinite(p)) return "n/a";
  if (p > 0.999 && p < 1.0) return "> 0.999";
  if (p > 0.0 && p < 0.001) return "< 0.001";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.3f", p);
  return buf;
}

namespace {

/// Width of `valid` (already valid UTF-8) at font size `size` [pt].
double width_of_valid(Canvas& canvas, const std::string& valid, double size, bool bold) {
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, valid.c_str(), &ext);
  cairo_restore(cr);
  return ext.x_advance;
}

}  // namespace

double text_width(Canvas& canvas, const std::string& s, double size, bool bold) {
  return width_of_valid(canvas, valid_utf8(s), size, bold);
}

std::string fit_text(Canvas& canvas, const std::string& raw, double size, double max_width_pt,
                     bool bold) {
  // No label of a figure holds more than a few hundred characters, so a long input is cut
  // to its first kMaxBytes (at a character boundary) before anything is measured, and the
  // longest prefix that fits is found by bisection over the code points: dropping one
  // character at a time and re-measuring was quadratic, minutes for a 100 kB layer name
  // (helper qa).
  constexpr std::size_t kMaxBytes = 4096;
  std::size_t keep = std::min(raw.size(), kMaxBytes);
  while (keep > 0 && keep < raw.size() && (static_cast<unsigned char>(raw[keep]) & 0xC0) == 0x80) --keep;
  const bool cut = keep < raw.size();
  const std::string s = valid_utf8(std::string_view(raw).substr(0, keep));
  if (!cut && width_of_valid(canvas, s, size, bold) <= max_width_pt) return s;
  const std::string ellipsis = "\u2026";
  std::vector<std::size_t> starts;  // byte offset of each code point, then the end
  for (std::size_t i = 0; i < s.size(); ++i)
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) starts.push_back(i);
  starts.push_back(s.size());
  auto fits = [&](std::size_t n) {  // the first n code points + "…"
    return width_of_valid(canvas, s.substr(0, starts[n]) + ellipsis, size, bold) <= max_width_pt;
  };
  const std::size_t all = starts.size() - 1;
  if (fits(all)) return s + ellipsis;  // cut input whose first 4 kB fit
  if (!fits(0)) return "";             // not even "…"
  std::size_t lo = 0, hi = all;        // fits(lo), !fits(hi)
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (fits(mid) ? lo : hi) = mid;
  }
  return s.substr(0, starts[lo]) + ellipsis;
}

void legend_row(Canvas& canvas, double x, double y,
                const std::vector<std::pair<std::string, Color>>& entries, double size) {
  cairo_t* cr = canvas.cr();
  for (const auto& [label, c] : entries) {
    cairo_save(cr);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_rectangle(cr, x, y - size * 0.85, 14, size);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.5);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
    cairo_restore(cr);
    canvas.text(x + 18, y, label, size);
    x += 18 + text_width(canvas, label, size) + 14;
  }
}

}  // namespace smear::cli::figures
