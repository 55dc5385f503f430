// Figures of issue 6: `smear predict --plot` and `smear triangle` write real PNG/SVG/PDF files
// of the expected pixel size, refuse bad requests with exit 2 and leave nothing behind; the
// triangle diagram's analytic pieces (juxtaposition polygons, SGR and smear thickness at a
// point) agree with predict().
#include <gtest/gtest.h>

#include "figures/figure_text.hpp"

#include "support/cli_fixture.hpp"
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <cairo.h>

#include "figures/canvas.hpp"
#include "support/models_example.hpp"
#include "figures/contour.hpp"
#include "figures/particle_snapshot.hpp"
#include "figures/profile_plot.hpp"
#include "figures/triangle_plot.hpp"
#include "smear/analytic/prediction.hpp"
#include "smear/analytic/triangle.hpp"

namespace fs = std::filesystem;
using namespace smear::analytic;

namespace {

using smear::test::CliResult;

class FiguresCli : public smear::test::CliTest {
 protected:
  static std::string head(const std::string& file, std::size_t n) {
    std::ifstream in(file, std::ios::binary);
    std::string s(n, '\0');
    in.read(s.data(), static_cast<std::streamsize>(n));
    s.resize(static_cast<std::size_t>(in.gcount()));
    return s;
  }
  /// Width and height from a PNG's IHDR chunk (bytes 16–23, big endian).
  static std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& file) {
    const std::string h = head(file, 24);
    EXPECT_EQ(h.size(), 24u);
    EXPECT_EQ(h.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(h.substr(12, 4), "IHDR");
    auto be32 = [&](std::size_t o) {
      return (std::uint32_t(std::uint8_t(h[o])) << 24) | (std::uint32_t(std::uint8_t(h[o + 1])) << 16) |
             (std::uint32_t(std::uint8_t(h[o + 2])) << 8) | std::uint32_t(std::uint8_t(h[o + 3]));
    };
    return {be32(16), be32(20)};
  }
  bool no_temporaries() const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
    }
    return true;
  }
};

TEST_F(FiguresCli, PredictPlotPngHasTheExpectedSize) {
  const auto png = path("profile.png");
  const auto r = run("predict --strat " + example("stratigraphy.json") + " --fault " +
                     example("fault.json") + " --uncalibrated --out " + path("r.json") +
                     " --plot " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 10000u);
  const auto [w, h] = png_size(png);
  // 2 device pixels per point; one bed row in the table: 578 + 14 + 14 = 606 pt.
  EXPECT_EQ(w, static_cast<std::uint32_t>(2 * smear::cli::figures::kProfileWidthPt));
  EXPECT_EQ(h, 2u * 606u);
  EXPECT_TRUE(fs::exists(path("r.json")));
  EXPECT_TRUE(no_temporaries());
}

// A figure given as a symbolic link replaces the link's target and keeps the link, and one
// given as a FIFO is written into it, as every other output (a figure replaced the link or
// the FIFO with a regular file; helper qa).
TEST_F(FiguresCli, FiguresWriteThroughLinksAndIntoFifos) {
  fs::create_symlink("target.png", path("link.png"));
  auto r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 60 --out " +
               path("link.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(path("link.png"))));
  EXPECT_EQ(head(path("target.png"), 8), std::string("\x89PNG\r\n\x1a\n", 8));
  ASSERT_EQ(::mkfifo(path("fifo.svg").c_str(), 0600), 0);
  const std::string copy = path("from-fifo.svg");
  // temporaries of FIFO outputs live in the temporary directory: none may be added there (one
  // left by an earlier, crashed run is not this run's)
  auto fifo_temporaries = [] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
      if (e.path().filename().string().rfind(".fifo.svg", 0) == 0) names.insert(e.path().filename().string());
    return names;
  };
  const auto temporaries_before = fifo_temporaries();
  const pid_t reader = ::fork();
  ASSERT_GE(reader, 0);
  if (reader == 0) {
    std::ifstream in(path("fifo.svg"), std::ios::binary);
    std::ofstream out(copy, std::ios::binary);
    out << in.rdbuf();
    ::_exit(0);
  }
  r = run("predict --strat " + example("stratigraphy.json") + " --fault " + example("fault.json") +
          " --uncalibrated --out " + path("r.json") + " --plot " + path("fifo.svg"));
  // a run that never opened the FIFO leaves the reader waiting in open(): a writer that
  // comes and goes lets it see the end (no writer needed when it is done already)
  if (const int fd = ::open(path("fifo.svg").c_str(), O_WRONLY | O_NONBLOCK); fd >= 0) ::close(fd);
  int status = 0;
  ::waitpid(reader, &status, 0);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(fs::status(path("fifo.svg")).type(), fs::file_type::fifo);
  EXPECT_NE(smear::test::slurp(copy).find("<svg"), std::string::npos);
  EXPECT_TRUE(no_temporaries());
  EXPECT_EQ(fifo_temporaries(), temporaries_before);
}

// A figure committed before a later output fails is removed (no figure without its result;
// predict left it), but only a regular file: calibrate fit removed a FIFO (or, through a link,
// a device) the figure had been written into (review).
TEST_F(FiguresCli, AFailedRunRemovesItsFigureButNeverAFifo) {
  if (!fs::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full";
  auto r = run("predict --strat " + example("stratigraphy.json") + " --fault " + example("fault.json") +
               " --uncalibrated --out /dev/full --plot " + path("p.png"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_FALSE(fs::exists(path("p.png")));
  ASSERT_EQ(::mkfifo(path("fifo.png").c_str(), 0600), 0);
  const pid_t reader = ::fork();
  ASSERT_GE(reader, 0);
  if (reader == 0) {
    std::ifstream in(path("fifo.png"), std::ios::binary);
    std::string sink((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ::_exit(0);
  }
  r = run("calibrate fit --table " + std::string(SMEAR_SOURCE_DIR) +
          "/data/calibration/small-cases.csv --bootstrap 100 --out /dev/full --plot " + path("fifo.png"));
  if (const int fd = ::open(path("fifo.png").c_str(), O_WRONLY | O_NONBLOCK); fd >= 0) ::close(fd);
  int status = 0;
  ::waitpid(reader, &status, 0);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(fs::symlink_status(path("fifo.png")).type(), fs::file_type::fifo);
}

TEST_F(FiguresCli, APlotOfFewStationsSaysItJoinsThemWithStraightLines) {
  // With 2 stations the smear line cut across every bed (helper qa): the figure is drawn,
  // with a note; at 20 stations and above there is none.
  for (const int n : {2, 19, 20}) {
    const std::string fault = path("f" + std::to_string(n) + ".json");
    std::ofstream(fault) << R"({"throw_m": 50, "dip_deg": 70, "depth_top_m": 1200, "stations": )" << n << "}";
    const auto r = run("predict --strat " + example("stratigraphy.json") + " --fault " + fault +
                       " --uncalibrated --out " + path("r.json") + " --plot " + path("p.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("joins them with straight lines") != std::string::npos, n < 20) << n << ": " << r.err;
  }
}

TEST_F(FiguresCli, PredictPlotWithSamplesAndVectorFormats) {
  const auto svg = path("profile.svg"), pdf = path("profile.pdf");
  const std::string base = "predict --strat " + example("multibed_stratigraphy.json") +
                           " --fault " + example("multibed_fault.json") + " --uncalibrated ";
  ASSERT_EQ(run(base + "--samples 200 --out " + path("a.json") + " --plot " + svg).code, 0);
  ASSERT_EQ(run(base + "--out " + path("b.json") + " --plot " + pdf).code, 0);
  EXPECT_NE(head(svg, 200).find("<svg"), std::string::npos);
  EXPECT_EQ(head(pdf, 5), "%PDF-");
  EXPECT_GT(fs::file_size(svg), 10000u);
  EXPECT_GT(fs::file_size(pdf), 5000u);
}

TEST_F(FiguresCli, PredictPlotBadExtensionIsExit2AndWritesNothing) {
  const auto r = run("predict --strat " + example("stratigraphy.json") + " --fault " +
                     example("fault.json") + " --out " + path("r.json") + " --plot " +
                     path("profile.gif"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("profile.gif"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("r.json")));
  EXPECT_FALSE(fs::exists(path("profile.gif")));
  const auto r2 = run("predict --strat " + example("stratigraphy.json") + " --fault " +
                      example("fault.json") + " --plot " + path("missing/dir/p.png"));
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("does not exist"), std::string::npos);
}

TEST_F(FiguresCli, TrianglePngSvgPdf) {
  const auto png = path("tri.png");
  auto r = run("triangle --strat " + example("multibed_stratigraphy.json") +
               " --max-throw 120 --fault " + example("multibed_fault.json") + " --out " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto [w, h] = png_size(png);
  EXPECT_EQ(w, static_cast<std::uint32_t>(2 * smear::cli::figures::kTriangleWidthPt));
  EXPECT_EQ(h, static_cast<std::uint32_t>(2 * smear::cli::figures::kTriangleHeightPt));
  EXPECT_GT(fs::file_size(png), 20000u);
  r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 60 --throws 31 --out " +
          path("tri.svg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(head(path("tri.svg"), 200).find("<svg"), std::string::npos);
  r = run("triangle --strat " + example("growth_stratigraphy.json") + " --max-throw 40 --out " +
          path("tri.pdf"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(head(path("tri.pdf"), 5), "%PDF-");
  EXPECT_TRUE(no_temporaries());
}

TEST_F(FiguresCli, TriangleBadInputIsExit2) {
  auto r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 0 --out " +
               path("t.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--max-throw"), std::string::npos);
  r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 50 --out " +
          path("t.bmp"));
  EXPECT_EQ(r.code, 2);
  r = run("triangle --strat " + example("stratigraphy.json") + " --out " + path("t.png"));
  EXPECT_EQ(r.code, 2);  // --max-throw is required
  std::ofstream(path("bad.json")) << R"({"layers": [{"thickness_m": -3, "lithology": "sand"}]})";
  r = run("triangle --strat " + path("bad.json") + " --max-throw 50 --out " + path("t.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("layers[0].thickness_m"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("t.png")));
}

TEST_F(FiguresCli, TriangleOutputThatCannotBeWrittenIsExit2BeforeAnyWork) {
  // --out a directory, or in a directory that cannot be written: exit 2 naming --out (it was
  // found only when the finished figure was moved into place: exit 1, "internal error").
  fs::create_directories(path("d.png"));
  auto r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 50 --out " +
               path("d.png"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directories(path("ro"));
    fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    r = run("triangle --strat " + example("stratigraphy.json") + " --max-throw 50 --out " +
            path("ro/t.png"));
    EXPECT_EQ(r.code, 2) << r.err;
    fs::permissions(path("ro"), fs::perms::owner_all);
  }
  // an uncertain input names the probabilistic mode of smear predict, not an option of triangle
  std::ofstream(path("u.json")) << R"({"layers": [{"thickness_m": {"dist": "uniform", "min": 5, "max": 10},
    "lithology": "sand", "friction_angle_deg": 35}]})";
  r = run("triangle --strat " + path("u.json") + " --max-throw 50 --out " + path("t.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("probabilistic mode of smear predict"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("t.png")));
}

TEST_F(FiguresCli, TriangleSaysWhenTheFaultThrowIsBeyondTheDiagram) {
  std::ofstream(path("f.json")) << R"({"throw_m": 120, "dip_deg": 70})";
  const auto r = run("triangle --strat " + example("stratigraphy.json") + " --fault " + path("f.json") +
                     " --max-throw 100 --out " + path("t.png"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the fault's throw 120 m is beyond --max-throw 100 m"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(path("t.png")));
}

// Tick labels: the decimals a step needs, and significant digits for tiny or huge steps (every
// tick of a 1e-9 m axis read "0").
TEST(FigureText, TickLabelsShowTheStepAtEveryScale) {
  using smear::cli::figures::format_tick;
  EXPECT_EQ(format_tick(0.5, 0.25), "0.50");
  EXPECT_EQ(format_tick(20, 10), "20");
  EXPECT_EQ(format_tick(1e-17, 0.25), "0.00");
  EXPECT_EQ(format_tick(2e-9, 1e-9), "2e\u221209");
  EXPECT_EQ(format_tick(2.5e-10, 5e-11), "2.5e\u221210");
  EXPECT_EQ(format_tick(0, 1e-9), "0");
  EXPECT_EQ(format_tick(3e7, 1e7), "3e+07");
  EXPECT_EQ(format_tick(1000.00002, 1e-5), "1000.00002");  // a thin column 1000 m deep
  EXPECT_EQ(format_tick(1000.00003, 1e-5), "1000.00003");
  EXPECT_EQ(format_tick(-0.5, 0.25), "\u22120.50");  // a typographic minus, as in the titles
  EXPECT_EQ(format_tick(-2e-9, 1e-9), "\u22122e\u221209");
  EXPECT_EQ(format_tick(-1e-17, 0.25), "0.00");  // no minus on a rounded zero
}

TEST(FigureText, ProbabilitiesNearTheEndsAreNotRoundedToCertainty) {
  using smear::cli::figures::format_probability;
  EXPECT_EQ(format_probability(0.99995), "> 0.999");
  EXPECT_EQ(format_probability(1.0), "1.000");
  EXPECT_EQ(format_probability(0.00004), "< 0.001");
  EXPECT_EQ(format_probability(0.0), "0.000");
  EXPECT_EQ(format_probability(0.7514), "0.751");
}

// ---- the diagram's analytic pieces ---------------------------------------------------------

using smear::test::models_example;

TEST(Triangle, PolygonsTileTheDiagram) {
  for (bool growth : {false, true}) {
    Stratigraphy s = models_example();
    if (growth) s.hanging_wall[0].thickness_m = 28;
    const auto polys = juxtaposition_polygons(s, 1200, 80);
    double area = 0;
    for (const auto& p : polys) area += p.area_m2();
    EXPECT_NEAR(area, 80.0 * 60.0, 1e-9 * 4800) << growth;
  }
}

// models_example(): clay 1220–1230 m on both walls. Its smear region runs from the footwall
// cutoff top (1220) down to the hanging-wall cutoff base, 1230 at throw 0 and 1230 + 80 at
// the diagram's largest throw 80.
// The 10 m clay of models_example() breaches at SSF = t/Tc = SSFc 4, i.e. t = 40 m: the
// grid's throw_to_breach_m is (SSFc − SSF)·Tc = 40 − t wherever its smear reaches, NaN above it.
TEST(Triangle, ThrowToBreachIsLinearInTheThrowAndZeroAtSsfcTimesTc) {
  smear::analytic::Fault f;
  f.depth_top_m = 1200;
  f.dip_deg = 60;
  const auto g = triangle_grid(models_example(), f, smear::analytic::Calibration{}, 80, 31, 61);
  std::size_t checked = 0;
  for (std::size_t i = 1; i < g.throws_m.size(); ++i)
    for (std::size_t j = 0; j < g.depths_m.size(); ++j) {
      const std::size_t k = g.index(i, j);
      if (g.depths_m[j] < 1220 - 1e-9) {
        EXPECT_TRUE(std::isnan(g.throw_to_breach_m[k])) << i << " " << j;
      } else if (g.smear_thickness_m[k] > 0) {
        EXPECT_NEAR(g.throw_to_breach_m[k], 40 - g.throws_m[i], 1e-9) << i << " " << j;
        EXPECT_EQ(g.breached[k] != 0, g.throws_m[i] > 40) << i << " " << j;
        ++checked;
      }
    }
  EXPECT_GT(checked, 500u);
}

TEST(Triangle, SmearRegionOfTheClayBedByHand) {
  smear::analytic::Fault f;
  f.depth_top_m = 1200;
  f.dip_deg = 60;
  const auto regions = smear_regions(models_example(), f, smear::analytic::Calibration{}, 80);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0].bed, "clay A");
  EXPECT_EQ(regions[0].throw_m, (std::vector<double>{0, 0, 80, 80}));
  ASSERT_EQ(regions[0].depth_m.size(), 4u);
  EXPECT_NEAR(regions[0].depth_m[0], 1220, 1e-9);
  EXPECT_NEAR(regions[0].depth_m[1], 1230, 1e-9);
  EXPECT_NEAR(regions[0].depth_m[2], 1310, 1e-9);
  EXPECT_NEAR(regions[0].depth_m[3], 1220, 1e-9);
}

TEST(Triangle, JuxtapositionClassesByHand) {
  const auto polys = juxtaposition_polygons(models_example(), 1200, 80);
  // Point-in-convex-polygon by the sign of the cross products.
  auto find = [&](double t, double z) -> const JuxtapositionPolygon* {
    for (const auto& p : polys) {
      bool pos = true, neg = true;
      for (std::size_t k = 0; k < p.throw_m.size(); ++k) {
        const std::size_t l = (k + 1) % p.throw_m.size();
        const double c = (p.throw_m[l] - p.throw_m[k]) * (z - p.depth_m[k]) -
                         (p.depth_m[l] - p.depth_m[k]) * (t - p.throw_m[k]);
        pos = pos && c >= 0;
        neg = neg && c <= 0;
      }
      if (pos || neg) return &p;
    }
    return nullptr;
  };
  // Throw 5: footwall clay 1220–1230, hanging-wall clay 1225–1235 -> clay-clay at 1227.
  ASSERT_NE(find(5, 1227), nullptr);
  EXPECT_EQ(find(5, 1227)->juxtaposition, Juxtaposition::clay_clay);
  // Throw 5 at 1222: footwall clay against the hanging-wall upper sand (1205–1225).
  EXPECT_EQ(find(5, 1222)->juxtaposition, Juxtaposition::sand_clay);
  // Throw 50 at 1250: footwall lower sand against the hanging-wall upper sand (1250–1270).
  EXPECT_EQ(find(50, 1255)->juxtaposition, Juxtaposition::sand_sand);
  EXPECT_EQ(find(50, 1255)->hanging_wall_layer, 0u);
  EXPECT_EQ(find(50, 1255)->footwall_layer, 2u);
}

TEST(Triangle, PointValuesEqualPredictAtItsStations) {
  const Stratigraphy s = models_example();
  Fault f;
  f.depth_top_m = 1200;
  f.dip_deg = 70;
  f.stations = 40;
  for (double t : {0.0, 12.0, 50.0}) {
    f.throw_m = t;
    const Prediction p = predict(s, f, {});
    for (const auto& st : p.stations) {
      EXPECT_EQ(sgr_at_pct(s, 1200, t, st.depth_m), st.sgr_pct);
      EXPECT_EQ(smear_thickness_at_m(s, f, {}, t, st.depth_m), st.smear_thickness_m);
    }
  }
}

TEST(Triangle, APointACoveredByAContinuousSmearIsNotBreached) {
  // Two clays: A (Tc 10) and B (Tc 40), 10 m of sand between; at a throw of 60 m A has SSF 6
  // (> 4, breached) and B SSF 1.5 (continuous). Where both smears overlap on the fault the
  // point is sealed by B (it used to be marked breached because A reached it).
  using smear::test::bed;
  const Stratigraphy s = smear::test::same_both_sides(
      {bed("s1", 20, Lithology::sand, 35, 0.1), bed("A", 10, Lithology::clay, 12, 0.8),
       bed("s2", 10, Lithology::sand, 35, 0.1), bed("B", 40, Lithology::clay, 12, 0.8),
       bed("s3", 60, Lithology::sand, 35, 0.1)});
  Fault f;
  f.dip_deg = 90;
  f.ssf_critical = 4;
  // A's smear spans [20, 90] (FW top of A to HW base of A = 30 + 60), B's [40, 140]: both at 60 m
  bool breached = true;
  EXPECT_GT(smear_thickness_at_m(s, f, {}, 60, 60, &breached), 0);
  EXPECT_FALSE(breached);
  // above B's smear only A reaches: breached
  EXPECT_GT(smear_thickness_at_m(s, f, {}, 60, 30, &breached), 0);
  EXPECT_TRUE(breached);
  // below A's smear only B reaches: continuous
  EXPECT_GT(smear_thickness_at_m(s, f, {}, 60, 120, &breached), 0);
  EXPECT_FALSE(breached);
}

TEST(Triangle, GridMarksBreachedSmearsBeyondSsfCritical) {
  const Stratigraphy s = models_example();
  Fault f;
  f.depth_top_m = 1200;
  f.dip_deg = 70;
  f.ssf_critical = 4;  // Tc = 10 m: breached beyond a throw of 40 m
  const TriangleGrid g = triangle_grid(s, f, {}, 80, 81, 61);  // 1 m throw steps, 1 m depth steps
  const std::size_t j = 25;  // depth 1225, inside the clay
  ASSERT_DOUBLE_EQ(g.depths_m[j], 1225);
  EXPECT_GT(g.smear_thickness_m[g.index(30, j)], 0);
  EXPECT_EQ(g.breached[g.index(30, j)], 0);
  EXPECT_EQ(g.breached[g.index(41, j)], 1);
  EXPECT_EQ(g.smear_thickness_m[g.index(0, j)], 0);  // no throw, no smear
  // SGR inside a uniform sand far from the clay, short throw: 100·Vsh.
  EXPECT_NEAR(g.sgr_pct[g.index(2, 5)], 10.0, 1e-9);
}

TEST(Contour, StraightLevelOfALinearField) {
  // f(x, y) = x on a 5x3 grid: the 1.5 level is the vertical line x = 1.5.
  const std::vector<double> xs{0, 1, 2, 3, 4}, ys{0, 1, 2};
  std::vector<double> v;
  for (double y : ys) {
    (void)y;
    for (double x : xs) v.push_back(x);
  }
  const auto segs = smear::cli::figures::contour_segments(xs, ys, v, 1.5);
  ASSERT_EQ(segs.size(), 2u);
  for (const auto& s : segs) {
    EXPECT_DOUBLE_EQ(s.x0, 1.5);
    EXPECT_DOUBLE_EQ(s.x1, 1.5);
  }
  EXPECT_TRUE(smear::cli::figures::contour_segments(xs, ys, v, 9).empty());
}

/// A per-process path in the temporary directory: STEM_PID plus `ext` (".png", or "" for a
/// directory).
std::string temp_path(const std::string& stem, const std::string& ext = ".png") {
  return (std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + ext)).string();
}

/// A PNG read back through cairo (ARGB32): its size and the B, G, R, A bytes of a pixel.
class PngPixels {
 public:
  explicit PngPixels(const std::string& path) : img_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~PngPixels() { cairo_surface_destroy(img_); }
  PngPixels(const PngPixels&) = delete;
  PngPixels& operator=(const PngPixels&) = delete;
  bool ok() const { return cairo_surface_status(img_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(img_); }
  int height() const { return cairo_image_surface_get_height(img_); }
  const unsigned char* at(int x, int y) const {
    return cairo_image_surface_get_data(img_) + y * cairo_image_surface_get_stride(img_) + 4 * x;
  }

 private:
  cairo_surface_t* img_;
};

}  // namespace

TEST(Canvas, TheLegendTakesTheCornerWithTheLeastInk) {
  // A fixed top-right legend covered the SGR line where it ran high (helper qa). A line
  // through the top-right corner, then a legend whose sample is pure red: the red must be
  // drawn in the top-left corner, the next in the order; with both top corners inked, in
  // the bottom-right one.
  using smear::cli::figures::Color;
  const std::string path = temp_path("canvas_legend");
  auto red_centre = [&](bool ink_top_left, bool top_half_filled = false) {
    {
      smear::cli::figures::Canvas c(path, 200, 200);
      smear::cli::figures::Panel p(c, 10, 10, 180, 180);
      p.set_limits(0, 1, 0, 1);
      p.line({0.55, 0.98}, {0.98, 0.55}, Color{0, 0, 1, 1}, 2);
      p.line({0.62, 0.98}, {0.98, 0.62}, Color{0, 0, 1, 1}, 2);
      if (ink_top_left) p.line({0.02, 0.45}, {0.95, 0.95}, Color{0, 0, 1, 1}, 2);
      // a filled rectangle is ink too (bed bars and bands drew over the legend; helper review)
      if (top_half_filled) p.rect(0, 0.5, 1, 1, Color{0, 0, 1, 1});
      p.legend({{"legend", Color{1, 0, 0, 1}}});
      c.save();
    }
    double sx = 0, sy = 0, n = 0;
    int w = 0, h = 0;
    {
      const PngPixels img(path);
      EXPECT_TRUE(img.ok());
      w = img.width();
      h = img.height();
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const unsigned char* q = img.at(x, y);  // B G R A
          if (q[2] > 200 && q[1] < 60 && q[0] < 60) {
            sx += x;
            sy += y;
            ++n;
          }
        }
    }
    fs::remove(path);
    EXPECT_GT(n, 10);
    return std::pair<double, double>{sx / n / w, sy / n / h};
  };
  const auto [x1, y1] = red_centre(false);
  EXPECT_LT(x1, 0.5);  // top-left
  EXPECT_LT(y1, 0.5);
  const auto [x2, y2] = red_centre(true);
  EXPECT_GT(x2, 0.5);  // bottom-right
  EXPECT_GT(y2, 0.5);
  const auto [x3, y3] = red_centre(false, true);
  EXPECT_GT(y3, 0.5);  // below the filled top half
}

TEST(Canvas, LongHorizontalTextIsShrunkToStayOnTheCanvas) {
  const std::string path = temp_path("canvas_text");
  {
    smear::cli::figures::Canvas c(path, 200, 60);
    c.text(100, 30, "a title far too long for a figure two hundred points wide, centred", 12,
           smear::cli::figures::palette::black, 0.5, 0, true);
    c.save();
  }
  int edge = 0, inside = 0;
  {
    const PngPixels img(path);
    ASSERT_TRUE(img.ok());
    const int w = img.width(), h = img.height();
    auto dark = [&](int x, int y) {
      const unsigned char* p = img.at(x, y);  // B G R A
      return p[3] > 128 && p[0] < 128 && p[1] < 128 && p[2] < 128;
    };
    for (int y = 0; y < h; ++y) {
      edge += dark(0, y) + dark(w - 1, y);
      for (int x = 1; x + 1 < w; ++x) inside += dark(x, y);
    }
  }
  fs::remove(path);
  EXPECT_EQ(edge, 0);     // nothing cut off at the edges
  EXPECT_GT(inside, 50);  // but the text is there
}

TEST(ParticleSnapshot, TraceAndEquation3GuidesAreDrawnAndTheirLabelsWrittenUnderThePicture) {
  // four discs in the corners of a 30 cm square, a vertical trace through the middle and
  // one guide; 300 pt wide: the panel is 225 pt square at (55, 28), 2 device pixels per pt
  namespace fig = smear::cli::figures;
  smear::sdem::ParticleState s;
  for (double x : {0.01, 0.29})
    for (double y : {0.01, 0.29}) s.push_back(x, y, 0.005, 0, 0);
  fig::SnapshotStyle style;
  style.width_pt = 300;
  style.window = {0.0, 0.30, 0.0, 0.30};
  const std::string plain = temp_path("snap_plain"), over = temp_path("snap_over");
  fig::draw_particle_snapshot(s, {}, {}, style, plain);
  style.trace = {{0.15, 0.25}, {0.15, 0.05}};
  style.guides.push_back({0.05, 0.05, 0.25, 0.25, "clay: dip 90\u00b0, Eq. 3: 47.5\u00b0 (dashed)"});
  style.guides.push_back({0.05, 0.05, 0.25, 0.25, "second line"});
  fig::draw_particle_snapshot(s, {}, {}, style, over);
  const PngPixels a(plain), b(over);
  EXPECT_TRUE(a.ok());
  EXPECT_TRUE(b.ok());
  // two caption lines: 2 × 12 pt + 6 pt more height, the same width
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(b.height() - a.height(), 2 * (2 * 12 + 6));
  auto dark = [](const PngPixels& img, int x, int y) {
    const unsigned char* p = img.at(x, y);
    return p[3] > 128 && p[0] < 100 && p[1] < 100 && p[2] < 100;
  };
  auto bluish = [](const PngPixels& img, int x, int y) {
    const unsigned char* p = img.at(x, y);
    return p[0] > 150 && p[2] < 100;  // B high, R low
  };
  // the trace at (15 cm, 10 cm) -> (55 + 112.5, 28 + 150) pt
  const int tx = 2 * (55 + 112), ty = 2 * (28 + 150);
  int trace_dark = 0, plain_dark = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    trace_dark += dark(b, tx + dx, ty);
    plain_dark += dark(a, tx + dx, ty);
  }
  EXPECT_GT(trace_dark, 0);
  EXPECT_EQ(plain_dark, 0);
  // the guide: some blue pixels along the diagonal from (10, 10) to (20, 20) cm
  int blue = 0;
  for (int k = 0; k <= 100; ++k) {
    const double x = 55 + 75 + 0.75 * k, y = 28 + 150 - 0.75 * k;  // pt
    blue += bluish(b, int(2 * x), int(2 * y));
  }
  EXPECT_GT(blue, 10);
  fs::remove(plain);
  fs::remove(over);
}

TEST(FigureText, FitTextKeepsTheLongestPrefixThatFitsAndNeverSplitsACharacter) {
  // fit_text dropped one character at a time and re-measured the rest: a 100 kB layer name
  // took minutes to draw (helper qa). It now bisects over the first 4 kB; the answer is the
  // same kind: a prefix, whole code points, an ellipsis, inside the width.
  using smear::cli::figures::fit_text;
  using smear::cli::figures::text_width;
  const std::string path = temp_path("fit_text");
  smear::cli::figures::Canvas c(path, 400, 100);
  EXPECT_EQ(fit_text(c, "clay A", 10, 200), "clay A");  // fits: unchanged
  std::string name;
  for (int i = 0; i < 50000; ++i) name += "\xc3\xa9x";  // "éx" × 50,000: 150 kB, 2-byte é
  const std::string ellipsis = "\u2026";
  for (double width : {30.0, 120.0, 390.0}) {
    const std::string t = fit_text(c, name, 10, width);
    ASSERT_GT(t.size(), ellipsis.size()) << width;
    ASSERT_EQ(t.compare(t.size() - ellipsis.size(), ellipsis.size(), ellipsis), 0) << t;
    const std::string kept = t.substr(0, t.size() - ellipsis.size());
    EXPECT_EQ(name.compare(0, kept.size(), kept), 0) << "not a prefix at width " << width;
    EXPECT_NE(static_cast<unsigned char>(kept.back()), 0xc3) << "split a character";
    EXPECT_LE(text_width(c, t, 10), width);
    // one more character would not fit (the longest prefix, not just any)
    const std::size_t next = kept.size() + ((static_cast<unsigned char>(name[kept.size()]) == 0xc3) ? 2 : 1);
    EXPECT_GT(text_width(c, name.substr(0, next) + ellipsis, 10), width) << width;
  }
  EXPECT_EQ(fit_text(c, name, 10, 1), "");  // not even "…" fits
}

TEST(Canvas, AFailedDrawingIsRefusedAndLeavesNoFile) {
  // A drawing call that fails leaves the cairo context in an error state and every later
  // call a no-op; the half-drawn figure used to be written with exit 0 (helper qa).
  const fs::path dir = temp_path("canvas_fail", "");
  fs::create_directories(dir);
  const std::string path = (dir / "f.png").string();
  {
    smear::cli::figures::Canvas c(path, 200, 60);
    const double bad_dash[] = {-1.0};
    cairo_set_dash(c.cr(), bad_dash, 1, 0);  // CAIRO_STATUS_INVALID_DASH on the context
    EXPECT_THROW(c.save(), std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir)) << "a temporary file was left behind";
  fs::remove_all(dir);
}

TEST(FigureText, InvalidUtf8IsReplacedNotAFailedFigure) {
  // Cairo refuses invalid UTF-8 and puts the drawing in an error state, which Canvas::save
  // now refuses: a title cut mid-character by a fixed buffer, or a Latin-1 file name, would
  // have failed a figure (helper review). Such bytes become U+FFFD.
  using smear::cli::figures::valid_utf8;
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(valid_utf8("clay A"), "clay A");
  EXPECT_EQ(valid_utf8("\xC3\xA9t\xC3\xA9"), "\xC3\xA9t\xC3\xA9");          // été
  EXPECT_EQ(valid_utf8("strat_\xE9.json"), "strat_" + fffd + ".json");    // Latin-1 é
  EXPECT_EQ(valid_utf8("ab\xC3"), "ab" + fffd);                          // cut mid-character
  EXPECT_EQ(valid_utf8("\xC0\xAF"), fffd + fffd);                        // overlong
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), fffd + fffd + fffd);             // a surrogate
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), fffd + fffd + fffd + fffd);  // above U+10FFFF
  EXPECT_EQ(valid_utf8("\xF0\x9F\x98\x80"), "\xF0\x9F\x98\x80");          // an emoji
  const fs::path dir = temp_path("utf8_fig", "");
  fs::create_directories(dir);
  const std::string path = (dir / "f.png").string();
  {
    smear::cli::figures::Canvas c(path, 200, 60);
    c.text(10, 30, "ab\xC3", 10);
    EXPECT_NO_THROW(c.save());
  }
  EXPECT_TRUE(fs::exists(path));
  fs::remove_all(dir);
}

TEST(FigureText, OnlyTheEllipsisFitsGivesTheEllipsis) {
  using smear::cli::figures::fit_text;
  using smear::cli::figures::text_width;
  const std::string path = temp_path("fit_ellipsis");
  smear::cli::figures::Canvas c(path, 400, 100);
  const std::string ellipsis = "\u2026";
  const double e = text_width(c, ellipsis, 10), we = text_width(c, "W" + ellipsis, 10);
  ASSERT_LT(e, we);
  EXPECT_EQ(fit_text(c, "WWWWWWWW", 10, 0.5 * (e + we)), ellipsis);
  // bold is measured in bold: a bold label fitted in regular weight would overflow
  const std::string bold = fit_text(c, std::string(200, 'W'), 12, 150, true);
  EXPECT_LE(text_width(c, bold, 12, true), 150.0);
}

TEST(ParticleSnapshot, MaterialPicturesCarryAKeyOfWhatTheColoursAre) {
  // Four discs: a plain layer-0 disc, a streak (tag 1), the source bed (layer 1, masked) and
  // sediment (layer 3 of 3). The key's swatches, in the picture's colours, sit in rows of
  // 13 pt under the axis label, from 45 pt below the 225 pt panel at 28 pt (2 px/pt); how
  // many rows depends on the font's widths.
  namespace fig = smear::cli::figures;
  smear::sdem::ParticleState s;
  s.push_back(0.01, 0.01, 0.005, 0, 0);
  s.push_back(0.29, 0.01, 0.005, 0, 1);
  s.push_back(0.01, 0.29, 0.005, 0, 2);
  s.push_back(0.29, 0.29, 0.005, 0, 6);
  const std::vector<std::uint8_t> source = {0, 0, 1, 0};
  fig::SnapshotStyle style;
  style.width_pt = 300;
  style.window = {0.0, 0.30, 0.0, 0.30};
  style.layer_count = 3;
  style.source_label = "clay (source bed)";
  const std::string wide = temp_path("snap_key"), narrow = temp_path("snap_key_narrow"),
                    plain = temp_path("snap_key_plain");
  fig::draw_particle_snapshot(s, {}, source, style, wide);
  const PngPixels img(wide);
  ASSERT_TRUE(img.ok());
  auto near = [](const unsigned char* p, fig::Color c) {  // B G R A
    return std::abs(p[2] - 255 * c.r) < 12 && std::abs(p[1] - 255 * c.g) < 12 &&
           std::abs(p[0] - 255 * c.b) < 12;
  };
  const fig::Color streak{0.96 * 0.62, 0.83 * 0.62, 0.35 * 0.62, 1}, sediment{0.98, 0.93, 0.70, 1};
  auto rows = [](const PngPixels& im, double panel_pt) {
    return static_cast<int>(std::lround((im.height() / 2.0 - 28 - panel_pt - 45) / 13));
  };
  const int key_rows = rows(img, 225);
  EXPECT_GE(key_rows, 1);
  auto count_in_key = [&](const PngPixels& im, double panel_pt, fig::Color c) {
    int found = 0;
    for (int y = 2 * static_cast<int>(28 + panel_pt + 45); y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x) found += near(im.at(x, y), c);
    return found;
  };
  for (const fig::Color c : {fig::palette::clay, fig::palette::sand, sediment, streak})
    EXPECT_GT(count_in_key(img, 225, c), 10) << c.r << " " << c.g << " " << c.b;
  // a narrow picture wraps the key onto more rows (13 pt each); without streaks and
  // sediment the key has two entries only and one row
  style.width_pt = 150;
  style.window = {0.0, 0.30, 0.0, 0.30};
  fig::draw_particle_snapshot(s, {}, source, style, narrow);
  smear::sdem::ParticleState two;
  two.push_back(0.01, 0.01, 0.005, 0, 0);
  two.push_back(0.29, 0.29, 0.005, 0, 2);
  style.width_pt = 300;
  fig::draw_particle_snapshot(two, {}, {0, 1}, style, plain);
  const PngPixels n(narrow), p(plain);
  ASSERT_TRUE(n.ok());
  ASSERT_TRUE(p.ok());
  const int key_rows_narrow = rows(n, 150 - 55 - 20);  // square panel
  EXPECT_GE(key_rows_narrow, 2);
  EXPECT_GE(key_rows_narrow, key_rows);
  EXPECT_EQ(rows(p, 225), 1);
  EXPECT_EQ(count_in_key(p, 225, streak), 0);
  EXPECT_EQ(count_in_key(p, 225, sediment), 0);
  EXPECT_GT(count_in_key(p, 225, fig::palette::clay), 10);
  for (const auto& f : {wide, narrow, plain}) fs::remove(f);
}
