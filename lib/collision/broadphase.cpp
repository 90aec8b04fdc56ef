#include "collision/broadphase.h"

#include <bit>
#include <cmath>

namespace guidesim::collision {

void Broadphase::BuildGrid(const std::vector<int>& items, const std::vector<Vec3>& lo,
                           const std::vector<Vec3>& hi) {
  const size_t n = items.size();
  extents_.resize(n);
  for (size_t k = 0; k < n; ++k) extents_[k] = (hi[items[k]] - lo[items[k]]).maxCoeff();
  std::nth_element(extents_.begin(), extents_.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   extents_.end());
  double cell = 2 * extents_[n / 2];
  if (!(cell > 1e-6)) cell = 1;
  const double inv = 1 / cell;
  cells_.resize(n);
  large_.clear();
  size_t total = 0;
  for (size_t k = 0; k < n; ++k) {
    const int g = items[k];
    Cells& c = cells_[k];
    double count = 1;
    for (int a = 0; a < 3; ++a) {
      // A non-finite bound (a body that blew up; the world's guard stops it) spans all
      // cells, so it goes to the large list instead of a cast of NaN to int.
      const double fl = std::floor(lo[g][a] * inv), fh = std::floor(hi[g][a] * inv);
      const double l = std::isfinite(fl) ? std::clamp(fl, -1e6, 1e6) : -1e6;
      const double h = std::isfinite(fh) ? std::clamp(fh, -1e6, 1e6) : 1e6;
      c.lo[a] = static_cast<int>(l);
      c.hi[a] = static_cast<int>(h);
      count *= h - l + 1;
    }
    if (count > 64) {
      large_.push_back(static_cast<int>(k));
      c.hi[0] = c.lo[0] - 1;  // no cells
    } else {
      total += static_cast<size_t>(count);
    }
  }
  size_t cap = 16;
  while (cap < 2 * total) cap *= 2;
  shift_ = 64 - std::countr_zero(cap);
  table_.assign(cap, {~uint64_t{0}, -1});
  entries_.clear();
  for (size_t k = 0; k < n; ++k) {
    const Cells& c = cells_[k];
    for (int x = c.lo[0]; x <= c.hi[0]; ++x) {
      for (int y = c.lo[1]; y <= c.hi[1]; ++y) {
        for (int z = c.lo[2]; z <= c.hi[2]; ++z) {
          const uint64_t key = CellKey(x, y, z);
          Slot& sl = SlotOf(key);
          sl.key = key;
          entries_.push_back({static_cast<int>(k), sl.head});
          sl.head = static_cast<int>(entries_.size()) - 1;
        }
      }
    }
  }
}

void Broadphase::SortPairs(size_t geom_count) {
  const size_t ng = geom_count;
  bucket_.assign(ng + 1, 0);
  for (uint64_t p : pairs_) ++bucket_[(p >> 32) + 1];
  for (size_t i = 0; i < ng; ++i) bucket_[i + 1] += bucket_[i];
  sorted_pairs_.resize(pairs_.size());
  for (uint64_t p : pairs_) sorted_pairs_[bucket_[p >> 32]++] = p;
  // bucket_[i] is now the end of first index i.
  size_t begin = 0;
  for (size_t i = 0; i < ng; ++i) {
    const size_t end = bucket_[i];
    if (end - begin > 1) {
      std::sort(sorted_pairs_.begin() + static_cast<std::ptrdiff_t>(begin),
                sorted_pairs_.begin() + static_cast<std::ptrdiff_t>(end));
    }
    begin = end;
  }
  pairs_.swap(sorted_pairs_);
}

}  // namespace guidesim::collision
