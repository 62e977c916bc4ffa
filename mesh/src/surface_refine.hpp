// SPDX-License-Identifier: MIT
// The sweep's local refinement (thesis §3.4.4), after the sweep on the closed mesh: Cheng et
// al.'s Conditions (the thesis's §3.4.3) for C = 0.08, Q = 1.65,
//   [L] R_ab > (C / Q) rho_ab for every edge ab     (R_ab = |ab| / 2, rho_ab = max(rho(a), rho(b)))
//   [U] R_abc < C Q rho_abc for every triangle abc  (R_abc its circumradius, rho_abc = min)
// enforced by the three stacks of §3.4.4, popped in that order: flips of edges that are not
// locally Delaunay (the angles across them add up to more than pi), contractions of the edges
// [L] refuses (one end merged into the other, where the edge's link is its two opposite
// vertices), and insertions into the triangles [U] refuses: the skin point along the normal
// through the circumcentre (Cheng et al.'s point at equal distance from the corners), put into
// the triangle the circumcentre lies in (a walk across the sides it lies beyond) or onto the
// side it lies near; failing that, the midpoint of the longest side, on the skin. An insertion
// that would make an edge [L] refuses is not made, so insertions never feed the contraction
// stack; a contraction may make a triangle [U] refuses, which goes on the insertion stack
// (as §3.4.4 says). Each operation pushes what it changed back on the stacks.
//
// Why the bound follows. In a triangle whose shortest edge is ab, the least angle t has
// sin t = |ab| / (2 R_abc) > (2 (C/Q) rho_ab) / (2 C Q rho_abc) >= 1 / Q^2, since
// rho_ab >= rho_abc: arcsin(1 / Q^2) = 21.54 degrees, once [L] and [U] hold everywhere.
// The thesis's sweep refines during the sweep, with its front edges not flippable; after the
// sweep there is no front, which is the setting of Cheng et al.'s own refinement. The
// operations keep the topology (a contraction only where the edge's link is its two
// opposite vertices, no operation making a triangle turn more than 45 degrees from the skin's
// normals); the caller certifies the mesh and claims the bound only when conditions_hold()
// finds both Conditions everywhere.
#pragma once

#include <cstddef>

#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh::detail {

inline constexpr double kConditionC = 0.08;
inline constexpr double kConditionQ = 1.65;

struct RefineCounts {
  std::size_t flips = 0, contractions = 0, insertions = 0;
  bool finished = false;  // the stacks ran empty (not stopped by the operation limit)
};

// `mesh` needs positions, normals and rho (the skin's local length scale at each vertex), and
// is closed and oriented; it stays so. Stops after `max_operations` (0: 20 per triangle).
RefineCounts refine_to_conditions(const skin::Skin& skin, SurfaceMesh& mesh,
                                  std::size_t max_operations = 0);

// Whether [L] holds on every edge and [U] on every triangle (from positions and rho alone),
// and the counts of those that fail.
struct ConditionCheck {
  std::size_t short_edges = 0;     // [L] fails
  std::size_t large_triangles = 0; // [U] fails
  bool holds() const { return short_edges == 0 && large_triangles == 0; }
};
ConditionCheck check_conditions(const SurfaceMesh& mesh);

}  // namespace skinmesh::mesh::detail
