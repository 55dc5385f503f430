#include "smear/calibrate/sweep.hpp"

#include <algorithm>
#include <utility>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace smear::calibrate {

const char* to_string(SweepDesign d) {
  return d == SweepDesign::grid ? "grid" : "paper";
}

bool sweep_design_from_string(std::string_view s, SweepDesign* out) {
  if (s == "paper") *out = SweepDesign::one_at_a_time;
  else if (s == "grid") *out = SweepDesign::grid;
  else return false;
  return true;
}

std::vector<double> default_phi_clay_deg() { return {5, 10, 15, 20, 25, 30}; }
std::vector<double> default_clay_thickness_factors() { return {0.5, 0.75, 1.0, 1.25, 1.5}; }

namespace {

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// The value printed with 12 significant digits and read back, so that 1.5 × 0.1 is written
/// as 0.15 in case files rather than 0.15000000000000002.
double tidy(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::strtod(buf, nullptr);
}

struct Params {
  double phi_clay, phi_sand, tc, throw_m;
};

}  // namespace

SweepPlan plan_sweep(const BaseCase& base, const SweepSpec& spec) {
  SweepPlan plan;
  auto bad = [&](const std::string& field, double v, const char* rule) {
    std::ostringstream os;
    os << field << ": " << v << " " << rule;
    plan.error = os.str();
    plan.cases.clear();
    return plan;
  };
  if (spec.replicates < 1 || spec.replicates > 1000)
    return bad("replicates", spec.replicates, "is outside [1, 1000]");
  if (!(spec.min_upper_sand_thickness_m >= 0.0))
    return bad("min_upper_sand_thickness_m", spec.min_upper_sand_thickness_m, "must be >= 0");

  // Each list with its repeated values dropped (first kept): the sets they would have made
  // were merged anyway, and now a grid's size is known before it is built (a 1.35-million
  // case grid used to be merged pair by pair, minutes, before the limit refused it; helper qa).
  constexpr std::size_t kMaxValues = 10000, kMaxCases = 100000;
  for (const auto& [name, v] : {std::pair{"phi_clay_deg", &spec.phi_clay_deg}, {"clay_thickness_m", &spec.clay_thickness_m},
                                 {"phi_sand_deg", &spec.phi_sand_deg}, {"throw_m", &spec.throw_m}})
    if (v->size() > kMaxValues)  // the list is named (it said "a sweep list"; fuzz review)
      return bad(name, static_cast<double>(v->size()), "values: at most 10000 per list");
  auto distinct = [](const std::vector<double>& v) {
    std::vector<double> out;
    for (double x : v) {
      bool seen = false;
      for (double y : out) seen = seen || same(x, y);
      if (!seen) out.push_back(x);
    }
    return out;
  };
  const std::vector<double> phic = distinct(spec.phi_clay_deg.empty() ? default_phi_clay_deg()
                                                                      : spec.phi_clay_deg);
  std::vector<double> tc = spec.clay_thickness_m;
  if (tc.empty())
    for (double f : default_clay_thickness_factors()) tc.push_back(tidy(f * base.clay_thickness_m));
  tc = distinct(tc);
  const std::vector<double> phis = distinct(
      spec.phi_sand_deg.empty() ? std::vector<double>{base.phi_sand_deg} : spec.phi_sand_deg);
  const std::vector<double> thr =
      distinct(spec.throw_m.empty() ? std::vector<double>{base.throw_m} : spec.throw_m);
  auto check_list = [&](const std::vector<double>& v, const char* name, double lo, double hi,
                        bool lo_open, const char* rule) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const bool ok = std::isfinite(v[i]) && (lo_open ? v[i] > lo : v[i] >= lo) && v[i] < hi;
      if (!ok) {
        bad(std::string(name) + "[" + std::to_string(i) + "]", v[i], rule);
        return false;
      }
    }
    return true;
  };
  if (!check_list(phic, "phi_clay_deg", 0, 90, false, "is outside [0, 90)")) return plan;
  if (!check_list(phis, "phi_sand_deg", 0, 90, false, "is outside [0, 90)")) return plan;
  if (!check_list(tc, "clay_thickness_m", 0, 1e308, true, "must be > 0")) return plan;
  if (!check_list(thr, "throw_m", 0, 1e308, true, "must be > 0")) return plan;

  if (spec.design != SweepDesign::one_at_a_time) {
    // distinct values make distinct grid points: the grid's size is the product
    const double grid = static_cast<double>(phic.size()) * static_cast<double>(tc.size()) *
                        static_cast<double>(phis.size()) * static_cast<double>(thr.size()) *
                        static_cast<double>(spec.replicates);
    if (grid > static_cast<double>(kMaxCases))
      return bad("number of cases", grid, "must be <= 100000");
  }

  // Parameter sets with their series, in order, merged when identical.
  std::vector<Params> sets;
  std::vector<std::vector<std::string>> series;
  auto add = [&](Params p, const std::string& name) {
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const Params& q = sets[i];
      if (same(p.phi_clay, q.phi_clay) && same(p.phi_sand, q.phi_sand) && same(p.tc, q.tc) &&
          same(p.throw_m, q.throw_m)) {
        bool has = false;
        for (const auto& s : series[i]) has = has || s == name;
        if (!has) series[i].push_back(name);
        return;
      }
    }
    sets.push_back(p);
    series.push_back({name});
  };
  const Params b{base.phi_clay_deg, base.phi_sand_deg, base.clay_thickness_m, base.throw_m};
  if (spec.design == SweepDesign::one_at_a_time) {
    for (double v : phic) add({v, b.phi_sand, b.tc, b.throw_m}, "phi_clay");
    for (double v : tc) add({b.phi_clay, b.phi_sand, v, b.throw_m}, "clay_thickness");
    if (!spec.phi_sand_deg.empty())
      for (double v : phis) add({b.phi_clay, v, b.tc, b.throw_m}, "phi_sand");
    if (!spec.throw_m.empty())
      for (double v : thr) add({b.phi_clay, b.phi_sand, b.tc, v}, "throw");
  } else {
    // the lists hold distinct values, so no two grid points are the same set: no merging
    // (add() compares with every set so far, quadratic in a 100,000-point grid)
    sets.reserve(phic.size() * tc.size() * phis.size() * thr.size());
    for (double a : phic)
      for (double t : tc)
        for (double s : phis)
          for (double w : thr) {
            sets.push_back({a, s, t, w});
            series.push_back({"grid"});
          }
  }
  const std::size_t total = sets.size() * static_cast<std::size_t>(spec.replicates);
  if (total > kMaxCases) return bad("number of cases", static_cast<double>(total), "must be <= 100000");

  const double column = base.upper_sand_thickness_m + base.clay_thickness_m;
  bool tc_varies = false, phis_varies = false, throw_varies = false;
  for (const auto& p : sets) {
    tc_varies = tc_varies || !same(p.tc, b.tc);
    phis_varies = phis_varies || !same(p.phi_sand, b.phi_sand);
    throw_varies = throw_varies || !same(p.throw_m, b.throw_m);
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Params& p = sets[i];
    const double upper = tidy(column - p.tc);
    if (!(upper > spec.min_upper_sand_thickness_m)) {
      std::ostringstream os;
      // the list entry it came from (modeller review: the index was not named)
      const auto at = std::find_if(spec.clay_thickness_m.begin(), spec.clay_thickness_m.end(),
                                   [&](double v) { return same(v, p.tc); });
      os << "clay_thickness_m";
      if (at != spec.clay_thickness_m.end()) os << "[" << (at - spec.clay_thickness_m.begin()) << "]";
      os << ": " << p.tc << " leaves an upper sand of " << upper
         << " m (the box height is kept: upper sand + clay = " << column
         << " m); it must be > " << spec.min_upper_sand_thickness_m << " m";
      plan.error = os.str();
      plan.cases.clear();
      return plan;
    }
    for (int r = 0; r < spec.replicates; ++r) {
      PlannedCase c;
      char idx[16];
      std::snprintf(idx, sizeof idx, "c%03zu", plan.cases.size());
      c.id = std::string(idx) + "-phic" + fmt(p.phi_clay) + "-tc" + fmt(p.tc * 1000.0) + "mm";
      if (phis_varies) c.id += "-phis" + fmt(p.phi_sand);
      if (throw_varies) c.id += "-throw" + fmt(p.throw_m * 100.0) + "cm";
      if (spec.replicates > 1) c.id += "-r" + std::to_string(r);
      c.series = series[i];
      c.phi_clay_deg = p.phi_clay;
      c.phi_sand_deg = p.phi_sand;
      c.clay_thickness_m = p.tc;
      c.upper_sand_thickness_m = upper;
      c.throw_m = p.throw_m;
      c.seed = base.seed + static_cast<std::uint64_t>(r);
      c.replicate = r;
      plan.cases.push_back(std::move(c));
    }
  }
  if (tc_varies) {
    std::ostringstream os;
    os << "clay_thickness_m varies: the box height is kept by adjusting the upper sand "
          "thickness (upper sand + clay = "
       << column << " m, base upper sand " << base.upper_sand_thickness_m << " m)";
    plan.notes.push_back(os.str());
  }
  // A throw that does not exceed the clay thickness leaves the clay in contact with itself
  // across the fault: the run measures no smear (beds_in_contact) and `fit` leaves it out
  // (the docs' example did this with the tiny preset's 5 cm; found by helper qa).
  std::size_t in_contact = 0;
  for (const auto& c : plan.cases) in_contact += c.throw_m <= c.clay_thickness_m ? 1 : 0;
  if (in_contact > 0) {
    std::ostringstream os;
    os << in_contact << " of " << plan.cases.size()
       << " cases have throw_m <= clay_thickness_m: their clay beds stay in contact across the "
          "fault, no smear is measured (beds_in_contact) and calibrate fit leaves them out (a "
          "throw only a grain diameter or so above Tc can leave them in contact too)";
    plan.notes.push_back(os.str());
  }
  if (spec.replicates > 1)
    plan.notes.push_back("each parameter set runs " + std::to_string(spec.replicates) +
                         " times with packing seeds " + std::to_string(base.seed) + ".." +
                         std::to_string(base.seed + spec.replicates - 1));
  return plan;
}

}  // namespace smear::calibrate
