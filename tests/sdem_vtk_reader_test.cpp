// read_vtp (vtk_reader.hpp): a snapshot written by write_vtp reads back with the measured
// fields exact, and every broken file is refused with a message naming the file and the
// fault, never a crash.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "smear/sdem/vtk_reader.hpp"
#include "smear/sdem/vtk_writer.hpp"

namespace fs = std::filesystem;
using smear::sdem::ParticleState;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SMEAR_BINARY_DIR) / "test-scratch" / "vtk_reader";
  fs::create_directories(dir);
  return dir / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Three discs with values that 9 significant digits would round (1/3, 1e-7 + π·1e-17, ...).
ParticleState three_discs() {
  ParticleState s;
  s.push_back(1.0 / 3.0, -0.123456789012345678, 0.0012650000000000001, 2, 7);
  s.push_back(0.30000000000000004, 2.0 / 7.0, 0.0019999999999999996, 3, 65535);
  s.push_back(-1e-300, 5e-7 + 3.14159e-17, 1e-3 / 3.0, 0, 0);
  s.ux = {1.0 / 7.0, -2.5e-5, 0.1 + 0.2};
  s.uy = {-1.0 / 9.0, 4.4e-9, -0.0};
  s.vx = {0.5, -1e-3, 2.0};
  s.vy = {0.25, 7.0, -3.0};
  s.sxx = {-1000.5, -20.25, 0.0};
  s.syy = {-999.0, -10.0, 1.5};
  s.sxy = {3.0, 0.0, -4.0};
  s.id = {42, 7, 4294967295u};
  return s;
}

/// read_vtp's message for `text` written as a file, or "" when it reads.
std::string refusal_of(const std::string& text, const std::string& name = "bad.vtp") {
  const fs::path p = scratch(name);
  std::ofstream(p, std::ios::trunc) << text;
  try {
    smear::sdem::read_vtp(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VtkReader, ASnapshotReadsBackWithPositionsRadiiAndDisplacementsExact) {
  const ParticleState s = three_discs();
  const fs::path p = scratch("three.vtp");
  smear::sdem::write_vtp(s, p.string());
  const ParticleState r = smear::sdem::read_vtp(p.string());
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r.x[i], s.x[i]);
    EXPECT_EQ(r.y[i], s.y[i]);
    EXPECT_EQ(r.radius[i], s.radius[i]);
    EXPECT_EQ(r.ux[i], s.ux[i]);
    EXPECT_EQ(r.uy[i], s.uy[i]);
    EXPECT_EQ(r.tag[i], s.tag[i]);
    EXPECT_EQ(r.material[i], s.material[i]);
    EXPECT_EQ(r.id[i], s.id[i]);
    // the rest to the writer's 9 significant digits
    EXPECT_NEAR(r.vx[i], s.vx[i], 1e-8 * std::abs(s.vx[i]));
    EXPECT_NEAR(r.vy[i], s.vy[i], 1e-8 * std::abs(s.vy[i]));
    EXPECT_NEAR(r.sxx[i], s.sxx[i], 1e-8 * std::abs(s.sxx[i]));
    EXPECT_NEAR(r.syy[i], s.syy[i], 1e-8 * std::abs(s.syy[i]));
    EXPECT_NEAR(r.sxy[i], s.sxy[i], 1e-8 * std::abs(s.sxy[i]));
    EXPECT_EQ(r.omega[i], 0.0);
  }
}

TEST(VtkReader, AnEmptyStateReadsBackEmpty) {
  const fs::path p = scratch("empty.vtp");
  smear::sdem::write_vtp(ParticleState{}, p.string());
  EXPECT_EQ(smear::sdem::read_vtp(p.string()).size(), 0u);
}

TEST(VtkReader, BrokenFilesAreRefusedNamingTheFileAndTheFault) {
  const fs::path good = scratch("good.vtp");
  smear::sdem::write_vtp(three_discs(), good.string());
  const std::string text = slurp(good);
  auto replaced = [&](const std::string& what, const std::string& with) {
    std::string t = text;
    const auto at = t.find(what);
    EXPECT_NE(at, std::string::npos) << what;
    if (at != std::string::npos) t.replace(at, what.size(), with);
    return t;
  };
  auto expect_refused = [&](const std::string& file_text, const std::string& says) {
    const std::string why = refusal_of(file_text);
    EXPECT_NE(why.find("bad.vtp: "), std::string::npos) << why;
    EXPECT_NE(why.find(says), std::string::npos) << why;
  };
  {
    const std::string why = [] {
      try {
        smear::sdem::read_vtp(scratch("does-not-exist.vtp").string());
      } catch (const std::runtime_error& e) {
        return std::string(e.what());
      }
      return std::string();
    }();
    EXPECT_NE(why.find("does-not-exist.vtp: cannot open"), std::string::npos) << why;
  }
  expect_refused("", "not a VTK PolyData");
  expect_refused("{\"schema\": \"smear-sdem-result/1\"}", "not a VTK PolyData");
  expect_refused(replaced("type=\"PolyData\"", "type=\"UnstructuredGrid\""), "not a VTK PolyData");
  expect_refused(replaced("NumberOfPoints=\"3\"", "NumberOfPoints=\"4\""), "holds 9 values, not the 12");
  expect_refused(replaced("NumberOfPoints=\"3\"", "NumberOfPoints=\"99999999999999999999\""), "NumberOfPoints");
  expect_refused(replaced("NumberOfPoints=\"3\"", "NumberOfPoints=\"-1\""), "NumberOfPoints");
  expect_refused(replaced("Name=\"radius\" NumberOfComponents=\"1\" format=\"ascii\"",
                          "Name=\"radius\" NumberOfComponents=\"1\" format=\"binary\""),
                 "format \"binary\"");
  expect_refused(replaced("Name=\"displacement\"", "Name=\"shift\""), "no DataArray \"displacement\"");
  expect_refused(replaced("Name=\"tag\" NumberOfComponents=\"1\"", "Name=\"tag\" NumberOfComponents=\"3\""),
                 "holds 3 values, not the 9");
  expect_refused(replaced("Name=\"radius\" NumberOfComponents=\"1\"", "Name=\"radius\" NumberOfComponents=\"0\""),
                 "NumberOfComponents \"0\"");
  expect_refused(text.substr(0, text.size() / 2), "");  // cut anywhere: refused, not a crash
  // values: not a number, not finite, a radius not positive, a tag beyond 16 bits
  const auto radius_at = text.find('\n', text.find("Name=\"radius\"")) + 1;
  std::string t = text;
  t.insert(radius_at, "x");
  expect_refused(t, "DataArray \"radius\": value 1 (\"x");
  t = text;
  t.insert(radius_at, "nan ");
  expect_refused(t, "is not a finite number");
  t = text;
  t.insert(radius_at, "-");
  expect_refused(t, "not positive");
  expect_refused(replaced(" 65535 ", " 65536 "), "DataArray \"tag\": point 1 has 65536");
  expect_refused(replaced("Name=\"speed\"", "Name=\"radius\""), "two DataArrays named \"radius\"");
  // a NUL byte in a value is shown as '?', and the message goes on past it (it was cut there)
  t = text;
  t.insert(radius_at, std::string("x\0y", 3));
  {
    const std::string why = refusal_of(t);
    EXPECT_EQ(why.find('\0'), std::string::npos);
    EXPECT_NE(why.find("(\"x?y"), std::string::npos) << why;
    EXPECT_NE(why.find("is not a finite number"), std::string::npos) << why;
  }
  // not a regular file: a FIFO would block the read forever
  const fs::path fifo = scratch("fifo.vtp");
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    smear::sdem::read_vtp(fifo.string());
    ADD_FAILURE() << "a FIFO was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fifo.vtp: not a regular file"), std::string::npos) << e.what();
  }
  fs::remove(fifo);
  // every prefix of the file: refused or read, never a crash
  for (std::size_t n = 0; n < text.size(); n += 97) (void)refusal_of(text.substr(0, n), "prefix.vtp");
}
