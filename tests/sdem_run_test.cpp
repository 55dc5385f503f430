// `smear sdem run` through the binary: the tiny preset end to end, kill -9 at a random
// point and --resume (the result must equal an uninterrupted run's, number for number),
// and bad case files (exit 2, JSON path and range named, nothing written).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kExe = SMEAR_EXE;
const std::string kTiny = std::string(SMEAR_SOURCE_DIR) + "/data/cases/tiny.json";

fs::path scratch(const std::string& name) {
  fs::path p = fs::path(SMEAR_BINARY_DIR) / "test-scratch" / "sdem_run" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = kExe + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

nlohmann::json result_numbers(const fs::path& dir) {
  auto j = nlohmann::json::parse(slurp(dir / "result.json"));
  j.erase("wall_time_s");  // the only things allowed to differ
  j.erase("resumes");
  return j;
}

/// Starts `smear args` as a child process (stdout/stderr to /dev/null); returns its pid.
pid_t spawn(const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kExe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execv(kExe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

TEST(SdemRun, TinyRunWritesResultSnapshotsAndResumesAfterKill) {
  // 1. uninterrupted run, with pictures
  const fs::path a = scratch("tiny-a");
  ASSERT_EQ(run("sdem run " + kTiny + " --out " + a.string() + " --threads 1", a.string() + ".log"), 0)
      << slurp(a.string() + ".log");
  const auto ra = nlohmann::json::parse(slurp(a / "result.json"));
  for (const char* key : {"throw_m", "fault_trace_length_m", "smear_thickness_mean_m",
                          "smear_thickness_min_m", "continuous", "profile", "clay_thickness_m",
                          "phi_clay_deg", "phi_sand_deg", "particles", "dt_s", "steps",
                          "wall_time_s", "input"})
    EXPECT_TRUE(ra.contains(key)) << key;
  EXPECT_NEAR(ra["throw_m"].get<double>(), 0.05, 1e-3);
  EXPECT_EQ(ra["input"]["name"], "tiny");
  EXPECT_GT(ra["particles"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(a / "snapshot-0-throw-00.0cm.vtp"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm.vtp"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-material.png"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-speed.png"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-stress.png"));
  EXPECT_NE(slurp(a.string() + ".log").find("time left"), std::string::npos);

  // 2. a second run killed with SIGKILL at a random point after its first checkpoint
  const fs::path b = scratch("tiny-b");
  pid_t pid = spawn({"sdem", "run", kTiny, "--out", b.string(), "--threads", "1", "--no-pictures"});
  ASSERT_GT(pid, 0);
  const auto driver = b / "checkpoint" / "driver.txt";
  for (int i = 0; i < 600 && !fs::exists(driver); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::mt19937 rng(std::random_device{}());
  const int delay_ms = std::uniform_int_distribution<int>(0, 2500)(rng);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const bool killed = WIFSIGNALED(status);
  // 3. resume
  ASSERT_EQ(run("sdem run " + kTiny + " --out " + b.string() + " --threads 1 --resume --no-pictures",
                b.string() + ".log"),
            0)
      << slurp(b.string() + ".log");
  const auto rb = nlohmann::json::parse(slurp(b / "result.json"));
  if (killed) {
    EXPECT_GE(rb["resumes"].get<int>(), 1) << "killed after " << delay_ms << " ms";
  }
  EXPECT_EQ(result_numbers(a), result_numbers(b)) << "killed after " << delay_ms << " ms";
}

TEST(SdemRun, BadCaseFileExitsTwoNamingPathAndRange) {
  auto tiny = nlohmann::json::parse(slurp(kTiny));
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  auto check = [&](nlohmann::json doc, const std::string& expect) {
    const fs::path file = dir / "case.json";
    std::ofstream(file) << doc.dump();
    const fs::path out = dir / "out";
    EXPECT_EQ(run("sdem run " + file.string() + " --out " + out.string(), dir / "log"), 2);
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find(expect), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out / "result.json"));
  };
  auto d1 = tiny;
  d1["layers"][1]["friction_angle_deg"] = 95;
  check(d1, "case.json: layers[1].friction_angle_deg: 95 is outside [0, 89]");
  auto d2 = tiny;
  d2["fault"]["thorw_m"] = 0.1;
  check(d2, "fault.thorw_m: unknown key");
  auto d3 = tiny;
  d3["particles"].erase("target_count");
  check(d3, "particles.target_count: required key is missing");
  auto d4 = tiny;
  d4["snapshot_throws_m"] = {0, 0.2};
  check(d4, "snapshot_throws_m[1]: 0.2 is outside [0, 0.05]");
  EXPECT_EQ(run("sdem run /nonexistent/case.json --out " + (dir / "o").string(), dir / "log"), 2);
}

}  // namespace
