#include "smear/calibrate/batch.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace smear::calibrate {

std::optional<Shard> parse_shard(std::string_view text, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<Shard> {
    if (error) *error = "shard \"" + std::string(text) + "\": " + why;
    return std::nullopt;
  };
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) return fail("expected I/N, e.g. 1/4");
  auto parse = [](std::string_view s, std::size_t* out) {
    if (s.empty()) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  Shard sh;
  if (!parse(text.substr(0, slash), &sh.index) || !parse(text.substr(slash + 1), &sh.count))
    return fail("I and N must be whole numbers, e.g. 1/4");
  if (sh.count < 1) return fail("N must be >= 1");
  if (sh.index < 1 || sh.index > sh.count) return fail("I must be in [1, N]");
  return sh;
}

bool in_shard(std::size_t case_index, const Shard& shard) {
  return case_index % shard.count == shard.index - 1;
}

std::vector<std::size_t> shard_members(std::size_t n_cases, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard.index - 1; i < n_cases; i += shard.count) out.push_back(i);
  return out;
}

std::vector<std::size_t> missing_cases(const BatchLayout& layout, const std::vector<std::string>& ids,
                                       const std::vector<std::size_t>& candidates) {
  std::vector<std::size_t> out;
  for (std::size_t i : candidates) {
    std::error_code ec;
    if (i < ids.size() && !std::filesystem::is_regular_file(layout.result_file(ids[i]), ec))
      out.push_back(i);
  }
  return out;
}

PoolReport run_pool(const std::vector<std::size_t>& todo, const PoolOptions& options,
                    const RunCaseFn& run_case, const ProgressFn& progress, const StopFn& stop) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PoolReport report;
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  double busy_s = 0.0;
  const std::size_t workers =
      std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(1, options.jobs)),
                                                     todo.size()));
  auto worker = [&] {
    for (;;) {
      if (stop && stop()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const std::size_t index = todo[k];
      const auto tc = Clock::now();
      CaseOutcome outcome;
      try {
        outcome = run_case(index);
      } catch (const std::exception& e) {
        outcome.ok = false;
        outcome.error = std::string("exception: ") + e.what();
      } catch (...) {
        outcome.ok = false;
        outcome.error = "unknown exception";
      }
      if (outcome.wall_s <= 0.0)
        outcome.wall_s = std::chrono::duration<double>(Clock::now() - tc).count();
      if (!outcome.ok && outcome.error.empty()) outcome.error = "failed (no reason given)";
      std::lock_guard<std::mutex> lock(mutex);
      (outcome.ok ? report.succeeded : report.failed) += 1;
      busy_s += outcome.wall_s;
      report.outcomes.emplace_back(index, outcome);
      if (progress) {
        PoolProgress p;
        p.finished = report.outcomes.size();
        p.succeeded = report.succeeded;
        p.failed = report.failed;
        p.total = todo.size();
        p.last_index = index;
        p.last = outcome;
        p.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
        const double mean = busy_s / static_cast<double>(p.finished);
        p.remaining_s = mean * static_cast<double>(p.total - p.finished) / static_cast<double>(workers);
        progress(p);
      }
    }
  };
  if (workers == 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
  }
  report.not_started = todo.size() - report.outcomes.size();
  report.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return report;
}

}  // namespace smear::calibrate
