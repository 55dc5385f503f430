// Binary checkpoints: every array of Simulation::Impl that carries state from one step to
// the next, so that a resumed run is bit-identical (checkpoint.hpp).
#include "smear/sdem/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "fnv1a.hpp"
#include "simulation_impl.hpp"

namespace smear::sdem {
namespace {

constexpr char kMagic[8] = {'S', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
// Version 2 added the classic DEM contact laws (contact_friction, rolling_resistance and
// the rolling moments); version 1 files still load, with both off.
constexpr std::uint32_t kVersion = 2;

struct Writer {
  std::string out;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out.append(s);
  }
  // Wall has 6 bytes of padding after `material`: written as zeros, field by field (the raw
  // copy carried whatever memory held there; helper qa). The layout, and so the reader, is
  // unchanged. Two runs that end in the same state still differ in the bytes of wall_time
  // (the engine's elapsed seconds) and of the checksum over them.
  void vec(const std::vector<Wall>& v) {
    pod<std::uint64_t>(v.size());
    for (const Wall& w : v) {
      char bytes[sizeof(Wall)] = {};
      auto put = [&bytes](std::size_t at, const auto& field) { std::memcpy(bytes + at, &field, sizeof field); };
      put(offsetof(Wall, x0), w.x0);
      put(offsetof(Wall, y0), w.y0);
      put(offsetof(Wall, x1), w.x1);
      put(offsetof(Wall, y1), w.y1);
      put(offsetof(Wall, material), w.material);
      put(offsetof(Wall, vx), w.vx);
      put(offsetof(Wall, vy), w.vy);
      out.append(bytes, sizeof bytes);
    }
  }
};

struct Reader {
  const std::string& in;
  std::size_t pos = 0;
  std::string file;
  void need(std::size_t n) {
    if (pos + n > in.size()) throw std::runtime_error(file + ": checkpoint is truncated");
  }
  template <class T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
  }
  // A bool or an enum is read through its integer and checked: copying any other byte
  // pattern into one is undefined behaviour (UBSan on an edited checkpoint: "load of value
  // 255, which is not a valid value for type 'bool'").
  void pod(bool& v) {
    std::uint8_t byte = 0;
    pod(byte);
    if (byte > 1) throw std::runtime_error(file + ": checkpoint is corrupt (a flag is not 0 or 1)");
    v = byte == 1;
  }
  void pod(DampingMode& v) {
    std::underlying_type_t<DampingMode> code = 0;
    pod(code);
    if (code < 0 || code > static_cast<decltype(code)>(DampingMode::local_mean))
      throw std::runtime_error(file + ": checkpoint is corrupt (unknown damping mode " +
                               std::to_string(code) + ")");
    v = static_cast<DampingMode>(code);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (in.size() - pos) / sizeof(T)) throw std::runtime_error(file + ": checkpoint is corrupt");
    v.resize(n);
    if (n) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(in.data() + pos, n);
    pos += n;
  }
};

template <class IO, class Impl>
void transfer(IO& io, Impl& m, std::uint32_t version) {
  auto& o = m.opt;
  io.pod(o.gravity_x); io.pod(o.gravity_y); io.pod(o.time_step_safety); io.pod(o.time_step_s);
  io.pod(o.damping); io.pod(o.damping_coefficient); io.pod(o.contact_damping_ratio);
  io.pod(o.density_scaling); io.pod(o.regulation); io.pod(o.regulation_smoothing_passes);
  io.pod(o.regulation_correction_passes); io.pod(o.regulation_interval);
  io.pod(o.plastic_overlap_cap); io.pod(o.porosity_n0); io.pod(o.rotations);
  io.pod(o.verlet_skin_m); io.pod(o.threads); io.pod(o.seed);
  auto& s = m.s;
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.radius, &s.ux, &s.uy, &s.sxx, &s.syy, &s.sxy, &s.omega})
    io.vec(*v);
  io.vec(s.material); io.vec(s.tag); io.vec(s.id);
  for (auto* v : {&m.inv_mass, &m.grav_mass, &m.area, &m.x_ref, &m.y_ref, &m.wall_ft, &m.wall_dp,
                  &m.ft, &m.dp, &m.wall_shift_x, &m.wall_shift_y})
    io.vec(*v);
  io.vec(m.list_slot); io.vec(m.wall_id); io.vec(m.bonded); io.vec(m.index_of_id);
  io.vec(m.nl.row_start); io.vec(m.nl.partner); io.vec(m.nl.first); io.vec(m.nl.col_start);
  io.vec(m.nl.col_pair);
  io.vec(m.walls); io.vec(m.wall_forces);
  io.pod(m.next_id); io.pod(m.dt); io.pod(m.time); io.pod(m.steps); io.pod(m.skin);
  io.pod(m.need_rebuild); io.pod(m.rebuilds); io.pod(m.affine); io.pod(m.rng);
  io.pod(m.wall_time); io.pod(m.regulated_fraction);
  if (version >= 2) {
    io.pod(o.contact_friction); io.pod(o.rolling_resistance);
    io.vec(m.mr);
  }
}

bool finite_all(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

/// What is wrong with a loaded state that passed its checksum, "" if nothing: every array
/// its size, every index in range, every number that is used as one finite. A file whose
/// checksum was recomputed after editing it (or one written by a broken build) crashed the
/// engine, or made it loop, on an index out of range (helper qa).
std::string structural_problem(const Simulation::Impl& m) {
  const auto& s = m.s;
  const std::size_t n = s.size(), nw = m.walls.size(), nm = m.materials.size();
  for (const auto* v : {&s.y, &s.vx, &s.vy, &s.radius, &s.ux, &s.uy, &s.sxx, &s.syy, &s.sxy,
                        &s.omega, &m.grav_mass, &m.area, &m.x_ref, &m.y_ref})
    if (v->size() != n) return "a particle array has the wrong length";
  if (s.material.size() != n || s.tag.size() != n || s.id.size() != n)
    return "a particle array has the wrong length";
  if (m.wall_ft.size() != n * kWallSlots || m.wall_dp.size() != n * kWallSlots ||
      m.wall_shift_x.size() != nw || m.wall_shift_y.size() != nw)
    return "a wall array has the wrong length";
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.ux, &s.uy, &s.sxx, &s.syy, &s.sxy, &s.omega,
                        &m.inv_mass, &m.grav_mass, &m.x_ref, &m.y_ref, &m.wall_ft, &m.wall_dp,
                        &m.ft, &m.dp, &m.mr, &m.wall_shift_x, &m.wall_shift_y})
    if (!finite_all(*v)) return "a position, velocity, force or history value is not finite";
  for (std::size_t i = 0; i < n; ++i) {
    if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i])) return "a radius is not positive";
    if (!(m.area[i] > 0.0) || !std::isfinite(m.area[i])) return "a particle area is not positive";
    if (!(m.inv_mass[i] >= 0.0)) return "an inverse mass is negative";
    if (s.material[i] >= nm) return "a particle's material is not in the material table";
  }
  for (std::size_t q = 0; q < n * kWallSlots; ++q)
    if (m.wall_id[q] < -1 || (m.wall_id[q] >= 0 && static_cast<std::size_t>(m.wall_id[q]) >= nw))
      return "a wall contact names no wall";
  for (const auto& w : m.walls) {
    if (w.material >= nm) return "a wall's material is not in the material table";
    for (double v : {w.x0, w.y0, w.x1, w.y1, w.vx, w.vy})
      if (!std::isfinite(v)) return "a wall's geometry or velocity is not finite";
  }
  if (!(m.dt > 0.0) || !std::isfinite(m.dt) || !std::isfinite(m.time) || !(m.skin >= 0.0) ||
      !std::isfinite(m.skin))
    return "the time step, time or skin is not valid";
  // ids: each particle's id is below next_id and maps back to it
  if (m.index_of_id.size() != m.next_id) return "the id table does not match next_id";
  for (std::size_t i = 0; i < n; ++i)
    if (s.id[i] >= m.index_of_id.size() || m.index_of_id[s.id[i]] != i) return "the id table does not match the particles";
  for (const std::uint32_t k : m.index_of_id)
    if (k != kNone && k >= n) return "the id table names no particle";
  // the neighbour list: rows and columns ordered, every index in range
  const auto& nl = m.nl;
  if (nl.row_start.empty()) {
    if (!nl.partner.empty() || !nl.first.empty() || !nl.col_pair.empty()) return "a neighbour list without rows";
    return "";
  }
  const std::size_t rows = nl.row_start.size() - 1, np = nl.partner.size();
  if (nl.first.size() != np || nl.col_pair.size() != np || nl.col_start.size() != rows + 1 ||
      nl.row_start.front() != 0 || nl.col_start.front() != 0 || nl.col_start.back() != np)
    return "the neighbour list's arrays do not fit together";
  for (std::size_t i = 0; i < rows; ++i)
    if (nl.row_start[i] > nl.row_start[i + 1] || nl.col_start[i] > nl.col_start[i + 1])
      return "the neighbour list's rows are not in order";
  for (std::size_t k = 0; k < np; ++k)
    if (nl.partner[k] >= rows || nl.first[k] >= rows || nl.col_pair[k] >= np)
      return "the neighbour list names a particle or pair out of range";
  return "";
}

}  // namespace

void Simulation::save_checkpoint(const std::string& path) const {
  state();  // brings the particle stresses up to date, so a loaded state has them too
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.pod(kVersion);
  w.pod<std::uint64_t>(impl_->materials.size());
  for (const auto& mat : impl_->materials) {
    w.str(mat.name);
    w.pod(mat.friction_angle_deg); w.pod(mat.cohesion_pa); w.pod(mat.density_kg_m3);
    w.pod(mat.normal_stiffness_pa); w.pod(mat.tangential_stiffness_ratio);
  }
  transfer(w, *impl_, kVersion);
  const std::uint64_t sum = fnv1a(w.out);
  w.pod(sum);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot write checkpoint (" + std::strerror(errno) + ")");
    f.write(w.out.data(), static_cast<std::streamsize>(w.out.size()));
    f.flush();
    if (!f) {
      // the system's reason (e.g. no space left on device), and no partial file left holding
      // the last free space (helper qa)
      const std::string why = std::strerror(errno);
      f.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write checkpoint (" + why + ")");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot move checkpoint into place");
  }
}

Simulation Simulation::load_checkpoint(const std::string& path) {
  // A regular file only: /dev/zero or /dev/urandom given as a state was read until memory
  // ran out, and a FIFO without a writer blocked (helper qa).
  {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
      throw std::runtime_error(path + ": not a regular file (a checkpoint is a file written by smear)");
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot read checkpoint");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof kMagic + 12 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": not an SDEM checkpoint");
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (fnv1a(std::string_view(bytes).substr(0, bytes.size() - 8)) != stored)
    throw std::runtime_error(path + ": checkpoint checksum mismatch: the file is truncated or altered");
  Reader r{bytes, sizeof kMagic, path};
  std::uint32_t version = 0;
  r.pod(version);
  if (version < 1 || version > kVersion)
    throw std::runtime_error(path + ": checkpoint version " + std::to_string(version) +
                             " (this build reads 1 to " + std::to_string(kVersion) + ")");
  auto impl = std::make_unique<Impl>();
  std::uint64_t nm = 0;
  r.pod(nm);
  if (nm == 0 || nm > 65535) throw std::runtime_error(path + ": checkpoint is corrupt");
  impl->materials.resize(nm);
  for (auto& mat : impl->materials) {
    r.str(mat.name);
    r.pod(mat.friction_angle_deg); r.pod(mat.cohesion_pa); r.pod(mat.density_kg_m3);
    r.pod(mat.normal_stiffness_pa); r.pod(mat.tangential_stiffness_ratio);
  }
  transfer(r, *impl, version);
  if (r.pos + 8 != bytes.size()) throw std::runtime_error(path + ": checkpoint is corrupt");
  Impl& m = *impl;
  const std::size_t n = m.s.size();
  try {
    m.opt.validate();
    for (const auto& mat : m.materials) mat.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": checkpoint holds invalid settings: " + e.what());
  }
  // Between a particle addition or removal and the next step the neighbour list still
  // describes the old particles (need_rebuild; list_slot maps each particle to its old row,
  // and the next step's rebuild carries the contact history over): such a list may have
  // any particle count, but it must hold together.
  const std::size_t list_n = m.nl.row_start.empty() ? 0 : m.nl.row_start.size() - 1;
  bool list_ok = m.nl.row_start.empty() ? m.nl.partner.empty()
                                        : (m.need_rebuild || list_n == n) &&
                                              m.nl.row_start.back() == m.nl.partner.size();
  for (const std::uint32_t slot : m.list_slot)
    if (slot != kNone && slot >= list_n) list_ok = false;
  if (m.inv_mass.size() != n || m.wall_id.size() != n * kWallSlots || m.list_slot.size() != n ||
      !list_ok || m.ft.size() != m.nl.partner.size() || m.dp.size() != m.nl.partner.size() ||
      m.bonded.size() != m.nl.partner.size() || m.wall_forces.size() != m.walls.size() ||
      m.mr.size() != m.rolling_moment_pairs())
    throw std::runtime_error(path + ": checkpoint is inconsistent");
  if (const std::string why = structural_problem(m); !why.empty())
    throw std::runtime_error(path + ": checkpoint is inconsistent (" + why + ")");
  m.resolve_threads();
  // Scratch arrays: sized, recomputed at the next step.
  m.resize_particle_arrays(n);
  m.recompute_params();
  const std::size_t np = m.nl.partner.size();
  m.touching.assign(np, 0);
  m.pc.assign(np, {});
  m.fn_damp.assign(np, 0.0);
  m.build_adjacency();
  m.collect_wall_particles();
  // The saved particle stresses are those of the saved step (save_checkpoint refreshes
  // them); the contact arrays they came from are recomputed at the next step.
  m.stress_stale = false;
  return Simulation(std::move(impl));
}

}  // namespace smear::sdem
