// A small charting layer over Cairo shared by every figure smear draws.
//
// The output format follows the file extension: .png, .svg or .pdf. Drawing happens in
// "data" coordinates of a Panel (an axes box with linear scales, ticks and labels) or in
// device points on the Canvas. Figures are written through smear::cli::AtomicOutput so a
// failed drawing never leaves a half-written file.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

struct _cairo;
struct _cairo_surface;

namespace smear::cli {
class AtomicOutput;
}

namespace smear::cli::figures {

/// The figure format a path asks for: its extension in lower case (".png", ".svg", ".pdf",
/// or anything else, which no figure writes). Inline: the executable's output checks
/// (figure_format_supported) and the Canvas of the figure library share it.
inline std::string figure_format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// `s` with every byte that does not start a valid UTF-8 sequence (RFC 3629: no overlong
/// forms, surrogates or code points above U+10FFFF) replaced by U+FFFD. Cairo refuses
/// invalid UTF-8 and puts the whole drawing into an error state; a title cut mid-character
/// by a fixed buffer, or a file name in Latin-1, did that (helper review).
std::string valid_utf8(std::string_view s);

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

/// Named colours used across figures so that sand/clay look the same everywhere.
namespace palette {
inline constexpr Color black{0, 0, 0, 1};
inline constexpr Color grey{0.55, 0.55, 0.55, 1};
inline constexpr Color sand{0.96, 0.83, 0.35, 1};
inline constexpr Color clay{0.80, 0.20, 0.15, 1};
inline constexpr Color blue{0.12, 0.35, 0.70, 1};
inline constexpr Color green{0.15, 0.55, 0.25, 1};
inline constexpr Color orange{0.90, 0.50, 0.10, 1};
inline constexpr Color purple{0.45, 0.25, 0.60, 1};
}  // namespace palette

/// Perceptually ordered colour map (viridis-like), t in [0, 1].
Color colormap_viridis(double t);

/// "Nice" tick positions covering [lo, hi] (about `target` of them).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

class Canvas;

/// An axes box inside a canvas with linear x and y scales.
class Panel {
 public:
  Panel(Canvas& canvas, double x, double y, double w, double h);
  /// Data limits. An inverted y (e.g. depth down) is set with y_lo > y_hi.
  void set_limits(double x_lo, double x_hi, double y_lo, double y_hi);
  void set_labels(const std::string& x_label, const std::string& y_label);
  void set_title(const std::string& title);
  /// Frame, grid, ticks, tick labels, axis labels and title.
  void draw_axes(bool grid = true);

  double px(double x) const;  // data -> device
  double py(double y) const;

  void line(const std::vector<double>& x, const std::vector<double>& y, Color c,
            double width = 1.5, bool dashed = false);
  void markers(const std::vector<double>& x, const std::vector<double>& y, Color c,
               double radius = 3.0, bool open = true);
  void rect(double x0, double y0, double x1, double y1, Color fill);
  void polygon(const std::vector<double>& x, const std::vector<double>& y, Color fill,
               bool outline = false);
  void text(double x, double y, const std::string& s, double size = 10, Color c = palette::black);
  /// Legend entries drawn in a corner inside the panel: of the four corners, the one whose
  /// box covers the least of the lines and markers drawn so far (ties: top-right, or
  /// top-left with `left`, then the other top corner, then the bottom ones). Entry i's line
  /// sample is dashed where `dashed[i]` is true (missing entries: solid), and an open circle
  /// (as markers() draws) where `marker[i]` is true.
  void legend(const std::vector<std::pair<std::string, Color>>& entries, bool left = false,
              bool as_boxes = false, const std::vector<bool>& dashed = {},
              const std::vector<bool>& marker = {});
  /// Counts the data point (x, y) as drawn on, for legend(): for what is painted past this
  /// Panel (a raster, contours drawn on the canvas).
  void mark_ink_at(double x, double y) { mark_ink(px(x), py(y)); }
  /// Clip subsequent drawing to the panel box (call unclip() after).
  void clip();
  void unclip();

  double x_lo() const { return x_lo_; }
  double x_hi() const { return x_hi_; }
  double y_lo() const { return y_lo_; }
  double y_hi() const { return y_hi_; }

 private:
  Canvas& canvas_;
  double x_, y_, w_, h_;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  std::string x_label_, y_label_, title_;
  // Where lines, markers and filled shapes have been drawn: cells of kInkCell points over
  // the panel box, for legend() to find the emptiest corner. Device coordinates below.
  static constexpr double kInkCell = 4.0;
  int ink_nx_ = 1, ink_ny_ = 1;
  std::vector<unsigned char> ink_;
  struct InkCells {
    int i0, i1, j0, j1;  ///< inclusive, inside the grid (empty when i0 > i1 or j0 > j1)
  };
  /// The cells the box [X0, X1] × [Y0, Y1] covers.
  InkCells ink_cells(double X0, double Y0, double X1, double Y1) const;
  void mark_ink_box(double X0, double Y0, double X1, double Y1);
  void mark_ink(double X, double Y, double radius = 0.0) {
    mark_ink_box(X - radius, Y - radius, X + radius, Y + radius);
  }
  void mark_ink_segment(double X0, double Y0, double X1, double Y1);
  std::size_t ink_in(double bx, double by, double bw, double bh) const;
};

/// A drawing surface whose format follows the extension of `path` (.png/.svg/.pdf).
class Canvas {
 public:
  /// Throws std::invalid_argument for an unsupported extension.
  Canvas(std::string path, double width_pt, double height_pt);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  _cairo* cr() { return cr_; }
  double width() const { return width_; }
  double height() const { return height_; }

  void text(double x, double y, const std::string& s, double size = 11, Color c = palette::black,
            double align_x = 0.0, double rotate_deg = 0.0, bool bold = false);
  /// A legend's line sample: from (x, y) `length` pt to the right, solid or dashed in the
  /// dash pattern of Panel::line.
  void key_line(double x, double y, double length, Color c, double width, bool dashed);
  /// A horizontal colour bar with min/max labels (for particle-field snapshots).
  void colorbar(double x, double y, double w, double h, double lo, double hi,
                const std::string& label);

  /// Finishes the drawing and moves the file into place atomically.
  void save();
  /// The temporary file the drawing goes to until save() (removed on a stop signal).
  const std::string& temporary_path() const;

 private:
  std::string path_;
  std::unique_ptr<AtomicOutput> out_;  // the temporary and its commit (links followed)
  std::string format_;
  double width_, height_;
  _cairo_surface* surface_ = nullptr;
  _cairo* cr_ = nullptr;
};

}  // namespace smear::cli::figures
