// The calibration figure (cli/figures/calibration_plot.hpp): which cases panels A and B
// show when the input is a table of measured values (no planned design levels).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "figures/calibration_plot.hpp"
#include "smear/calibrate/fit.hpp"

using namespace smear;

TEST(CalibrationPlot, DesignLevelsGroupMeasuredValuesWithinTwelvePercent) {
  const std::vector<double> tc{0.102, 0.051, 0.113, 0.056, 0.110, 0.153, 0.169};
  const auto lv = cli::figures::design_levels(tc);
  EXPECT_DOUBLE_EQ(lv[0], (0.102 + 0.113 + 0.110) / 3);
  EXPECT_DOUBLE_EQ(lv[2], lv[0]);
  EXPECT_DOUBLE_EQ(lv[1], (0.051 + 0.056) / 2);
  EXPECT_DOUBLE_EQ(lv[5], (0.153 + 0.169) / 2);
  EXPECT_NE(lv[0], lv[5]);
}

TEST(CalibrationPlot, TableInputKeepsEveryCaseOfTheBaseThicknessInPanelA) {
  // φc series at Tc ≈ 10 cm whose measured Tc scatter by a few % (layer rescaling), and a
  // Tc series at φc = 5°: panel A must show all six φc cases, panel B the four Tc cases.
  std::vector<calibrate::SmearCase> cases;
  const double tc_jitter[6] = {0.1022, 0.1103, 0.1130, 0.1021, 0.1102, 0.1126};
  const double phis[6] = {5, 10, 15, 20, 25, 30};
  for (int i = 0; i < 6; ++i)
    cases.push_back({phis[i], 35, tc_jitter[i], 0.58, 0.03 - 0.004 * i, std::to_string(i)});
  for (double tc : {0.051, 0.077, 0.128, 0.153})
    cases.push_back({5, 35, tc, 0.5 + tc, 0.3 * tc, "b"});
  cli::figures::CalibrationPlotInput in;
  in.cases = cases;
  in.fit = calibrate::fit_k(cases);
  ASSERT_TRUE(in.fit.ok());
  const std::string path =
      (std::filesystem::temp_directory_path() / ("calplot_" + std::to_string(::getpid()) + ".png")).string();
  const auto counts = cli::figures::draw_calibration_plot(path, in);
  EXPECT_TRUE(std::filesystem::exists(path));
  std::filesystem::remove(path);
  EXPECT_EQ(counts.panel_a, 6u);
  EXPECT_EQ(counts.panel_b, 5u);  // the four Tc cases and the φc = 5° case at Tc ≈ 10 cm
}
