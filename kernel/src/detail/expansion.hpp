// SPDX-License-Identifier: MIT
// Floating-point expansion arithmetic (Shewchuk, "Adaptive precision floating-point arithmetic
// and fast robust geometric predicates", DCG 18:305-363, 1997).
//
// An expansion is a sum of doubles e_0 + e_1 + ... + e_{n-1}, stored in increasing order of
// magnitude, with no zero components and no two components overlapping (the lowest set bit of
// e_{i+1} is above the highest set bit of e_i). Sums and products of expansions are exact as
// long as no intermediate overflows and no product's rounding error underflows; the staged
// predicates check that on the input exponents before they use this type (see staged.hpp).
// Requires IEEE round-to-nearest double arithmetic, each operation rounded on its own
// (the kernel is compiled with -ffp-contract=off).
#pragma once

#include <cfloat>
#include <cstdint>
#include <memory>

static_assert(FLT_EVAL_METHOD == 0, "expansion arithmetic needs operations rounded to double");

namespace skinmesh::kernel::detail {

// x + y = a + b exactly, |y| <= ulp(x)/2 (Knuth's TwoSum, Shewchuk Thm. 7).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// x + y = a - b exactly.
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

// x + y = a * b exactly (Dekker's product with Veltkamp's split, Shewchuk Thm. 18; with a
// hardware FMA the error term is fma(a, b, -x)).
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
#if defined(__FMA__)
  y = __builtin_fma(a, b, -x);
#else
  constexpr double kSplitter = 134217729.0;  // 2^27 + 1: splits a double into two 26-bit halves
  double c = kSplitter * a;
  const double ahi = c - (c - a);
  const double alo = a - ahi;
  c = kSplitter * b;
  const double bhi = c - (c - b);
  const double blo = b - bhi;
  y = ((ahi * bhi - x) + ahi * blo + alo * bhi) + alo * blo;
#endif
}

class Expansion {
 public:
  Expansion() = default;
  explicit Expansion(double a) {
    if (a != 0) push(a);
  }
  // The exact difference a - b, one or two components.
  static Expansion difference(double a, double b);

  Expansion(const Expansion& other);
  Expansion(Expansion&& other) noexcept;
  Expansion& operator=(const Expansion& other);
  Expansion& operator=(Expansion&& other) noexcept;
  ~Expansion() = default;

  int size() const { return size_; }
  double operator[](int i) const { return data()[i]; }
  // Sign of the exact value: the sign of the largest component.
  int sign() const { return size_ == 0 ? 0 : (data()[size_ - 1] > 0 ? 1 : -1); }
  // The value rounded (approximately; the sum of the components from the smallest up).
  double estimate() const;

  friend Expansion operator+(const Expansion& a, const Expansion& b);
  friend Expansion operator-(const Expansion& a, const Expansion& b);
  friend Expansion operator-(const Expansion& a);
  friend Expansion operator*(const Expansion& a, const Expansion& b);

  // Sum of a and b*f for a double f (Shewchuk's scale_expansion_zeroelim fused with a sum).
  static Expansion scale(const Expansion& e, double f);

 private:
  // Components live inline up to kInline, on the heap beyond (rare: long products).
  static constexpr int kInline = 24;

  const double* data() const { return heap_ ? heap_.get() : inline_; }
  double* data() { return heap_ ? heap_.get() : inline_; }
  void reserve(int n);
  void push(double v) { data()[size_++] = v; }

  double inline_[kInline];
  std::unique_ptr<double[]> heap_;
  int size_ = 0;
  int capacity_ = kInline;
};

}  // namespace skinmesh::kernel::detail
