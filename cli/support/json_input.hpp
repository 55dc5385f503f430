// Validated reading of JSON input files.
//
// Every failure throws smear::cli::InputError whose message names the file, the JSON path
// and the rule that was broken, e.g.
//   strat.json: layers[2].friction_angle_deg: 95 is outside [0, 90)
// The command-line front end turns InputError into exit code 2. Nothing here knows about
// physics: it only checks types, ranges, required and unknown keys.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace smear::cli {

/// `s` safe to print on a terminal: control characters other than newline and tab (C0, DEL,
/// C1), bidirectional controls, and bytes that do not form valid UTF-8, written as \xNN per
/// byte. (A backslash is left as it is.) An input's bytes quoted in a message were
/// printed raw, and a NUL byte cut the message short (helper qa).
std::string printable(std::string_view s);

/// Bad user input (file, JSON path, allowed range). Maps to exit code 2. The message is
/// made printable().
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(printable(message)) {}
};

/// An output could not be written (disk full, a device refusing data): exit 1 like an
/// internal failure, but reported as what it is rather than as "internal error".
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `v` with `significant_digits` significant digits (%g style), as messages show numbers.
std::string format_value(double v, int significant_digits = 6);

/// An output document as text, `indent` spaces per level, ending in a newline. Bytes that
/// are not UTF-8 (a file name, a CSV id or a --note given in Latin-1) become U+FFFD instead
/// of failing the write as an internal error (exit 1 after the whole fit; fuzz review).
template <class Json>
std::string json_text(const Json& doc, int indent = 2) {
  return doc.dump(indent, ' ', false, Json::error_handler_t::replace) + "\n";
}

/// A closed/open numeric interval used to validate numbers, printed as "[0, 90)".
struct Range {
  double lo = -1e308;
  double hi = 1e308;
  bool lo_open = false;
  bool hi_open = false;

  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range half_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range positive() { return {0.0, 1e308, true, false}; }       // (0, inf)
  static Range non_negative() { return {0.0, 1e308, false, false}; }  // [0, inf)
  static Range any() { return {}; }

  bool contains(double v) const;
  std::string describe() const;
};

/// A read-only view of one node of a parsed JSON document, with its file and path.
class JsonNode {
 public:
  /// Reads and parses a file. Throws InputError naming the file if it cannot be read or
  /// is not JSON (with the parser's line/column).
  static JsonNode load_file(const std::string& file);
  /// Parses text (used by tests and the fuzzer); `file` names the source in messages.
  static JsonNode parse(std::string_view text, const std::string& file);

  JsonNode(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* node,
           std::shared_ptr<const std::string> file, std::string path);

  const std::string& file() const { return *file_; }
  /// JSON path of this node, e.g. "layers[2]" ("" for the root, printed as "(root)").
  const std::string& path() const { return path_; }
  const nlohmann::json& raw() const { return *node_; }

  bool is_object() const { return node_->is_object(); }
  bool is_array() const { return node_->is_array(); }
  bool is_number() const { return node_->is_number(); }
  bool has(const std::string& key) const;

  /// Throws unless this node is an object (resp. array).
  void require_object() const;
  void require_array() const;
  /// Throws naming the first key not in `allowed` (typos must not be ignored).
  void allow_only(std::initializer_list<std::string_view> allowed) const;
  void allow_only(const std::vector<std::string>& allowed) const;

  /// Child access: `at` requires the key, `find` returns nullopt when absent.
  JsonNode at(const std::string& key) const;
  std::optional<JsonNode> find(const std::string& key) const;
  /// Elements of an array child with at least `min_size` entries.
  std::vector<JsonNode> array(const std::string& key, std::size_t min_size = 0) const;
  /// Elements of this node (must be an array).
  std::vector<JsonNode> elements(std::size_t min_size = 0) const;

  /// This node as a finite number inside `range`.
  double as_number(const Range& range = Range::any()) const;
  /// This node as an integer inside [lo, hi].
  long long as_integer(long long lo, long long hi) const;
  std::string as_string() const;
  bool as_bool() const;

  double number(const std::string& key, const Range& range = Range::any()) const;
  double number_or(const std::string& key, double fallback,
                   const Range& range = Range::any()) const;
  long long integer(const std::string& key, long long lo, long long hi) const;
  long long integer_or(const std::string& key, long long fallback, long long lo,
                       long long hi) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;
  bool boolean_or(const std::string& key, bool fallback) const;

  /// Throws InputError "<file>: <path>: <message>".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string child_path(const std::string& key) const;
  std::string child_path(std::size_t index) const;

  std::shared_ptr<const nlohmann::json> root_;
  const nlohmann::json* node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

/// Writes `content` to `path` atomically: a temporary file beside it, then rename, so
/// nothing half-written is ever left at `path`. Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, std::string_view content);

/// Checks, before any work, that `path` can be written as an output file of `option`
/// (InputError, exit 2, otherwise): not empty, its directory exists, it is not itself a
/// directory, and a file can be created in that directory.
void require_writable_output(const std::string& option, const std::string& path);

/// The last of those checks alone: InputError (exit 2) naming `option` unless a file can be
/// created next to `path` (a read-only directory is bad usage, found before any work). The
/// probe is the AtomicOutput temporary name and is removed again.
void require_creatable_output(const std::string& option, const std::string& path);

/// Whether `path` names one of this process's open descriptors (/dev/stdout, /dev/stderr,
/// /dev/fd/N, /proc/self/fd/N): such an output is written through the descriptor, never
/// replaced or given files beside it, whatever it points to (a shell's `> log` file is
/// appended to, not swapped for a new one; review).
bool names_a_descriptor(const std::string& path);

/// The file an output `path` writes: symbolic links followed (a dangling one too), made
/// absolute. Two outputs of one run with the same resolved path are the same file.
std::string resolved_output_path(const std::string& path);

/// Removes the file a figure output `path` was committed to, after a later output of the same
/// run failed (no figure without its result): only a regular file, never a FIFO or device it
/// was written into, nor the link that led to it. Errors are ignored.
void remove_committed_figure(const std::string& path);
/// True when `a` and `b` name the same file: equivalent when both exist, else the same
/// resolved_output_path (absolute, normalised, links followed).
bool same_file(const std::string& a, const std::string& b);

/// The largest input file read (256 MiB): inputs are text; /dev/zero or a wrong multi-GB
/// file used to be read until memory ran out (helper qa).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;
/// The whole of a text input file, read in chunks. InputError naming `file` when it cannot be
/// opened or read, is larger than kMaxInputFileBytes, or holds a NUL byte (`format` names the
/// expected format in that message, e.g. "JSON": a NUL file is refused at its first chunk).
std::string read_input_text(const std::string& file, const std::string& format);

/// RAII temporary path beside `final_path` for writers that need a file name (Cairo, VTK):
/// write to tmp(), then commit() renames it into place; otherwise it is removed.
/// A symbolic link is followed (the file it points to is replaced, the link kept). A path
/// that exists and is neither a regular file nor a directory (/dev/null, /dev/stdout, a
/// FIFO) cannot be replaced: the temporary then lives in the system's temporary directory
/// and commit() copies it into that file (a write error, e.g. /dev/full, throws).
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& tmp() const { return tmp_; }
  /// Whether `file_name` (no directory) has the form of a temporary: ".NAME.tmp-PID".
  static bool is_temporary_name(const std::string& file_name);
  /// Writes `content` to tmp() (OutputError when it cannot be opened or written).
  void write(std::string_view content) const;
  void commit();
  /// Commits every output of one run (null entries skipped): those written into devices,
  /// FIFOs or descriptors first, since their write can fail, then the renames; when one
  /// fails, the files already renamed into place are removed again (an earlier file of the
  /// same name is then gone too), so none of them outlives the failed run.
  static void commit_all(const std::vector<AtomicOutput*>& outputs);

 private:
  std::string final_;   // as given (messages)
  std::string target_;  // final_ with symbolic links resolved
  std::string tmp_;
  bool direct_ = false;  // target_ is a special file: copy into it instead of renaming
  bool committed_ = false;
  int temporary_slot_ = -1;  // register_temporary(): removed on a stop signal
};

}  // namespace smear::cli
