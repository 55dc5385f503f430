// Neighbour search: a cell grid and a Verlet half list with a skin (docs/design/SDEM.md §1). Knows
// nothing of forces. Pairs (i, j) with i < j and |xi − xj| < ri + rj + skin are listed in
// row i (CSR), partners in increasing order (`first` repeats i per pair); a transposed index lists, for each j, the
// pairs in which it is the second particle. Both orders are fixed by the particle order,
// so sums over them do not depend on the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace smear::sdem {

struct NeighbourList {
  std::vector<std::uint32_t> row_start;  ///< size n+1: pairs of i are [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;    ///< j of each pair
  std::vector<std::uint32_t> first;      ///< i of each pair
  std::vector<std::uint32_t> col_start;  ///< size n+1: transposed rows
  std::vector<std::uint32_t> col_pair;   ///< pair indices in which the particle is j, increasing i

  std::size_t pairs() const { return partner.size(); }
  /// Rebuilds the list for positions x, y and radii r (cell size 2·r_max + skin).
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<double>& r, double skin, int threads);
};

/// A permutation of 0..n−1 that orders particles along a Morton (Z) curve of cells of
/// size `cell` (stable: ties keep their order). Used to re-sort particles for locality.
std::vector<std::uint32_t> morton_order(const std::vector<double>& x,
                                        const std::vector<double>& y, double cell);

}  // namespace smear::sdem
