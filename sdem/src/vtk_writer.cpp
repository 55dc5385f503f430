// VTK PolyData XML writer (ASCII) for particle states and walls.
#include "smear/sdem/vtk_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace smear::sdem {
namespace {

void commit(const std::string& text, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot write VTK file");
    f << text;
    if (!f) throw std::runtime_error(path + ": cannot write VTK file");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot move VTK file into place");
  }
}

template <class F>
void array(std::ostringstream& o, const char* name, int components, std::size_t n, F value,
           const char* type = "Float64") {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << name
    << "\" NumberOfComponents=\"" << components << "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    value(o, i);
    o << ((i + 1) % 6 == 0 ? "\n" : " ");
  }
  o << "\n        </DataArray>\n";
}

}  // namespace

void write_vtp(const ParticleState& s, const std::string& path) {
  const std::size_t n = s.size();
  std::ostringstream o;
  o.precision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <PolyData>\n    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  // what the smear measurement reads (positions, radii, displacements) to 17 significant
  // digits, the doubles exactly, so that `smear sdem measure` re-measures a snapshot as the
  // run measured it (vtk_reader.hpp); the rest to 9
  o.precision(17);
  o << "      <Points>\n";
  array(o, "Points", 3, n, [&](auto& os, std::size_t i) { os << s.x[i] << ' ' << s.y[i] << " 0"; });
  o << "      </Points>\n      <PointData Scalars=\"radius\">\n";
  array(o, "radius", 1, n, [&](auto& os, std::size_t i) { os << s.radius[i]; });
  array(o, "displacement", 3, n, [&](auto& os, std::size_t i) { os << s.ux[i] << ' ' << s.uy[i] << " 0"; });
  o.precision(9);
  array(o, "velocity", 3, n, [&](auto& os, std::size_t i) { os << s.vx[i] << ' ' << s.vy[i] << " 0"; });
  array(o, "speed", 1, n, [&](auto& os, std::size_t i) { os << std::hypot(s.vx[i], s.vy[i]); });
  array(o, "stress", 3, n, [&](auto& os, std::size_t i) { os << s.sxx[i] << ' ' << s.syy[i] << ' ' << s.sxy[i]; });
  array(o, "mean_stress_p", 1, n, [&](auto& os, std::size_t i) { os << s.mean_stress_pa(i); });
  array(o, "material", 1, n, [&](auto& os, std::size_t i) { os << s.material[i]; }, "UInt16");
  array(o, "tag", 1, n, [&](auto& os, std::size_t i) { os << s.tag[i]; }, "UInt16");
  array(o, "id", 1, n, [&](auto& os, std::size_t i) { os << s.id[i]; }, "UInt32");
  o << "      </PointData>\n      <Verts>\n";
  array(o, "connectivity", 1, n, [&](auto& os, std::size_t i) { os << i; }, "Int64");
  array(o, "offsets", 1, n, [&](auto& os, std::size_t i) { os << i + 1; }, "Int64");
  o << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  commit(o.str(), path);
}

void write_walls_vtp(const std::vector<Wall>& walls, const std::string& path) {
  const std::size_t n = walls.size();
  std::ostringstream o;
  o.precision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <PolyData>\n    <Piece NumberOfPoints=\"" << 2 * n << "\" NumberOfVerts=\"0\" NumberOfLines=\""
    << n << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <Points>\n";
  array(o, "Points", 3, n, [&](auto& os, std::size_t i) {
    os << walls[i].x0 << ' ' << walls[i].y0 << " 0 " << walls[i].x1 << ' ' << walls[i].y1 << " 0";
  });
  o << "      </Points>\n      <CellData>\n";
  array(o, "material", 1, n, [&](auto& os, std::size_t i) { os << walls[i].material; }, "UInt16");
  o << "      </CellData>\n      <Lines>\n";
  array(o, "connectivity", 1, n, [&](auto& os, std::size_t i) { os << 2 * i << ' ' << 2 * i + 1; }, "Int64");
  array(o, "offsets", 1, n, [&](auto& os, std::size_t i) { os << 2 * i + 2; }, "Int64");
  o << "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  commit(o.str(), path);
}

}  // namespace smear::sdem
