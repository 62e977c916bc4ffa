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

// Shewchuk's FAST-EXPANSION-SUM with zero elimination (Thm. 13): merge the components of a and
// b by magnitude and run them through a chain of TwoSums; each rounding error that is not zero
// is a component of the result, in increasing order. Both inputs are strongly nonoverlapping
// (every expansion built here is, under round-to-even), and so is the output.
Expansion operator+(const Expansion& a, const Expansion& b) {
  if (a.size_ == 0) return b;
  if (b.size_ == 0) return a;
  Expansion r;
  r.reserve(a.size_ + b.size_);
  const double* e = a.data();
  const double* f = b.data();
  int i = 0, j = 0;
  auto next = [&]() {
    if (j >= b.size_ || (i < a.size_ && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  while (i < a.size_ || j < b.size_) {
    double sum, err;
    two_sum(q, next(), sum, err);
    if (err != 0) r.push(err);
    q = sum;
  }
  if (q != 0) r.push(q);
  return r;
}

Expansion operator-(const Expansion& a) {
  Expansion r(a);
  double* d = r.data();
  for (int i = 0; i < r.size_; ++i) d[i] = -d[i];
  return r;
}

Expansion operator-(const Expansion& a, const Expansion& b) { return a + (-b); }

// Shewchuk's SCALE-EXPANSION with zero elimination (Thm. 19): e * f for a double f.
Expansion Expansion::scale(const Expansion& e, double f) {
  Expansion r;
  if (e.size_ == 0 || f == 0) return r;
  r.reserve(2 * e.size_);
  const double* c = e.data();
  double q, err;
  two_product(c[0], f, q, err);
  if (err != 0) r.push(err);
  for (int i = 1; i < e.size_; ++i) {
    double hi, lo, sum;
    two_product(c[i], f, hi, lo);
    two_sum(q, lo, sum, err);
    if (err != 0) r.push(err);
    two_sum(hi, sum, q, err);
    if (err != 0) r.push(err);
  }
  if (q != 0) r.push(q);
  return r;
}

namespace {

// Shewchuk's COMPRESS (§2.8): the same value in fewer components, still nonoverlapping, with
// the largest component a good approximation of the whole. Keeps long products short.
void compress(double* e, int& n) {
  if (n < 2) return;
  int bottom = n - 1;
  double q = e[bottom];
  for (int i = n - 2; i >= 0; --i) {
    double sum, err;
    two_sum(q, e[i], sum, err);
    if (err != 0) {
      e[bottom--] = sum;
      q = err;
    } else {
      q = sum;
    }
  }
  e[bottom] = q;
  int top = 0;
  for (int i = bottom + 1; i < n; ++i) {
    double sum, err;
    two_sum(e[i], q, sum, err);
    if (err != 0) e[top++] = err;
    q = sum;
  }
  if (q != 0) e[top++] = q;
  n = top;
}

}  // namespace

// Product by distillation: the sum of the shorter factor's components times the longer factor.
Expansion operator*(const Expansion& a, const Expansion& b) {
  const Expansion& shorter = a.size_ <= b.size_ ? a : b;
  const Expansion& longer = a.size_ <= b.size_ ? b : a;
  if (shorter.size_ == 0) return Expansion();
  Expansion r = Expansion::scale(longer, shorter.data()[0]);
  for (int i = 1; i < shorter.size_; ++i) r = r + Expansion::scale(longer, shorter.data()[i]);
  if (r.size_ > 4) compress(r.data(), r.size_);
  return r;
}

}  // namespace skinmesh::kernel::detail
