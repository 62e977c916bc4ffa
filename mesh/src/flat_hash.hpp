// SPDX-License-Identifier: MIT
// A small open-addressing hash map (linear probing, power-of-two capacity, backward-shift
// erase) for the mesher's hot lookups: std::unordered_map's prime bucket counts cost a
// division per lookup, which was a third of the sampling time (perf, 1hpv).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace skinmesh::mesh::detail {

inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

// Hash must give well-mixed 64-bit values (mix64 of the key's bits).
template <class Key, class Value, class Hash>
class FlatMap {
 public:
  FlatMap() { rehash(16); }

  std::size_t size() const { return size_; }

  Value* find(const Key& k) {
    std::size_t i = slot(k);
    while (used_[i]) {
      if (keys_[i] == k) return &values_[i];
      i = (i + 1) & mask_;
    }
    return nullptr;
  }
  const Value* find(const Key& k) const { return const_cast<FlatMap*>(this)->find(k); }
  bool contains(const Key& k) const { return find(k) != nullptr; }

  // The value of k, default-constructed first if absent; second is true when inserted.
  std::pair<Value*, bool> emplace(const Key& k) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    std::size_t i = slot(k);
    while (used_[i]) {
      if (keys_[i] == k) return {&values_[i], false};
      i = (i + 1) & mask_;
    }
    used_[i] = 1;
    keys_[i] = k;
    values_[i] = Value{};
    ++size_;
    return {&values_[i], true};
  }

  bool erase(const Key& k) {
    std::size_t i = slot(k);
    while (used_[i] && !(keys_[i] == k)) i = (i + 1) & mask_;
    if (!used_[i]) return false;
    // Backward-shift: move later members of the probe run into the hole.
    std::size_t hole = i;
    for (std::size_t j = (i + 1) & mask_; used_[j]; j = (j + 1) & mask_) {
      const std::size_t home = slot(keys_[j]);
      // j's key may fill the hole when its home is not cyclically in (hole, j].
      const bool in_between = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!in_between) {
        keys_[hole] = std::move(keys_[j]);
        values_[hole] = std::move(values_[j]);
        hole = j;
      }
    }
    used_[hole] = 0;
    values_[hole] = Value{};
    --size_;
    return true;
  }

 private:
  std::size_t slot(const Key& k) const { return static_cast<std::size_t>(Hash{}(k)) & mask_; }
  void rehash(std::size_t capacity) {
    std::vector<Key> keys(capacity);
    std::vector<Value> values(capacity);
    std::vector<unsigned char> used(capacity, 0);
    std::swap(keys, keys_);
    std::swap(values, values_);
    std::swap(used, used_);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (!used[i]) continue;
      *emplace(keys[i]).first = std::move(values[i]);
    }
  }

  std::vector<Key> keys_;
  std::vector<Value> values_;
  std::vector<unsigned char> used_;
  std::size_t size_ = 0, mask_ = 0;
};

}  // namespace skinmesh::mesh::detail
