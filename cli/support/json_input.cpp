#include "json_input.hpp"
#include "temporary_files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace smear::cli {

std::string format_value(double v, int significant_digits) {
  std::ostringstream os;
  os.precision(significant_digits);
  os << v;
  return os.str();
}

namespace {

// The path of `key` under `parent`: parent.key, or parent["..."] for a key that would not
// read back as one path step (empty, or with a control character, DEL, a quote, a
// backslash, '.', '[' or ']'), written as an escaped, ASCII-only JSON string so that a
// message keeps to one line and names the key unambiguously: layers[0]["a\nb"].
std::string json_path_step(const std::string& parent, const std::string& key) {
  const bool plain = !key.empty() && std::none_of(key.begin(), key.end(), [](unsigned char ch) {
    return ch < 0x20 || ch == 0x7f || ch == '"' || ch == '\\' || ch == '.' || ch == '[' || ch == ']';
  });
  if (!plain)
    return parent + "[" + nlohmann::json(key).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace) + "]";
  return parent.empty() ? key : parent + "." + key;
}

std::string format_number(double v) {
  if (v >= 1e307) return "inf";
  if (v <= -1e307) return "-inf";
  return format_value(v, 12);
}

std::string type_name(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

std::string short_dump(const nlohmann::json& j) {
  std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// SAX pass that finds the first repeated key of an object (nlohmann::json keeps the last
/// silently, which would hide a typo or a pasted-over value: found by helper qa). Iterative
/// (an explicit stack), so deeply nested input cannot overflow the call stack.
class DuplicateKeyFinder : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::string duplicate_path;  ///< JSON path of the repeated key, empty when none

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool start_array(std::size_t) override { return open(false); }
  /// No input of smear nests deeper than a few levels; much deeper documents are refused
  /// (copying or walking them recursively could overflow the call stack: found by helper qa).
  static constexpr std::size_t kMaxDepth = 100;
  std::string too_deep_path;  ///< JSON path where kMaxDepth was exceeded, empty when not
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    if (!f.keys.insert(k).second) {
      f.last_key = k;
      duplicate_path = path_of_stack();
      return false;
    }
    f.last_key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    error_path = stack_.empty() ? "(root)" : path_of_stack();
    return false;
  }
  std::string error_path;  ///< JSON path of the value the parse stopped at (an error)

 private:
  // No path strings per frame (that was quadratic in the depth): the path is built from the
  // stack only when a duplicate is found.
  struct Frame {
    bool object = false;
    std::size_t index = 0;
    std::string last_key;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack_;

  std::string path_of_stack() const {
    std::string path;
    for (const Frame& f : stack_) {
      if (f.object) {
        path = json_path_step(path, f.last_key);
      } else {
        path += "[" + std::to_string(f.index) + "]";
      }
    }
    return path;
  }
  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  bool open(bool object) {
    if (stack_.size() >= kMaxDepth) {
      too_deep_path = path_of_stack();
      return false;
    }
    Frame f;
    f.object = object;
    stack_.push_back(std::move(f));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }
};

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

JsonNode JsonNode::load_file(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(file + ": is a directory, not a JSON file");
  return parse(read_input_text(file, "JSON"), file);
}

namespace {
/// The JSON path of the value a parse of `text` stops at ("(root)" at the top), found by a
/// SAX pass: for the error messages of a document that did not parse.
std::string error_path_of(std::string_view text) {
  DuplicateKeyFinder finder;
  nlohmann::json::sax_parse(text.begin(), text.end(), &finder, nlohmann::json::input_format_t::json, true,
                            false);
  return finder.error_path;
}
}  // namespace

JsonNode JsonNode::parse(std::string_view text, const std::string& file) {
  // The parser would stop at a NUL byte and ignore what follows it (found by helper qa).
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    throw InputError(file + ": not valid JSON: a NUL byte at offset " + std::to_string(nul));
  }
  auto root = std::make_shared<nlohmann::json>();
  try {
    *root = nlohmann::json::parse(text.begin(), text.end(), nullptr, true, false);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    auto pos = what.find("parse error");
    // NaN/Infinity, which Python's json.dump writes: the JSON path of the value (below) and
    // what to write instead (predict review). The word the parse stopped in is read from the
    // text at the error's byte (the "last read" of the message holds a tab as <U+0009> and
    // cannot tell NaN from None; review).
    std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    auto word_char = [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) != 0; };
    if (at < text.size() && (text[at] == '-' || text[at] == '+')) ++at;  // "+Infinity" fails at the sign
    std::size_t begin = at;
    while (begin > 0 && word_char(text[begin - 1])) --begin;
    std::size_t end = at;
    while (end < text.size() && word_char(text[end])) ++end;
    std::string word(text.substr(begin, end - begin));
    for (char& ch : word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    // only where a value was expected: not inside a string ("invalid string: ..."), nor after
    // the document ("expected end of input"; review)
    const bool at_a_value = (what.find("invalid literal") != std::string::npos ||
                             what.find("invalid number") != std::string::npos) &&
                            what.find("expected end of input") == std::string::npos;
    const bool non_finite = at_a_value && (word == "nan" || word == "infinity" || word == "inf");
    // the path only for a non-finite number: a structural error is found past the value the
    // SAX pass names last, which would point at the wrong value (and costs a second pass)
    std::string where;
    if (non_finite) {
      const std::string path = error_path_of(text);
      if (!path.empty() && path != "(root)") where = path + ": ";
    }
    throw InputError(file + ": " + where + "not valid JSON: " +
                     (pos == std::string::npos ? what : what.substr(pos)) +
                     (non_finite ? " (NaN and Infinity are not JSON numbers: give a finite number)" : ""));
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e400'" (found by the fuzzer): the
    // SAX pass names the JSON path of the value.
    const std::string_view what = e.what();
    const auto pos = what.find("] ");
    const std::string path = error_path_of(text);
    const std::string where = path.empty() ? "" : path + ": ";
    throw InputError(file + ": " + where + "not valid JSON: " +
                     std::string(pos == std::string_view::npos ? what : what.substr(pos + 2)) +
                     " (numbers must be finite doubles, |x| < 1.8e308)");
  }
  DuplicateKeyFinder duplicates;
  nlohmann::json::sax_parse(text.begin(), text.end(), &duplicates,
                            nlohmann::json::input_format_t::json, true, false);
  if (!duplicates.too_deep_path.empty()) {
    std::string where = duplicates.too_deep_path;
    if (where.size() > 100) where = where.substr(0, 60) + "..." + where.substr(where.size() - 30);
    throw InputError(file + ": " + where + ": nested deeper than " +
                     std::to_string(DuplicateKeyFinder::kMaxDepth) +
                     " levels (smear's inputs nest a few levels)");
  }
  if (!duplicates.duplicate_path.empty()) {
    throw InputError(file + ": " + duplicates.duplicate_path +
                     ": duplicate key (each key may appear once in an object)");
  }
  const nlohmann::json* node = root.get();
  return JsonNode(root, node, std::make_shared<const std::string>(file), "");
}

JsonNode::JsonNode(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* node,
                   std::shared_ptr<const std::string> file, std::string path)
    : root_(std::move(root)), node_(node), file_(std::move(file)), path_(std::move(path)) {}

void JsonNode::fail(const std::string& message) const {
  throw InputError(*file_ + ": " + (path_.empty() ? std::string("(root)") : path_) + ": " +
                   message);
}

std::string JsonNode::child_path(const std::string& key) const { return json_path_step(path_, key); }
std::string JsonNode::child_path(std::size_t index) const {
  return path_ + "[" + std::to_string(index) + "]";
}

bool JsonNode::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

void JsonNode::require_object() const {
  if (!node_->is_object()) fail("expected an object, got " + type_name(*node_));
}
void JsonNode::require_array() const {
  if (!node_->is_array()) fail("expected an array, got " + type_name(*node_));
}

void JsonNode::allow_only(std::initializer_list<std::string_view> allowed) const {
  allow_only(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void JsonNode::allow_only(const std::vector<std::string>& allowed) const {
  require_object();
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      JsonNode(root_, &it.value(), file_, child_path(it.key()))
          .fail("unknown key (allowed keys: " + list + ")");
    }
  }
}

JsonNode JsonNode::at(const std::string& key) const {
  require_object();
  auto it = node_->find(key);
  if (it == node_->end()) {
    JsonNode(root_, node_, file_, child_path(key)).fail("required key is missing");
  }
  return JsonNode(root_, &*it, file_, child_path(key));
}

std::optional<JsonNode> JsonNode::find(const std::string& key) const {
  require_object();
  auto it = node_->find(key);
  if (it == node_->end() || it->is_null()) return std::nullopt;
  return JsonNode(root_, &*it, file_, child_path(key));
}

std::vector<JsonNode> JsonNode::array(const std::string& key, std::size_t min_size) const {
  return at(key).elements(min_size);
}

std::vector<JsonNode> JsonNode::elements(std::size_t min_size) const {
  require_array();
  if (node_->size() < min_size) {
    fail("needs at least " + std::to_string(min_size) + " entr" + (min_size == 1 ? "y" : "ies") +
         ", got " + std::to_string(node_->size()));
  }
  std::vector<JsonNode> out;
  out.reserve(node_->size());
  for (std::size_t i = 0; i < node_->size(); ++i) {
    out.emplace_back(root_, &(*node_)[i], file_, child_path(i));
  }
  return out;
}

double JsonNode::as_number(const Range& range) const {
  if (!node_->is_number()) fail("expected a number, got " + type_name(*node_));
  double v = node_->get<double>();
  if (!range.contains(v)) fail(short_dump(*node_) + " is outside " + range.describe());
  return v;
}

long long JsonNode::as_integer(long long lo, long long hi) const {
  if (!node_->is_number()) fail("expected an integer, got " + type_name(*node_));
  double v = node_->get<double>();
  if (!std::isfinite(v) || std::floor(v) != v) fail(short_dump(*node_) + " is not an integer");
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    fail(short_dump(*node_) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "]");
  }
  return static_cast<long long>(v);
}

std::string JsonNode::as_string() const {
  if (!node_->is_string()) fail("expected a string, got " + type_name(*node_));
  return node_->get<std::string>();
}

bool JsonNode::as_bool() const {
  if (!node_->is_boolean()) fail("expected true or false, got " + type_name(*node_));
  return node_->get<bool>();
}

double JsonNode::number(const std::string& key, const Range& range) const {
  return at(key).as_number(range);
}
double JsonNode::number_or(const std::string& key, double fallback, const Range& range) const {
  auto n = find(key);
  return n ? n->as_number(range) : fallback;
}
long long JsonNode::integer(const std::string& key, long long lo, long long hi) const {
  return at(key).as_integer(lo, hi);
}
long long JsonNode::integer_or(const std::string& key, long long fallback, long long lo,
                               long long hi) const {
  auto n = find(key);
  return n ? n->as_integer(lo, hi) : fallback;
}
std::string JsonNode::string(const std::string& key) const { return at(key).as_string(); }
std::string JsonNode::string_or(const std::string& key, const std::string& fallback) const {
  auto n = find(key);
  return n ? n->as_string() : fallback;
}
std::string JsonNode::choice(const std::string& key, const std::vector<std::string>& choices) const {
  JsonNode n = at(key);
  std::string v = n.as_string();
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  n.fail("\"" + v + "\" is not one of: " + list);
}
std::string JsonNode::choice_or(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& choices) const {
  return has(key) && !node_->at(key).is_null() ? choice(key, choices) : fallback;
}
bool JsonNode::boolean_or(const std::string& key, bool fallback) const {
  auto n = find(key);
  return n ? n->as_bool() : fallback;
}

void write_file_atomic(const std::string& path, std::string_view content) {
  AtomicOutput out(path);
  out.write(content);
  out.commit();
}

void AtomicOutput::write(std::string_view content) const {
  std::ofstream f(tmp_, std::ios::binary | std::ios::trunc);
  if (!f) throw OutputError(final_ + ": cannot open for writing");
  f.write(content.data(), static_cast<std::streamsize>(content.size()));
  f.flush();
  if (!f) throw OutputError(final_ + ": write failed");
}

void require_writable_output(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option + ": the output path is empty");
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError(option + " " + path + ": directory " + parent.string() + " does not exist");
  }
  if (fs::is_directory(path, ec))
    throw InputError(option + " " + path + ": is a directory (give a file name)");
  require_creatable_output(option, path);
}

void require_creatable_output(const std::string& option, const std::string& path) {
  AtomicOutput probe(path);  // its destructor removes the probe file
  std::FILE* f = std::fopen(probe.tmp().c_str(), "wb");
  if (f == nullptr) {
    throw InputError(option + " " + path + ": cannot create a file in its directory (" +
                     std::strerror(errno) + ")");
  }
  std::fclose(f);
}

bool names_a_descriptor(const std::string& path) {
  return path == "/dev/stdout" || path == "/dev/stderr" || path.rfind("/dev/fd/", 0) == 0 ||
         path.rfind("/proc/self/fd/", 0) == 0;
}

namespace {
/// `path` with its symbolic links followed by hand (weakly_canonical leaves a dangling link
/// itself, which a rename would then replace): at most 40 hops, like the kernel.
std::filesystem::path follow_links(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path target(path);
  for (int hop = 0; hop < 40 && fs::is_symlink(fs::symlink_status(target, ec)); ++hop) {
    const fs::path next = fs::read_symlink(target, ec);
    if (ec) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  return target;
}
}  // namespace

void remove_committed_figure(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = resolved_output_path(path);
  if (fs::is_regular_file(fs::symlink_status(target, ec))) fs::remove(target, ec);
}

std::string resolved_output_path(const std::string& path) {
  std::error_code ec;
  std::filesystem::path target = follow_links(path);
  // absolute first: weakly_canonical keeps a relative name with no existing prefix as it is,
  // so "a.json" and "./a.json" (nothing there yet) used to be two files (helper qa)
  const std::filesystem::path absolute = std::filesystem::absolute(target, ec);
  if (!ec) target = absolute;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(target, ec);
  return ec ? target.lexically_normal().string() : canonical.string();
}

bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  // not both there yet: the files they would write, links followed (a dangling link and
  // the name it points to are one file; review)
  return resolved_output_path(a) == resolved_output_path(b);
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  auto escape = [&](unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02X", c);
    out += buf;
  };
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7F) escape(c);
      else out += static_cast<char>(c);
      ++i;
      continue;
    }
    // the length of a valid UTF-8 sequence starting here (RFC 3629), 0 if none
    std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (n > 0 && i + n <= s.size()) {
      for (std::size_t k = 1; k < n; ++k)
        if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) n = 0;
      if (n > 0) {
        const auto c1 = static_cast<unsigned char>(s[i + 1]);
        if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F) || (c == 0xF0 && c1 < 0x90) ||
            (c == 0xF4 && c1 > 0x8F))
          n = 0;  // overlong, surrogate or beyond U+10FFFF
      }
    } else {
      n = 0;
    }
    if (n == 2 && c == 0xC2 && static_cast<unsigned char>(s[i + 1]) <= 0x9F) {
      escape(c);  // a C1 control (U+0080-U+009F): terminals may act on it (review)
      escape(static_cast<unsigned char>(s[i + 1]));
      i += 2;
      continue;
    }
    if (n == 3 && c == 0xE2) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]), c2 = static_cast<unsigned char>(s[i + 2]);
      // bidirectional controls (U+200E-U+200F, U+202A-U+202E, U+2066-U+2069) reorder
      // what follows them on the line (review)
      if ((c1 == 0x80 && (c2 == 0x8E || c2 == 0x8F || (c2 >= 0xAA && c2 <= 0xAE))) ||
          (c1 == 0x81 && c2 >= 0xA6 && c2 <= 0xA9)) {
        for (int k = 0; k < 3; ++k) escape(static_cast<unsigned char>(s[i + k]));
        i += 3;
        continue;
      }
    }
    if (n == 0) {
      escape(c);
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

std::string read_input_text(const std::string& file, const std::string& format) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file for reading");
  std::string text;
  std::error_code size_ec;
  if (const auto size = std::filesystem::file_size(file, size_ec); !size_ec && size <= kMaxInputFileBytes)
    text.reserve(static_cast<std::size_t>(size));  // one allocation for a regular file (review)
  // an uninitialised buffer: a zeroed 1 MiB vector cost two page-faulting memsets per run,
  // 2 ms of a 20 ms `smear predict`
  std::array<char, 65536> chunk;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    if (const void* nul = std::memchr(chunk.data(), '\0', got)) {
      const auto at = text.size() + static_cast<std::size_t>(static_cast<const char*>(nul) - chunk.data());
      throw InputError(file + ": not valid " + format + ": a NUL byte at offset " + std::to_string(at));
    }
    if (text.size() + got > kMaxInputFileBytes)
      throw InputError(file + ": is larger than " + std::to_string(kMaxInputFileBytes >> 20) +
                       " MiB, too large for a " + format + " input (is it the right file?)");
    text.append(chunk.data(), got);
  }
  if (in.bad()) throw InputError(file + ": cannot read file");
  return text;
}

AtomicOutput::AtomicOutput(std::string final_path) : final_(std::move(final_path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = follow_links(final_);
  const fs::file_status st = fs::status(target, ec);
  direct_ = !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
  target_ = target.string();
  // /dev/stdout on a pipe ends in /proc/self/fd/1 -> "pipe:[N]", a link no path resolves,
  // and on a file it ends in the file: either way it is written through the descriptor
  if (names_a_descriptor(final_) && fs::exists(fs::status(final_, ec))) {
    direct_ = true;
    target_ = final_;
  }
  // two outputs of one run that resolve to one file get two temporaries (review)
  static std::atomic<unsigned> serial{0};
  std::string name = ".";
  name += target.filename().string();
  if (const unsigned k = serial.fetch_add(1); k > 0) name += "." + std::to_string(k);
  name += ".tmp-";
  name += std::to_string(::getpid());
  fs::path dir = target.parent_path();
  if (direct_) {
    dir = fs::temp_directory_path(ec);
    if (ec) dir = "/tmp";
  }
  tmp_ = (dir / name).string();
  temporary_slot_ = register_temporary(tmp_);
}

bool AtomicOutput::is_temporary_name(const std::string& name) {
  const auto at = name.rfind(".tmp-");
  if (name.size() < 2 || name[0] != '.' || at == std::string::npos || at < 2 || at + 5 >= name.size())
    return false;
  for (std::size_t k = at + 5; k < name.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(name[k]))) return false;
  return true;
}

AtomicOutput::~AtomicOutput() {
  if (!committed_ || direct_) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  unregister_temporary(temporary_slot_);
}

void AtomicOutput::commit_all(const std::vector<AtomicOutput*>& outputs) {
  for (AtomicOutput* o : outputs)
    if (o != nullptr && o->direct_) o->commit();
  std::vector<AtomicOutput*> renamed;
  try {
    for (AtomicOutput* o : outputs)
      if (o != nullptr && !o->direct_) {
        o->commit();
        renamed.push_back(o);
      }
  } catch (...) {
    // the files renamed into place before the failure go again (by the path they were
    // renamed to: a symbolic link the user gave stays, a device is never removed)
    for (AtomicOutput* o : renamed) {
      std::error_code ec;
      std::filesystem::remove(o->target_, ec);
    }
    throw;
  }
}

void AtomicOutput::commit() {
  if (direct_) {
    std::ifstream in(tmp_, std::ios::binary);
    std::ofstream out(target_, std::ios::binary);
    if (!in || !out) throw OutputError(final_ + ": cannot open for writing");
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) out.write(buf, in.gcount());
    out.flush();
    if (!out) throw OutputError(final_ + ": write failed");
    committed_ = true;
    return;
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) throw OutputError(final_ + ": cannot move output into place: " + ec.message());
  committed_ = true;
}

}  // namespace smear::cli
