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
//
// Two interfaces share one implementation: free functions on arrays (const double* e, int n),
// which the lifted-determinant routine (lifted_expansion.hpp) runs on fixed-size stack arrays
// with statically bounded lengths, and the class Expansion, which owns its components and
// serves every other polynomial through operator overloading.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// a = hi + lo exactly, each half with at most 26 significant bits (Veltkamp's split,
// Shewchuk Thm. 17), so that products of halves are exact.
inline void split(double a, double& hi, double& lo) {
  constexpr double kSplitter = 134217729.0;  // 2^27 + 1: splits a double into two 26-bit halves
  const double c = kSplitter * a;
  hi = c - (c - a);
  lo = a - hi;
}

// x + y = a * b exactly, with b already split into bhi + blo (split above): scaling many
// components by one b splits b once (Dekker's product, Shewchuk Thm. 18). With a hardware FMA
// the error term is fma(a, b, -x) and the halves are not used.
inline void two_product_presplit(double a, double b, [[maybe_unused]] double bhi,
                                 [[maybe_unused]] double blo, double& x, double& y) {
  x = a * b;
#if defined(__FMA__)
  y = __builtin_fma(a, b, -x);
#else
  double ahi, alo;
  split(a, ahi, alo);
  y = ((ahi * bhi - x) + ahi * blo + alo * bhi) + alo * blo;
#endif
}

// x + y = a * b exactly.
inline void two_product(double a, double b, double& x, double& y) {
#if defined(__FMA__)
  two_product_presplit(a, b, 0.0, 0.0, x, y);
#else
  double bhi, blo;
  split(b, bhi, blo);
  two_product_presplit(a, b, bhi, blo, x, y);
#endif
}

// ---- expansions as arrays -------------------------------------------------------------------
// An expansion here is (e, n): n components e[0..n-1], no zeros, in increasing magnitude, and
// nonoverlapping. The empty expansion (n = 0) is zero. Outputs never alias inputs, and each
// function states the room it needs in its output: a bound on the result's length from the
// input lengths alone, so that callers can size arrays statically (FixedExpansion below checks
// those bounds at compile time). The stronger properties the algorithms need (Shewchuk §2.3;
// round-to-nearest-even throughout):
//   * a TwoSum, TwoDiff or TwoProduct result and its error are nonadjacent;
//   * SCALE-EXPANSION keeps an expansion nonoverlapping, and nonadjacent (Thm. 19);
//   * COMPRESS turns any nonoverlapping expansion into a nonadjacent one (Thm. 23);
//   * FAST-EXPANSION-SUM needs strongly nonoverlapping inputs (nonadjacent ones are) and gives
//     a nonoverlapping sum (Thm. 13), but not always a strongly nonoverlapping one (an
//     adjacent pair that are not both powers of two: test_lifted_expansion.cpp has a case).
//     So a sum that is to be summed again is compressed first.
// Nonoverlapping is all the sign needs: the lower components sum to less than the lowest set
// bit of the largest.

// The sign (-1, 0, 1) of an expansion: that of its largest component.
inline int expansion_sign(const double* e, int n) { return n == 0 ? 0 : (e[n - 1] > 0 ? 1 : -1); }

// h = e + f, Shewchuk's FAST-EXPANSION-SUM with zero elimination (Thm. 13): merge the
// components of e and f by magnitude and run them through a chain of TwoSums; each rounding
// error that is not zero is a component of the result, in increasing order, and the final
// running sum is the largest. Room: ne + nf (at most one output per input component).
// Inputs strongly nonoverlapping (nonadjacent suffices); the sum is nonoverlapping.
inline int expansion_sum(const double* e, int ne, const double* f, int nf, double* h) {
  if (ne == 0 || nf == 0) {
    const double* only = ne == 0 ? f : e;
    const int n = ne == 0 ? nf : ne;
    if (n > 0) std::memcpy(h, only, sizeof(double) * static_cast<std::size_t>(n));
    return n;
  }
  int i = 0, j = 0, n = 0;
  // The next component in order of magnitude (ties: f's first; either order is a valid merge).
  auto next = [&]() {
    if (j >= nf || (i < ne && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  while (i < ne || j < nf) {
    double sum, err;
    two_sum(q, next(), sum, err);
    if (err != 0) h[n++] = err;
    q = sum;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// h = e * b for a double b, Shewchuk's SCALE-EXPANSION with zero elimination (Thm. 19): each
// component's product is split into its rounded value and its error by TwoProduct and both are
// folded into the running sum by TwoSums. Room: 2 ne. Nonadjacent in, nonadjacent out.
inline int expansion_scale(const double* e, int ne, double b, double* h) {
  if (ne == 0 || b == 0) return 0;
  double bhi = 0, blo = 0;
#if !defined(__FMA__)
  split(b, bhi, blo);
#endif
  int n = 0;
  double q, err;
  two_product_presplit(e[0], b, bhi, blo, q, err);
  if (err != 0) h[n++] = err;
  for (int i = 1; i < ne; ++i) {
    double hi, lo, sum;
    two_product_presplit(e[i], b, bhi, blo, hi, lo);
    two_sum(q, lo, sum, err);
    if (err != 0) h[n++] = err;
    two_sum(hi, sum, q, err);
    if (err != 0) h[n++] = err;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// e rewritten in place with the same value in fewer components, Shewchuk's COMPRESS (§2.8,
// Thm. 23): a TwoSum pass from the largest component down gathers runs of components that fit
// in one double, then a pass from the smallest up renormalises. For nonoverlapping input the
// result is nonadjacent and its largest component approximates the whole to within one ulp;
// lengths only shrink, so every static bound on the input still holds. Returns the new length.
inline int expansion_compress(double* e, int n) {
  if (n < 2) return n;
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
  return top;
}

// An expansion in a fixed array (on the stack: no heap, never copied by the code using it) of
// at most N components. The operations below take their output's capacity as a template
// argument and check at compile time that it covers the worst-case length of the result, so
// that no array bound depends on the input values.
template <int N>
struct FixedExpansion {
  static_assert(N > 0);
  static constexpr int kCapacity = N;
  double c[static_cast<unsigned>(N)];
  int n = 0;

  int sign() const { return expansion_sign(c, n); }
  void negate() {
    for (int i = 0; i < n; ++i) c[i] = -c[i];  // exact
  }
  void compress() { n = expansion_compress(c, n); }
};

// The exact two-component value hi + lo of an error-free transformation, zero-free.
template <int N>
void assign_pair(double hi, double lo, FixedExpansion<N>& h) {
  static_assert(N >= 2, "a TwoSum, TwoDiff or TwoProduct result has two components");
  h.n = 0;
  if (lo != 0) h.c[h.n++] = lo;
  if (hi != 0) h.c[h.n++] = hi;
}

template <int NE, int NF, int NH>
void sum(const FixedExpansion<NE>& e, const FixedExpansion<NF>& f, FixedExpansion<NH>& h) {
  static_assert(NH >= NE + NF, "FAST-EXPANSION-SUM of n and m components gives at most n + m");
  h.n = expansion_sum(e.c, e.n, f.c, f.n, h.c);
}

template <int NE, int NH>
void scale(const FixedExpansion<NE>& e, double b, FixedExpansion<NH>& h) {
  static_assert(NH >= 2 * NE, "SCALE-EXPANSION of n components gives at most 2n");
  h.n = expansion_scale(e.c, e.n, b, h.c);
}

// h = e * f by distillation, for nonadjacent e: the sum of e scaled by each component of f,
// accumulated in h and one scratch array of the same size, alternating so that the last sum
// lands in h; each partial sum is compressed (so that it is nonadjacent for the next sum), and
// so is h. Room: 2 ne nf (after k of the nf partial products the sum has at most 2 ne k
// components, and COMPRESS never lengthens). f may be any expansion of the value (only its
// components' values are used).
template <int NE, int NF, int NH>
void product(const FixedExpansion<NE>& e, const FixedExpansion<NF>& f, FixedExpansion<NH>& h) {
  static_assert(NH >= 2 * NE * NF, "the product of n and m components has at most 2nm");
  FixedExpansion<2 * NE> piece;
  FixedExpansion<NH> other;
  const double* acc = nullptr;
  int n = 0;
  for (int k = 0; k < f.n; ++k) {
    double* target = (f.n - 1 - k) % 2 == 0 ? h.c : other.c;
    if (k == 0) {
      n = expansion_scale(e.c, e.n, f.c[0], target);
    } else {
      piece.n = expansion_scale(e.c, e.n, f.c[k], piece.c);
      n = expansion_sum(acc, n, piece.c, piece.n, target);
      n = expansion_compress(target, n);
    }
    acc = target;
  }
  h.n = n;
}

// An expansion that owns its components, for the generic polynomial code (operator overloading,
// any length). Implemented with the array functions above (expansion.cpp).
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
