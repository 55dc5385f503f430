// `smear sdem run` through the binary: the tiny preset end to end, kill -9 at a random
// point and --resume (the result must equal an uninterrupted run's, number for number),
// and bad case files (exit 2, JSON path and range named, nothing written); corrupt or
// mismatched checkpoints on --resume (exit 2 naming the file), leftovers of killed and
// earlier runs, --out problems found before the run, and progress reports in every phase.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "smear/sdem/sandbox.hpp"
#include "support/fnv1a.hpp"
#include "support/sdem_case.hpp"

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

/// Writes `case_doc` to DIR/case.json and runs it on one thread, quietly and without
/// pictures, into DIR/out with stderr in DIR/log; returns the exit code.
int run_case_quietly(const nlohmann::json& case_doc, const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "case.json") << case_doc.dump();
  return run("sdem run " + (dir / "case.json").string() + " --out " + (dir / "out").string() +
                 " --threads 1 --quiet --no-pictures",
             dir / "log");
}

nlohmann::json result_numbers(const fs::path& dir) {
  auto j = nlohmann::json::parse(slurp(dir / "result.json"));
  j.erase("wall_time_s");  // the only things allowed to differ
  j.erase("resumes");
  return j;
}

/// Starts `smear args` as a child process (stdout to /dev/null, stderr to `stderr_path`),
/// with SIGINT at its default as from a terminal (a test run as a script's `ctest &` would
/// pass it on ignored); returns its pid.
pid_t spawn(const std::vector<std::string>& args, const std::string& stderr_path = "/dev/null") {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kExe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::signal(SIGINT, SIG_DFL);
    std::freopen("/dev/null", "w", stdout);
    std::freopen(stderr_path.c_str(), "w", stderr);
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
  // the measurement's options, defaults included, and a face flag per trace point
  EXPECT_EQ(ra["measurement"]["trace_basement_face"], true);
  EXPECT_EQ(ra["measurement"]["stations"], 20);
  ASSERT_EQ(ra["fault_trace_on_face"].size(), ra["fault_trace"].size());
  for (std::size_t k = 0; k < ra["fault_trace"].size(); ++k)
    if (ra["fault_trace_on_face"][k].get<bool>()) {
      EXPECT_LT(ra["fault_trace"][k][1].get<double>(), 0.0) << k;  // the face lies below y = 0
    }
  EXPECT_TRUE(fs::exists(a / "snapshot-0-throw-00.0cm.vtp"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm.vtp"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-material.png"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-speed.png"));
  EXPECT_TRUE(fs::exists(a / "snapshot-2-throw-05.0cm-stress.png"));
  EXPECT_NE(slurp(a.string() + ".log").find("time left"), std::string::npos);
  // the fault's dip through each of the case's three layers, with Eq. 3's 45° + φ/2 beside it
  const auto& dips = ra["final"]["fault_dip_by_layer"];
  ASSERT_EQ(dips.size(), 3u);
  for (const auto& d : dips) {
    EXPECT_NEAR(d["eq3_dip_deg"].get<double>(), 45.0 + 0.5 * d["friction_angle_deg"].get<double>(), 1e-12);
    for (const std::string prefix : {"", "active_"}) {
      if (d[prefix + "rows"].get<int>() >= 3) {
        EXPECT_GT(d[prefix + "dip_deg"].get<double>(), 0.0);
        EXPECT_LT(d[prefix + "dip_deg"].get<double>(), 180.0);
      } else {
        EXPECT_TRUE(d[prefix + "dip_deg"].is_null());
      }
    }
  }
  EXPECT_EQ(dips[1]["lithology"], "clay");
  for (const auto& snap : ra["snapshots"]) EXPECT_EQ(snap["fault_dip_by_layer"].size(), 3u);  // rows 0 before a fault
  EXPECT_EQ(ra["snapshots"][0]["fault_dip_by_layer"][0]["rows"], 0);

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

TEST(SdemRun, AFaultTooFastForQuasiStaticFlowIsWarnedAbout) {
  // fault.speed_m_s 10 on the tiny preset: I ≈ 9, reported without a word (helper qa); the
  // shipped 5 cm/s (I = 0.045) gets no warning.
  for (const double speed : {10.0, 0.05}) {
    auto tiny = nlohmann::json::parse(slurp(kTiny));
    tiny["fault"]["speed_m_s"] = speed;
    const fs::path dir = scratch(speed > 1 ? "fast" : "shipped-speed");
    ASSERT_EQ(run_case_quietly(tiny, dir), 0) << slurp(dir / "log");
    const std::string log = slurp(dir / "log");
    EXPECT_EQ(log.find("far above the quasi-static range") != std::string::npos, speed > 1) << log;
    // and in result.json, for whoever reads the batch later (new-user review)
    const auto notes = nlohmann::json::parse(slurp(dir / "out" / "result.json")).at("notes");
    bool warned = false;
    for (const auto& n : notes)
      warned = warned || n.get<std::string>().rfind("warning: the fault zone's inertial number is", 0) == 0;
    EXPECT_EQ(warned, speed > 1) << notes.dump();
  }
}

TEST(SdemRun, AFaceOffRunAtFortyTwoCentimetresSaysItsTraceIsPartial) {
  // The calibration's base case (the tiny preset at 42 cm of throw, ~25 s) measured the old
  // way, "trace_basement_face": false: the trace ends near y = 0 and reaches 43 % of the height
  // between the cutoffs (docs/sdem-cases.md), which the run now says on stderr as well as in
  // result.json; the measurement block records the option.
  auto c = nlohmann::json::parse(slurp(std::string(SMEAR_SOURCE_DIR) + "/data/calibration/default-base-case.json"));
  c["measurement"] = {{"trace_basement_face", false}};
  const fs::path dir = scratch("face-off");
  fs::create_directories(dir);
  std::ofstream(dir / "case.json") << c.dump();
  ASSERT_EQ(run("sdem run " + (dir / "case.json").string() + " --out " + (dir / "out").string() +
                    " --threads 1 --no-pictures",
                dir / "log"),
            0)
      << slurp(dir / "log");
  const auto r = nlohmann::json::parse(slurp(dir / "out" / "result.json"));
  ASSERT_EQ(r["smear_status"], "ok") << r["smear_message"];
  EXPECT_LT(r["fault_trace_coverage"].get<double>(), 0.9);
  EXPECT_EQ(r["measurement"]["trace_basement_face"], false);
  for (const auto& on : r["fault_trace_on_face"]) EXPECT_FALSE(on.get<bool>());
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("note: the fault trace reaches only "), std::string::npos) << log;
  auto has_partial_note = [](const nlohmann::json& doc) {
    for (const auto& n : doc["notes"])
      if (n.get<std::string>().rfind("the fault trace reaches only ", 0) == 0) return true;
    return false;
  };
  EXPECT_TRUE(has_partial_note(r)) << r["notes"].dump();  // in result.json too
  // every snapshot reports its coverage too (0 where no smear was measured)
  for (const auto& snap : r["snapshots"]) EXPECT_TRUE(snap.contains("fault_trace_coverage"));

  // `smear sdem measure` on the last snapshot: with the run's options it gives result.json's
  // smear exactly (the snapshot keeps positions, radii and displacements to 17 digits) ...
  const fs::path same = dir / "same.json", face = dir / "face.json", png = dir / "face.png";
  ASSERT_EQ(run("sdem measure " + (dir / "out").string() + " --out " + same.string(), dir / "m.log"), 0)
      << slurp(dir / "m.log");
  const auto m = nlohmann::json::parse(slurp(same));
  for (const char* key : {"throw_m", "fault_trace_length_m", "fault_trace_coverage", "smear_thickness_mean_m",
                          "smear_thickness_min_m", "continuous", "smear_status", "profile", "cutoffs",
                          "fault_trace", "fault_trace_on_face", "measurement", "input", "snapshots"})
    EXPECT_EQ(m[key], r[key]) << key;
  ASSERT_EQ(m["final"]["fault_dip_by_layer"].size(), 3u);
  for (std::size_t l = 0; l < 3; ++l)
    EXPECT_EQ(m["final"]["fault_dip_by_layer"][l]["dip_deg"], r["final"]["fault_dip_by_layer"][l]["dip_deg"]) << l;
  EXPECT_EQ(m["remeasured"]["snapshot"], r["snapshots"].size() - 1);
  EXPECT_EQ(m["remeasured"]["run"]["fault_trace_length_m"], r["fault_trace_length_m"]);
  // ... and with the trace down the basement face, the whole height between the cutoffs, a
  // longer Lf, the option recorded; the profile figure beside it
  ASSERT_EQ(run("sdem measure " + (dir / "out").string() + " --out " + face.string() +
                    " --trace-basement-face true --stations 10 --plot " + png.string(),
                dir / "m2.log"),
            0)
      << slurp(dir / "m2.log");
  const auto f = nlohmann::json::parse(slurp(face));
  ASSERT_EQ(f["smear_status"], "ok") << f["smear_message"];
  EXPECT_GT(f["fault_trace_coverage"].get<double>(), 0.95);
  EXPECT_GT(f["fault_trace_length_m"].get<double>(), r["fault_trace_length_m"].get<double>());
  EXPECT_EQ(f["measurement"]["trace_basement_face"], true);
  EXPECT_EQ(f["measurement"]["stations"], 10);
  EXPECT_EQ(f["profile"].size(), 10u);
  EXPECT_EQ(f["remeasured"]["run"]["measurement"]["trace_basement_face"], false);
  // the run's partial-trace note is the run's, not this full re-measurement's (review)
  EXPECT_TRUE(has_partial_note(m)) << m["notes"].dump();
  EXPECT_FALSE(has_partial_note(f)) << f["notes"].dump();
  EXPECT_TRUE(has_partial_note(f["remeasured"]["run"])) << f["remeasured"]["run"].dump();
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(slurp(dir / "m2.log").find("the run measured in it: Lf"), std::string::npos);
}

TEST(SdemRun, MeasureTakesRunsWithRescaledLayersOrAFastFault) {
  // legitimate runs the first checks refused (helper review): layers of 0.1 mm scaled x1021 to
  // the settled height, and a fault so fast that its last step overshoots the target throw by
  // 3 mm (0.0063 m for 0.0032); both measure as the run did
  auto thin = nlohmann::json::parse(slurp(kTiny));
  for (auto& l : thin["layers"]) l["thickness_m"] = 0.0001;
  auto fast = nlohmann::json::parse(slurp(kTiny));
  fast["fault"]["speed_m_s"] = 10;
  fast["fault"]["throw_m"] = 0.0032;
  fast["snapshot_throws_m"] = {0, 0.0032};
  for (const auto& [name, c] : {std::pair<std::string, nlohmann::json>{"thin", thin}, {"fast", fast}}) {
    SCOPED_TRACE(name);
    const fs::path dir = scratch("measure-" + name);
    ASSERT_EQ(run_case_quietly(c, dir), 0) << slurp(dir / "log");
    ASSERT_EQ(run("sdem measure " + (dir / "out").string() + " --out " + (dir / "m.json").string(), dir / "m.log"), 0)
        << slurp(dir / "m.log");
    const auto r = nlohmann::json::parse(slurp(dir / "out" / "result.json"));
    const auto m = nlohmann::json::parse(slurp(dir / "m.json"));
    EXPECT_EQ(m["smear_status"], r["smear_status"]);
    EXPECT_EQ(m["fault_trace"], r["fault_trace"]);
    EXPECT_EQ(m["remeasured"]["final_state"], true);
  }
}

TEST(SdemRun, MeasureRefusesWhatIsNotAFinishedRunsSnapshot) {
  // a finished tiny run, then bad uses of `smear sdem measure`: exit 2, a message naming the
  // file or option, nothing written, the run's files untouched
  const fs::path dir = scratch("measure-bad");
  auto tiny = nlohmann::json::parse(slurp(kTiny));
  ASSERT_EQ(run_case_quietly(tiny, dir), 0) << slurp(dir / "log");
  const fs::path out = dir / "out", m = dir / "m.json";
  const std::string result_before = slurp(out / "result.json");
  auto refused = [&](const std::string& args, const std::string& says) {
    SCOPED_TRACE(args);
    EXPECT_EQ(run("sdem measure " + args, dir / "bad.log"), 2);
    EXPECT_NE(slurp(dir / "bad.log").find(says), std::string::npos) << slurp(dir / "bad.log");
    EXPECT_FALSE(fs::exists(m));
  };
  refused((dir / "nothere").string() + " --out " + m.string(), "not a directory");
  refused(dir.string() + " --out " + m.string(), "holds no finished run");
  refused(out.string() + " --out " + (out / "result.json").string(), "result.json is one of the run's own files");
  refused(out.string() + " --out " + m.string() + " --snapshot 7", "--snapshot 7: the run has snapshots 0 to 2");
  refused(out.string() + " --out " + m.string() + " --far-min 2.5", "far_min < far_max");
  refused(out.string() + " --out " + m.string() + " --trace-basement-face maybe", "--trace-basement-face");
  refused(out.string() + " --out " + (dir / "no" / "m.json").string(), "--out");
  // none of the run's own files may be replaced (helper review: a snapshot and
  // checkpoint/case.json were), nor a figure written in an unknown format after the work
  refused(out.string() + " --out " + (out / "snapshot-2-throw-05.0cm.vtp").string(), "one of the run's own files");
  refused(out.string() + " --out " + (out / "checkpoint" / "case.json").string(), "one of the run's own files");
  refused(out.string() + " --out " + m.string() + " --plot " + (out / "profile.png").string(),
          "--plot " + (out / "profile.png").string() + " is one of the run's own files");
  refused(out.string() + " --out " + m.string() + " --plot " + (dir / "p.txt").string(), "unsupported figure format");
  EXPECT_FALSE(fs::exists(dir / "p.txt"));
  // result.json's numbers must be this run's: a settled height that is not the layers' x
  // layer_scale (1e300 reached the measurement's allocations)
  {
    auto doc = nlohmann::json::parse(result_before);
    doc["settled_height_m"] = 1e300;
    std::ofstream(out / "result.json", std::ios::trunc) << doc.dump();
    refused(out.string() + " --out " + m.string(), "settled_height_m: is 1e+300 m, not the layers'");
    doc = nlohmann::json::parse(result_before);
    doc["snapshots"][2]["throw_m"] = 0.03;  // the file's name says 5.0 cm
    std::ofstream(out / "result.json", std::ios::trunc) << doc.dump();
    refused(out.string() + " --out " + m.string(), "its name does not carry the throw");
    // a snapshot that measures otherwise than the run said, with the run's own options: a note
    doc = nlohmann::json::parse(result_before);
    doc["snapshots"][2]["smear_status"] = "ok";  // the run measured beds_in_contact there
    std::ofstream(out / "result.json", std::ios::trunc) << doc.dump();
    EXPECT_EQ(run("sdem measure " + out.string() + " --out " + m.string(), dir / "note.log"), 0);
    EXPECT_NE(slurp(dir / "note.log").find("note: with the options the run recorded, this differs"), std::string::npos)
        << slurp(dir / "note.log");
    fs::remove(m);
    std::ofstream(out / "result.json", std::ios::trunc) << result_before;
  }
  // no profile here (beds_in_contact): --plot is not written, and an old file of that name goes
  std::ofstream(dir / "old.png") << "an earlier figure";
  EXPECT_EQ(run("sdem measure " + out.string() + " --out " + m.string() + " --plot " + (dir / "old.png").string(),
                dir / "plot.log"),
            0)
      << slurp(dir / "plot.log");
  EXPECT_FALSE(fs::exists(dir / "old.png"));
  EXPECT_EQ(slurp(dir / "plot.log").find("note: with the options"), std::string::npos) << slurp(dir / "plot.log");
  fs::remove(m);
  // a snapshot cut short, one with a radius not positive, one of another run
  const fs::path vtp = out / "snapshot-2-throw-05.0cm.vtp";
  const std::string text = slurp(vtp);
  std::ofstream(vtp, std::ios::trunc) << text.substr(0, text.size() / 2);
  refused(out.string() + " --out " + m.string(), "snapshot-2-throw-05.0cm.vtp: ");
  std::string bad = text;
  const auto at = bad.find("Name=\"radius\"");
  ASSERT_NE(at, std::string::npos);
  const auto first = bad.find('\n', at) + 1;
  bad.insert(first, "-");
  std::ofstream(vtp, std::ios::trunc) << bad;
  refused(out.string() + " --out " + m.string(), "not positive");
  bad = text;
  bad.insert(first, "9");  // a radius of 90 mm and more, beyond the tiny preset's 18 mm
  std::ofstream(vtp, std::ios::trunc) << bad;
  refused(out.string() + " --out " + m.string(), "not of the case's radii");
  // a disc moved far out of the box (it sized the measurement's rows: out of memory)
  bad = text;
  const auto points = bad.find('\n', bad.find("Name=\"Points\"")) + 1;
  bad.replace(points, bad.find(' ', points) - points, "1e9");
  std::ofstream(vtp, std::ios::trunc) << bad;
  refused(out.string() + " --out " + m.string(), "point 0 at (1e+09");
  // a FIFO in place of the snapshot: refused at once, not read forever
  fs::remove(vtp);
  ASSERT_EQ(mkfifo(vtp.c_str(), 0600), 0);
  refused(out.string() + " --out " + m.string(), "not a regular file");
  fs::remove(vtp);
  // (1,500 discs at throw 0, 1,518 at 5 cm: sediment was added)
  std::ofstream(vtp, std::ios::trunc) << slurp(out / "snapshot-0-throw-00.0cm.vtp");
  refused(out.string() + " --out " + m.string(), "not this run's snapshot");
  std::ofstream(vtp, std::ios::trunc) << text;
  EXPECT_EQ(run("sdem measure " + out.string() + " --out " + m.string(), dir / "ok.log"), 0) << slurp(dir / "ok.log");
  EXPECT_EQ(slurp(out / "result.json"), result_before);
}

TEST(SdemRun, LayersRescaledFarFromTheBoxHeightAreNoted) {
  // 600 uniform discs of the tiny preset settle to 0.474 m in a box of 0.3 m: every layer is
  // scaled x1.58, which used to pass without a word (helper qa); the shipped tiny settles
  // to 0.306 m (x1.02) and says nothing.
  auto tiny = nlohmann::json::parse(slurp(kTiny));
  tiny["particles"]["size_distribution"] = "uniform";
  tiny["particles"]["target_count"] = 600;
  const fs::path dir = scratch("scaled");
  ASSERT_EQ(run_case_quietly(tiny, dir), 0) << slurp(dir / "log");
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("and the layers sum to 0.3 m, so every layer was scaled x1.58"), std::string::npos) << log;
  const auto r = nlohmann::json::parse(slurp(dir / "out" / "result.json"));
  EXPECT_NEAR(r["layer_scale"].get<double>(), 1.58, 0.01);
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
  // in range one by one, nonsense together (fuzz review: these ran, exit 0, garbage or forever)
  auto d5 = tiny;
  d5["engine"]["normal_stiffness_pa"] = 1;  // tiny's column needs 20·3000·9.81·0.3 = 176,580 Pa
  check(d5, "engine.normal_stiffness_pa: 1 Pa is too soft for the column");
  check(d5, "it must be at least 20·density·g·height = 176580 Pa");
  auto d6 = tiny;
  d6["particles"]["density_kg_m3"] = 1e-300;
  check(d6, "particles.density_kg_m3: with these discs the time step is");
  check(d6, "steps, more than 1e10");
  auto d7 = tiny;
  d7["measurement"] = {{"far_min", 2}};
  check(d7, "measurement.far_min: 2 is not below the default far_max 2: allowed [0, 2)");
  auto d8 = tiny;
  d8["engine"]["time_step_s"] = -1;  // said "outside [0, inf]"
  check(d8, "engine.time_step_s: -1 s is negative: give 0 to derive the step");
  EXPECT_EQ(run("sdem run /nonexistent/case.json --out " + (dir / "o").string(), dir / "log"), 2);
}

/// The tiny case with checkpoints every 0.25 s (several checkpoints, in both phases).
fs::path tiny_with_frequent_checkpoints(const fs::path& dir) {
  auto doc = nlohmann::json::parse(slurp(kTiny));
  doc["checkpoint_interval_s"] = 0.25;
  fs::create_directories(dir);
  const fs::path file = dir / "tiny-frequent.json";
  std::ofstream(file) << doc.dump();
  return file;
}

/// The value of `key` in a driver.txt ("" if absent).
std::string driver_value(const fs::path& driver, const std::string& key) {
  std::istringstream in(slurp(driver));
  for (std::string line; std::getline(in, line);)
    if (line.compare(0, key.size() + 1, key + " ") == 0) return line.substr(key.size() + 1);
  return "";
}

/// driver.txt text `body` with its closing checksum line (FNV-1a of the text before it, as
/// the engine writes it; a wrong one when `right` is false).
std::string with_driver_checksum(const std::string& body, bool right = true) {
  const std::uint64_t h = smear::test::fnv1a(body);
  char line[40];
  std::snprintf(line, sizeof line, "checksum %016llx\n", static_cast<unsigned long long>(right ? h : h ^ 1));
  return body + line;
}

/// driver.txt with the line of `key` replaced by "key value" (removed for an empty value,
/// added before "end" when there is none), and its closing checksum line recomputed (FNV-1a
/// of the text before it) unless `resum` is false: the checks behind the checksum are what
/// most cases below test.
void set_driver_value(const fs::path& driver, const std::string& key, const std::string& value,
                      bool resum = true) {
  std::istringstream in(slurp(driver));
  std::string out;
  bool found = false, had_sum = false;
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, 9, "checksum ") == 0) {
      had_sum = true;
    } else if (line.compare(0, key.size() + 1, key + " ") == 0) {
      found = true;
      if (!value.empty()) out += key + " " + value + "\n";
    } else {
      if (line == "end" && !found && !value.empty()) out += key + " " + value + "\n";
      out += line + "\n";
    }
  }
  std::ofstream(driver, std::ios::trunc) << (had_sum ? with_driver_checksum(out, resum) : out);
}

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

TEST(SdemRun, CorruptOrMismatchedCheckpointOnResumeExitsTwoNamingTheFile) {
  const fs::path root = scratch("corrupt");
  const fs::path tiny = tiny_with_frequent_checkpoints(root);
  const fs::path pristine = root / "pristine";
  // a run to its end (its last checkpoint stays), keeping a copy of an early engine file
  pid_t pid = spawn({"sdem", "run", tiny.string(), "--out", pristine.string(), "--threads", "1",
                     "--no-pictures"});
  ASSERT_GT(pid, 0);
  const fs::path driver = pristine / "checkpoint" / "driver.txt";
  const fs::path early = root / "early.ckpt";
  std::string early_name;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (early_name.empty() && fs::exists(driver)) {
      const std::string name = driver_value(driver, "engine_file");
      std::error_code ec;
      if (!name.empty() && fs::copy_file(pristine / "checkpoint" / name, early,
                                         fs::copy_options::overwrite_existing, ec) && !ec)
        early_name = name;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_EQ(driver_value(driver, "phase"), "1") << slurp(driver);
  const std::string engine_name = driver_value(driver, "engine_file");
  ASSERT_FALSE(early_name.empty());
  ASSERT_NE(early_name, engine_name) << "no second checkpoint";

  // Resuming the finished run itself does nothing: it says so, exits 0, runs no step and
  // leaves the result as it was.
  {
    const fs::path done = root / "done";
    fs::copy(pristine, done, fs::copy_options::recursive);
    const std::string before = slurp(done / "result.json");
    const fs::path log = done.string() + ".log";
    ASSERT_EQ(run("sdem run " + tiny.string() + " --out " + done.string() +
                      " --threads 1 --no-pictures --resume", log),
              0)
        << slurp(log);
    EXPECT_NE(slurp(log).find("this run is finished, nothing to resume"), std::string::npos) << slurp(log);
    EXPECT_EQ(slurp(log).find("steps/s"), std::string::npos) << "ran: " << slurp(log);
    EXPECT_EQ(slurp(done / "result.json"), before);
    // the same case written differently (spacing, 2650.0 for 2650) is the same case: it was
    // refused as "written for a different case" (commit review)
    auto j = nlohmann::json::parse(slurp(tiny));
    const fs::path reformatted = root / "tiny-reformatted.json";
    std::string text = j.dump(4);
    const std::string density = "\"density_kg_m3\": " + j["particles"]["density_kg_m3"].dump();
    ASSERT_NE(text.find(density), std::string::npos) << text;
    text.replace(text.find(density), density.size(), density + ".0");
    std::ofstream(reformatted) << text;
    ASSERT_EQ(run("sdem run " + reformatted.string() + " --out " + done.string() +
                      " --threads 1 --no-pictures --resume", log),
              0)
        << slurp(log);
    EXPECT_NE(slurp(log).find("this run is finished, nothing to resume"), std::string::npos) << slurp(log);
  }

  int tried = 0;
  // `edit` spoils a copy of the finished run's checkpoint, without its result.json (as if it
  // had been stopped after its last checkpoint); the resume must exit 2 naming `file` and
  // telling to run without --resume, before any simulation
  auto expect_refused = [&](const std::string& what, const std::function<void(const fs::path&)>& edit,
                            const std::string& file) {
    const fs::path dir = root / ("case-" + std::to_string(tried++));
    fs::copy(pristine, dir, fs::copy_options::recursive);
    fs::remove(dir / "result.json");
    edit(dir / "checkpoint");
    const fs::path log = dir.string() + ".log";
    EXPECT_EQ(run("sdem run " + tiny.string() + " --out " + dir.string() +
                      " --threads 1 --no-pictures --resume", log),
              2)
        << what << ": " << slurp(log);
    const std::string text = slurp(log);
    EXPECT_NE(text.find(file), std::string::npos) << what << ": " << text;
    EXPECT_NE(text.find("without --resume"), std::string::npos) << what << ": " << text;
    EXPECT_EQ(text.find("internal error"), std::string::npos) << what << ": " << text;
    EXPECT_EQ(text.find("steps/s"), std::string::npos) << what << ": ran: " << text;
  };
  auto driver_edit = [&](const std::string& key, const std::string& value) {
    return [key, value](const fs::path& ckpt) { set_driver_value(ckpt / "driver.txt", key, value); };
  };
  // an edit that leaves the checksum as it was: a one-bit flip in a hex float still parses,
  // and was resumed with changed results before the checksum (helper qa)
  expect_refused("settled porosity flipped, not re-summed",
                 [](const fs::path& ckpt) {
                   set_driver_value(ckpt / "driver.txt", "settled_porosity", "0x3.668d24a55e264p-3", false);
                 },
                 "checksum mismatch");
  expect_refused("another seed's checkpoint", driver_edit("case_seed", "2"), "case_seed");
  // another case's case.json: the message names where they differ (modeller review)
  expect_refused("another case's case.json",
                 [](const fs::path& ckpt) {
                   auto j = nlohmann::json::parse(slurp(ckpt / "case.json"));
                   j["particles"]["seed"] = 99;
                   std::ofstream(ckpt / "case.json") << j.dump(2);
                 },
                 "was written for a different case than " + tiny.string() + " (they differ at /particles/seed)");
  for (const char* phase : {"7", "2", "-1", "x"})
    expect_refused(std::string("phase ") + phase, driver_edit("phase", phase), "driver.txt");
  expect_refused("settled height nan", driver_edit("settled_height_m", "nan"), "settled_height_m");
  expect_refused("settled height < 0", driver_edit("settled_height_m", "-0x1p+0"), "settled_height_m");
  expect_refused("settled height huge", driver_edit("settled_height_m", "0x1p+60"), "settled_height_m");
  expect_refused("engine file outside", driver_edit("engine_file", "../../../x"), "engine_file");
  {
    // a snapshot line: 19 statistics, then the layer count, 8 fault-dip values per layer and
    // the trace coverage (driver version 4)
    std::string stats = "0x0p+0 10";
    for (int k = 0; k < 8; ++k) stats += " 0x0p+0";
    stats += " 0 0x0p+0 0x0p+0 0x0p+0 0 0x0p+0 0x0p+0 0x0p+0 0x0p+0";
    expect_refused("fault dips short of the layer count",
                   driver_edit("snapshot", stats + " 3 0x1p+6 5 0x0p+0 0x0p+0 0x0p+0"), "snapshot");
    expect_refused("fault dip out of range",
                   driver_edit("snapshot", stats + " 1 0x1.9p+7 5 0x0p+0 0x0p+0 0x1p+6 5 0x0p+0 0x0p+0 0x0p+0"),
                   "fault dip");
    expect_refused("no trace coverage",
                   driver_edit("snapshot", stats + " 1 0x1p+6 5 0x0p+0 0x0p+0 0x1p+6 5 0x0p+0 0x0p+0"),
                   "trace coverage");
    expect_refused("trace coverage above 1",
                   driver_edit("snapshot", stats + " 1 0x1p+6 5 0x0p+0 0x0p+0 0x1p+6 5 0x0p+0 0x0p+0 0x1p+1"),
                   "trace coverage");
  }
  expect_refused("engine file renamed", driver_edit("engine_file", "engine-999.ckpt"), "engine_file");
  expect_refused("fault steps beyond the end", driver_edit("fault_steps", "99999999"), "driver.txt");
  expect_refused("snapshot index", driver_edit("next_snapshot", "3"), "next_snapshot");
  expect_refused("missing field", driver_edit("rng", ""), "rng: required field is missing");
  expect_refused("unknown field", driver_edit("colour", "red"), "unknown key");
  expect_refused("not a number", driver_edit("wall_time_s", "soon"), "wall_time_s");
  expect_refused("truncated driver", [](const fs::path& ckpt) {
    const std::string text = slurp(ckpt / "driver.txt");
    std::ofstream(ckpt / "driver.txt", std::ios::trunc) << text.substr(0, text.size() / 2);
  }, "driver.txt");
  expect_refused("driver of another engine", [&](const fs::path& ckpt) {
    fs::copy_file(early, ckpt / engine_name, fs::copy_options::overwrite_existing);
  }, engine_name);
  // said as such (helper qa: it read "not the engine checkpoint driver.txt was written with")
  expect_refused("truncated engine", [&](const fs::path& ckpt) {
    fs::resize_file(ckpt / engine_name, fs::file_size(ckpt / engine_name) / 2);
  }, "truncated or altered");
  expect_refused("flipped byte", [&](const fs::path& ckpt) {
    std::fstream f(ckpt / engine_name, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(100);
    const char b = char(f.get());
    f.seekp(100);
    f.put(char(b ^ 0x5a));
  }, engine_name);
  expect_refused("empty engine", [&](const fs::path& ckpt) {
    std::ofstream(ckpt / engine_name, std::ios::trunc);
  }, engine_name);
  expect_refused("JSON engine", [&](const fs::path& ckpt) {
    std::ofstream(ckpt / engine_name, std::ios::trunc) << "{\"not\": \"a checkpoint\"}\n";
  }, engine_name);
  expect_refused("engine missing", [&](const fs::path& ckpt) { fs::remove(ckpt / engine_name); },
                 engine_name);
  expect_refused("case.json missing", [&](const fs::path& ckpt) { fs::remove(ckpt / "case.json"); },
                 "case.json");

  // the untouched checkpoint resumes (to the same result), and leftovers of the writers go
  const fs::path good = root / "good";
  fs::copy(pristine, good, fs::copy_options::recursive);
  fs::remove(good / "result.json");
  const std::vector<fs::path> leftovers{good / ".result.json.tmp-4242",
                                        good / ".snapshot-1-throw-02.0cm-stress.png.tmp-26166",
                                        good / "checkpoint" / ".case.json.tmp-77",
                                        good / "checkpoint" / (engine_name + ".tmp"),
                                        good / "checkpoint" / "driver.txt.tmp",
                                        good / "checkpoint" / early_name};
  const std::vector<fs::path> keepers{good / "notes.tmp-1", good / ".keep", good / "my.tmp-x"};
  for (const auto& p : leftovers) touch(p);
  for (const auto& p : keepers) touch(p);
  ASSERT_EQ(run("sdem run " + tiny.string() + " --out " + good.string() +
                    " --threads 1 --no-pictures --resume",
                good.string() + ".log"),
            0)
      << slurp(good.string() + ".log");
  for (const auto& p : leftovers) EXPECT_FALSE(fs::exists(p)) << p;
  for (const auto& p : keepers) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_TRUE(fs::exists(good / "checkpoint" / driver_value(good / "checkpoint" / "driver.txt", "engine_file")));
  EXPECT_EQ(result_numbers(pristine), result_numbers(good));
}

TEST(SdemRun, FreshRunRemovesAnEarlierRunsOutputsAndTemporaries) {
  const fs::path root = scratch("stale");
  const fs::path tiny = tiny_with_frequent_checkpoints(root);
  const fs::path dir = root / "out";
  fs::create_directories(dir / "checkpoint");
  const std::vector<fs::path> stale{dir / "result.json", dir / "profile.png",
                                    dir / "snapshot-2-throw-05.0cm.vtp",
                                    dir / "snapshot-2-throw-05.0cm-zone-stress.png",
                                    dir / ".snapshot-1-throw-02.0cm-stress.png.tmp-26166",
                                    dir / "checkpoint" / ".case.json.tmp-12"};
  const std::vector<fs::path> keepers{dir / "notes.txt", dir / ".hidden", dir / "snapshot-notes.txt"};
  for (const auto& p : stale) touch(p, "{}");
  for (const auto& p : keepers) touch(p);
  pid_t pid = spawn({"sdem", "run", tiny.string(), "--out", dir.string(), "--threads", "1", "--no-pictures"});
  ASSERT_GT(pid, 0);
  for (int i = 0; i < 3000 && !fs::exists(dir / "checkpoint" / "driver.txt"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was stopped";
  for (const auto& p : stale) EXPECT_FALSE(fs::exists(p)) << p;
  for (const auto& p : keepers) EXPECT_TRUE(fs::exists(p)) << p;
}

TEST(SdemRun, OutputProblemsExitTwoBeforeTheRun) {
  const fs::path root = scratch("out-problems");
  fs::create_directories(root);
  const fs::path log = root / "log";
  EXPECT_EQ(run("sdem run " + kTiny + " --out ''", log), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("--out: empty path"), std::string::npos) << slurp(log);
  for (const char* name : {"result.json", "profile.png"}) {
    const fs::path dir = root / (std::string("dir-") + name);
    fs::create_directories(dir / name);
    EXPECT_EQ(run("sdem run " + kTiny + " --out " + dir.string() + " --threads 1", log), 2) << slurp(log);
    EXPECT_NE(slurp(log).find((dir / name).string() + " is a directory"), std::string::npos) << slurp(log);
    EXPECT_FALSE(fs::exists(dir / "checkpoint")) << "not refused before the run";
  }
  const fs::path file_ckpt = root / "file-checkpoint";
  fs::create_directories(file_ckpt);
  touch(file_ckpt / "checkpoint");
  EXPECT_EQ(run("sdem run " + kTiny + " --out " + file_ckpt.string() + " --resume", log), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("is not a directory"), std::string::npos) << slurp(log);
  // a case file named like one of the run's outputs inside --out is not overwritten
  const fs::path od = root / "case-inside";
  fs::create_directories(od);
  fs::copy_file(kTiny, od / "result.json");
  const std::string before = slurp(od / "result.json");
  EXPECT_EQ(run("sdem run " + (od / "result.json").string() + " --out " + od.string() + " --threads 1", log), 2)
      << slurp(log);
  EXPECT_NE(slurp(log).find("the case file is a file this run writes or removes"), std::string::npos) << slurp(log);
  EXPECT_EQ(slurp(od / "result.json"), before);
}

/// tiny, cut down for library runs of a fraction of a second: 400 discs, 0.1–0.3 s of
/// settling, 1 cm of throw, snapshots at 0 and 1 cm.
smear::sdem::SandboxCase quick_library_case() {
  auto config = smear::cli::load_sdem_case_file(kTiny).config;
  config.target_count = 400;
  config.settling_min_time_s = 0.1;
  config.settling_max_time_s = 0.3;
  config.target_throw_m = 0.01;
  config.snapshot_throws_m = {0.0, 0.01};
  return config;
}

TEST(SdemRun, AStopRequestWritesACheckpointAndTheResumedRunIsTheUninterruptedOne) {
  // A run asked to stop before its first settling chunk ends, resumed and asked again at
  // 4 mm of throw, resumed to the end, against one uninterrupted run: every figure of the
  // result and the final snapshot's particles agree bit for bit.
  auto config = quick_library_case();
  config.checkpoint_interval_s = 1e6;  // only the stop requests write checkpoints
  // snapshots every 1 mm, closer than the 2 mm control throw: every control step is cut
  // short to land on one, and a stop used to wait for the end of the run (review)
  config.snapshot_throws_m.clear();
  for (int mm = 0; mm <= 10; ++mm) config.snapshot_throws_m.push_back(0.001 * mm);
  auto final_state_hash = [](std::uint64_t& hash) {
    smear::sdem::SandboxCallbacks cb;
    cb.snapshot = [&hash](const smear::sdem::SandboxSnapshot& s) {
      auto bytes = [](const std::vector<double>& v) {
        return std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
      };
      hash = smear::test::fnv1a(bytes(s.state->x)) ^ (31 * smear::test::fnv1a(bytes(s.state->y)));
    };
    return cb;
  };
  smear::sdem::SandboxRunOptions plain;
  plain.threads = 1;
  std::uint64_t hash_plain = 0;
  const auto a = smear::sdem::run_sandbox(config, plain, final_state_hash(hash_plain));

  const fs::path dir = scratch("stop-request");
  fs::create_directories(dir);
  std::atomic<bool> stop{true};  // asked before the run: it stops at the first settling chunk
  smear::sdem::SandboxRunOptions options;
  options.threads = 1;
  options.checkpoint_dir = dir.string();
  options.stop = &stop;
  std::uint64_t hash_resumed = 0;
  try {
    smear::sdem::run_sandbox(config, options, final_state_hash(hash_resumed));
    FAIL() << "the run did not stop";
  } catch (const smear::sdem::SandboxStopped& e) {
    EXPECT_EQ(e.phase, "settling");
    EXPECT_EQ(e.throw_m, 0.0);
    EXPECT_TRUE(e.checkpointed);
  }
  ASSERT_TRUE(fs::exists(dir / "driver.txt"));
  stop = false;
  options.resume = true;
  options.progress_interval_s = 0;
  auto cb = final_state_hash(hash_resumed);
  cb.progress = [&stop](const smear::sdem::SandboxProgress& p) {
    if (p.phase == "faulting" && p.throw_m >= 0.004) stop = true;
  };
  try {
    smear::sdem::run_sandbox(config, options, cb);
    FAIL() << "the resumed run did not stop";
  } catch (const smear::sdem::SandboxStopped& e) {
    EXPECT_EQ(e.phase, "faulting");
    EXPECT_GE(e.throw_m, 0.004);
    EXPECT_LT(e.throw_m, 0.008);
  }
  // the checkpoint is the faulting stop's own, not the settling one's
  EXPECT_EQ(driver_value(dir / "driver.txt", "phase"), "1");
  EXPECT_NE(driver_value(dir / "driver.txt", "fault_steps"), "0");
  EXPECT_EQ(driver_value(dir / "driver.txt", "saves"), "2");
  // each snapshot's line ends with its trace coverage, which the resume reads back: a
  // resumed run reported 0 for the snapshots before the stop (review). Set the first
  // snapshot's to 0.5 (re-summed) and find it in the resumed result.
  {
    std::istringstream in(slurp(dir / "driver.txt"));
    std::string text;
    bool edited = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("checksum ", 0) == 0) continue;
      if (!edited && line.rfind("snapshot ", 0) == 0) {
        line = line.substr(0, line.rfind(' ')) + " 0x1p-1";
        edited = true;
      }
      text += line + "\n";
    }
    ASSERT_TRUE(edited);
    std::ofstream(dir / "driver.txt", std::ios::trunc) << with_driver_checksum(text);
  }
  stop = false;
  const auto b = smear::sdem::run_sandbox(config, options, final_state_hash(hash_resumed));
  EXPECT_EQ(b.resumes, 2u);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.settling_steps, b.settling_steps);
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_EQ(a.throw_m, b.throw_m);
  EXPECT_EQ(a.settled_height_m, b.settled_height_m);
  EXPECT_EQ(a.smear.thickness_mean_m, b.smear.thickness_mean_m);
  EXPECT_EQ(a.smear.fault_trace_length_m, b.smear.fault_trace_length_m);
  EXPECT_NE(hash_plain, 0u);
  EXPECT_EQ(hash_plain, hash_resumed);
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  EXPECT_EQ(b.snapshots[0].smear.trace_coverage, 0.5);
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    EXPECT_EQ(a.snapshots[k].throw_m, b.snapshots[k].throw_m) << k;
    EXPECT_EQ(a.snapshots[k].smear.thickness_mean_m, b.snapshots[k].smear.thickness_mean_m) << k;
  }
}

TEST(SdemRun, ASignalStopsTheRunAtACheckpointAndSaysHowToGoOn) {
  // SIGINT to `smear sdem run`: it writes a checkpoint at its next control step, names the
  // --resume command and dies of the signal (so a shell or batch runner sees it); the
  // command it names finishes the run as an uninterrupted one would.
  const fs::path root = scratch("signal-stop");
  auto doc = nlohmann::json::parse(slurp(kTiny));
  doc["fault"]["throw_m"] = 0.15;  // a faulting phase of seconds to stop in
  doc["snapshot_throws_m"] = {0.0, 0.15};
  doc["checkpoint_interval_s"] = 1e6;  // the only checkpoint is the stop's
  fs::create_directories(root);
  const fs::path tiny = root / "tiny-long.json";
  std::ofstream(tiny) << doc.dump();
  const fs::path dir = root / "out dir";  // a space: the printed command quotes it
  const fs::path log = root / "log";
  const pid_t pid =
      spawn({"sdem", "run", tiny.string(), "--out", dir.string(), "--threads", "1", "--no-pictures"}, log.string());
  ASSERT_GT(pid, 0);
  // wait until faulting has begun (the first snapshot, at throw 0, is written)
  for (int i = 0; i < 3000 && !fs::exists(dir / "snapshot-0-throw-00.0cm.vtp"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the signal came: " << slurp(log);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  const std::string err = slurp(log);
  EXPECT_NE(err.find("stopping at the next control step"), std::string::npos) << err;
  const std::string hint = "go on with: smear sdem run " + tiny.string() + " --out '" + dir.string() +
                           "' --resume --threads 1 --no-pictures";
  EXPECT_NE(err.find(hint), std::string::npos) << err;
  EXPECT_EQ(driver_value(dir / "checkpoint" / "driver.txt", "phase"), "1");
  EXPECT_FALSE(fs::exists(dir / "result.json"));
  // the command it names
  ASSERT_EQ(run(hint.substr(std::string("go on with: smear ").size()) + " --quiet", log), 0) << slurp(log);
  const auto resumed = result_numbers(dir);
  // a fresh run into the same directory says what it removes, and is the uninterrupted run
  ASSERT_EQ(run("sdem run " + tiny.string() + " --out '" + dir.string() + "' --threads 1 --no-pictures --quiet", log), 0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("holds an earlier finished run; this run starts from the beginning and removes "
                            "its checkpoint and results\n"),
            std::string::npos)
      << slurp(log);
  EXPECT_EQ(resumed, result_numbers(dir));
}

TEST(SdemRun, ProgressComesInEveryPhaseFromTheWallClockWithAnHonestTimeLeft) {
  auto config = quick_library_case();
  smear::sdem::SandboxRunOptions options;
  options.threads = 1;
  options.progress_interval_s = 0;  // every piece of steps: shows where reports can come
  std::vector<smear::sdem::SandboxProgress> reports;
  smear::sdem::SandboxCallbacks cb;
  cb.progress = [&](const smear::sdem::SandboxProgress& p) { reports.push_back(p); };
  smear::sdem::run_sandbox(config, options, cb);
  ASSERT_FALSE(reports.empty());
  std::vector<std::string> phases;
  for (const auto& p : reports)
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
  EXPECT_EQ(phases, (std::vector<std::string>{"depositing", "settling", "faulting", "done"}));
  using smear::sdem::TimeLeftKind;
  int settling_lower_bounds = 0, faulting_estimates = 0, within_a_chunk = 0;
  double last_settling_time = -1;
  for (const auto& p : reports) {
    EXPECT_TRUE(std::isfinite(p.time_left_s) && p.time_left_s >= 0) << p.phase << " " << p.time_left_s;
    if (p.phase == "depositing") {
      // nothing placed: not known; else at least the deposition's rest (settling to come)
      EXPECT_LE(p.deposited, p.particles);
      EXPECT_EQ(p.time_left_kind, p.deposited == 0 ? TimeLeftKind::unknown : TimeLeftKind::at_least);
    }
    if (p.phase == "settling") {
      EXPECT_NE(p.time_left_kind, TimeLeftKind::estimate) << "settling's end is not known";
      if (p.time_left_kind == TimeLeftKind::at_least) {
        ++settling_lower_bounds;
        EXPECT_GT(p.time_left_s, 0) << "the faulting is still to come";
      }
      // settling steps in chunks of 0.1 s of simulated time: reports come between
      if (last_settling_time >= 0 && p.settling_time_s > last_settling_time &&
          p.settling_time_s - last_settling_time < 0.05)
        ++within_a_chunk;
      last_settling_time = p.settling_time_s;
    }
    if (p.phase == "faulting" && p.time_left_kind == TimeLeftKind::estimate) ++faulting_estimates;
  }
  EXPECT_GT(settling_lower_bounds, 0);
  EXPECT_GT(within_a_chunk, 0);
  EXPECT_GT(faulting_estimates, 0);
  EXPECT_EQ(reports.back().phase, "done");
  EXPECT_EQ(reports.back().time_left_s, 0);
}

}  // namespace
