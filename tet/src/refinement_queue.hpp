// SPDX-License-Identifier: MIT
// The max-priority queue of the prioritized Delaunay refinement (thesis Algorithm 5.1): the
// skinny cells by d'(t), the distance from their circumcentre t to the nearest sample.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

namespace skinmesh::tet::detail {

// 16 bytes: the queue holds most of T0's cells at the start, and its pops miss the cache.
struct RefinementEntry {
  double priority;  // d'(t)^2 of the circumcentre t
  std::uint32_t cell;
  std::uint32_t generation;  // the slot's when queued: a stale entry no longer matches
  // Ties broken by cell id, so that the order (and the mesh) is deterministic.
  friend bool operator<(const RefinementEntry& x, const RefinementEntry& y) {
    if (x.priority != y.priority) return x.priority < y.priority;
    return x.cell < y.cell;
  }
};

// Algorithm 5.1's max-priority queue. The entries are kept in buckets by the leading bits of
// their key (d'^2 >= 0, whose bit pattern orders like its value: 16 buckets per doubling), and
// only the highest non-empty bucket is a heap; a bucket below is a heap from the time it was
// reached, a list until then. A pop takes the highest bucket's greatest entry, so the pops are
// exactly those of one heap of all the entries (same key, same bucket), and the mesh is the
// same. One heap of everything, hundreds of thousands of 16-byte entries (T0's skinny cells
// and the million that the insertions make on 1ACB), spent most of the refinement's own time
// in its sift-down, whose loads missed the cache at every level; a bucket's heap is small.
class RefinementQueue {
 public:
  RefinementQueue() : buckets_(std::size_t{1} << kKeyBits), heap_(std::size_t{1} << kKeyBits) {}
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  // Precondition: priority >= 0 (a negative key's bit pattern would sort above every other).
  void push(const RefinementEntry& e) {
    if (std::signbit(e.priority)) throw std::logic_error("refinement queue: a negative priority");
    const std::size_t b = bucket_of(e);
    std::vector<RefinementEntry>& v = buckets_[b];
    v.push_back(e);
    ++size_;
    if (size_ == 1 || b > top_) {
      // Empty until now (every entry lies at or below the top bucket).
      top_ = b;
      heap_[b] = true;
    }
    if (heap_[b]) std::push_heap(v.begin(), v.end());
  }
  // The greatest entry but those `stale` tells, or nothing when none is left. A stale entry
  // must stay stale (the refinement's: its cell slot has been reborn since it was queued).
  // Such entries of a bucket below the top are dropped when it becomes the top one, before
  // its heap is made; the caller skips those that went stale in the top bucket, as it would
  // all of them, so the entries it takes are the same in the same order. On 1IYE 97% of the
  // pops were stale (a cell dies at a later insertion nearby) and cost a heap pop each.
  template <class Stale>
  std::optional<RefinementEntry> pop(Stale&& stale) {
    for (;;) {
      if (size_ == 0) return std::nullopt;
      while (buckets_[top_].empty()) --top_;
      std::vector<RefinementEntry>& v = buckets_[top_];
      if (!heap_[top_]) {
        const std::size_t before = v.size();
        std::erase_if(v, stale);
        size_ -= before - v.size();
        heap_[top_] = true;
        if (v.empty()) continue;
        std::make_heap(v.begin(), v.end());
      }
      std::pop_heap(v.begin(), v.end());
      const RefinementEntry e = v.back();
      v.pop_back();
      --size_;
      return e;
    }
  }
  // The entry the next pop takes when it is in the top bucket, for a prefetch.
  const RefinementEntry* next() const {
    const std::vector<RefinementEntry>& v = buckets_[top_];
    return v.empty() ? nullptr : &v.front();
  }

 private:
  static constexpr int kKeyBits = 16;  // the sign bit (0), 11 exponent bits, 4 mantissa bits
  static std::size_t bucket_of(const RefinementEntry& e) {
    return static_cast<std::size_t>(std::bit_cast<std::uint64_t>(e.priority) >> (64 - kKeyBits));
  }
  std::vector<std::vector<RefinementEntry>> buckets_;
  std::vector<bool> heap_;  // the bucket is a heap (it has been the top one)
  std::size_t top_ = 0;     // no bucket above holds an entry
  std::size_t size_ = 0;
};

}  // namespace skinmesh::tet::detail
