#pragma once
// Internal to lib/collision: the broadphase. It finds the candidate pairs of a query, the
// geometries whose world boxes overlap, with a uniform hash grid, and keeps them within the
// query's budget of pairs. The pairs are sorted at the end, so neither the hash layout nor
// the order of discovery ever shows in the contacts.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "math/types.h"

namespace guidesim::collision {

class Broadphase {
 public:
  // Starts a query: no pairs, a budget of `max_pairs`.
  void Reset(size_t max_pairs) {
    pairs_.clear();
    overflow_ = false;
    max_pairs_ = max_pairs;
  }

  // Adds the pairs (i, j) of `items` (geometry indices, ascending) whose boxes [lo, hi]
  // (indexed by geometry) overlap and for which accept(i, j) is true. A uniform hash grid
  // with cells twice the median box size: each pair is reported from the one cell holding
  // the low corner of the two boxes' overlap; boxes spanning more than 64 cells are tested
  // against everything. Stops when the budget runs out.
  template <class Accept>
  void GridPairs(const std::vector<int>& items, const std::vector<Vec3>& lo,
                 const std::vector<Vec3>& hi, Accept accept);

  // Adds the pair (min(i, j), max(i, j)), or marks the budget as run out.
  void AddPair(int i, int j) {
    const uint32_t a = static_cast<uint32_t>(std::min(i, j));
    const uint32_t b = static_cast<uint32_t>(std::max(i, j));
    if (pairs_.size() >= max_pairs_) {
      overflow_ = true;
      return;
    }
    pairs_.push_back(uint64_t{a} << 32 | b);
  }

  // Sorts the pairs by (first, second), both below `geom_count`: a counting sort on the
  // first index, then the few pairs of each first index by the second.
  void SortPairs(size_t geom_count);

  // True when a pair was refused because the budget had run out.
  bool overflow() const { return overflow_; }
  size_t max_pairs() const { return max_pairs_; }
  // The pairs, each (first << 32 | second) with first < second.
  const std::vector<uint64_t>& pairs() const { return pairs_; }
  void ClearPairs() { pairs_.clear(); }

  static int First(uint64_t pair) { return static_cast<int>(pair >> 32); }
  static int Second(uint64_t pair) { return static_cast<int>(pair & 0xffffffffu); }
  static bool Overlap(const std::vector<Vec3>& lo, const std::vector<Vec3>& hi, int i, int j) {
    return !((lo[j].array() > hi[i].array()).any() || (hi[j].array() < lo[i].array()).any());
  }

 private:
  struct Cells {
    int lo[3], hi[3];
  };
  struct Slot {
    uint64_t key;
    int head;
  };
  struct Entry {
    int item, next;
  };

  static uint64_t CellKey(int x, int y, int z) {
    auto u = [](int v) { return static_cast<uint64_t>(static_cast<uint32_t>(v)) & 0x1fffff; };
    return (u(x) << 42) | (u(y) << 21) | u(z);
  }
  // Fills cells_ (and large_) for `items` and the hash table of the cells they cover.
  void BuildGrid(const std::vector<int>& items, const std::vector<Vec3>& lo,
                 const std::vector<Vec3>& hi);
  Slot& SlotOf(uint64_t key) {
    size_t h = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
    while (table_[h].key != key && table_[h].head >= 0) h = (h + 1) & (table_.size() - 1);
    return table_[h];
  }

  std::vector<uint64_t> pairs_;
  size_t max_pairs_ = 0;   // this query's budget of candidate pairs
  bool overflow_ = false;  // the budget ran out
  // Per-query buffers, reused.
  std::vector<Cells> cells_;  // per item
  std::vector<double> extents_;
  std::vector<int> large_;  // items spanning too many cells: tested against all
  std::vector<Slot> table_;
  int shift_ = 0;
  std::vector<Entry> entries_;
  std::vector<uint64_t> sorted_pairs_;
  std::vector<int> bucket_;
};

template <class Accept>
void Broadphase::GridPairs(const std::vector<int>& items, const std::vector<Vec3>& lo,
                           const std::vector<Vec3>& hi, Accept accept) {
  const size_t n = items.size();
  if (n < 2) return;
  BuildGrid(items, lo, hi);
  for (size_t k = 0; k < n && !overflow_; ++k) {
    const Cells& c = cells_[k];
    const int i = items[k];
    for (int x = c.lo[0]; x <= c.hi[0]; ++x) {
      for (int y = c.lo[1]; y <= c.hi[1]; ++y) {
        for (int z = c.lo[2]; z <= c.hi[2]; ++z) {
          for (int e = SlotOf(CellKey(x, y, z)).head; e >= 0; e = entries_[e].next) {
            const int kj = entries_[e].item;
            if (kj <= static_cast<int>(k)) continue;
            const Cells& d = cells_[kj];
            if (std::max(c.lo[0], d.lo[0]) != x || std::max(c.lo[1], d.lo[1]) != y ||
                std::max(c.lo[2], d.lo[2]) != z) {
              continue;
            }
            const int j = items[kj];
            if (Overlap(lo, hi, i, j) && accept(i, j)) AddPair(i, j);
          }
        }
      }
    }
  }
  for (size_t l = 0; l < large_.size() && !overflow_; ++l) {
    const int kl = large_[l];
    const int i = items[kl];
    for (size_t k = 0; k < n; ++k) {
      const bool other_large = cells_[k].hi[0] < cells_[k].lo[0];
      if (static_cast<int>(k) == kl || (other_large && static_cast<int>(k) < kl)) continue;
      const int j = items[k];
      if (Overlap(lo, hi, i, j) && accept(i, j)) AddPair(i, j);
    }
  }
}

}  // namespace guidesim::collision
