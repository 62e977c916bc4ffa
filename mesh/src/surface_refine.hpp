// SPDX-License-Identifier: MIT
// The sweep's local refinement (thesis §3.4.4), on the closed mesh after the sweep and, with
// SweepOptions::refine_in_sweep, on the partial mesh during it (LocalRefiner with FrontHooks): Cheng et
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
// After the sweep there is no front, which is the setting of Cheng et al.'s own refinement.
// During it (the thesis's extensions): a front edge has one triangle, so it is never flipped;
// a contraction never removes a front vertex; an insertion whose walk leaves the partial mesh
// across a front edge, or whose vertex falls on one, splits that front edge instead, when the
// front allows it (the sweep allows only edges of at least two disk radii; the others keep the
// triangle waiting until the edge has left the front). Either way a flip is made only when its
// new edge is locally Delaunay in its turn. The operations keep the topology (a contraction only where the edge's link is its two
// opposite vertices, no operation making a triangle turn more than 45 degrees from the skin's
// normals); the caller certifies the mesh and claims the bound only when conditions_hold()
// finds both Conditions everywhere.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh::detail {

inline constexpr double kConditionC = 0.08;
inline constexpr double kConditionQ = 1.65;

struct RefineCounts {
  std::size_t flips = 0, contractions = 0, insertions = 0;
  std::size_t front_splits = 0;  // insertions made as a split of a front edge (a partial mesh)
  std::size_t waits = 0;         // insertions put off until the front passed (FrontHooks)
  bool finished = false;  // the stacks ran empty (not stopped by the operation limit)
};

// What the refinement of a partial mesh (the sweep's, during the sweep: §3.4.4) needs of the
// front around it. A front edge a -> b is a side with no triangle across it (b -> a); the
// refinement never flips it (it has one triangle), never removes a front vertex, and where an
// insertion would put its vertex beyond the front, or on a front edge, splits that edge
// instead (the thesis's three extensions of Cheng et al.'s refinement).
class FrontHooks {
 public:
  virtual ~FrontHooks() = default;
  // Whether v has a front edge (it may then not be removed by a contraction).
  virtual bool on_front(std::uint32_t v) const = 0;
  // Vertex v (the mesh's last) was made at skin point c: its record, not yet on the front.
  virtual void vertex_added(std::uint32_t v, const skin::Crossing& c) = 0;
  // Whether the front edge a -> b may be split (else the insertion waits, wait_for).
  virtual bool may_split(std::uint32_t a, std::uint32_t b) const = 0;
  // The front edge a -> b became a -> m -> b (m made just before, by vertex_added).
  virtual void front_split(std::uint32_t a, std::uint32_t b, std::uint32_t m) = 0;
  // The insertion into triangle slot t needs front edge a -> b split, which may_split
  // refused: the triangle is to be pushed again once a -> b has left the front.
  virtual void wait_for(std::uint32_t a, std::uint32_t b, std::uint32_t t) = 0;
  // A triangle came into the mesh (sign 1) or left it (-1).
  virtual void triangle_changed(const std::array<std::uint32_t, 3>& t, double sign) = 0;
};

// The refinement's mesh and stacks, for a closed mesh (refine_to_conditions, no hooks) or for
// a partial one that grows between runs (the sweep's, with hooks). Triangles are kept in slots
// (a removed triangle's slot is dead until compact()); each vertex knows its live triangles.
class LocalRefiner {
 public:
  using Tri = std::array<std::uint32_t, 3>;
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  // `mesh` needs positions, normals and rho; its triangles are taken as they are.
  LocalRefiner(const skin::Skin& skin, SurfaceMesh& mesh, FrontHooks* front = nullptr);

  // The mesh's new last vertex (added by the caller with its normal and rho), and a new
  // triangle (returns its slot) or a triangle's slot given new corners.
  void vertex_added();
  std::uint32_t add_triangle(const Tri& t);
  void replace_triangle(std::uint32_t t, const Tri& tri);
  // The live triangle holding the directed side a -> b, or kNone.
  std::uint32_t side(std::uint32_t a, std::uint32_t b) const;
  bool alive(std::uint32_t t) const { return t < alive_.size() && alive_[t]; }

  // The triangle in slot t, and the triangles around v, onto the stacks.
  void push_triangle(std::uint32_t t);
  void push_star(std::uint32_t v);
  // Pops the stacks (flips, then contractions, then insertions) until they are empty or
  // `max_operations` have been made in this call; false in the second case. clear() empties
  // the stacks.
  bool run(std::size_t max_operations);
  void clear();
  // The dead slots dropped, and the vertices without a triangle (renumbering the rest): the
  // refiner's last use (it keeps nothing of the mesh after it).
  void compact();
  const RefineCounts& counts() const { return counts_; }

 private:
  void add(std::uint32_t t, const Tri& tri, bool fresh, bool notify);
  void remove(std::uint32_t t, bool notify);
  std::uint32_t new_triangle(const Tri& tri);
  void replace(std::uint32_t t, const Tri& tri);
  static std::uint32_t third(const Tri& t, std::uint32_t a, std::uint32_t b);
  bool adjacent(std::uint32_t a, std::uint32_t b) const;
  std::vector<std::uint32_t> neighbours(std::uint32_t v) const;
  bool faces_out(const Tri& t) const;
  std::uint32_t add_vertex(const skin::Crossing& c);
  void drop_last_vertex();
  double angle_at(std::uint32_t c, std::uint32_t a, std::uint32_t b) const;
  bool flip_if_not_delaunay(std::uint32_t a, std::uint32_t b);
  bool contract(std::uint32_t a, std::uint32_t b);
  bool collapse(std::uint32_t gone, std::uint32_t kept);
  bool insert(std::uint32_t t, const Tri& tri);
  bool split_longest(const Tri& tri);
  bool insert_circumcentre(std::uint32_t t, const Tri& tri);
  bool split(std::uint32_t p, std::uint32_t q, const skin::Crossing& c);
  bool split_front(std::uint32_t p, std::uint32_t q, const skin::Crossing& c);
  bool split_at_midpoint(std::uint32_t p, std::uint32_t q);
  bool wait(std::uint32_t p, std::uint32_t q);
  bool accept(const skin::Crossing& c, std::initializer_list<Tri> made,
              std::initializer_list<std::uint32_t> ends);

  const skin::Skin& skin_;
  SurfaceMesh& m_;
  FrontHooks* front_;
  std::vector<std::vector<std::uint32_t>> star_;  // per vertex, its live triangles
  std::vector<char> alive_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> flips_, contractions_;
  std::vector<std::pair<std::uint32_t, Tri>> insertions_;
  std::uint32_t inserting_ = kNone;  // the slot whose insertion is being tried
  bool waiting_ = false;             // and it waits for the front (FrontHooks::wait_for)
  RefineCounts counts_;
};

// The refinement of a closed mesh: `mesh` needs positions, normals and rho (the skin's local
// length scale at each vertex), and is closed and oriented; it stays so. Stops after
// `max_operations` (0: 20 per triangle).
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
