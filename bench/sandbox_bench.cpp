// Sandbox throughput: for each CASE.json given, deposit the packing, step the engine a
// fixed number of steps under gravity (regulation on, as in the run) and project the wall
// time per centimetre of basement throw:
//   steps per cm = (0.01 m / sin dip) / (speed · dt),  time per cm = steps per cm / (steps/s).
// Usage: sandbox_bench [--steps N] [--threads T] CASE.json...   (docs/sdem-cases.md)
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "smear/sdem/sandbox.hpp"
#include "support/sdem_case.hpp"

int main(int argc, char** argv) {
  int steps = 200, threads = 1;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else files.push_back(a);
  }
  std::printf("%-12s %9s %10s %10s %12s %14s %12s %12s %12s\n", "case", "particles", "deposit_s",
              "dt_s", "steps/s", "particle-st/s", "steps/cm", "wall_s/cm", "cpu_s/cm");
  for (const auto& f : files) {
    try {
      auto c = smear::cli::load_sdem_case_file(f).config;
      const auto t0 = std::chrono::steady_clock::now();
      auto sim = smear::sdem::sandbox_initial_simulation(c, threads);
      const auto t1 = std::chrono::steady_clock::now();
      sim.step(10);  // warm-up (first neighbour list)
      const auto t2 = std::chrono::steady_clock::now();
      const std::clock_t c2 = std::clock();
      sim.step(std::uint64_t(steps));
      const std::clock_t c3 = std::clock();
      const auto t3 = std::chrono::steady_clock::now();
      const double cpu = double(c3 - c2) / CLOCKS_PER_SEC;
      const double dep = std::chrono::duration<double>(t1 - t0).count();
      const double run = std::chrono::duration<double>(t3 - t2).count();
      const double sps = steps / run;
      const double dip = c.fault_dip_deg * 3.14159265358979323846 / 180.0;
      const double steps_per_cm = 0.01 / std::sin(dip) / (c.fault_speed_m_s * sim.dt());
      // CPU time as well: on a shared machine wall time overstates the cost
      const double sps_cpu = steps / cpu;
      std::printf("%-12s %9zu %10.2f %10.3g %12.1f %14.3g %12.0f %12.1f %12.1f\n", c.name.c_str(),
                  sim.state().size(), dep, sim.dt(), sps, sps * double(sim.state().size()),
                  steps_per_cm, steps_per_cm / sps, steps_per_cm / sps_cpu);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", f.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
