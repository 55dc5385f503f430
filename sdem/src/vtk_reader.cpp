// Reader of write_vtp's particle snapshots (vtk_reader.hpp).
#include "smear/sdem/vtk_reader.hpp"

#include <charconv>
#include <filesystem>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace smear::sdem {
namespace {

struct Array {
  int components = 0;
  std::vector<double> values;
};

/// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string attribute(std::string_view tag, std::string_view name) {
  std::string key(1, ' ');
  key.append(name);
  key.append("=\"");
  const auto at = tag.find(key);
  if (at == std::string_view::npos) return {};
  const auto begin = at + key.size();
  const auto end = tag.find('"', begin);
  if (end == std::string_view::npos) return {};
  return std::string(tag.substr(begin, end - begin));
}

bool parse_count(const std::string& text, long long lo, long long hi, long long& v) {
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  return !text.empty() && r.ec == std::errc() && r.ptr == e && v >= lo && v <= hi;
}

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }

/// `text` for a message: bytes outside printable ASCII as '?' (a NUL cut the message short)
std::string shown(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return out;
}

}  // namespace

ParticleState read_vtp(const std::string& path) {
  auto fail = [&](const std::string& why) -> std::runtime_error {
    return std::runtime_error(path + ": " + shown(why));  // what the file holds, printable
  };
  // a regular file only: a FIFO would block the read forever, /dev/zero never end (helper review)
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw fail("cannot open the file: it does not exist");
  if (!std::filesystem::is_regular_file(status)) throw fail("not a regular file (a snapshot is one)");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxVtpBytes)
    throw fail("is larger than " + std::to_string(kMaxVtpBytes >> 20) + " MiB, too large for a snapshot");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw fail("cannot open the file");
  std::stringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw fail("cannot read the file");
  const std::string text = ss.str();
  const std::string_view all(text);

  const auto head = all.find("<VTKFile");
  if (head == std::string_view::npos || attribute(all.substr(head, all.find('>', head) - head), "type") != "PolyData")
    throw fail("not a VTK PolyData (.vtp) file written by smear (no <VTKFile type=\"PolyData\">)");
  const auto piece = all.find("<Piece", head);
  if (piece == std::string_view::npos) throw fail("no <Piece> element");
  const auto piece_end = all.find('>', piece);
  if (piece_end == std::string_view::npos) throw fail("the <Piece> element is not closed");
  if (all.find("<Piece", piece + 1) != std::string_view::npos)
    throw fail("more than one <Piece>: smear writes one per snapshot");
  long long points = 0;
  // at least 2 characters per value in the file, so a count beyond that is not this file's
  if (!parse_count(attribute(all.substr(piece, piece_end - piece), "NumberOfPoints"), 0,
                   static_cast<long long>(text.size() / 2), points))
    throw fail("<Piece> has no NumberOfPoints that fits the file");
  const auto n = static_cast<std::size_t>(points);

  std::map<std::string, Array> arrays;
  for (auto pos = all.find("<DataArray", piece); pos != std::string_view::npos;
       pos = all.find("<DataArray", pos)) {
    const auto tag_end = all.find('>', pos);
    if (tag_end == std::string_view::npos) throw fail("a <DataArray> element is not closed");
    const std::string_view tag = all.substr(pos, tag_end - pos);
    const std::string name = attribute(tag, "Name");
    if (name.empty()) throw fail("a <DataArray> without a Name");
    const std::string format = attribute(tag, "format");
    if (format != "ascii")
      throw fail("DataArray \"" + name + "\" is in format \"" + format +
                 "\"; only the ASCII data smear writes is read");
    long long components = 1;
    if (const auto c = attribute(tag, "NumberOfComponents"); !c.empty() && !parse_count(c, 1, 9, components))
      throw fail("DataArray \"" + name + "\": NumberOfComponents \"" + c + "\" is not 1 to 9");
    const auto body_end = all.find("</DataArray>", tag_end);
    if (body_end == std::string_view::npos) throw fail("DataArray \"" + name + "\" is not closed");
    Array a;
    a.components = static_cast<int>(components);
    const std::size_t expected = n * static_cast<std::size_t>(components);
    a.values.reserve(expected);
    const char* p = text.data() + tag_end + 1;
    const char* end = text.data() + body_end;
    while (p < end) {
      while (p < end && is_space(*p)) ++p;
      if (p == end) break;
      const char* q = p;
      while (q < end && !is_space(*q)) ++q;
      double v = 0;
      const auto r = std::from_chars(p, q, v);
      if (r.ec != std::errc() || r.ptr != q || !std::isfinite(v))
        throw fail("DataArray \"" + name + "\": value " + std::to_string(a.values.size() + 1) + " (\"" +
                   std::string(p, std::min<std::size_t>(std::size_t(q - p), 40)) +
                   "\") is not a finite number");
      if (a.values.size() == expected)
        throw fail("DataArray \"" + name + "\" holds more than the " + std::to_string(expected) +
                   " values of " + std::to_string(n) + " points");
      a.values.push_back(v);
      p = q;
    }
    if (a.values.size() != expected)
      throw fail("DataArray \"" + name + "\" holds " + std::to_string(a.values.size()) + " values, not the " +
                 std::to_string(expected) + " of " + std::to_string(n) + " points x " +
                 std::to_string(components) + " components");
    if (arrays.count(name))
      throw fail("two DataArrays named \"" + name + "\": smear writes each once");
    arrays[name] = std::move(a);
    pos = body_end;
  }

  auto need = [&](const char* name, int components) -> const std::vector<double>* {
    const auto it = arrays.find(name);
    if (it == arrays.end()) return nullptr;
    if (it->second.components != components)
      throw fail(std::string("DataArray \"") + name + "\" has " + std::to_string(it->second.components) +
                 " components, not " + std::to_string(components));
    return &it->second.values;
  };
  auto required = [&](const char* name, int components) -> const std::vector<double>& {
    const auto* v = need(name, components);
    if (!v) throw fail(std::string("no DataArray \"") + name + "\" (a smear snapshot has one)");
    return *v;
  };
  const auto& xyz = required("Points", 3);
  const auto& radius = required("radius", 1);
  const auto& disp = required("displacement", 3);
  const auto& tag = required("tag", 1);
  const auto* vel = need("velocity", 3);
  const auto* stress = need("stress", 3);
  const auto* material = need("material", 1);
  const auto* id = need("id", 1);

  auto integer = [&](const char* name, double v, double hi, std::size_t i) {
    if (v < 0 || v > hi || v != std::floor(v))
      throw fail(std::string("DataArray \"") + name + "\": point " + std::to_string(i) + " has " +
                 std::to_string(v) + ", not a whole number in [0, " + std::to_string(static_cast<long long>(hi)) + "]");
    return v;
  };
  ParticleState s;
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = xyz[3 * i];
    s.y[i] = xyz[3 * i + 1];
    s.radius[i] = radius[i];
    if (!(radius[i] > 0))
      throw fail("DataArray \"radius\": point " + std::to_string(i) + " has radius " +
                 std::to_string(radius[i]) + ", not positive");
    s.ux[i] = disp[3 * i];
    s.uy[i] = disp[3 * i + 1];
    s.tag[i] = static_cast<std::uint16_t>(integer("tag", tag[i], 65535, i));
    if (vel) s.vx[i] = (*vel)[3 * i], s.vy[i] = (*vel)[3 * i + 1];
    if (stress) s.sxx[i] = (*stress)[3 * i], s.syy[i] = (*stress)[3 * i + 1], s.sxy[i] = (*stress)[3 * i + 2];
    if (material) s.material[i] = static_cast<std::uint16_t>(integer("material", (*material)[i], 65535, i));
    s.id[i] = id ? static_cast<std::uint32_t>(integer("id", (*id)[i], 4294967295.0, i)) : static_cast<std::uint32_t>(i);
  }
  return s;
}

}  // namespace smear::sdem
