// SPDX-License-Identifier: MIT
// Insertion orders for incremental construction: input order, random, and the biased
// randomized insertion order (BRIO; Amenta, Choi and Rote, "Incremental constructions con
// BRIO", SoCG 2003) with each round sorted along a Hilbert curve. Spatially coherent orders
// make the walk from the previously inserted point short; the randomness of BRIO keeps the
// expected work of randomized incremental construction.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::delaunay {

enum class InsertionOrder { kInput, kRandom, kHilbert, kBrioHilbert };

// A permutation of 0..points.size()-1: the order in which to insert the points. Deterministic
// for a given seed. kHilbert sorts all points along one 3D Hilbert curve over their bounding
// box; kBrioHilbert shuffles, splits into rounds of doubling size (the last round holds about
// half the points) and sorts each round along the Hilbert curve.
//
// kInput: 0, 1, ..., n-1.
//
// kRandom: a uniform random permutation, by Fisher-Yates driven by std::mt19937_64(seed) with
// a written-out index draw, so a seed gives the same permutation with every compiler and
// standard library. kInput and kHilbert ignore the seed.
//
// kHilbert: each point's cell in a grid of 2^21 cubes per axis over the bounding box (cubes of
// the box's largest extent) is numbered along the Hilbert curve (Skilling's construction), and
// points are sorted by (cell number, index): ties, duplicates included, keep the input order.
// On a regular 2^m grid spanning the box, consecutive points are face neighbours. An axis whose
// extent is below 2^-21 of the largest (zero for axis-aligned coplanar or collinear input) is
// dropped, and the curve is the 2D Hilbert curve (32 bits per axis) or the order along the
// line; all points equal gives the input order.
//
// kBrioHilbert (Amenta, Choi and Rote): the kRandom permutation for the same seed, cut from
// the back into rounds: the last round is its last ceil(n/2) positions, the round before the
// last ceil(m/2) of the m = floor(n/2) positions left, and so on while more than 64 are left;
// those form the first round. Each round holds the points of those positions in kHilbert order
// (the curve of the box of all the points, so consecutive rounds sweep space the same way).
// For n <= 64 this is the kHilbert order.
//
// Preconditions: points.size() < 2^32 (else std::length_error). Coordinates finite; a
// non-finite coordinate does not crash: the box is that of the finite coordinates, and NaN and
// -inf sort as the low end of their axis, +inf as the high end. Coordinates may span the whole
// double range (1e-300 .. 1e300, up to +-DBL_MAX, subnormal).
//
// Cost: O(n log n) time at worst, a few linear passes in practice (bench/bench_spatial_sort;
// figures in docs/performance.md); scratch of 16 bytes per point (21 for kBrioHilbert)
// besides the result, in a few allocations (none per point).
std::vector<std::uint32_t> insertion_order(std::span<const Point3> points, InsertionOrder order,
                                           std::uint64_t seed = 0);

}  // namespace skinmesh::delaunay
