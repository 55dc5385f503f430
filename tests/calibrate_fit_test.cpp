// Tests of the k fit of Eq. 5 and the c fit of Eq. 1 (smear::calibrate).
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "smear/calibrate/csp.hpp"
#include "smear/calibrate/fit.hpp"

namespace cal = smear::calibrate;

namespace {

/// 20 cases over φc 5..30°, Tc 0.05..0.15 m, Lf ~ (0.42 + Tc)/sin 65°, with T̄cs = k·V/Lf
/// times (1 + 1% Gaussian noise), seeded.
std::vector<cal::SmearCase> synthetic_cases(double k, double noise, unsigned long seed,
                                            int n = 20) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::vector<cal::SmearCase> out;
  for (int i = 0; i < n; ++i) {
    cal::SmearCase c;
    c.phi_clay_deg = 5.0 + 25.0 * (i % 6) / 5.0;
    c.phi_sand_deg = 35.0;
    c.clay_thickness_m = 0.05 + 0.10 * (i % 5) / 4.0;
    c.fault_trace_length_m = (0.42 + c.clay_thickness_m) / std::sin(65.0 * std::numbers::pi / 180);
    c.id = "s" + std::to_string(i);
    c.smear_thickness_mean_m =
        k * cal::eq5_regressor_m(c) * (1.0 + noise * gsl_ran_gaussian(rng, 1.0));
    out.push_back(c);
  }
  gsl_rng_free(rng);
  return out;
}

}  // namespace

TEST(CalibrateEq5, RegressorByHand) {
  // φc = 5°: θc = 47.5°, φs = 35°: θs = 62.5°; cot 47.5° = 0.916331, cot 62.5° = 0.520567.
  cal::SmearCase c{5, 35, 0.1, 0.5, 0.0, ""};
  EXPECT_NEAR(cal::eq5_regressor_m(c), (0.916331 - 0.520567) * 0.01 / 0.5, 1e-7);
  c.phi_clay_deg = 35;
  EXPECT_EQ(cal::eq5_regressor_m(c), 0.0);
  c.phi_clay_deg = 40;  // φc > φs: no smear, never negative
  EXPECT_EQ(cal::eq5_regressor_m(c), 0.0);
}

TEST(CalibrateFitK, RecoversKnownKFromTwentyNoisyCases) {
  const double k_true = 1.7;
  const auto cases = synthetic_cases(k_true, 0.01, 42);
  const cal::FitSummary s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok()) << s.full_report();
  EXPECT_NEAR(s.k, k_true, 0.02 * k_true);
  EXPECT_EQ(s.n_cases, 20u);
  EXPECT_EQ(s.residuals.size(), 20u);
  EXPECT_GT(s.r2, 0.99);
  EXPECT_LT(s.k_ci95[0], s.k);
  EXPECT_GT(s.k_ci95[1], s.k);
  EXPECT_LT(s.k_ci95[1] - s.k_ci95[0], 0.05 * k_true);  // 1% noise: a tight interval
  EXPECT_EQ(s.bootstrap_samples, 2000);
  EXPECT_GT(s.evaluations, 0);
}

TEST(CalibrateFitK, AgreesWithClosedFormThroughOrigin) {
  for (unsigned long seed : {1ul, 2ul, 3ul}) {
    const auto cases = synthetic_cases(0.8, 0.05, seed);
    for (const char* alg : {"LD_LBFGS", "LD_MMA", "LN_COBYLA", "LN_BOBYQA"}) {
      cal::FitOptions o;
      o.algorithm = alg;
      o.bootstrap_samples = 50;
      const cal::FitSummary s = cal::fit_k(cases, o);
      ASSERT_TRUE(s.ok()) << alg << ": " << s.full_report();
      EXPECT_NEAR(s.k, cal::closed_form_k(cases), 1e-8 * s.k) << alg;
      EXPECT_DOUBLE_EQ(s.k_closed_form, cal::closed_form_k(cases));
    }
  }
}

TEST(CalibrateFitK, ResidualsAndStatisticsAreConsistent) {
  const auto cases = synthetic_cases(2.0, 0.03, 7);
  const cal::FitSummary s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok());
  double ss = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& r = s.residuals[i];
    EXPECT_EQ(r.id, cases[i].id);
    EXPECT_DOUBLE_EQ(r.measured_m, cases[i].smear_thickness_mean_m);
    EXPECT_NEAR(r.predicted_m, s.k * cal::eq5_regressor_m(cases[i]), 1e-15);
    EXPECT_NEAR(r.residual_m, r.measured_m - r.predicted_m, 1e-15);
    ss += r.residual_m * r.residual_m;
  }
  EXPECT_NEAR(s.rmse, std::sqrt(ss / cases.size()), 1e-15);
}

TEST(CalibrateFitK, BootstrapIsReproducibleAndSeeded) {
  const auto cases = synthetic_cases(1.0, 0.05, 3);
  cal::FitOptions o;
  const auto a = cal::fit_k(cases, o);
  const auto b = cal::fit_k(cases, o);
  EXPECT_EQ(a.k_ci95, b.k_ci95);
  o.seed = 99;
  const auto c = cal::fit_k(cases, o);
  EXPECT_NE(a.k_ci95, c.k_ci95);
  EXPECT_DOUBLE_EQ(a.k, c.k);
}

TEST(CalibrateFitK, ExactDataGiveRSquaredOne) {
  const auto cases = synthetic_cases(1.25, 0.0, 1);
  const auto s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.k, 1.25, 1e-9);
  EXPECT_NEAR(s.r2, 1.0, 1e-12);
  EXPECT_NEAR(s.k_ci95[0], 1.25, 1e-8);
  EXPECT_NEAR(s.k_ci95[1], 1.25, 1e-8);
}

TEST(CalibrateFitK, OneCaseIsTooFew) {
  auto cases = synthetic_cases(1.0, 0.0, 1, 1);
  const auto s = cal::fit_k(cases);
  EXPECT_EQ(s.status, cal::FitStatus::too_few_cases);
  EXPECT_NE(s.message.find("1 case"), std::string::npos) << s.message;
  EXPECT_NE(s.brief_report().find("too_few_cases"), std::string::npos);
  EXPECT_EQ(cal::fit_k({}).status, cal::FitStatus::too_few_cases);
}

TEST(CalibrateFitK, AllZeroVolumeIsDegenerate) {
  auto cases = synthetic_cases(1.0, 0.0, 1, 5);
  for (auto& c : cases) {
    c.phi_clay_deg = 35.0;  // φc = φs: V = 0 (Eq. 4)
    c.smear_thickness_mean_m = 0.01;
  }
  const auto s = cal::fit_k(cases);
  EXPECT_EQ(s.status, cal::FitStatus::degenerate);
  EXPECT_NE(s.message.find("V = 0"), std::string::npos) << s.message;
}

TEST(CalibrateFitK, NoMeasuredSmearIsDegenerate) {
  auto cases = synthetic_cases(1.0, 0.0, 1, 5);
  for (auto& c : cases) c.smear_thickness_mean_m = 0.0;
  EXPECT_EQ(cal::fit_k(cases).status, cal::FitStatus::degenerate);
}

TEST(CalibrateFitK, SomeZeroVolumeCasesAreKept) {
  auto cases = synthetic_cases(1.0, 0.0, 1, 10);
  cases[0].phi_clay_deg = 40.0;
  cases[0].smear_thickness_mean_m = 0.0;
  const auto s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(s.n_zero_regressor, 1u);
  EXPECT_NEAR(s.k, 1.0, 1e-9);
}

TEST(CalibrateFitK, BadCasesNameTheCaseAndField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    void (*edit)(cal::SmearCase&, double);
    const char* field;
  };
  const Bad bad[] = {
      {[](cal::SmearCase& c, double v) { c.smear_thickness_mean_m = v; }, "smear_thickness_mean_m"},
      {[](cal::SmearCase& c, double) { c.smear_thickness_mean_m = -0.01; }, "smear_thickness_mean_m"},
      {[](cal::SmearCase& c, double) { c.fault_trace_length_m = 0.0; }, "fault_trace_length_m"},
      {[](cal::SmearCase& c, double) { c.fault_trace_length_m = -1.0; }, "fault_trace_length_m"},
      {[](cal::SmearCase& c, double) { c.clay_thickness_m = 0.0; }, "clay_thickness_m"},
      {[](cal::SmearCase& c, double v) { c.clay_thickness_m = v; }, "clay_thickness_m"},
      {[](cal::SmearCase& c, double) { c.phi_clay_deg = 90.0; }, "phi_clay_deg"},
      {[](cal::SmearCase& c, double) { c.phi_sand_deg = -1.0; }, "phi_sand_deg"},
  };
  for (const auto& b : bad) {
    auto cases = synthetic_cases(1.0, 0.0, 1, 6);
    b.edit(cases[3], nan);
    const auto s = cal::fit_k(cases);
    EXPECT_EQ(s.status, cal::FitStatus::invalid_input) << b.field;
    EXPECT_NE(s.message.find("case 4 (s3)"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(b.field), std::string::npos) << s.message;
  }
}

TEST(CalibrateFitOptions, ValidateNamesTheField) {
  std::string err;
  cal::FitOptions o;
  EXPECT_TRUE(o.validate(&err));
  o.bootstrap_samples = -1;
  EXPECT_FALSE(o.validate(&err));
  EXPECT_NE(err.find("bootstrap_samples: -1"), std::string::npos) << err;
  o = {};
  o.algorithm = "LD_NOPE";
  EXPECT_FALSE(o.validate(&err));
  EXPECT_NE(err.find("algorithm"), std::string::npos);
  o = {};
  o.confidence = 1.0;
  EXPECT_FALSE(o.validate(&err));
  EXPECT_NE(err.find("confidence"), std::string::npos);
  o = {};
  o.upper_bound = -1.0;
  EXPECT_FALSE(o.validate(&err));
  o = {};
  o.min_cases = 1;
  EXPECT_FALSE(o.validate(&err));
  const auto s = cal::fit_k(synthetic_cases(1, 0, 1), o);
  EXPECT_EQ(s.status, cal::FitStatus::invalid_options);
  EXPECT_NE(s.message.find("min_cases"), std::string::npos);
}

TEST(CalibrateFitK, AnAlgorithmNloptRefusesIsABadOption) {
  // AUGLAG without a local optimiser and GD_STOGO here make NLopt throw
  // std::invalid_argument: the user's option is refused (invalid_options, exit 2 in the
  // CLI), not reported as an internal failure (it was optimizer_failure, exit 1; helper qa).
  for (const char* alg : {"AUGLAG", "GD_STOGO"}) {
    cal::FitOptions o;
    o.algorithm = alg;
    const auto s = cal::fit_k(synthetic_cases(1, 0.01, 1), o);
    EXPECT_EQ(s.status, cal::FitStatus::invalid_options) << alg << ": " << s.full_report();
    EXPECT_NE(s.message.find("NLopt refused"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(alg), std::string::npos) << s.message;
  }
}

TEST(CalibrateFitStatus, RoundTripsThroughStrings) {
  for (auto st : {cal::FitStatus::success, cal::FitStatus::invalid_options,
                  cal::FitStatus::invalid_input, cal::FitStatus::too_few_cases,
                  cal::FitStatus::degenerate, cal::FitStatus::optimizer_failure})
    EXPECT_EQ(cal::fit_status_from_string(cal::to_string(st)), st);
  EXPECT_FALSE(cal::fit_status_from_string("nope"));
}

TEST(CalibrateCsp, RegressorHasMinimumAtMidTrace) {
  // Tc = 0.1, Lf = 1: at s = 0.5, Tc²·(2 + 2) = 0.04; at s = 0.25: 0.01·(4 + 4/3).
  EXPECT_NEAR(cal::csp_regressor_m(0.5, 0.1, 1.0), 0.04, 1e-15);
  EXPECT_NEAR(cal::csp_regressor_m(0.25, 0.1, 1.0), 0.01 * (4.0 + 4.0 / 3.0), 1e-15);
  EXPECT_GT(cal::csp_regressor_m(0.1, 0.1, 1.0), cal::csp_regressor_m(0.5, 0.1, 1.0));
  // d capped at Tc/2 = 0.05 at the cutoff: 0.01·(1/0.05 + 1/1).
  EXPECT_NEAR(cal::csp_regressor_m(0.0, 0.1, 1.0), 0.01 * 21.0, 1e-14);
}

TEST(CalibrateCsp, RecoversKnownConstant) {
  std::vector<cal::SmearProfile> profiles;
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  for (int p = 0; p < 3; ++p) {
    cal::SmearProfile prof{"p" + std::to_string(p), 0.05 + 0.05 * p, 0.6 + 0.1 * p, {}};
    for (int i = 1; i < 20; ++i) {
      const double s = i / 20.0;
      const double t = 0.3 * cal::csp_regressor_m(s, prof.clay_thickness_m, prof.fault_trace_length_m);
      prof.points.push_back({s, t * (1.0 + 0.01 * gsl_ran_gaussian(rng, 1.0))});
    }
    profiles.push_back(prof);
  }
  gsl_rng_free(rng);
  const auto s = cal::fit_csp_constant(profiles);
  ASSERT_TRUE(s.ok()) << s.full_report();
  EXPECT_NEAR(s.k, 0.3, 0.006);
  EXPECT_EQ(s.residuals.size(), 57u);
  EXPECT_EQ(s.model, "Eq. 1 (CSP c)");
  EXPECT_NE(s.brief_report().find("c = "), std::string::npos);
}

TEST(CalibrateCsp, DegenerateProfiles) {
  EXPECT_EQ(cal::fit_csp_constant({}).status, cal::FitStatus::too_few_cases);
  cal::SmearProfile prof{"x", 0.1, 1.0, {{0.5, 0.01}, {1.5, 0.01}}};
  auto s = cal::fit_csp_constant({prof});
  EXPECT_EQ(s.status, cal::FitStatus::invalid_input);
  EXPECT_NE(s.message.find("points[1].d_over_lf"), std::string::npos) << s.message;
  prof.points[1] = {0.4, -0.01};
  s = cal::fit_csp_constant({prof});
  EXPECT_NE(s.message.find("points[1].thickness_m"), std::string::npos) << s.message;
  prof.points[1] = {0.4, 0.01};
  prof.fault_trace_length_m = 0.0;
  EXPECT_EQ(cal::fit_csp_constant({prof}).status, cal::FitStatus::invalid_input);
}

#include "smear/calibrate/friction_map.hpp"

TEST(CalibrateFrictionMap, InterpolatesAndRefusesToExtrapolate) {
  cal::FrictionMap m{{5, 15, 25, 35}, {7, 14, 24, 34}, "biaxial"};
  EXPECT_EQ(m.validate(), "");
  EXPECT_EQ(*m.measured(5), 7.0);
  EXPECT_DOUBLE_EQ(*m.measured(10), 10.5);
  EXPECT_DOUBLE_EQ(*m.measured(30), 29.0);
  EXPECT_EQ(*m.measured(35), 34.0);
  EXPECT_FALSE(m.measured(4.9));
  EXPECT_FALSE(m.measured(36));
  std::vector<cal::SmearCase> cases{{5, 35, 0.1, 0.5, 0.01, "a"}, {40, 35, 0.1, 0.5, 0.0, "b"}};
  std::string err;
  EXPECT_FALSE(cal::apply_friction_map(cases, m, &err));
  EXPECT_NE(err.find("case 2 (b): phi_clay_deg 40"), std::string::npos) << err;
  cases.pop_back();
  const auto mapped = cal::apply_friction_map(cases, m, &err);
  ASSERT_TRUE(mapped);
  EXPECT_EQ((*mapped)[0].phi_clay_deg, 7.0);
  EXPECT_EQ((*mapped)[0].phi_sand_deg, 34.0);
  cal::FrictionMap bad{{5, 5}, {1, 2}, ""};
  EXPECT_NE(bad.validate().find("assigned_deg[1]"), std::string::npos);
  bad = {{5}, {1, 2}, ""};
  EXPECT_FALSE(bad.validate().empty());
}

// ---- the grain floor: T̄cs = k·V/Lf + f·d̄ ----------------------------------------------

namespace {
/// Cases of two resolutions (d̄ = 9 mm and 6 mm) over φc 5..30° and Tc 0.05..0.15 m with
/// T̄cs = k·V/Lf + f·d̄ exactly.
std::vector<cal::SmearCase> floored_cases(double k, double f) {
  std::vector<cal::SmearCase> out;
  for (double d : {0.009, 0.006})
    for (int i = 0; i < 8; ++i) {
      cal::SmearCase c;
      c.phi_clay_deg = 5.0 + 25.0 * (i % 6) / 5.0;
      c.phi_sand_deg = 35.0;
      c.clay_thickness_m = 0.05 + 0.10 * (i % 4) / 3.0;
      c.fault_trace_length_m = (0.42 + c.clay_thickness_m) / std::sin(65.0 * std::numbers::pi / 180);
      c.grain_diameter_m = d;
      c.smear_thickness_mean_m = k * cal::eq5_regressor_m(c) + f * d;
      c.id = "g" + std::to_string(out.size());
      out.push_back(c);
    }
  return out;
}
}  // namespace

TEST(CalibrateGrainFloor, RecoversKAndFloorFromExactData) {
  const auto cases = floored_cases(2.0, 1.5);
  cal::FitOptions o;
  o.grain_floor = true;
  o.bootstrap_samples = 200;
  const cal::FitSummary s = cal::fit_k(cases, o);
  ASSERT_TRUE(s.ok()) << s.full_report();
  EXPECT_TRUE(s.grain_floor);
  EXPECT_NEAR(s.k, 2.0, 1e-6);
  EXPECT_NEAR(s.floor_diameters, 1.5, 1e-6);
  EXPECT_NEAR(s.k_closed_form, 2.0, 1e-9);
  EXPECT_NEAR(s.floor_closed_form, 1.5, 1e-9);
  EXPECT_NEAR(s.r2, 1.0, 1e-9);
  // the first case: φc = 5°, Tc = 0.05 m, d̄ = 9 mm, predicted = 2·V/Lf + 13.5 mm
  EXPECT_NEAR(s.residuals[0].predicted_m, 2.0 * cal::eq5_regressor_m(cases[0]) + 0.0135, 1e-9);
  EXPECT_NEAR(s.floor_ci95[0], 1.5, 1e-5);
  EXPECT_NEAR(s.floor_ci95[1], 1.5, 1e-5);
  EXPECT_NE(s.brief_report().find("f = 1.5"), std::string::npos) << s.brief_report();
  // Through the origin the floor is folded into k, which comes out too large.
  const cal::FitSummary origin = cal::fit_k(cases);
  ASSERT_TRUE(origin.ok());
  EXPECT_GT(origin.k, 2.5);
  EXPECT_LT(origin.r2, s.r2);
}

TEST(CalibrateGrainFloor, NoisyDataStayCloseAndMatchTheUnboundedLeastSquares) {
  auto cases = floored_cases(2.0, 1.5);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  for (auto& c : cases) c.smear_thickness_mean_m *= 1.0 + 0.03 * gsl_ran_gaussian(rng, 1.0);
  gsl_rng_free(rng);
  cal::FitOptions o;
  o.grain_floor = true;
  o.bootstrap_samples = 300;
  const cal::FitSummary s = cal::fit_k(cases, o);
  ASSERT_TRUE(s.ok()) << s.full_report();
  EXPECT_NEAR(s.k, s.k_closed_form, 1e-6 * s.k);  // bounds inactive: NLopt = unbounded least squares
  EXPECT_NEAR(s.floor_diameters, s.floor_closed_form, 1e-6);
  EXPECT_NEAR(s.k, 2.0, 0.3);
  EXPECT_NEAR(s.floor_diameters, 1.5, 0.3);
  EXPECT_LT(s.floor_ci95[0], s.floor_diameters);
  EXPECT_GT(s.floor_ci95[1], s.floor_diameters);
}

TEST(CalibrateGrainFloor, MissingDiameterConfoundedOrTooFewAreReported) {
  cal::FitOptions o;
  o.grain_floor = true;
  o.bootstrap_samples = 0;
  auto cases = floored_cases(2.0, 1.5);
  cases[3].grain_diameter_m = 0.0;
  cal::FitSummary s = cal::fit_k(cases, o);
  EXPECT_EQ(s.status, cal::FitStatus::invalid_input);
  EXPECT_NE(s.message.find("case 4 (g3)"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("grain_diameter_m"), std::string::npos) << s.message;
  // Without the floor the same cases fit (the diameter is not needed).
  EXPECT_TRUE(cal::fit_k(cases).ok());
  // V/Lf proportional to d̄ over the cases (Tc² and d̄ both ∝ i at fixed φc and Lf): k and
  // the floor cannot be told apart.
  std::vector<cal::SmearCase> confounded;
  for (int i = 1; i <= 4; ++i) {
    cal::SmearCase c{5, 35, 0.1 * std::sqrt(static_cast<double>(i)), 0.5, 0.0, "c" + std::to_string(i)};
    c.grain_diameter_m = 0.01 * i;
    c.smear_thickness_mean_m = 2.0 * cal::eq5_regressor_m(c) + 0.015 * i;
    confounded.push_back(c);
  }
  s = cal::fit_k(confounded, o);
  EXPECT_EQ(s.status, cal::FitStatus::degenerate) << s.full_report();
  const std::vector<cal::SmearCase> two(cases.begin() + 4, cases.begin() + 6);
  s = cal::fit_k(two, o);
  EXPECT_EQ(s.status, cal::FitStatus::too_few_cases);
  EXPECT_NE(s.message.find("at least 3"), std::string::npos) << s.message;
  // A negative diameter is a bad case, with or without the floor.
  cases[3].grain_diameter_m = -1.0;
  EXPECT_EQ(cal::fit_k(cases).status, cal::FitStatus::invalid_input);
}

// ---- degenerate data and the corners of the input ranges ----------------------------------

TEST(CalibrateFitK, OneValueOfVOverLfHasNoRSquaredAndNoInterval) {
  // Three identical cases (their mean thickness is not exactly one of them in floating point,
  // which made R² = -1.1e4 before): k is a ratio, R² undefined, no interval.
  std::vector<cal::SmearCase> cases(3, cal::SmearCase{5, 35, 0.1, 0.6, 0.1, "same"});
  auto s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok()) << s.full_report();
  EXPECT_NEAR(s.k, 0.1 / cal::eq5_regressor_m(cases[0]), 1e-9 * s.k);
  EXPECT_TRUE(std::isnan(s.r2));
  EXPECT_FALSE(s.has_interval);
  EXPECT_EQ(s.bootstrap_samples, 0);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("every case has the same V/Lf"), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.brief_report().find("(no interval)"), std::string::npos) << s.brief_report();
  EXPECT_NE(s.brief_report().find("R² undefined"), std::string::npos);
  EXPECT_EQ(s.full_report().find("nan"), std::string::npos) << s.full_report();
  // Different thicknesses at the one V/Lf, and V = 0 cases beside it: still only a ratio.
  cases[1].smear_thickness_mean_m = 0.2;
  cases.push_back({40, 35, 0.1, 0.6, 0.0, "no V"});
  s = cal::fit_k(cases);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s.has_interval);
  EXPECT_NE(s.warnings.at(0).find("every case with V/Lf > 0 has the same V/Lf"), std::string::npos);
  // Equal thicknesses at different V/Lf: R² undefined (SStot = 0), the interval is real.
  auto flat = synthetic_cases(1.0, 0.0, 1, 10);
  for (auto& c : flat) c.smear_thickness_mean_m = 0.01;
  s = cal::fit_k(flat);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(std::isnan(s.r2));
  EXPECT_TRUE(s.has_interval);
  EXPECT_NE(s.warnings.at(0).find("every measured thickness is the same"), std::string::npos);
  // No bootstrap: no interval, and nothing else is lost.
  cal::FitOptions o;
  o.bootstrap_samples = 0;
  s = cal::fit_k(synthetic_cases(1.3, 0.01, 3), o);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s.has_interval);
  EXPECT_TRUE(std::isfinite(s.r2));
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_TRUE(cal::fit_k(synthetic_cases(1.3, 0.01, 3)).has_interval);
}

TEST(CalibrateFitK, AnIntervalFromFewerThanSixCasesIsCalledCoarse) {
  // n cases have C(2n - 1, n) distinct bootstrap resamples: 3 for 2 cases, 10 for 3, 126 for
  // 5, 462 for 6. Below 6 the interval is given with a warning that says so; from 6 on, none.
  const std::pair<int, const char*> few[] = {{2, "at most 3 distinct"}, {3, "at most 10 distinct"},
                                             {5, "at most 126 distinct"}};
  for (const auto& [n, says] : few) {
    SCOPED_TRACE(n);
    const auto s = cal::fit_k(synthetic_cases(1.3, 0.05, 2, n));
    ASSERT_TRUE(s.ok()) << s.full_report();
    EXPECT_TRUE(s.has_interval);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find(says), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.full_report().find("warning: only " + std::to_string(n) + " cases"), std::string::npos);
  }
  EXPECT_TRUE(cal::fit_k(synthetic_cases(1.3, 0.05, 2, 6)).warnings.empty());
  cal::FitOptions none;
  none.bootstrap_samples = 0;  // no bootstrap, no interval: nothing to call coarse
  EXPECT_TRUE(cal::fit_k(synthetic_cases(1.3, 0.05, 2, 2), none).warnings.empty());
}

TEST(CalibrateFitK, UnderflowAndOverflowOfVOverLfSayWhy) {
  auto cases = synthetic_cases(1.0, 0.0, 1, 4);
  for (auto& c : cases) c.clay_thickness_m = 1e-300;  // Tc² underflows: V/Lf = 0
  auto s = cal::fit_k(cases);
  EXPECT_EQ(s.status, cal::FitStatus::degenerate);
  EXPECT_NE(s.message.find("Tc²/Lf underflows"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("every case has phi_clay >= phi_sand"), std::string::npos) << s.message;
  cases = synthetic_cases(1.0, 0.0, 1, 4);
  cases[2].clay_thickness_m = 1e300;  // Tc² overflows
  s = cal::fit_k(cases);
  EXPECT_EQ(s.status, cal::FitStatus::invalid_input);
  EXPECT_NE(s.message.find("case 3 (s2): V/Lf"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("overflows"), std::string::npos) << s.message;
  // Thicknesses that k would need to exceed its upper bound for: named, not "success".
  cases = synthetic_cases(1.0, 0.0, 1, 4);
  for (auto& c : cases) c.smear_thickness_mean_m *= 1e9;
  s = cal::fit_k(cases);
  EXPECT_EQ(s.status, cal::FitStatus::degenerate);
  EXPECT_NE(s.message.find("upper bound"), std::string::npos) << s.message;
}

TEST(CalibrateFitK, CasesAnywhereInTheInputRangesNeverFailTheOptimizer) {
  // The ranges of CASES.csv (docs/calibration.md): φ in [0, 90), Tc in [1e-6, 1e5] m, Lf in
  // [1e-6, 1e6] m, T̄cs 0 or [1e-9, 1e5] m, d̄ in (0, 1] m; log-uniform draws, seeded. NLopt
  // stops far from the optimum on such data without the rescaled retry and the exact check.
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 11);
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * gsl_rng_uniform(rng));
  };
  int fitted = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<cal::SmearCase> cases;
    const int n = 3 + static_cast<int>(gsl_rng_uniform_int(rng, 5));
    for (int i = 0; i < n; ++i) {
      cal::SmearCase c;
      c.phi_clay_deg = 89.9 * gsl_rng_uniform(rng);
      c.phi_sand_deg = 89.9 * gsl_rng_uniform(rng);
      c.clay_thickness_m = log_uniform(1e-6, 1e5);
      c.fault_trace_length_m = log_uniform(1e-6, 1e6);
      c.smear_thickness_mean_m = gsl_rng_uniform(rng) < 0.2 ? 0.0 : log_uniform(1e-9, 1e5);
      c.grain_diameter_m = log_uniform(1e-6, 1.0);
      cases.push_back(c);
    }
    for (bool floor : {false, true}) {
      cal::FitOptions o;
      o.grain_floor = floor;
      o.bootstrap_samples = 100;
      const auto s = cal::fit_k(cases, o);
      ASSERT_NE(s.status, cal::FitStatus::optimizer_failure) << trial << " " << s.full_report();
      ASSERT_NE(s.status, cal::FitStatus::invalid_input) << trial << " " << s.full_report();
      if (!s.ok()) continue;
      ++fitted;
      EXPECT_TRUE(std::isfinite(s.k) && s.k > 0.0);
      if (!floor) {
        EXPECT_NEAR(s.k, std::min(s.k_closed_form, o.upper_bound), 1e-4 * s.k) << trial;
      }
      EXPECT_EQ(s.brief_report().find("nan"), std::string::npos) << s.brief_report();
    }
  }
  gsl_rng_free(rng);
  EXPECT_GT(fitted, 100);
}
