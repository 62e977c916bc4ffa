// SPDX-License-Identifier: MIT
// Per-sample lists of the candidate triangles at a sample, all in one pool. Why: a
// std::vector per sample, with its 24-byte header, the allocator's 16 bytes and the doubling
// slack, costs about twice the bytes of its triangles. Here a sample costs an 8-byte head and
// a block of 2^k entries of 8 bytes (the triangle's two other samples); a block outgrown goes
// to a free list of its size.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "skinmesh/base/pod_vector.hpp"

namespace skinmesh::mesh::detail {

class IncidenceLists {
 public:
  // A triangle seen from one of its samples: its other two, in the order they were given.
  struct Entry {
    std::uint32_t u, w;
    friend bool operator==(const Entry&, const Entry&) = default;
  };

  std::size_t lists() const { return heads_.size(); }
  // A new sample, with an empty list.
  void add_list() { heads_.push_back(Head{0, 0}); }

  std::span<const Entry> at(std::uint32_t v) const {
    const Head& h = heads_[v];
    return {pool_.data() + h.offset, size_of(h)};
  }

  void push(std::uint32_t v, Entry e) {
    Head& h = heads_[v];
    const std::uint32_t n = size_of(h);
    if (n == capacity_of(h)) grow(v);
    Head& g = heads_[v];
    pool_[g.offset + n] = e;
    g.size_cls = pack(n + 1, cls_of(g));
  }

  // Removes the first occurrence of e, keeping the order of the others; false when absent.
  bool erase(std::uint32_t v, Entry e) {
    Head& h = heads_[v];
    const std::uint32_t n = size_of(h);
    Entry* p = pool_.data() + h.offset;
    std::uint32_t i = 0;
    while (i < n && !(p[i] == e)) ++i;
    if (i == n) return false;
    for (; i + 1 < n; ++i) p[i] = p[i + 1];
    h.size_cls = pack(n - 1, cls_of(h));
    return true;
  }

  // The first entry {a, b} or {b, a} of v's list, or null.
  const Entry* find_unordered(std::uint32_t v, std::uint32_t a, std::uint32_t b) const {
    for (const Entry& e : at(v)) {
      if ((e.u == a && e.w == b) || (e.u == b && e.w == a)) return &e;
    }
    return nullptr;
  }
  // Removes that entry; false when there is none.
  bool erase_unordered(std::uint32_t v, std::uint32_t a, std::uint32_t b) {
    const Entry* e = find_unordered(v, a, b);
    return e != nullptr && erase(v, *e);
  }

  std::size_t bytes() const {
    std::size_t b = heads_.capacity() * sizeof(Head) + pool_.capacity() * sizeof(Entry);
    for (const auto& f : free_) b += f.capacity() * sizeof(std::uint32_t);
    return b;
  }

 private:
  // offset into the pool; size in the low 26 bits, block class k (2^k entries, 0 = none
  // yet) in the high 6.
  struct Head {
    std::uint32_t offset;
    std::uint32_t size_cls;
  };
  static constexpr std::uint32_t kSizeBits = 26;
  static constexpr std::uint32_t kSizeMask = (1u << kSizeBits) - 1;
  static constexpr std::uint32_t kFirstClass = 2;  // blocks of 4 entries and more

  static std::uint32_t size_of(const Head& h) { return h.size_cls & kSizeMask; }
  static std::uint32_t cls_of(const Head& h) { return h.size_cls >> kSizeBits; }
  static std::uint32_t capacity_of(const Head& h) { return cls_of(h) == 0 ? 0 : 1u << cls_of(h); }
  static std::uint32_t pack(std::uint32_t size, std::uint32_t cls) {
    return size | cls << kSizeBits;
  }

  // Moves v's list into a block of twice the size (or the first block).
  void grow(std::uint32_t v) {
    const Head h = heads_[v];
    const std::uint32_t cls = cls_of(h) == 0 ? kFirstClass : cls_of(h) + 1;
    if (cls >= 26) throw std::length_error("sample mesher: a sample in too many candidates");
    std::uint32_t offset;
    std::vector<std::uint32_t>& spare = free_[cls];
    if (!spare.empty()) {
      offset = spare.back();
      spare.pop_back();
    } else {
      const std::size_t at = pool_.size();
      if (at + (std::size_t{1} << cls) > 0xffffffffu) {
        throw std::length_error("sample mesher: candidate pool over 2^32 entries");
      }
      offset = static_cast<std::uint32_t>(at);
      for (std::uint32_t k = 0; k < 1u << cls; ++k) pool_.push_back(Entry{0, 0});
    }
    const std::uint32_t n = size_of(h);
    for (std::uint32_t k = 0; k < n; ++k) pool_[offset + k] = pool_[h.offset + k];
    if (cls_of(h) != 0) free_[cls_of(h)].push_back(h.offset);
    heads_[v] = Head{offset, pack(n, cls)};
  }

  std::vector<Head> heads_;
  base::PodVector<Entry> pool_;
  std::array<std::vector<std::uint32_t>, 26> free_;
};

}  // namespace skinmesh::mesh::detail
