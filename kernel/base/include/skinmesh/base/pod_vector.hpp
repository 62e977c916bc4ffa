// SPDX-License-Identifier: MIT
// A growable array of trivially copyable values that grows by std::realloc. Why: the cell array
// of a triangulation is its largest allocation, and std::vector's growth allocates the new
// buffer, copies and only then frees the old one, so the peak at each doubling is three times
// the old size. glibc serves a large realloc by mremap, which moves the pages without a copy,
// and so lowers the surface mesher's peak memory (docs/performance.md). Elsewhere realloc is
// at worst the vector's copy.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace skinmesh::base {

template <class T>
class PodVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "PodVector moves its values with realloc");

 public:
  PodVector() = default;
  PodVector(const PodVector& other) { *this = other; }
  PodVector(PodVector&& other) noexcept { swap(other); }
  PodVector& operator=(const PodVector& other) {
    if (this != &other) {
      clear();
      reserve(other.size_);
      if (other.size_ > 0) std::memcpy(data_, other.data_, other.size_ * sizeof(T));
      size_ = other.size_;
    }
    return *this;
  }
  PodVector& operator=(PodVector&& other) noexcept {
    PodVector moved(std::move(other));
    swap(moved);
    return *this;
  }
  ~PodVector() { std::free(data_); }

  void swap(PodVector& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

  void clear() { size_ = 0; }
  // Appends a value-initialised element (zero bytes for the aggregates stored here).
  T& emplace_back() {
    if (size_ == capacity_) grow(capacity_ < 8 ? 8 : 2 * capacity_);
    T* slot = data_ + size_++;
    std::memset(static_cast<void*>(slot), 0, sizeof(T));
    return *slot;
  }
  void push_back(const T& value) {
    if (size_ == capacity_) grow(capacity_ < 8 ? 8 : 2 * capacity_);
    data_[size_++] = value;
  }
  void reserve(std::size_t n) {
    if (n > capacity_) grow(n);
  }
  void shrink_to_fit() {
    if (capacity_ == size_) return;
    if (size_ == 0) {
      std::free(data_);
      data_ = nullptr;
      capacity_ = 0;
      return;
    }
    grow(size_);
  }

 private:
  void grow(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    void* p = std::realloc(static_cast<void*>(data_), n * sizeof(T));
    if (p == nullptr) throw std::bad_alloc();
    data_ = static_cast<T*>(p);
    capacity_ = n;
  }

  T* data_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace skinmesh::base
