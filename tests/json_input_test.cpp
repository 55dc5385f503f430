#include "support/json_input.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "figures/canvas.hpp"
#include "support/temporary_files.hpp"

using smear::cli::InputError;
using smear::cli::JsonNode;
using smear::cli::Range;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonInput, OutOfRangeNamesFilePathAndRange) {
  auto root = JsonNode::parse(R"({"layers":[{},{},{"friction_angle_deg":95}]})", "s.json");
  auto layers = root.array("layers", 1);
  EXPECT_EQ(error_of([&] { layers[2].number("friction_angle_deg", Range::half_open(0, 90)); }),
            "s.json: layers[2].friction_angle_deg: 95 is outside [0, 90)");
}

TEST(JsonInput, DeeplyNestedDocumentIsRefusedNotACrash) {
  // 100,000 levels (the auditor's case: copying such a document overflowed the stack in
  // `sdem run` and `calibrate plan`): refused at level 100 with its path; 100 levels pass.
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "{\"box\":";
  deep += "1";
  deep += std::string(100000, '}');
  const std::string msg = error_of([&] { JsonNode::parse(deep, "deep.json"); });
  EXPECT_NE(msg.find("deep.json: box.box."), std::string::npos) << msg.substr(0, 200);
  EXPECT_NE(msg.find("nested deeper than 100 levels"), std::string::npos);
  std::string arrays = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(error_of([&] { JsonNode::parse("{\"layers\":" + arrays + "}", "a.json"); })
                .find("a.json: layers[0][0]"),
            std::string::npos);
  std::string ok;
  for (int i = 0; i < 99; ++i) ok += "{\"a\":";
  ok += "1" + std::string(99, '}');
  EXPECT_EQ(error_of([&] { JsonNode::parse(ok, "ok.json"); }), "");
}

TEST(JsonInput, NulByteIsNotTheEndOfTheDocument) {
  const std::string text = std::string(R"({"throw_m": 1})") + '\0' + "garbage";
  EXPECT_EQ(error_of([&] { JsonNode::parse(text, "f.json"); }),
            "f.json: not valid JSON: a NUL byte at offset 14");
}

TEST(JsonInput, UnknownKeyIsNamed) {
  auto root = JsonNode::parse(R"({"throw_m":1,"thorw":2})", "f.json");
  std::string msg = error_of([&] { root.allow_only({"throw_m", "dip_deg"}); });
  EXPECT_NE(msg.find("f.json: thorw: unknown key"), std::string::npos) << msg;
}

TEST(JsonInput, AnOddKeyIsNamedEscapedOnOneLine) {
  // a newline, a backslash, a quote, a dot or an empty key: the path writes the key as an
  // escaped JSON string in brackets (the newline used to break the message in two)
  auto root = JsonNode::parse(R"({"fault": {"thr\now": 1, "a\\b": 2, "x.y": 3, "": 4, "q\"": 5}})", "f.json");
  const auto fault = root.at("fault");
  const std::string msg = error_of([&] { fault.allow_only({"throw_m"}); });
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind("f.json: fault[\"\"]: unknown key", 0), 0u) << msg;  // keys in order: "" first
  const std::pair<std::string, std::string> keys[] = {
      {"thr\now", "thr\\now"}, {"a\\b", "a\\\\b"}, {"x.y", "x.y"}, {"q\"", "q\\\""}};
  for (const auto& [key, escaped] : keys)
    EXPECT_EQ(error_of([&] { fault.at(key).fail("m"); }), "f.json: fault[\"" + escaped + "\"]: m") << escaped;
  // ordinary keys are unchanged
  EXPECT_EQ(error_of([&] { root.at("fault").at("missing"); }), "f.json: fault.missing: required key is missing");
  // the parse-time checks name their paths the same way: a duplicate key, an overflowing
  // number; DEL and non-ASCII come out as \u escapes
  EXPECT_EQ(error_of([] { JsonNode::parse("{\"a\\nb\": {\"x\": 1, \"x\": 2}}", "d.json"); }),
            "d.json: [\"a\\nb\"].x: duplicate key (each key may appear once in an object)");
  EXPECT_EQ(error_of([] { JsonNode::parse("{\"a.b\": 1, \"a.b\": 2}", "d.json"); }),
            "d.json: [\"a.b\"]: duplicate key (each key may appear once in an object)");
  const std::string ovf = error_of([] { JsonNode::parse("{\"a\\nb\": 1e400}", "o.json"); });
  EXPECT_EQ(ovf.rfind("o.json: [\"a\\nb\"]: ", 0), 0u) << ovf;
  auto odd = JsonNode::parse("{\"d\u007f\u00e9.\": 1}", "u.json");
  EXPECT_EQ(error_of([&] { odd.allow_only({"z"}); }).rfind("u.json: [\"d\\u007f\\u00e9.\"]: unknown key", 0), 0u)
      << error_of([&] { odd.allow_only({"z"}); });
}

TEST(JsonInput, MissingWrongTypeAndNotJson) {
  auto root = JsonNode::parse(R"({"a":"x"})", "f.json");
  EXPECT_EQ(error_of([&] { root.number("b"); }), "f.json: b: required key is missing");
  EXPECT_EQ(error_of([&] { root.number("a"); }), "f.json: a: expected a number, got a string");
  EXPECT_NE(error_of([] { JsonNode::parse("{", "bad.json"); }).find("bad.json: not valid JSON"),
            std::string::npos);
  EXPECT_NE(error_of([] { JsonNode::load_file("/nonexistent/x.json"); }).find("cannot open"),
            std::string::npos);
}

TEST(JsonInput, NanAndInfinityAreNamedByPathWithWhatToWrite) {
  // Python's json.dump writes NaN and Infinity, which JSON does not have (predict review)
  for (const char* text : {R"({"layers":[{"t":1},{"t": NaN}]})", R"({"layers":[{"t":1},{"t":Infinity}]})",
                           R"({"layers":[{"t":1},{"t":-Infinity}]})", "{\"layers\":[{\"t\":1},{\"t\":\tNaN}]}",
                           R"({"layers":[{"t":1},{"t": nan}]})", R"({"layers":[{"t":1},{"t": -inf}]})",
                           R"({"layers":[{"t":1},{"t": +Infinity}]})"}) {
    const std::string e = error_of([&] { JsonNode::parse(text, "s.json"); });
    EXPECT_EQ(e.rfind("s.json: layers[1].t: not valid JSON: parse error", 0), 0u) << e;
    EXPECT_NE(e.find("(NaN and Infinity are not JSON numbers: give a finite number)"), std::string::npos) << e;
  }
  // a structural error names no path (the parse stops past the value the path would name),
  // and other words that fail as NaN does get no NaN hint (review)
  for (const char* text : {R"({"a":1 "b":2})", R"({"a": None})", R"({"a": North})", R"({"name": "Lower Nile)",
                           R"({"a": +1})", "{\"a\": \"nan\tx\"}", R"({"a": "Lower Inf)", "[1,2]Infinity"}) {
    const std::string e = error_of([&] { JsonNode::parse(text, "s.json"); });
    EXPECT_EQ(e.rfind("s.json: not valid JSON: parse error", 0), 0u) << e;
    EXPECT_EQ(e.find("NaN and Infinity"), std::string::npos) << e;
  }
}

TEST(JsonInput, EmptyArrayRejectedAndIntegerChecked) {
  auto root = JsonNode::parse(R"({"l":[],"n":2.5})", "f.json");
  EXPECT_EQ(error_of([&] { root.array("l", 1); }), "f.json: l: needs at least 1 entry, got 0");
  EXPECT_EQ(error_of([&] { root.integer("n", 2, 10); }), "f.json: n: 2.5 is not an integer");
}

}  // namespace

TEST(JsonInput, MessagesArePrintable) {
  // an input's bytes quoted in a message were printed raw (a NUL cut it short; helper qa)
  using smear::cli::printable;
  EXPECT_EQ(printable("a\tb\nc \u00e9 \u2013 \U0001F600"), "a\tb\nc \u00e9 \u2013 \U0001F600");
  EXPECT_EQ(printable(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(printable("\x1b[31m"), "\\x1B[31m");
  EXPECT_EQ(printable("caf\xe9!"), "caf\\xE9!");            // Latin-1, not UTF-8
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");          // overlong
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a surrogate
  EXPECT_EQ(printable("\xe2\x80"), "\\xE2\\x80");          // cut short
  EXPECT_EQ(printable("a\xc2\x9b" "b"), "a\\xC2\\x9Bb");        // C1 CSI
  EXPECT_EQ(printable("x\u202ey"), "x\\xE2\\x80\\xAEy");       // right-to-left override
  EXPECT_EQ(printable("\u00a0\u2014"), "\u00a0\u2014");        // ordinary characters stay
  const InputError e(std::string("f.csv: cell \"a\0b\"", 17));
  EXPECT_EQ(std::string(e.what()), "f.csv: cell \"a\\x00b\"");
}

TEST(SameFile, NamesOfOneFileNotYetWrittenAreOneFile) {
  // "a.json" and "./a.json" with nothing there yet were two files, so --out a.json --csv
  // ./a.json wrote the CSV over the JSON and exited 0 (helper qa)
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("smear-same-file-" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  EXPECT_TRUE(smear::cli::same_file("a.json", "./a.json"));
  EXPECT_TRUE(smear::cli::same_file("a.json", (dir / "a.json").string()));
  EXPECT_TRUE(smear::cli::same_file("sub/../z.json", "z.json"));
  EXPECT_TRUE(smear::cli::same_file("missing/../z.json", "./z.json"));
  EXPECT_FALSE(smear::cli::same_file("a.json", "sub/a.json"));
  EXPECT_FALSE(smear::cli::same_file("a.json", "a.csv"));
  fs::current_path(old);
  fs::remove_all(dir);
}

TEST(AtomicOutput, AStopSignalRemovesTheTemporariesOfOutputsAndFiguresInFlight) {
  // SIGTERM while an output was being written left ".NAME.tmp-PID" files (helper qa). A
  // child writes an output and a figure to their temporaries, then is stopped.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("atomic_signal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int sig : {SIGTERM, SIGINT}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      smear::cli::install_temporary_cleanup();
      smear::cli::AtomicOutput out((dir / "r.json").string());
      out.write(std::string(1 << 20, 'x'));
      smear::cli::figures::Canvas figure((dir / "f.png").string(), 100, 50);
      std::FILE* f = std::fopen(figure.temporary_path().c_str(), "wb");  // as Cairo would
      if (f) std::fclose(f);
      ::raise(sig);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(fs::is_empty(dir)) << "signal " << sig << " left " << fs::directory_iterator(dir)->path();
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  fs::remove_all(dir);
}

TEST(AtomicOutput, ASignalIgnoredAtStartStaysIgnored) {
  // nohup ignores SIGHUP, a script's `cmd &` SIGINT: installing the cleanup handlers over
  // them made `nohup smear sdem run ...` die on hangup (helper review).
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGHUP, SIG_IGN);
    smear::cli::install_temporary_cleanup();
    ::raise(SIGHUP);
    ::_exit(7);  // reached only if SIGHUP stayed ignored
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 7) << status;
}
