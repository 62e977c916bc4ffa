// SPDX-License-Identifier: MIT
// A small open-addressing hash map (linear probing, power-of-two capacity, backward-shift
// erase) for the mesher's hot lookups: std::unordered_map's prime bucket counts cost a
// division per lookup (docs/performance.md has the profile).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace skinmesh::base {

inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

// Hash must give well-mixed 64-bit values (mix64 of the key's bits). Each slot holds its key,
// value and occupancy together, so that a probe touches one cache line (the mesher's tables
// are megabytes, and separate arrays cost three misses a probe); the load stays under 0.7.
template <class Key, class Value, class Hash>
class FlatMap {
 public:
  FlatMap() { rehash(16); }

  std::size_t size() const { return size_; }

  Value* find(const Key& k) {
    std::size_t i = slot(k);
    while (slots_[i].used) {
      if (slots_[i].key == k) return &slots_[i].value;
      i = (i + 1) & mask_;
    }
    return nullptr;
  }
  const Value* find(const Key& k) const { return const_cast<FlatMap*>(this)->find(k); }
  bool contains(const Key& k) const { return find(k) != nullptr; }

  // The value of k, default-constructed first if absent; second is true when inserted.
  std::pair<Value*, bool> emplace(const Key& k) {
    if (10 * (size_ + 1) > 7 * slots_.size()) rehash(2 * slots_.size());
    std::size_t i = slot(k);
    while (slots_[i].used) {
      if (slots_[i].key == k) return {&slots_[i].value, false};
      i = (i + 1) & mask_;
    }
    slots_[i] = Slot{k, Value{}, true};
    ++size_;
    return {&slots_[i].value, true};
  }

  // Calls f(key, value) for every member, in slot order, until f returns false.
  template <class F>
  void for_each(F&& f) const {
    for (const Slot& s : slots_) {
      if (s.used && !f(s.key, s.value)) return;
    }
  }

  bool erase(const Key& k) {
    std::size_t i = slot(k);
    while (slots_[i].used && !(slots_[i].key == k)) i = (i + 1) & mask_;
    if (!slots_[i].used) return false;
    // Backward-shift: move later members of the probe run into the hole.
    std::size_t hole = i;
    for (std::size_t j = (i + 1) & mask_; slots_[j].used; j = (j + 1) & mask_) {
      const std::size_t home = slot(slots_[j].key);
      // j's key may fill the hole when its home is not cyclically in (hole, j].
      const bool in_between = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!in_between) {
        slots_[hole] = std::move(slots_[j]);
        hole = j;
      }
    }
    slots_[hole] = Slot{};
    --size_;
    return true;
  }

 private:
  struct Slot {
    Key key{};
    Value value{};
    bool used = false;
  };
  std::size_t slot(const Key& k) const { return static_cast<std::size_t>(Hash{}(k)) & mask_; }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    std::swap(old, slots_);
    mask_ = capacity - 1;
    size_ = 0;
    for (Slot& s : old) {
      if (s.used) *emplace(s.key).first = std::move(s.value);
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0, mask_ = 0;
};

}  // namespace skinmesh::base
