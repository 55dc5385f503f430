// Benchmark of the probabilistic prediction (issue 6): N samples of a 20-layer case with 200
// stations through predict_distribution(), on 1 thread (and optionally more).
//
//   uncertainty_bench [samples=100000] [threads=1]
//
// Prints the wall time of the whole Monte-Carlo run, of predict() alone for the same number
// of calls, of the sampler alone, and the reduction to percentiles. docs/performance-geologist.md
// records the figures.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "smear/analytic/uncertainty.hpp"

using namespace smear::analytic;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of this process [s] (user + system): on a shared, loaded machine this is the
/// fairer single-thread figure; wall time is printed beside it.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Timer {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpu_seconds();
  double wall_s() const { return seconds_since(wall); }
  double cpu_s() const { return cpu_seconds() - cpu; }
};

// 20 layers, alternating sand and clay, 10 clay source beds; 40 uncertain layer fields
// (thickness and friction angle of every layer, both walls alike) + throw, dip and SSFc.
void twenty_layer_case(Stratigraphy& s, Fault& f, std::vector<UncertainInput>& inputs) {
  using FT = FieldTarget;
  s = {};
  inputs.clear();
  for (int i = 0; i < 20; ++i) {
    const bool clay = i % 2 == 1;
    Layer l;
    l.name = (clay ? "clay " : "sand ") + std::to_string(i / 2 + 1);
    l.lithology = clay ? Lithology::clay : Lithology::sand;
    l.thickness_m = clay ? 4.0 + (i % 5) : 12.0 + (i % 7);
    l.friction_angle_deg = clay ? 12.0 : 33.0;
    l.vshale = clay ? 0.75 : 0.12;
    s.footwall.push_back(l);
    const double t = l.thickness_m;
    inputs.push_back({l.name + " thickness", Distribution::triangular(0.8 * t, t, 1.3 * t),
                      {FT::of_layer(Side::footwall, i, LayerField::thickness_m),
                       FT::of_layer(Side::hanging_wall, i, LayerField::thickness_m)}});
    const Distribution phi = clay ? Distribution::uniform(8, 16)
                                  : Distribution::normal(33, 2).truncated_to(0, 89.999);
    inputs.push_back({l.name + " phi", phi,
                      {FT::of_layer(Side::footwall, i, LayerField::friction_angle_deg),
                       FT::of_layer(Side::hanging_wall, i, LayerField::friction_angle_deg)}});
  }
  s.hanging_wall = s.footwall;
  f = {};
  f.throw_m = 60;
  f.dip_deg = 65;
  f.depth_top_m = 1500;
  f.max_burial_m = 2800;
  f.stations = 200;
  inputs.push_back({"throw", Distribution::normal(60, 10).truncated_to(0, 1e5),
                    {FT::fault(FaultField::throw_m)}});
  inputs.push_back({"dip", Distribution::triangular(55, 65, 75), {FT::fault(FaultField::dip_deg)}});
  inputs.push_back({"ssfc", Distribution::uniform(4, 7), {FT::fault(FaultField::ssf_critical)}});
  set_to_means(inputs, s, f);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t samples = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  Stratigraphy strat;
  Fault fault;
  std::vector<UncertainInput> inputs;
  twenty_layer_case(strat, fault, inputs);
  const ModelSampler sampler = make_field_sampler(inputs);
  const Calibration cal;

  // The straightforward Monte Carlo: full predict() (200 stations) per sample.
  Timer naive;
  double sink = 0;
  {
    Rng rng(1);
    Stratigraphy s = strat;
    Fault f = fault;
    std::vector<double> sgr(static_cast<std::size_t>(fault.stations) * samples);
    for (std::size_t i = 0; i < samples; ++i) {
      sampler(rng.get(), s, f);
      const Prediction p = predict(s, f, cal);
      for (std::size_t k = 0; k < p.stations.size(); ++k) sgr[k * samples + i] = p.stations[k].sgr_pct;
      sink += p.beds[0].smear_thickness_mean_m;
    }
    sink += sgr[samples / 2];
  }
  const double t_naive_wall = naive.wall_s(), t_naive_cpu = naive.cpu_s();

  // The sampler alone.
  Timer ts;
  {
    Rng rng(1);
    Stratigraphy s = strat;
    Fault f = fault;
    for (std::size_t i = 0; i < samples; ++i) sampler(rng.get(), s, f);
    sink += s.footwall[0].thickness_m;
  }
  const double t_sampler = ts.cpu_s();

  MonteCarloOptions opt;
  opt.samples = samples;
  opt.seed = 1;
  opt.threads = 1;
  Timer tm;
  const PredictionDistribution one = predict_distribution(strat, fault, cal, sampler, opt);
  const double t_mc_wall = tm.wall_s(), t_mc_cpu = tm.cpu_s();

  std::printf("case: 20 layers (10 clay beds), %d stations, %zu uncertain inputs\n",
              fault.stations, inputs.size());
  std::printf("samples: %zu\n", samples);
  std::printf("sampler alone:                          %.3f s CPU (%.2f us/sample)\n", t_sampler,
              1e6 * t_sampler / samples);
  std::printf("straightforward loop (full predict, 200 stations): %.3f s CPU, %.3f s wall "
              "(%.1f us/sample)\n",
              t_naive_cpu, t_naive_wall, 1e6 * t_naive_cpu / samples);
  std::printf("predict_distribution, 1 thread:        %.3f s CPU, %.3f s wall (%.1f us/sample; "
              "target <= 2 s)\n",
              t_mc_cpu, t_mc_wall, 1e6 * t_mc_cpu / samples);
  std::printf("speed-up over the straightforward loop (CPU): %.2fx\n", t_naive_cpu / t_mc_cpu);
  if (threads > 1) {
    opt.threads = threads;
    Timer tn;
    const PredictionDistribution many = predict_distribution(strat, fault, cal, sampler, opt);
    const double t_mcn = tn.wall_s();
    bool same = many.beds.size() == one.beds.size();
    for (std::size_t i = 0; same && i < one.stations.size(); ++i) {
      same = one.stations[i].sgr_pct.p50 == many.stations[i].sgr_pct.p50 &&
             one.stations[i].sgr_pct.p10 == many.stations[i].sgr_pct.p10;
    }
    std::printf("predict_distribution, %d threads:       %.3f s wall (identical result: %s)\n", threads,
                t_mcn, same ? "yes" : "NO");
  }
  std::printf("bed '%s': P10/P50/P90 mean smear thickness %.4f / %.4f / %.4f m, P(continuous) %.3f\n",
              one.beds[0].name.c_str(), one.beds[0].smear_thickness_mean_m.p10,
              one.beds[0].smear_thickness_mean_m.p50, one.beds[0].smear_thickness_mean_m.p90,
              one.beds[0].probability_continuous);
  std::printf("(checksum %.6g)\n", sink);
  return 0;
}
