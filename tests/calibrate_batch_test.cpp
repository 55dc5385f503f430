// Tests of batch planning, shards, missing-case detection and the local pool runner
// (smear::calibrate), with a fake runner callback in place of `smear sdem run`.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "smear/calibrate/batch.hpp"
#include "smear/calibrate/process.hpp"
#include "smear/calibrate/sweep.hpp"

namespace cal = smear::calibrate;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path p = fs::path(SMEAR_BINARY_DIR) / "test-output" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

TEST(CalibrateShard, ParsesAndRejects) {
  auto s = cal::parse_shard("2/5");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2u);
  EXPECT_EQ(s->count, 5u);
  for (const char* bad : {"0/4", "5/4", "2", "a/b", "1/0", "/3", "1/", "-1/3", "1/3x", ""}) {
    std::string err;
    EXPECT_FALSE(cal::parse_shard(bad, &err)) << bad;
    EXPECT_NE(err.find("shard"), std::string::npos) << bad;
  }
}

TEST(CalibrateShard, EveryCaseInExactlyOneShard) {
  for (std::size_t n : {0u, 1u, 7u, 30u, 101u}) {
    for (std::size_t count : {1u, 2u, 3u, 8u, 200u}) {
      std::vector<int> seen(n, 0);
      std::size_t smallest = n + 1, largest = 0;
      for (std::size_t i = 1; i <= count; ++i) {
        const auto members = cal::shard_members(n, {i, count});
        smallest = std::min(smallest, members.size());
        largest = std::max(largest, members.size());
        for (std::size_t m : members) {
          ASSERT_LT(m, n);
          EXPECT_TRUE(cal::in_shard(m, {i, count}));
          ++seen[m];
        }
      }
      for (std::size_t m = 0; m < n; ++m) EXPECT_EQ(seen[m], 1) << n << " " << count << " " << m;
      EXPECT_LE(largest - smallest, 1u);
    }
  }
}

TEST(CalibrateSweep, DefaultFollowsPaperFig4Design) {
  cal::BaseCase base;  // φc 5, φs 35, Tc 0.1, upper sand 0.1, throw 0.42
  const auto plan = cal::plan_sweep(base, {});
  ASSERT_TRUE(plan.ok()) << plan.error;
  // 6 φc values at the base Tc + 5 Tc values at the base φc, base case shared: 10 runs.
  ASSERT_EQ(plan.cases.size(), 10u);
  EXPECT_EQ(plan.cases[0].phi_clay_deg, 5.0);
  EXPECT_EQ(plan.cases[0].series, (std::vector<std::string>{"phi_clay", "clay_thickness"}));
  std::set<std::string> ids;
  int at_base_tc = 0, at_base_phi = 0;
  for (const auto& c : plan.cases) {
    ids.insert(c.id);
    EXPECT_NEAR(c.upper_sand_thickness_m + c.clay_thickness_m, 0.2, 1e-12) << c.id;
    at_base_tc += c.clay_thickness_m == 0.1;
    at_base_phi += c.phi_clay_deg == 5.0;
    EXPECT_EQ(c.phi_sand_deg, 35.0);
    EXPECT_EQ(c.throw_m, 0.42);
  }
  EXPECT_EQ(ids.size(), 10u);
  EXPECT_EQ(at_base_tc, 6);
  EXPECT_EQ(at_base_phi, 5);
  EXPECT_DOUBLE_EQ(plan.cases.back().clay_thickness_m, 0.15);
  EXPECT_NEAR(plan.cases.back().upper_sand_thickness_m, 0.05, 1e-12);
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_NE(plan.notes[0].find("upper sand"), std::string::npos);
  EXPECT_EQ(plan.cases[3].id, "c003-phic20-tc100mm");
}

TEST(CalibrateSweep, GridReplicatesAndOptionalAxes) {
  cal::BaseCase base;
  cal::SweepSpec spec;
  spec.design = cal::SweepDesign::grid;
  spec.phi_clay_deg = {5, 15};
  spec.clay_thickness_m = {0.08, 0.1, 0.12};
  spec.phi_sand_deg = {30, 35};
  spec.replicates = 2;
  const auto plan = cal::plan_sweep(base, spec);
  ASSERT_TRUE(plan.ok()) << plan.error;
  EXPECT_EQ(plan.cases.size(), 2u * 3u * 2u * 2u);
  EXPECT_EQ(plan.cases[0].seed, 1u);
  EXPECT_EQ(plan.cases[1].seed, 2u);
  EXPECT_NE(plan.cases[1].id.find("-r1"), std::string::npos);
  EXPECT_NE(plan.cases[0].id.find("-phis"), std::string::npos);

  cal::SweepSpec one;
  one.phi_clay_deg = {5};
  one.clay_thickness_m = {0.1};
  one.throw_m = {0.2, 0.42};
  const auto p2 = cal::plan_sweep(base, one);
  ASSERT_TRUE(p2.ok());
  EXPECT_EQ(p2.cases.size(), 2u);
  EXPECT_TRUE(p2.notes.empty());
}

TEST(CalibrateSweep, AGridOverTheCaseLimitIsRefusedAtOnceAndRepeatedValuesCountOnce) {
  // 110 x 110 x 112 = 1.355 million grid points: refused before any is built (they were
  // merged pair by pair for minutes first; helper qa). Repeated values make no new case.
  cal::BaseCase base;
  cal::SweepSpec spec;
  spec.design = cal::SweepDesign::grid;
  for (int i = 0; i < 110; ++i) spec.phi_clay_deg.push_back(0.1 * i);
  for (int i = 0; i < 110; ++i) spec.clay_thickness_m.push_back(0.05 + 0.0001 * i);
  for (int i = 0; i < 112; ++i) spec.phi_sand_deg.push_back(30 + 0.01 * i);
  const auto big = cal::plan_sweep(base, spec);
  EXPECT_FALSE(big.ok());
  EXPECT_NE(big.error.find("number of cases"), std::string::npos) << big.error;
  cal::SweepSpec dup;
  dup.design = cal::SweepDesign::grid;
  dup.phi_clay_deg = {5, 15, 5, 15.0000000000001};
  dup.clay_thickness_m = {0.1, 0.1};
  const auto plan = cal::plan_sweep(base, dup);
  ASSERT_TRUE(plan.ok()) << plan.error;
  EXPECT_EQ(plan.cases.size(), 2u);
}

TEST(CalibrateSweep, SaysHowManyCasesHaveAThrowNoLargerThanTheClay) {
  // Base Tc 0.1 m; throws 0.05 (< Tc), 0.1 (= Tc: the HW clay top meets the FW clay base)
  // and 0.42: two of the three cases keep the clay in contact across the fault.
  cal::BaseCase base;
  cal::SweepSpec spec;
  spec.phi_clay_deg = {5};
  spec.clay_thickness_m = {0.1};
  spec.throw_m = {0.05, 0.1, 0.42};
  const auto plan = cal::plan_sweep(base, spec);
  ASSERT_TRUE(plan.ok()) << plan.error;
  ASSERT_EQ(plan.cases.size(), 3u);
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_NE(plan.notes[0].find("2 of 3 cases have throw_m <= clay_thickness_m"), std::string::npos)
      << plan.notes[0];
}

TEST(CalibrateSweep, RejectsBadValuesWithTheirName) {
  cal::BaseCase base;
  cal::SweepSpec spec;
  spec.clay_thickness_m = {0.1, 0.25};  // upper sand would be -0.05
  auto plan = cal::plan_sweep(base, spec);
  EXPECT_FALSE(plan.ok());
  EXPECT_NE(plan.error.find("clay_thickness_m[1]: 0.25 leaves an upper sand"), std::string::npos) << plan.error;
  EXPECT_TRUE(plan.cases.empty());
  spec = {};
  spec.phi_clay_deg = {5, 95};
  plan = cal::plan_sweep(base, spec);
  EXPECT_NE(plan.error.find("phi_clay_deg[1]: 95"), std::string::npos) << plan.error;
  spec = {};
  spec.replicates = 0;
  EXPECT_FALSE(cal::plan_sweep(base, spec).ok());
  spec = {};
  spec.throw_m = {-1};
  EXPECT_FALSE(cal::plan_sweep(base, spec).ok());
  cal::SweepDesign d;
  EXPECT_TRUE(cal::sweep_design_from_string("grid", &d));
  EXPECT_EQ(d, cal::SweepDesign::grid);
  EXPECT_FALSE(cal::sweep_design_from_string("Grid", &d));
}

TEST(CalibratePool, RunsEveryCaseAndRecordsFailures) {
  std::mutex m;
  std::multiset<std::size_t> ran;
  const std::vector<std::size_t> todo{0, 1, 2, 3, 4, 5, 6};
  int progress_calls = 0;
  const auto report = cal::run_pool(
      todo, {3},
      [&](std::size_t i) {
        {
          std::lock_guard<std::mutex> lock(m);
          ran.insert(i);
        }
        if (i == 2) throw std::runtime_error("boom");
        if (i == 5) return cal::CaseOutcome{false, "exit code 1", 0.0};
        return cal::CaseOutcome{true, "", 0.0};
      },
      [&](const cal::PoolProgress& p) {
        ++progress_calls;
        EXPECT_EQ(p.total, 7u);
        EXPECT_LE(p.finished, 7u);
      });
  EXPECT_EQ(ran, (std::multiset<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(report.succeeded, 5u);
  EXPECT_EQ(report.failed, 2u);
  EXPECT_EQ(progress_calls, 7);
  for (const auto& [i, o] : report.outcomes) {
    if (i == 2) {
      EXPECT_NE(o.error.find("boom"), std::string::npos);
    }
    if (i == 5) {
      EXPECT_EQ(o.error, "exit code 1");
    }
    EXPECT_EQ(o.ok, i != 2 && i != 5);
  }
}

TEST(CalibratePool, RerunAfterCrashDoesOnlyTheMissingCases) {
  const fs::path root = fresh_dir("calibrate_pool_crash");
  const cal::BatchLayout layout{root};
  std::vector<std::string> ids;
  for (int i = 0; i < 9; ++i) ids.push_back("case" + std::to_string(i));
  std::vector<std::size_t> all(ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;

  // First pass: the fake runner writes a result for each case; case 4 fails, and the whole
  // run "crashes" after 6 cases (cases 6..8 never start; case 5 dies half-way, leaving a
  // run directory without result.json).
  std::atomic<int> started{0};
  auto fake_first = [&](std::size_t i) {
    if (started.fetch_add(1) >= 6) return cal::CaseOutcome{false, "not started (crash)", 0.0};
    fs::create_directories(layout.run_dir(ids[i]));
    if (i == 4) return cal::CaseOutcome{false, "exit code 1", 0.0};
    if (i == 5) {
      write_file(layout.run_dir(ids[i]) / "checkpoint.bin", "partial");
      return cal::CaseOutcome{false, "killed by signal 9", 0.0};
    }
    write_file(layout.result_file(ids[i]), "{}");
    return cal::CaseOutcome{true, "", 0.0};
  };
  auto todo = cal::missing_cases(layout, ids, all);
  EXPECT_EQ(todo, all);
  cal::run_pool(todo, {1}, fake_first);

  todo = cal::missing_cases(layout, ids, all);
  EXPECT_EQ(todo, (std::vector<std::size_t>{4, 5, 6, 7, 8}));

  std::vector<std::size_t> second_ran;
  const auto report = cal::run_pool(todo, {1}, [&](std::size_t i) {
    second_ran.push_back(i);
    write_file(layout.result_file(ids[i]), "{}");
    return cal::CaseOutcome{true, "", 0.0};
  });
  EXPECT_EQ(second_ran, (std::vector<std::size_t>{4, 5, 6, 7, 8}));
  EXPECT_EQ(report.succeeded, 5u);
  EXPECT_TRUE(cal::missing_cases(layout, ids, all).empty());

  // A third pass has nothing to do.
  int third = 0;
  cal::run_pool(cal::missing_cases(layout, ids, all), {2}, [&](std::size_t) {
    ++third;
    return cal::CaseOutcome{true, "", 0.0};
  });
  EXPECT_EQ(third, 0);
}

TEST(CalibratePool, ShardsOfMissingCasesPartitionTheWork) {
  const fs::path root = fresh_dir("calibrate_pool_shards");
  const cal::BatchLayout layout{root};
  std::vector<std::string> ids;
  for (int i = 0; i < 11; ++i) ids.push_back("s" + std::to_string(i));
  write_file(layout.result_file(ids[3]), "{}");
  std::multiset<std::size_t> ran;
  for (std::size_t s = 1; s <= 3; ++s) {
    const auto members = cal::shard_members(ids.size(), {s, 3});
    cal::run_pool(cal::missing_cases(layout, ids, members), {2}, [&](std::size_t i) {
      static std::mutex m;
      std::lock_guard<std::mutex> lock(m);
      ran.insert(i);
      return cal::CaseOutcome{true, "", 0.0};
    });
  }
  std::multiset<std::size_t> expected;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (i != 3) expected.insert(i);
  EXPECT_EQ(ran, expected);
}

TEST(CalibrateProcess, RunsAChildAndReportsItsExit) {
  const fs::path root = fresh_dir("calibrate_process");
  cal::ProcessOptions o;
  o.log_file = root / "log.txt";
  o.environment = {{"SMEAR_TEST_VALUE", "hello"}};
  auto r = cal::run_process({"/bin/sh", "-c", "echo out $SMEAR_TEST_VALUE; echo err >&2; exit 3"}, o);
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(cal::describe(r), "exit code 3");
  const std::string log = cal::file_tail(o.log_file);
  EXPECT_NE(log.find("out hello"), std::string::npos) << log;
  EXPECT_NE(log.find("err"), std::string::npos);
  EXPECT_EQ(cal::file_tail(o.log_file, 4), "err\n");
  // a second run appends after its own header line: the first attempt's output stays
  r = cal::run_process({"/bin/sh", "-c", "echo again"}, o);
  EXPECT_EQ(r.exit_code, 0);
  const std::string both = cal::file_tail(o.log_file);
  EXPECT_EQ(both.find("=== "), 0u) << both;
  EXPECT_NE(both.find("out hello"), std::string::npos) << both;
  EXPECT_NE(both.find(": /bin/sh -c echo again\nagain\n"), std::string::npos) << both;
  // from the attempt's log_offset on, only its own output (the failure record's tail)
  EXPECT_EQ(cal::file_tail(o.log_file, 2000, r.log_offset), "again\n");
  EXPECT_EQ(cal::file_tail(o.log_file, 3, r.log_offset), "in\n");

  r = cal::run_process({"/nonexistent/program"}, o);
  EXPECT_FALSE(r.started);
  EXPECT_NE(cal::describe(r).find("could not start"), std::string::npos);

  o.timeout_s = 0.2;
  r = cal::run_process({"/bin/sleep", "10"}, o);
  EXPECT_TRUE(r.timed_out);
  EXPECT_LT(r.wall_s, 5.0);
  EXPECT_FALSE(cal::self_executable().empty());
}

TEST(CalibratePool, AStopRequestStartsNoFurtherCase) {
  std::atomic<bool> stop{false};
  std::vector<std::size_t> ran;
  const std::vector<std::size_t> todo{0, 1, 2, 3, 4};
  const auto report = cal::run_pool(
      todo, {1},
      [&](std::size_t i) {
        ran.push_back(i);
        if (i == 1) stop = true;  // e.g. SIGINT while case 1 runs
        return cal::CaseOutcome{true, "", 0.0};
      },
      {}, [&] { return stop.load(); });
  EXPECT_EQ(ran, (std::vector<std::size_t>{0, 1}));  // the running case finishes
  EXPECT_EQ(report.succeeded, 2u);
  EXPECT_EQ(report.not_started, 3u);
  EXPECT_EQ(cal::run_pool(todo, {2}, [](std::size_t) { return cal::CaseOutcome{true, "", 0.0}; })
                .not_started,
            0u);
}

TEST(CalibrateProcess, OwnProcessGroupReachesTheWholeTreeOnTimeout) {
  // A wrapper whose child would outlive it by 30 s: with its own process group the timeout's
  // SIGTERM reaches both, so nothing is left running.
  const fs::path root = fresh_dir("calibrate_process_group");
  cal::ProcessOptions o;
  o.own_process_group = true;
  o.timeout_s = 0.3;
  const std::string pid_file = (root / "grandchild.pid").string();
  const auto r = cal::run_process(
      {"/bin/sh", "-c", "sh -c 'echo $$ > \"" + pid_file + "\"; exec sleep 30' & wait"}, o);
  EXPECT_TRUE(r.timed_out);
  EXPECT_NE(cal::describe(r).find("timed out"), std::string::npos);
  long pid = 0;
  std::ifstream(pid_file) >> pid;
  ASSERT_GT(pid, 0);
  // Gone, or a zombie waiting for its new parent to reap it (no time limit is asserted:
  // without the process group it would sleep on for 30 s and this loop would fail).
  auto running = [&] {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const auto close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
  };
  for (int i = 0; i < 200 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(running()) << "pid " << pid << " outlived the timeout";
  EXPECT_EQ(cal::signal_name(SIGINT), "SIGINT");
  EXPECT_EQ(cal::signal_name(SIGTERM), "SIGTERM");
  EXPECT_EQ(cal::stop_signal(), 0);  // no handlers in this process
}
