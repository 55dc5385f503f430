#include "smear/sdem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

namespace smear::sdem {
namespace {

std::uint64_t spread_bits(std::uint32_t v) {
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

}  // namespace

std::vector<std::uint32_t> morton_order(const std::vector<double>& x,
                                        const std::vector<double>& y, double cell) {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  const double x0 = *std::min_element(x.begin(), x.end());
  const double y0 = *std::min_element(y.begin(), y.end());
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    // clamped: a cast of a value beyond the type's range would be undefined
    const auto cx = static_cast<std::uint32_t>(std::clamp((x[i] - x0) / cell, 0.0, 4294967295.0));
    const auto cy = static_cast<std::uint32_t>(std::clamp((y[i] - y0) / cell, 0.0, 4294967295.0));
    key[i] = spread_bits(cx) | (spread_bits(cy) << 1);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

void NeighbourList::build(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& r, double skin, int threads) {
  const std::size_t n = x.size();
  row_start.assign(n + 1, 0);
  partner.clear();
  first.clear();
  col_start.assign(n + 1, 0);
  col_pair.clear();
  if (n == 0) return;
  const double r_max = *std::max_element(r.begin(), r.end());
  const double cell = 2.0 * r_max + skin;
  double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  // Cell coordinates, clamped so that a huge extent cannot overflow (a clamped far cell only
  // gathers more candidates; the distance test below decides).
  constexpr double kMaxCells = 1u << 30;
  const long ncx = static_cast<long>(std::min(kMaxCells, (xmax - xmin) / cell)) + 1;
  const long ncy = static_cast<long>(std::min(kMaxCells, (ymax - ymin) / cell)) + 1;
  // A dense grid (one slot per cell) while it is at most a few times the particle count;
  // a sparse one (the occupied cells, sorted, found by binary search) for scattered
  // particles: two discs 100 m apart needed a grid of 10^10 cells (bad_alloc; found by
  // helper qa). Either gives the same candidates, so the same list.
  const bool dense = static_cast<double>(ncx) * static_cast<double>(ncy) <= 4.0 * static_cast<double>(n) + 4096.0;
  std::vector<std::uint64_t> cell_of(n);  // cy·ncx + cx
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(ncx - 1, static_cast<long>(std::min(kMaxCells, (x[i] - xmin) / cell)));
    const long cy = std::min(ncy - 1, static_cast<long>(std::min(kMaxCells, (y[i] - ymin) / cell)));
    cell_of[i] = static_cast<std::uint64_t>(cy) * static_cast<std::uint64_t>(ncx) + static_cast<std::uint64_t>(cx);
  }
  std::vector<std::uint32_t> cell_items(n);
  std::vector<std::uint32_t> cell_start;  // dense: per cell; sparse: per occupied cell
  std::vector<std::uint64_t> occupied;    // sparse: the occupied cells' cell_of, increasing
  if (dense) {
    cell_start.assign(static_cast<std::size_t>(ncx * ncy) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
    for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  } else {
    std::iota(cell_items.begin(), cell_items.end(), 0u);
    std::stable_sort(cell_items.begin(), cell_items.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return cell_of[a] < cell_of[b]; });
    for (std::size_t k = 0; k < n; ++k) {
      if (occupied.empty() || occupied.back() != cell_of[cell_items[k]]) {
        occupied.push_back(cell_of[cell_items[k]]);
        cell_start.push_back(static_cast<std::uint32_t>(k));
      }
    }
    cell_start.push_back(static_cast<std::uint32_t>(n));
  }
  // Pass 1 counts, pass 2 fills: partners of i sorted increasingly, so the list does not
  // depend on how the rows were split between threads.
  std::vector<std::uint32_t> count(n, 0);
  auto visit = [&](std::size_t i, auto&& emit) {
    const long cx = static_cast<long>(cell_of[i] % static_cast<std::uint64_t>(ncx));
    const long cy = static_cast<long>(cell_of[i] / static_cast<std::uint64_t>(ncx));
    for (long dy = -1; dy <= 1; ++dy) {
      const long yy = cy + dy;
      if (yy < 0 || yy >= ncy) continue;
      for (long dx = -1; dx <= 1; ++dx) {
        const long xx = cx + dx;
        if (xx < 0 || xx >= ncx) continue;
        const auto c = static_cast<std::uint64_t>(yy * ncx + xx);
        std::uint32_t begin, end;
        if (dense) {
          begin = cell_start[c];
          end = cell_start[c + 1];
        } else {
          const auto it = std::lower_bound(occupied.begin(), occupied.end(), c);
          if (it == occupied.end() || *it != c) continue;
          const auto o = static_cast<std::size_t>(it - occupied.begin());
          begin = cell_start[o];
          end = cell_start[o + 1];
        }
        for (std::uint32_t k = begin; k < end; ++k) {
          const std::uint32_t j = cell_items[k];
          if (j <= i) continue;
          const double ddx = x[j] - x[i], ddy = y[j] - y[i];
          const double cut = r[i] + r[j] + skin;
          if (ddx * ddx + ddy * ddy < cut * cut) emit(j);
        }
      }
    }
  };
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long i = 0; i < ln; ++i) {
    std::uint32_t c = 0;
    visit(static_cast<std::size_t>(i), [&](std::uint32_t) { ++c; });
    count[static_cast<std::size_t>(i)] = c;
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + count[i];
  partner.resize(row_start[n]);
  first.resize(row_start[n]);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long i = 0; i < ln; ++i) {
    std::uint32_t k = row_start[static_cast<std::size_t>(i)];
    visit(static_cast<std::size_t>(i), [&](std::uint32_t j) { partner[k++] = j; });
    std::sort(partner.begin() + row_start[static_cast<std::size_t>(i)], partner.begin() + k);
    for (std::uint32_t p = row_start[static_cast<std::size_t>(i)]; p < k; ++p)
      first[p] = static_cast<std::uint32_t>(i);
  }
  // Transposed index (serial counting sort: increasing i within each column).
  for (std::uint32_t p = 0; p < partner.size(); ++p) ++col_start[partner[p] + 1];
  for (std::size_t i = 0; i < n; ++i) col_start[i + 1] += col_start[i];
  col_pair.resize(partner.size());
  std::vector<std::uint32_t> fill(col_start.begin(), col_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t p = row_start[i]; p < row_start[i + 1]; ++p) col_pair[fill[partner[p]]++] = p;
}

}  // namespace smear::sdem
