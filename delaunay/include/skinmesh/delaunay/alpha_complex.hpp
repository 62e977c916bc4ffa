// SPDX-License-Identifier: MIT
// The alpha filtration of a regular triangulation, the dual complex K_B of the union of balls,
// its components, voids and Betti numbers (thesis §2.1.4, §4.3, Algorithm 4.1; Edelsbrunner,
// "The union of balls and its dual shape", DCG 13, 1995; Delfinado and Edelsbrunner, "An
// incremental algorithm for Betti numbers of simplicial complexes on the 3-sphere", CAGD 12,
// 1995).
//
// Convention: alpha is added to every weight (squared radius). The balls at alpha are
// B_i(alpha) = {x : pi(x, b_i) <= alpha}, so alpha = 0 is the union of the input balls and
// alpha is a squared length (the thesis grows by alpha^2 in §2.1.4 and by alpha in §2.2.3;
// docs/design.md §4 fixes the squared radius). A simplex X of the triangulation D_B belongs to the
// alpha complex K_alpha when its power cell nu_X meets the union of the balls B(alpha).
//
// Birth values. On the flat orthogonal to X the power distance to X's spheres is
// pi(x, X) = w_X + ||x - z_X||^2, with (z_X, w_X) the smallest orthosphere of X. When z_X lies
// in nu_X -- no vertex of X's link is closer than orthogonal to that orthosphere, X is
// "unattached" -- the minimum of pi over nu_X is w_X, and X is born at alpha = w_X. Otherwise
// ("attached") the minimum lies on the boundary of nu_X, which is the union of the power
// cells of the cofaces one dimension up, so X is born with the first of them. Faces are thus
// never born after their cofaces. Births are doubles (constructions); they are made monotone
// along faces by taking the minimum with the cofaces' births, so every threshold gives a
// subcomplex.
//
// Exact membership at alpha = 0. The dual complex is decided by exact predicates only, from
// the top dimension down: X is in K_0 if a coface is, or if it is unattached (exact
// orthosphere_power_sign / power_test, a tie -- z_X on the boundary of nu_X -- counts as
// unattached, the cell being closed) and the exact sign of w_X is not positive (closed
// balls: tangent balls meet). The result is a simplicial complex by construction, whatever
// the rounding of the births.
//
// Voids (Algorithm 4.1). The complement of K in R^3 is the union of the open tetrahedra,
// triangles, edges and vertices outside K and of the unbounded outside of the hull. A simplex
// outside K has all its cofaces outside K, so every complement component contains
// tetrahedra (or the outside), and two tetrahedra are in one component iff they are joined by
// a chain of triangles outside K. Union-find over the tetrahedra outside K and one extra
// element for the outside (every infinite cell), merged across the triangles outside K,
// gives the components; the one holding the outside is unbounded, the others are the voids.
// The thesis scans the filter backwards from the last tetrahedron; the final sets do not
// depend on the scan order, so at a single alpha the storage order is used and no sorting is
// needed. The backward scan in filter order is what betti_curve() does.
//
// Betti numbers of K: b0 by union-find over its vertices and edges, b2 the number of bounded
// voids (Alexander duality), b1 = b0 + b2 - chi(K). betti_curve() computes all three
// incrementally along the filter (Delfinado-Edelsbrunner: an edge joins two components or
// creates a cycle; a triangle creates a void or kills a cycle, decided by the backward scan; a
// tetrahedron fills a void), independently of chi.
//
// Dimensions: a triangulation of dimension 3 is read from its cells; lower-dimensional inputs
// (one sphere, collinear or coplanar centres) from their finite simplices. Redundant spheres
// are in no simplex: they are covered by the other balls at every alpha.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/base/large_array.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::delaunay {

// A triangle's coface on the unbounded side of the hull.
inline constexpr std::uint32_t kOutside = ~std::uint32_t{0};

// A subcomplex of D_B: a flag per simplex, by dimension.
struct Subcomplex {
  std::array<std::vector<unsigned char>, 4> member;
  std::array<std::size_t, 4> counts{};  // members by dimension
  long long euler() const {
    return static_cast<long long>(counts[0]) - static_cast<long long>(counts[1]) +
           static_cast<long long>(counts[2]) - static_cast<long long>(counts[3]);
  }
};

// A component of the complement of a subcomplex.
struct Void {
  std::vector<std::uint32_t> tetrahedra;  // indices into AlphaComplex::tetrahedra()
  double volume = 0;                      // of those tetrahedra (the void of the complex)
  // The power vertex of the void's tetrahedron with the largest birth: a point outside
  // every ball (pi >= that birth > alpha for every sphere), in the void of the union of balls
  // that corresponds to this one. Bounded voids only.
  Point3 interior_point;
  bool has_interior_point = false;
  bool bounded = true;  // false for the component holding the outside of the hull
};

struct Topology {
  std::array<long long, 3> betti{};  // b0, b1, b2
  long long euler = 0;
  // Per input sphere: its component of K (0..b0-1), or kOutside when it is not a vertex of K
  // (a redundant sphere is covered by others but is no vertex: look up a ball covering it).
  std::vector<std::uint32_t> component;
  // When voids are requested: the bounded voids (b2 of them, the largest first), then the
  // unbounded component (always present; without tetrahedra below dimension 3).
  std::vector<Void> voids;
};

struct FiltrationEntry {
  double birth;
  std::uint32_t index;  // into the simplices of that dimension
  std::uint8_t dimension;
};

// The Betti numbers on [alpha, next alpha): one entry per birth value where they change.
struct BettiStep {
  double alpha;
  std::array<long long, 3> betti;
};

class AlphaComplex {
 public:
  explicit AlphaComplex(const RegularTriangulation& rt);
  // The same from an explicit list of top simplices (sorted input indices, all of dimension
  // `dimension`), for lower-dimensional triangulations and for cross-checks of the cell path.
  AlphaComplex(std::span<const WeightedPoint> spheres, int dimension,
               std::span<const std::vector<std::uint32_t>> top_simplices);

  int dimension() const { return dimension_; }
  std::span<const WeightedPoint> spheres() const { return spheres_; }

  // The simplices of D_B, as input sphere indices in increasing order.
  std::span<const std::uint32_t> vertices() const { return vertices_; }
  std::span<const std::array<std::uint32_t, 2>> edges() const { return edges_; }
  std::span<const std::array<std::uint32_t, 3>> triangles() const { return triangles_; }
  std::span<const std::array<std::uint32_t, 4>> tetrahedra() const { return tetrahedra_; }
  // The tetrahedra on the two sides of each triangle (kOutside beyond the hull); empty below
  // dimension 3.
  std::span<const std::array<std::uint32_t, 2>> triangle_cofaces() const { return cofaces_; }
  std::array<std::size_t, 4> counts() const {
    return {vertices_.size(), edges_.size(), triangles_.size(), tetrahedra_.size()};
  }

  // Birth values and attachment, by dimension and index (see above). attached() is the
  // decision the birth value was computed with (double arithmetic); membership in K_0 never
  // depends on it, it uses the exact predicates.
  std::span<const double> births(int dim) const { return birth_[static_cast<std::size_t>(dim)]; }
  bool attached(int dim, std::size_t i) const {
    return (flags_[static_cast<std::size_t>(dim)][i] & kAttached) != 0;
  }
  // The smallest orthosphere of a simplex (double construction).
  kernel::Orthosphere orthosphere(int dim, std::size_t i) const;

  // K_0, the dual complex of the balls, decided exactly.
  Subcomplex dual_complex() const;
  // K_alpha from the double births (births <= alpha); alpha == 0 gives dual_complex().
  Subcomplex complex_at(double alpha) const;

  // Components, voids and Betti numbers of a subcomplex of this complex.
  Topology topology(const Subcomplex& k, bool list_voids = false) const;

  // All simplices ordered by (birth, dimension, index): the filter of §4.3.
  std::vector<FiltrationEntry> filtration() const;
  // The Betti numbers along the whole filtration (Delfinado-Edelsbrunner), starting from the
  // empty complex at -infinity.
  std::vector<BettiStep> betti_curve() const;

  std::size_t bytes() const;

 private:
  static constexpr unsigned char kAttached = 1;
  static constexpr unsigned char kMember = 2;  // of K_0 (exact)

  struct Decision {
    double birth = 0;
    unsigned char flags = 0;
  };
  static Decision decide(std::span<const WeightedPoint> s, std::span<const std::uint32_t> x,
                         std::span<const std::uint32_t> link, double coface_birth,
                         bool coface_member);
  void build_from_cells(const RegularTriangulation& rt);
  void build_from_simplices(std::span<const std::vector<std::uint32_t>> top);

  int dimension_ = -1;
  std::vector<WeightedPoint> spheres_;
  base::LargeVector<std::uint32_t> vertices_;
  base::LargeVector<std::array<std::uint32_t, 2>> edges_;
  base::LargeVector<std::array<std::uint32_t, 3>> triangles_;
  base::LargeVector<std::array<std::uint32_t, 4>> tetrahedra_;
  base::LargeVector<std::array<std::uint32_t, 2>> cofaces_;
  std::array<base::LargeVector<double>, 4> birth_;
  std::array<base::LargeVector<unsigned char>, 4> flags_;
};

}  // namespace skinmesh::delaunay
