// Shale gouge ratio (Yielding et al. 1997) worked by hand on multi-layer windows, and the
// cumulative column tables it uses.
#include <gtest/gtest.h>

#include <vector>

#include "smear/analytic/column.hpp"
#include "smear/analytic/prediction.hpp"
#include "support/models_example.hpp"

using namespace smear::analytic;

namespace {
using smear::test::bed;
// Top at 1000 m: A [1000,1010] 0.1, B [1010,1014] 0.9 clay, C [1014,1020] 0.3, D [1020,1040] 0.05.
std::vector<Layer> four_layers() {
  return {bed("A", 10, Lithology::sand, 30, 0.1), bed("B", 4, Lithology::clay, 10, 0.9),
          bed("C", 6, Lithology::sand, 36, 0.3), bed("D", 20, Lithology::sand, 40, 0.05)};
}
}  // namespace

TEST(ShaleGougeRatio, ExplicitWindow) {
  // (5·0.1 + 10·0.8 + 5·0.2)/20 = (0.5 + 8 + 1)/20 = 47.5 %.
  const std::vector<WindowBed> w{{5, 0.1}, {10, 0.8}, {5, 0.2}};
  EXPECT_NEAR(shale_gouge_ratio_pct(w, 20.0), 47.5, 1e-12);
  const std::vector<WindowBed> clean{{7, 0.0}};
  EXPECT_EQ(shale_gouge_ratio_pct(clean, 7.0), 0.0);
  const std::vector<WindowBed> shale{{3, 1.0}, {2, 1.0}};
  EXPECT_NEAR(shale_gouge_ratio_pct(shale, 5.0), 100.0, 1e-12);
}

TEST(ShaleGougeRatio, ColumnWindowAcrossFourLayers) {
  const auto layers = four_layers();
  const Column c(layers, 1000.0);
  // Window [1005, 1025], throw 20: A 5·0.1 + B 4·0.9 + C 6·0.3 + D 5·0.05
  //   = 0.5 + 3.6 + 1.8 + 0.25 = 6.15 -> 6.15/20 = 30.75 %.
  EXPECT_NEAR(c.sgr_pct(1005.0, 1025.0), 30.75, 1e-10);
  // Window [1012, 1016]: B 2·0.9 + C 2·0.3 = 2.4 -> 60 %.
  EXPECT_NEAR(c.sgr_pct(1012.0, 1016.0), 60.0, 1e-10);
  // Whole column: (1 + 3.6 + 1.8 + 1)/40 = 18.5 %.
  EXPECT_NEAR(c.sgr_pct(1000.0, 1040.0), 18.5, 1e-10);
}

TEST(ShaleGougeRatio, EndLayersExtendBeyondTheColumn) {
  const auto layers = four_layers();
  const Column c(layers, 1000.0);
  EXPECT_NEAR(c.sgr_pct(990.0, 1000.0), 10.0, 1e-10);  // the top layer continues upwards
  EXPECT_NEAR(c.sgr_pct(995.0, 1005.0), 10.0, 1e-10);
  EXPECT_NEAR(c.sgr_pct(1035.0, 1050.0), 5.0, 1e-10);   // the bottom layer continues down
  EXPECT_NEAR(c.sgr_pct(1012.0, 1012.0), 90.0, 1e-10);  // zero window: local Vsh
}

TEST(Column, LayerLookupAndNonClayTables) {
  const auto layers = four_layers();
  const Column c(layers, 1000.0);
  EXPECT_EQ(c.layer_at(999.0), 0u);
  EXPECT_EQ(c.layer_at(1009.9), 0u);
  EXPECT_EQ(c.layer_at(1010.0), 1u);  // a boundary belongs to the layer below
  EXPECT_EQ(c.layer_at(1100.0), 3u);
  EXPECT_EQ(c.lithology_at(1012.0), Lithology::clay);
  EXPECT_DOUBLE_EQ(c.layer_top_m(2), 1014.0);
  EXPECT_DOUBLE_EQ(c.bottom_depth_m(), 1040.0);
  // Non-clay between 1008 and 1022: A 2 m (30°), C 6 m (36°), D 2 m (40°) -> 10 m, 356 deg·m.
  const auto nc = c.non_clay_between(1008.0, 1022.0);
  EXPECT_NEAR(nc.thickness_m, 10.0, 1e-12);
  EXPECT_NEAR(nc.phi_thickness_deg_m, 2 * 30 + 6 * 36 + 2 * 40, 1e-9);
}

TEST(Column, AnEmptyColumnHasNoShaleThroughEitherLookup) {
  // the cursor overload read vshale_[0] of an empty column (out of bounds; library review)
  const Column empty;
  Column::Cursor a, b;
  EXPECT_EQ(empty.sgr_pct(10.0, 20.0), 0.0);
  EXPECT_EQ(empty.sgr_pct(10.0, 20.0, a, b), 0.0);
  EXPECT_EQ(empty.sgr_pct(10.0, 10.0, a, b), 0.0);
}

TEST(ShaleGougeRatio, PredictStationMatchesHandWindow) {
  // docs/design/MODELS.md example: FW top 1200 m, throw 50, stations every 1 m from 1200 to 1310.
  // At 1240 m the footwall window is [1190, 1240]: upper sand (extended) 10·0.1 + upper
  // sand 20·0.1 + clay 10·0.8 + lower sand 10·0.15 = 1 + 2 + 8 + 1.5 = 12.5 -> 25 %.
  const Stratigraphy s = smear::test::models_example();
  Fault f;
  f.throw_m = 50;
  f.dip_deg = 70;
  f.depth_top_m = 1200;
  f.max_burial_m = 2500;
  f.stations = 111;
  const auto p = predict(s, f, {});
  ASSERT_EQ(p.stations.size(), 111u);
  EXPECT_NEAR(p.stations[40].depth_m, 1240.0, 1e-9);
  EXPECT_NEAR(p.stations[40].sgr_pct, 25.0, 1e-9);
  // At 1275: [1225, 1275] = clay 5·0.8 + lower sand 30·0.15 + (extended) 15·0.15 = 10.75 -> 21.5 %.
  EXPECT_NEAR(p.stations[75].sgr_pct, 21.5, 1e-9);
}
