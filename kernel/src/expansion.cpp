// SPDX-License-Identifier: MIT
// Expansion arithmetic; algorithms and their proofs in Shewchuk (1997), §2.
#include "detail/expansion.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace skinmesh::kernel::detail {

Expansion Expansion::difference(double a, double b) {
  Expansion r;
  double x, y;
  two_diff(a, b, x, y);
  if (y != 0) r.push(y);
  if (x != 0) r.push(x);
  return r;
}

Expansion::Expansion(const Expansion& other) { *this = other; }

Expansion::Expansion(Expansion&& other) noexcept { *this = std::move(other); }

Expansion& Expansion::operator=(const Expansion& other) {
  if (this == &other) return *this;
  size_ = 0;
  reserve(other.size_);
  std::memcpy(data(), other.data(), sizeof(double) * static_cast<std::size_t>(other.size_));
  size_ = other.size_;
  return *this;
}

Expansion& Expansion::operator=(Expansion&& other) noexcept {
  if (this == &other) return *this;
  if (other.heap_) {
    heap_ = std::move(other.heap_);
    capacity_ = other.capacity_;
  } else {
    heap_.reset();
    capacity_ = kInline;
    std::memcpy(inline_, other.inline_, sizeof(double) * static_cast<std::size_t>(other.size_));
  }
  size_ = other.size_;
  other.size_ = 0;
  other.capacity_ = kInline;
  return *this;
}

void Expansion::reserve(int n) {
  if (n <= capacity_) return;
  auto grown = std::make_unique<double[]>(static_cast<std::size_t>(n));
  std::memcpy(grown.get(), data(), sizeof(double) * static_cast<std::size_t>(size_));
  heap_ = std::move(grown);
  capacity_ = n;
}

double Expansion::estimate() const {
  double s = 0;
  for (int i = 0; i < size_; ++i) s += data()[i];
  return s;
}

// Shewchuk's FAST-EXPANSION-SUM with zero elimination (Thm. 13), see expansion_sum. The
// theorem wants strongly nonoverlapping inputs; a sum itself is nonoverlapping but not always
// strongly so (expansion.hpp), and the generic polynomial code sums sums again: so a sum of
// more than one component is compressed (Thm. 23: nonadjacent, hence strongly
// nonoverlapping) before anything uses it.
Expansion operator+(const Expansion& a, const Expansion& b) {
  if (a.size_ == 0) return b;
  if (b.size_ == 0) return a;
  Expansion r;
  r.reserve(a.size_ + b.size_);
  r.size_ = expansion_sum(a.data(), a.size_, b.data(), b.size_, r.data());
  if (r.size_ > 1) r.size_ = expansion_compress(r.data(), r.size_);
  return r;
}

Expansion operator-(const Expansion& a) {
  Expansion r(a);
  double* d = r.data();
  for (int i = 0; i < r.size_; ++i) d[i] = -d[i];
  return r;
}

Expansion operator-(const Expansion& a, const Expansion& b) { return a + (-b); }

// Shewchuk's SCALE-EXPANSION with zero elimination (Thm. 19), see expansion_scale.
Expansion Expansion::scale(const Expansion& e, double f) {
  Expansion r;
  if (e.size_ == 0 || f == 0) return r;
  r.reserve(2 * e.size_);
  r.size_ = expansion_scale(e.data(), e.size_, f, r.data());
  return r;
}

// Product by distillation: the sum of the shorter factor's components times the longer factor.
Expansion operator*(const Expansion& a, const Expansion& b) {
  const Expansion& shorter = a.size_ <= b.size_ ? a : b;
  const Expansion& longer = a.size_ <= b.size_ ? b : a;
  if (shorter.size_ == 0) return Expansion();
  Expansion r = Expansion::scale(longer, shorter.data()[0]);
  for (int i = 1; i < shorter.size_; ++i) r = r + Expansion::scale(longer, shorter.data()[i]);
  // COMPRESS (expansion_compress) keeps long products short.
  if (r.size_ > 4) r.size_ = expansion_compress(r.data(), r.size_);
  return r;
}

}  // namespace skinmesh::kernel::detail
