// Running a calibration batch: the on-disk layout of a batch, shards (`--shard I/N`),
// "what is missing" detection and a local pool that runs cases through a callback (the
// library does not know how a case is run; the CLI passes one that starts
// `smear sdem run` as a child process, a test passes a fake).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smear::calibrate {

/// Where the files of a batch live (BATCH/ as written by `smear calibrate plan`):
///   manifest.json, submit.sbatch, cases/<id>.json, runs/<id>/result.json,
///   logs/<id>.log (the run's stdout+stderr), failed/<id>.json (the last failure).
struct BatchLayout {
  std::filesystem::path root;

  std::filesystem::path manifest() const { return root / "manifest.json"; }
  std::filesystem::path sbatch() const { return root / "submit.sbatch"; }
  std::filesystem::path case_file(const std::string& id) const {
    return root / "cases" / (id + ".json");
  }
  std::filesystem::path run_dir(const std::string& id) const { return root / "runs" / id; }
  std::filesystem::path result_file(const std::string& id) const {
    return run_dir(id) / "result.json";
  }
  std::filesystem::path log_file(const std::string& id) const {
    return root / "logs" / (id + ".log");
  }
  std::filesystem::path failure_file(const std::string& id) const {
    return root / "failed" / (id + ".json");
  }
};

/// Shard I of N (1-based): case i (0-based, manifest order) belongs to shard (i mod N) + 1,
/// so every case is in exactly one shard and shards differ in size by at most one.
struct Shard {
  std::size_t index = 1;  ///< I, in [1, N]
  std::size_t count = 1;  ///< N, >= 1
};
/// Parses "I/N". Returns nullopt and sets `*error` for anything else (e.g. "0/4", "5/4",
/// "2", "a/b").
std::optional<Shard> parse_shard(std::string_view text, std::string* error = nullptr);
bool in_shard(std::size_t case_index, const Shard& shard);
/// The case indices of a shard among n cases, ascending.
std::vector<std::size_t> shard_members(std::size_t n_cases, const Shard& shard);

/// The candidates (indices into ids) whose result file does not exist yet, in order. A case
/// whose run crashed or failed has no result and so is missing again.
std::vector<std::size_t> missing_cases(const BatchLayout& layout, const std::vector<std::string>& ids,
                                       const std::vector<std::size_t>& candidates);

/// What running one case gave.
struct CaseOutcome {
  bool ok = false;
  std::string error;  ///< why it failed (empty on success)
  double wall_s = 0.0;
};

/// Progress after each finished case.
struct PoolProgress {
  std::size_t finished = 0, succeeded = 0, failed = 0, total = 0;
  std::size_t last_index = 0;  ///< the case that just finished
  CaseOutcome last;
  double elapsed_s = 0.0;
  double remaining_s = 0.0;  ///< estimate from the mean case time and the number of workers
};

struct PoolOptions {
  int jobs = 1;  ///< cases run at the same time, >= 1
};

struct PoolReport {
  std::size_t succeeded = 0, failed = 0;
  std::size_t not_started = 0;  ///< cases of `todo` not started because `stop` said so
  std::vector<std::pair<std::size_t, CaseOutcome>> outcomes;  ///< in order of completion
  double wall_s = 0.0;
};

using RunCaseFn = std::function<CaseOutcome(std::size_t case_index)>;
using ProgressFn = std::function<void(const PoolProgress&)>;
/// Asked before each case is started; once it returns true no further case is started (the
/// running ones are waited for): how a stop signal ends a pool (process.hpp).
using StopFn = std::function<bool()>;

/// Runs `run_case` for every index in `todo` on `jobs` worker threads (each typically waits
/// on a child process). A failing case (ok = false, or an exception from run_case, caught
/// into its outcome) is recorded and the others go on. `progress` is called after each
/// case, from one thread at a time. With `stop`, the cases not yet started when it turns
/// true are skipped and counted in not_started.
PoolReport run_pool(const std::vector<std::size_t>& todo, const PoolOptions& options,
                    const RunCaseFn& run_case, const ProgressFn& progress = {},
                    const StopFn& stop = {});

}  // namespace smear::calibrate
