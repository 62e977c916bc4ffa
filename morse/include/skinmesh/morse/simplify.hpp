// SPDX-License-Identifier: MIT
// Protecting spheres at the critical points and the contraction of noisy saddle-extremum pairs
// in the Morse-Smale complex (thesis §3.3 "Elimination of the noisy critical points", Fig. 3.8;
// the radius from §3.4.3).
//
// The radius. The sweep's tangent disks at a vertex x have radius 0.208 rho(x): the largest
// edge length 2 R_ab that keeps Condition [U] for both ends, R_ab < CQ/(1 + 2CQ) rho(a) with
// C = 0.08, Q = 1.65 (the thesis's value; its printed formula drops the factor 2). The
// protecting sphere of a critical point has the same radius (§3.4.3), so that no step of the
// front jumps across one.
//
// The contraction (Fig. 3.8). Two protecting spheres meet when the distance of their centres is
// below the sum of their radii. For a saddle a whose sphere meets that of an extremum b at the
// end of one of its arcs, with a's other arc of that kind ending at c != b: a and b are removed,
// a's four arcs with them, and every other arc that ended at b now ends at c, its polyline
// extended by the arc back from b to a and on from a to c. Around c those arcs take the place
// of a's arc to c, in the order they had around b from a's arc on (the rotation of the merged
// vertex when the path b-a-c shrinks to a point), so the regions stay quadrangles
// min-saddle-max-saddle. The pairs are contracted nearest first (relative to the sum of their
// radii). A saddle whose two arcs of the kind both end at b is not contracted with b: that
// would make a loop (Morse theory cancels a pair joined by exactly one integral line).
//
// What is left. The thesis's reference [44] argues the contractions suffice for no two spheres
// to meet; spheres of two extrema, or of vertices not joined by an arc, can still meet on a
// bumpy surface. Those radii are then shrunk (beyond the thesis), each pair's distance shared
// in proportion to their radii, so that the sweep gets disjoint spheres; the count says how
// many were.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skinmesh/morse/morse_smale.hpp"

namespace skinmesh::morse {

inline constexpr double kProtectingFactor = 0.208;  // times rho (§3.4.3)

struct SimplifiedArc {
  std::uint32_t saddle = kNoVertex;  // index into MorseSmaleComplex::vertices
  std::uint32_t extremum = kNoVertex;
  ArcKind kind = ArcKind::kAscending;
  // The arcs of the traced complex it runs along: its own first, then for each contraction it
  // was extended through the contracted arc (walked backwards) and the saddle's other arc.
  std::vector<std::uint32_t> pieces;
  std::vector<Point3> points;  // from the saddle to the extremum
};

struct SimplifiedComplex {
  // Per vertex of the traced complex.
  std::vector<double> radius;  // the protecting radius, after any shrinking
  std::vector<char> alive;     // not contracted
  // Per arc of the traced complex (same indices): saddle == kNoVertex once removed.
  std::vector<SimplifiedArc> arcs;
  std::vector<std::vector<std::uint32_t>> rotation;  // per vertex, darts as in rotation_system
  CriticalCounts before, after;                      // min, saddle, max (direction: the complex's)
  std::size_t contracted_min = 0;  // saddle-minimum pairs removed
  std::size_t contracted_max = 0;  // saddle-maximum pairs removed
  std::size_t meeting_before = 0;  // pairs of vertices whose spheres meet, before contracting
  std::size_t meeting_after = 0;   // ... after contracting, before shrinking
  std::size_t refused = 0;         // meeting saddle-extremum pairs joined by both arcs (kept)
  std::size_t shrunk = 0;          // radii shrunk so that no two spheres meet
  bool ok = false;                 // the traced complex was consistent and the result checks
  std::string status;              // "ok" or the first reason it is not
};

// Requires a complex check_morse_smale finds consistent (otherwise returns ok = false with the
// reason and no contraction); `checked`, when given, is that check's result for msc, which is
// then not run again. Checks its result with check_simplified.
SimplifiedComplex simplify_morse_smale(const skin::Skin& skin, const MorseSmaleComplex& msc,
                                       double protecting_factor = kProtectingFactor,
                                       const std::vector<std::string>* checked = nullptr);

// The minima, saddles and maxima among the vertices marked alive.
CriticalCounts count_live(const MorseSmaleComplex& msc, const std::vector<char>& alive);

// Which vertices the contraction leaves, from the arcs' ends alone (no rotations, polylines
// or checks), for a traced complex that is not consistent: the same pairs in the same order
// as simplify_morse_smale (nearest first; a saddle whose two arcs of the kind end at the same
// extremum refused; the arcs into a removed extremum ending at the saddle's other one
// since), which on a consistent complex leaves the same vertices (tests/morse). An arc whose
// tracing failed contracts nothing. For the sweep's bowls: where the complex's regions cannot
// be trusted, its minima and their noisy pairs still can, where the arcs reach them.
std::vector<char> contract_by_arc_ends(const skin::Skin& skin, const MorseSmaleComplex& msc,
                                       double protecting_factor = kProtectingFactor);

// Sentences for what is wrong with a simplified complex (empty: consistent), from its arcs and
// rotations only: each live saddle has two ascending and two descending arcs, each ending at a
// live extremum of its kind with a polyline from the one to the other; check_regions on the
// rotations; no two live vertices' spheres meet.
std::vector<std::string> check_simplified(const skin::Skin& skin, const MorseSmaleComplex& msc,
                                          const SimplifiedComplex& simplified,
                                          MorseSmaleRegions* regions = nullptr);

}  // namespace skinmesh::morse
