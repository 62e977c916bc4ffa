// SPDX-License-Identifier: MIT
// Every tolerance and loop bound of the epsilon-sampling mesher, in one place (the skin's own
// are in skin/src/tolerances.hpp). None of them decides a combinatorial question: those go to
// the kernel's exact predicates. Each is a relative margin on a comparison of lengths that
// only saves work (a shortcut whose margin keeps it on the safe side of the exact test it
// stands for), a floor against a degenerate input, or a bound that stops a loop the theory
// says ends. Changing a value changes no guarantee, but may change which samples are placed.
#pragma once

#include <cstddef>

namespace skinmesh::mesh::tolerance {

// The long-edge shortcut (Algorithm 4.3; restricted_delaunay.hpp, has_long_edge): a triangle
// with an edge longer than twice the circumradius limit is dropped before its Voronoi edge is
// walked. The squared limit is widened by this relative margin so that the rounding of the
// squared lengths (a few ulps) never drops a triangle the exact comparison would keep.
inline constexpr double kLongEdge = 1e-9;

// mark_star applies the same shortcut once more, on the distances of a star cell's corners
// measured once, before restricted() applies it exactly; this looser margin keeps the
// pre-check from ever dropping a triangle that restricted()'s own check would take.
inline constexpr double kLongEdgePreCheck = 1e-6;

// The gamma-ball test's search radius gamma rho / (1 - gamma) (ball_free), widened by this
// relative margin so that no sample within the exact reach is missed by the grid query.
inline constexpr double kBallReach = 1e-9;

// The gamma-ball grid's cell side is never below this fraction of the skin's scale (the box
// diagonal): a skin of zero-radius spheres would otherwise ask for cells of size zero.
inline constexpr double kGridCellFloor = 1e-9;
// The median sphere's weight is taken as at least this (a set of zero radii).
inline constexpr double kGridWeightFloor = 1e-300;

// The outer scaffold keeps a point when no sphere is nearer than D (|q - z_j| >= r_j + D); the
// squared comparison is relaxed by this margin so that a point at exactly D (a sphere placed
// on the lattice of candidate directions) is not refused for a rounding error. The scaffold's
// result is certified afterwards, so the margin only decides which points are tried.
inline constexpr double kScaffoldClearance = 1e-12;

// The scaffold's grid searches (scaffold.cpp) give up past this many distance tests per
// sphere: a bucket can hold many spheres where radii differ much, and the scaffold only saves
// time (the molecules of the tables make 300 to 570).
inline constexpr std::size_t kScaffoldTestsPerSphere = 4096;

// The gap rounds (close_gaps) end when a round inserts nothing; each inserted point is a skin
// point with no sample within gamma rho, so the rounds end (the samples stay an empty-ball
// packing). This bound only stops a run that would not: no input of the tests or of the
// molecule tables takes more than 2 rounds.
inline constexpr std::size_t kMaxGapRounds = 32;

}  // namespace skinmesh::mesh::tolerance
