// In-process throughput of analytic::predict (one thread): full predictions per second for
// the 20-layer, 200-station case in bench/data/. Prints the median of 7 batches of ~0.3 s.
//   build/bench/predict_bench [STRAT.json FAULT.json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "smear/analytic/prediction.hpp"
#include "support/json_input.hpp"
#include "support/model_input.hpp"

int main(int argc, char** argv) {
  using namespace smear;
  const std::string strat_path = argc > 1 ? argv[1] : "bench/data/bench20_stratigraphy.json";
  const std::string fault_path = argc > 2 ? argv[2] : "bench/data/bench20_fault.json";
  analytic::Stratigraphy strat;
  analytic::Fault fault;
  try {
    strat = cli::load_stratigraphy(cli::JsonNode::load_file(strat_path));
    fault = cli::load_fault(cli::JsonNode::load_file(fault_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "predict_bench: %s\n", e.what());
    return 2;
  }
  const analytic::Calibration calibration;
  using clock = std::chrono::steady_clock;
  double checksum = 0.0;
  // Warm-up and batch sizing: ~0.3 s per batch.
  long per_batch = 1000;
  for (;;) {
    const auto t0 = clock::now();
    for (long i = 0; i < per_batch; ++i) {
      checksum += analytic::predict(strat, fault, calibration).stations[100].csp;
    }
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    if (s > 0.1) {
      per_batch = static_cast<long>(per_batch * 0.3 / s) + 1;
      break;
    }
    per_batch *= 4;
  }
  // Wall-clock rate, and the rate per second of this thread's CPU time (what one core
  // delivers when other processes share the machine).
  auto thread_cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  std::vector<double> rates, cpu_rates;
  for (int batch = 0; batch < 7; ++batch) {
    const auto t0 = clock::now();
    const double c0 = thread_cpu_s();
    for (long i = 0; i < per_batch; ++i) {
      checksum += analytic::predict(strat, fault, calibration).stations[100].csp;
    }
    cpu_rates.push_back(per_batch / (thread_cpu_s() - c0));
    rates.push_back(per_batch / std::chrono::duration<double>(clock::now() - t0).count());
  }
  std::sort(rates.begin(), rates.end());
  std::sort(cpu_rates.begin(), cpu_rates.end());
  const auto p = analytic::predict(strat, fault, calibration);
  std::printf("predict_bench: %zu footwall layers, %zu beds, %zu stations, 1 thread\n",
              strat.footwall.size(), p.beds.size(), p.stations.size());
  std::printf(
      "predictions/s: median %.0f (min %.0f, max %.0f) over 7 batches of %ld; %.2f us each\n",
      rates[3], rates.front(), rates.back(), per_batch, 1e6 / rates[3]);
  std::printf("predictions per CPU-second: median %.0f (min %.0f, max %.0f); %.2f us CPU each\n",
              cpu_rates[3], cpu_rates.front(), cpu_rates.back(), 1e6 / cpu_rates[3]);
  std::printf("(checksum %.6g)\n", checksum);
  return 0;
}
