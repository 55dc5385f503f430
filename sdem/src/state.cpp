#include "smear/sdem/state.hpp"

namespace smear::sdem {

void ParticleState::resize(std::size_t n) {
  const std::size_t old = id.size();
  for (auto* v : {&x, &y, &vx, &vy, &radius, &ux, &uy, &sxx, &syy, &sxy, &omega})
    v->resize(n, 0.0);
  material.resize(n, 0);
  tag.resize(n, 0);
  id.resize(n);
  for (std::size_t i = old; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
}

void ParticleState::push_back(double px, double py, double r, std::uint16_t mat,
                              std::uint16_t colour_tag) {
  id.push_back(static_cast<std::uint32_t>(x.size()));
  x.push_back(px);
  y.push_back(py);
  radius.push_back(r);
  for (auto* v : {&vx, &vy, &ux, &uy, &sxx, &syy, &sxy, &omega}) v->push_back(0.0);
  material.push_back(mat);
  tag.push_back(colour_tag);
}

}  // namespace smear::sdem
