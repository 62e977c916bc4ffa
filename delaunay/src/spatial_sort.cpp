// SPDX-License-Identifier: MIT
// Insertion orders for incremental Delaunay construction (see spatial_sort.hpp).
//
// Why these orders. Randomized incremental construction inserts the points in random order
// and its expected total work is optimal (Clarkson and Shor, "Applications of random sampling
// in computational geometry II", DCG 4, 1989); but consecutive random points are far apart,
// so the point location walk from the last inserted point crosses many cells and every
// insertion touches cold memory. A space-filling-curve order makes consecutive points
// neighbours, so walks are short and memory is warm, but it gives up the randomness that the
// analysis needs (sorted orders have bad worst cases). Amenta, Choi and Rote ("Incremental
// constructions con BRIO", SoCG 2003) keep both: a biased randomized insertion order (BRIO)
// inserts a random sample in rounds, round r being roughly a 1/2 sample of what is left, and
// any order may be used inside a round without losing the expected bound; inside each round
// we use the Hilbert curve. CGAL's Delaunay_triangulation_3 does the same through its
// Spatial Sorting package (spatial_sort: Multiscale_sort over Hilbert_sort).
//
// The Hilbert curve. We use a key-based sort, not CGAL's recursive median split:
//   1. The bounding box of the points is divided into a grid of 2^b cubes per axis over its
//      largest extent (cubical cells, so the curve's locality is geometric, not stretched
//      along the short axes), and each point is quantized to its cell. b = 21 in 3D, so the
//      key fits in 63 bits.
//   2. The key is the cell's index along the b-level Hilbert curve, computed with Skilling's
//      transform ("Programming the Hilbert curve", AIP Conf. Proc. 707, 381-387, 2004), which
//      works in any dimension: the coordinates are turned into the "transposed" index, whose
//      bits read level by level, axis by axis, are the Hilbert index.
//   3. Points are sorted by (key, input index); the index makes the order a total order, so
//      the result depends neither on the input order of points in distinct cells nor on the
//      standard library's sort.
// The key is hierarchical: its top 3m bits (2m in 2D) are the index of the point's cell along
// the m-level curve. So on a regular 2^m grid spanning the box, consecutive points are face
// neighbours (the defining property of the Hilbert curve), which the tests check.
//
// Degenerate boxes. An axis whose extent is below one cell of the 3D grid (less than 2^-21 of
// the largest extent; zero for coplanar or collinear axis-aligned input) carries no position
// information, and keeping it would make the curve the restriction of the 3D curve to one face
// of the cube, which is not a Hilbert curve of that face. Such axes are dropped and the curve
// is the Hilbert curve of the remaining dimension: 2D with 32 bits per axis, 1D (the order
// along the axis) with 63 bits. With no axis left (all points equal, one point, none) every
// key is zero and the order is the input order.
//
// Large and small coordinates. Quantization computes t = (x - lo) / E in [0, 1] with E the
// largest extent, by a division rather than a reciprocal (1 / E overflows for subnormal E).
// x - lo <= hi - lo in floating point because rounding is monotone, so t never exceeds 1. If
// some extent overflows (coordinates near +-1.8e308), everything is computed on halved
// coordinates x/2 - lo/2, which cannot overflow; halving loses nothing that the quantization
// keeps. Non-finite coordinates are a precondition violation; they are ignored by the bounding
// box and quantize without undefined behaviour: NaN and -inf to the low end of their axis,
// +inf to the high end.
//
// Cost. O(n) for the keys (a few hundred integer operations per point, no branches that depend
// on the data) and an in-place radix sort of 16-byte records: O(n log n) at worst, a few linear
// passes in practice; 16 bytes of scratch per point besides the result, no allocation per
// point (timings: bench/bench_spatial_sort, recorded in docs/performance.md).
#include "skinmesh/delaunay/spatial_sort.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace skinmesh::delaunay {
namespace {

// ---- the random permutation ------------------------------------------------------------------

// Uniform in [0, n) for 0 < n < 2^32, from one or (rarely) more 64-bit engine outputs.
// Lemire's multiply-and-reject ("Fast random integer generation in an interval", ACM TOMACS
// 29(1), 2019): the high half of r * n for a 32-bit r is uniform once the products whose low
// half falls below 2^32 mod n are rejected. Written out rather than taken from
// std::uniform_int_distribution, whose algorithm differs between standard libraries, so that a
// seed gives the same permutation everywhere (std::mt19937_64's output is fixed by the
// standard).
std::uint32_t uniform_below(std::mt19937_64& engine, std::uint32_t n) {
  // The high 32 bits of the output: mt19937_64's high bits are as good as its low bits, and
  // taking a fixed half keeps the draw a function of the engine's sequence alone.
  std::uint64_t m = (engine() >> 32) * n;
  auto low = static_cast<std::uint32_t>(m);
  if (low < n) {
    const std::uint32_t reject_below = static_cast<std::uint32_t>(0u - n) % n;  // 2^32 mod n
    while (low < reject_below) {
      m = (engine() >> 32) * n;
      low = static_cast<std::uint32_t>(m);
    }
  }
  return static_cast<std::uint32_t>(m >> 32);
}

// Fisher-Yates (Durstenfeld's in-place form): position i receives a uniform choice among the
// elements not yet placed, so every permutation has probability 1/n!.
void shuffle(std::vector<std::uint32_t>& v, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::uint32_t j = uniform_below(engine, static_cast<std::uint32_t>(i));
    std::swap(v[i - 1], v[j]);
  }
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  std::iota(v.begin(), v.end(), std::uint32_t{0});
  return v;
}

// ---- Hilbert keys ----------------------------------------------------------------------------

// Bits per axis of the d-dimensional key: the most that fit in 64 bits, 63 for d = 3 and 1.
constexpr std::array<int, 4> kBitsPerAxis = {0, 63, 32, 21};

// Spreads the low 21 bits of x so that bit i lands on bit 3i (the classic shift-and-mask
// cascade: each step moves the upper half of every group into place).
constexpr std::uint64_t spread_by_3(std::uint64_t x) {
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// Spreads the 32 bits of x so that bit i lands on bit 2i.
constexpr std::uint64_t spread_by_2(std::uint64_t x) {
  x &= 0xffffffffULL;
  x = (x | x << 16) & 0x0000ffff0000ffffULL;
  x = (x | x << 8) & 0x00ff00ff00ff00ffULL;
  x = (x | x << 4) & 0x0f0f0f0f0f0f0f0fULL;
  x = (x | x << 2) & 0x3333333333333333ULL;
  x = (x | x << 1) & 0x5555555555555555ULL;
  return x;
}

// The spreads against the definition, bit by bit, at compile time.
constexpr bool spread_is_correct(std::uint64_t x, int stride, int bits) {
  const std::uint64_t s = stride == 3 ? spread_by_3(x) : spread_by_2(x);
  std::uint64_t expected = 0;
  for (int i = 0; i < bits; ++i) expected |= ((x >> i) & 1u) << (stride * i);
  return s == expected;
}
static_assert(spread_is_correct(0x1fffff, 3, 21) && spread_is_correct(0x155555, 3, 21) &&
              spread_is_correct(0x0abcde, 3, 21) && spread_is_correct(0x100001, 3, 21));
static_assert(spread_is_correct(0xffffffff, 2, 32) && spread_is_correct(0x55555555, 2, 32) &&
              spread_is_correct(0x89abcdef, 2, 32) && spread_is_correct(0x80000001, 2, 32));

// Points are quantized and encoded in blocks of kBlock, axis-major (lane k holds kept axis k of
// the block's points), so that the encoding's loops run across independent points: the
// transform below is one long chain of dependent operations per point, and interleaving points
// lets the vectorizer (SSE2: four points per instruction) and the processor overlap the chains.
// 32 rather than 16: with 16, GCC 12 at -O3 unrolls the loops completely and then fails to
// vectorize the straight-line code (the keys took 1.6x longer than at -O2).
constexpr std::size_t kBlock = 32;
using Lane = std::array<std::uint32_t, kBlock>;  // one axis of a block of points
template <std::size_t N>
using CellBlock = std::array<Lane, N>;

// Pass 1 of the transform at one level for a pair of distinct axes (see below): where xi has
// the level's bit set, invert the low bits of x0, else exchange the low bits of x0 and xi.
inline void undo_level(Lane& x0, Lane& xi, int level, std::uint32_t below) {
  for (std::size_t b = 0; b < kBlock; ++b) {
    const std::uint32_t set = 0u - ((xi[b] >> level) & 1u);  // all ones iff the bit is set
    const std::uint32_t exchange = (x0[b] ^ xi[b]) & below & ~set;
    x0[b] ^= (below & set) | exchange;
    xi[b] ^= exchange;
  }
}

// Indices along the kBits-level Hilbert curve in N = 2 or 3 dimensions of the cells with integer
// coordinates cells[.][b] (each < 2^kBits), by Skilling's transform (2004, see the file
// comment).
//
// Pass 1 goes from the coarsest level to the finest. At level q the curve's sub-cube in which
// a point lies is a reflected and axis-permuted copy of the parent pattern; the reflection and
// the permutation depend only on the point's bits above q and are undone on the bits below q,
// axis by axis: if x[i] has bit q set the low bits of x[0] are inverted (a reflection), else
// the low bits of x[0] and x[i] are exchanged (a transposition of two axes; nothing for
// i = 0). After this pass each level holds the binary-reflected Gray code of that level's digit
// of the index. Pass 2 undoes the Gray code: prefix XOR across the axes within a level
// (x[i] ^= x[i-1]), and across the levels the parity of the last axis's higher bits (t). The
// index's bits, most significant first, are then bit kBits-1 of x[0], x[1], ..., x[N-1], then
// bit kBits-2 of each, and so on.
//
// Both passes are written without data-dependent branches (masks instead of ifs): the bits of
// random points are coin flips, and mispredicted branches would cost more than the arithmetic.
// The axes are separate local arrays so that the compiler sees they do not alias and can
// vectorize across the block.
template <std::size_t N, int kBits>
void hilbert_indices(const CellBlock<N>& cells, std::array<std::uint64_t, kBlock>& index) {
  static_assert((N == 2 && kBits == 32) || (N == 3 && kBits == 21));
  Lane x0 = cells[0], x1 = cells[1], x2{};
  if constexpr (N == 3) x2 = cells[2];
  for (int level = kBits - 1; level >= 1; --level) {
    const std::uint32_t below = (std::uint32_t{1} << level) - 1;
    for (std::size_t b = 0; b < kBlock; ++b) x0[b] ^= below & (0u - ((x0[b] >> level) & 1u));
    undo_level(x0, x1, level, below);
    if constexpr (N == 3) undo_level(x0, x2, level, below);
  }
  for (std::size_t b = 0; b < kBlock; ++b) {
    x1[b] ^= x0[b];
    if constexpr (N == 3) x2[b] ^= x1[b];
    // t's bit j is the parity of the bits of x[N-1] above j: a prefix XOR from the top, shifted.
    std::uint32_t t = N == 3 ? x2[b] : x1[b];
    t ^= t >> 1;
    t ^= t >> 2;
    t ^= t >> 4;
    t ^= t >> 8;
    t ^= t >> 16;
    t >>= 1;
    x0[b] ^= t;
    x1[b] ^= t;
    if constexpr (N == 3) {
      x2[b] ^= t;
      index[b] = spread_by_3(x0[b]) << 2 | spread_by_3(x1[b]) << 1 | spread_by_3(x2[b]);
    } else {
      index[b] = spread_by_2(x0[b]) << 1 | spread_by_2(x1[b]);
    }
  }
}

// How to quantize: the axes kept (see "Degenerate boxes" above), the box corner and the common
// extent, and whether coordinates are halved first (see "Large and small coordinates").
struct Frame {
  int dim = 0;                 // number of axes kept, 0..3
  std::array<int, 3> axis{};   // the kept axes, in x, y, z order
  std::array<double, 3> lo{};  // per kept axis: the low end of the box (halved if `halve`)
  double extent = 0;           // the largest extent of the box (halved if `halve`)
  bool halve = false;
  double scale = 0;  // 2^bits for the dimension
  double top = 0;    // the largest double below 2^bits: its integer part is 2^bits - 1
};

Frame make_frame(std::span<const Point3> points) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 3> lo = {kInf, kInf, kInf}, hi = {-kInf, -kInf, -kInf};
  for (const Point3& p : points) {
    const std::array<double, 3> v = {p.x, p.y, p.z};
    for (std::size_t a = 0; a < 3; ++a) {
      if (!std::isfinite(v[a])) continue;  // precondition violation: ignored by the box
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  }
  Frame f;
  std::array<double, 3> ext{};
  for (std::size_t a = 0; a < 3; ++a) {
    ext[a] = lo[a] <= hi[a] ? hi[a] - lo[a] : 0.0;  // an axis with no finite value: no extent
    f.halve = f.halve || std::isinf(ext[a]);
  }
  if (f.halve) {
    for (std::size_t a = 0; a < 3; ++a) {
      if (lo[a] <= hi[a]) {
        ext[a] = hi[a] * 0.5 - lo[a] * 0.5;  // at most DBL_MAX: cannot overflow
        lo[a] *= 0.5;
      }
    }
  }
  f.extent = std::max({ext[0], ext[1], ext[2]});
  if (!(f.extent > 0)) return f;  // dim 0: all points equal (or none): every key is 0
  // An axis is kept when it spans at least one cell of the 3D grid: ext / E >= 2^-21.
  const double min_ratio = std::ldexp(1.0, -kBitsPerAxis[3]);
  for (std::size_t a = 0; a < 3; ++a) {
    if (ext[a] / f.extent >= min_ratio) {
      const auto k = static_cast<std::size_t>(f.dim++);
      f.axis[k] = static_cast<int>(a);
      f.lo[k] = lo[a];
    }
  }
  const int bits = kBitsPerAxis[static_cast<std::size_t>(f.dim)];
  f.scale = std::ldexp(1.0, bits);
  f.top = std::nextafter(f.scale, 0.0);
  return f;
}

// Kept axis k of p quantized to a cell in [0, 2^bits): floor(t * 2^bits) for
// t = (x - lo) / E in [0, 1], with t = 1 in the last cell. t * 2^bits is exact (a power of
// two). The clamps come before the conversion, so no out-of-range double is ever converted to
// an integer (undefined behaviour): NaN fails `c > 0` and goes to cell 0 with -inf, +inf to the
// last cell.
inline std::uint64_t cell(const Frame& f, const Point3& p, std::size_t k) {
  const double x = p[f.axis[k]];
  double c = (f.halve ? x * 0.5 - f.lo[k] : x - f.lo[k]) / f.extent * f.scale;
  c = c > 0 ? c : 0.0;
  c = c < f.top ? c : f.top;
  return static_cast<std::uint64_t>(c);
}

// ---- sorting ---------------------------------------------------------------------------------

struct Keyed {
  std::uint64_t key;
  std::uint32_t index;
};

// Records {key, i} for all points i, in increasing i.
template <std::size_t N>
void hilbert_keys(std::span<const Point3> points, const Frame& f, Keyed* rec) {
  constexpr int kBits = kBitsPerAxis[N];
  CellBlock<N> x{};
  std::array<std::uint64_t, kBlock> key{};
  for (std::size_t first = 0; first < points.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, points.size() - first);
    for (std::size_t k = 0; k < N; ++k) {
      for (std::size_t b = 0; b < count; ++b) {
        x[k][b] = static_cast<std::uint32_t>(cell(f, points[first + b], k));
      }
      for (std::size_t b = count; b < kBlock; ++b) x[k][b] = 0;  // padding, discarded
    }
    hilbert_indices<N, kBits>(x, key);
    for (std::size_t b = 0; b < count; ++b) {
      rec[first + b] = {key[b], static_cast<std::uint32_t>(first + b)};
    }
  }
}

bool key_then_index(const Keyed& a, const Keyed& b) {
  return a.key < b.key || (a.key == b.key && a.index < b.index);
}

// Sorts rec[0, n) by (key, index), in place: a most-significant-digit radix sort, 8 bits per
// level from the top ("American flag sort": McIlroy, Bostic and McIlroy, "Engineering radix
// sort", Computing Systems 6(1), 1993). Each level counts the digit values, permutes the
// records into their buckets by following cycles, and recurses into each bucket; a level whose
// digit is the same in every record only counts. Buckets of at most kSmallBucket records, and
// records whose whole keys are equal, go to std::sort by (key, index), so ties are broken by
// index and any correct sort gives the same result.
//
// Why not std::sort throughout: on 1e6 uniform keys two radix levels leave buckets of about
// 15 records, against 20 levels of comparisons. Why not the simpler stable LSD radix sort
// (Knuth, TAOCP vol. 3, 5.2.5), whose passes are faster still: it needs a second buffer of n
// records, and the first touch of that fresh memory (page faults) costs more than the whole
// sort. Both measured: docs/performance.md, "Insertion orders".
constexpr std::size_t kSmallBucket = 64;

void sort_by_key(Keyed* rec, std::size_t n, int shift = 56) {
  if (n <= kSmallBucket || shift < 0) {
    std::sort(rec, rec + n, key_then_index);
    return;
  }
  constexpr std::size_t kRadix = 256;
  const auto digit = [shift](const Keyed& r) {
    return static_cast<std::size_t>((r.key >> shift) & 0xff);
  };
  // 32-bit counts (n < 2^32): 2 KiB of stack per level, at most 8 levels deep.
  std::array<std::uint32_t, kRadix> next{}, end{};
  for (std::size_t i = 0; i < n; ++i) ++end[digit(rec[i])];  // the counts, for now
  if (end[digit(rec[0])] == n) {  // one digit value: nothing moves at this level
    sort_by_key(rec, n, shift - 8);
    return;
  }
  std::uint32_t sum = 0;
  for (std::size_t v = 0; v < kRadix; ++v) {
    next[v] = sum;
    sum += end[v];
    end[v] = sum;
  }
  // Each record is moved once: take the first misplaced record of bucket v, drop it into its
  // bucket's next free slot, carry the record found there, until one belonging to v comes back.
  for (std::size_t v = 0; v < kRadix; ++v) {
    while (next[v] < end[v]) {
      Keyed carried = rec[next[v]];
      for (std::size_t d = digit(carried); d != v; d = digit(carried)) {
        std::swap(carried, rec[next[d]++]);
      }
      rec[next[v]++] = carried;
    }
  }
  std::size_t begin = 0;
  for (std::size_t v = 0; v < kRadix; ++v) {
    sort_by_key(rec + begin, end[v] - begin, shift - 8);
    begin = end[v];
  }
}

// All points along the curve, ties by index.
std::vector<std::uint32_t> hilbert_order(std::span<const Point3> points) {
  const std::size_t n = points.size();
  const Frame f = make_frame(points);
  // Uninitialized: every record is written before it is read, so zero-filling would be a wasted
  // pass over 16 bytes per point.
  const auto rec = std::make_unique_for_overwrite<Keyed[]>(n);
  switch (f.dim) {
    case 3:
      hilbert_keys<3>(points, f, rec.get());
      break;
    case 2:
      hilbert_keys<2>(points, f, rec.get());
      break;
    case 1:  // the 1D Hilbert curve is the order along the axis
      for (std::size_t i = 0; i < n; ++i) {
        rec[i] = {cell(f, points[i], 0), static_cast<std::uint32_t>(i)};
      }
      break;
    default:  // all points equal, or none: the input order
      return identity(n);
  }
  sort_by_key(rec.get(), n);
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = rec[i].index;
  return order;
}

// The largest first round of BRIO. Amenta, Choi and Rote's rounds are 1/2 samples down to a
// constant-size first round; what matters for the analysis is only that each round is a random
// sample of about half of what remains, so the constant is free. Below a few dozen points a
// spatial order buys nothing (the first points build the initial tetrahedra, walks are short
// anyway), so the halving stops at 64 (CGAL's Multiscale_sort stops at a threshold of the same
// kind).
constexpr std::size_t kBrioFirstRoundMax = 64;

// Rounds over the shuffled order, taken from the back: the last round is the last ceil(m/2) of
// the m = n positions, the one before it the last ceil(m/2) of the m = floor(n/2) positions
// left, and so on while more than kBrioFirstRoundMax are left; those form the first round.
// Each round is sorted along the Hilbert curve of the box of all the points (not of the round),
// so a round's curve passes through the regions in the same order as the previous round's.
//
// Rather than sorting each round on its own, all points are sorted along the curve once and
// then distributed to their rounds, keeping the curve order (a stable counting sort by round):
// the same result, each round in (key, index) order, at the cost of one Hilbert sort.
std::vector<std::uint32_t> brio_order(std::span<const Point3> points, std::uint64_t seed) {
  const std::size_t n = points.size();
  std::vector<std::uint32_t> order = identity(n);
  shuffle(order, seed);
  std::vector<std::uint8_t> round_of(n);  // at most 28 rounds for n < 2^32
  std::vector<std::size_t> next;          // per round: the next free position in it
  for (std::size_t end = n; end > 0;) {
    const std::size_t begin = end > kBrioFirstRoundMax ? end / 2 : 0;
    const auto r = static_cast<std::uint8_t>(next.size());
    for (std::size_t p = begin; p < end; ++p) round_of[order[p]] = r;
    next.push_back(begin);
    end = begin;
  }
  for (const std::uint32_t i : hilbert_order(points)) order[next[round_of[i]]++] = i;
  return order;
}

}  // namespace

std::vector<std::uint32_t> insertion_order(std::span<const Point3> points, InsertionOrder order,
                                           std::uint64_t seed) {
  if (points.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("insertion_order: more than 2^32 - 1 points");
  }
  switch (order) {
    case InsertionOrder::kInput:
      return identity(points.size());
    case InsertionOrder::kRandom: {
      std::vector<std::uint32_t> v = identity(points.size());
      shuffle(v, seed);
      return v;
    }
    case InsertionOrder::kHilbert:
      return hilbert_order(points);
    case InsertionOrder::kBrioHilbert:
      return brio_order(points, seed);
  }
  return identity(points.size());  // not reached for valid enumerators
}

}  // namespace skinmesh::delaunay
