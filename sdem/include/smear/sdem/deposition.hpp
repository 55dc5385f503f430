// Geometric "drop and roll" deposition of discs into a box: a dense, nearly static initial
// packing, so that settling under gravity (packing.hpp settle()) only has to relax the
// contacts instead of letting a loose column fall (which costs ~T_fall/dt steps whatever
// the density scaling, because the fall is driven by gravity, not by the boundary).
//
// Method (Visscher & Bolsterli 1972, Nature 239, 504, in 2D): discs are taken in random
// order; each is dropped vertically at a random x until it touches the floor or a placed
// disc, then rolls downhill over the disc it rests on (keeping contact) until it is
// supported from both sides (two discs, a disc and the floor, or a disc and a wall) or
// falls off the side and drops again. No overlaps beyond round-off.
#pragma once

#include <atomic>
#include <cstddef>

#include "smear/sdem/packing.hpp"
#include "smear/sdem/state.hpp"

namespace smear::sdem {

/// Deposits `options.target_count` discs (radii from options.distribution, seeded by
/// options.seed) into [0, options.box_width_m] above y = 0. Particles at rest, material
/// options.material, tag 0. Throws std::invalid_argument for a zero count or bad radii.
/// `placed`, when given, counts the discs placed so far (relaxed stores; another thread may
/// read it for progress reports). The packing does not depend on it.
ParticleState deposit_packing(const PackingOptions& options,
                              std::atomic<std::size_t>* placed = nullptr);

}  // namespace smear::sdem
