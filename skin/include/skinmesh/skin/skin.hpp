// SPDX-License-Identifier: MIT
// The skin surface F_B of a set of spheres B for a shrink factor s in (0,1): its mixed complex,
// patch quadrics, implicit value and gradient, local length scale, segment and ray
// intersection, projections and components (thesis §2.2, §3.2, §4.3; docs/design.md §4).
//
// Mixed cells. For every simplex delta_X of the regular triangulation D_B (vertices, edges,
// triangles, tetrahedra) the mixed cell is mu_X = (1-s) delta_X + s nu_X, with nu_X the power
// cell of X. Let z_X be the centre of the smallest orthosphere of X and w_X = pi_i(z_X) its
// weight (for a vertex, z_i and -w_i). Every x splits as x - z_X = y_d + y_n, parallel to
// aff(delta_X) and to its orthogonal complement aff(nu_X) - z_X, and
//   p(x) = z_X + y_d/(1-s),   q(x) = z_X + y_n/s,   x = (1-s) p(x) + s q(x).
// Hence x lies in mu_X iff p(x) lies in delta_X and q(x) in nu_X: both are linear conditions
// on x, so a mixed cell is an intersection of half-spaces, one per facet of delta_X (the
// barycentric coordinate of p opposite a vertex, crossing into the facet's mixed cell) and one
// per vertex j of X's link (q no farther in power from X than from j, crossing into the
// coface X+j). The half-spaces are formed on the fly, in double, from the sphere data; no
// mixed-cell vertex is ever constructed.
//
// The skin in mu_X is the quadric Q_X(x) = |y_d|^2/(1-s) - |y_n|^2/s - w_X = 0, and the
// continuous implicit function is F(x) = -s Q_X(x) on mu_X:
//   F(x) = |y_n|^2 - s/(1-s) |y_d|^2 + s w_X,
// which equals min over the convex combinations b of B of pi(x, shrunk b) (the definitional
// oracle of docs/design.md §4): negative in the body, zero on the skin, positive outside, C^1
// across the faces of the mixed complex. Its gradient is 2 y_n - 2 s/(1-s) y_d, so the outward
// normal is that vector normalised.
//
// Point location is a walk in the mixed complex: at a cell, the most violated half-space
// names the neighbour to go to. For s = 1/2 this is an active-set method on F's quadratic
// program (the support of the minimiser names the cell). The walk starts at the vertex cell
// of a sphere near x (a uniform grid of the centres) or at a caller's hint; after a number of
// steps it picks violated half-spaces at random (a stochastic walk, which cannot cycle for
// ever) and after many more it falls back to examining every cell, taking the one that x
// violates least. It therefore always returns a cell, within a tolerance of 1e-12 times the
// input's size, or of the rounding of its coordinates when that is larger (far from the
// origin: location_tolerance()); there the value is right to the same order because F is C^1.
// That tolerance and the others of the queries are named and explained in
// skin/src/tolerances.hpp.
//
// Queries and threads. A Skin does not change once built: every query is const, any number of
// threads may query one Skin at once, and an answer depends only on the query's arguments --
// not on other threads, nor on earlier queries (tests/skin/test_skin_threads.cpp checks this).
// What the queries keep between calls (the half-spaces of the last cells asked for, 256 slots;
// the frame of the last cell; project()'s buffer of crossings) lives in thread_local caches,
// keyed by a number no other Skin of the process has, and is never handed out: every span and
// reference a public function returns (spheres(), cell_spheres(), components(),
// singular_points(), triangulation(), ...) is into the Skin itself and valid while it lives.
// stats() sums over all threads (relaxed atomic counters). A thread's caches are freed when the
// thread ends, not with the Skin.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "skinmesh/delaunay/alpha_complex.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::skin {

using ::skinmesh::Point3;
using ::skinmesh::Vec3;
using ::skinmesh::WeightedPoint;

inline constexpr std::uint32_t kNone = ~std::uint32_t{0};

// A mixed cell, named by its Delaunay simplex: dimension 0..3 and index into the simplices of
// that dimension (AlphaComplex order).
struct MixedCell {
  std::uint8_t dim = 0;
  std::uint32_t index = kNone;
  bool valid() const { return index != kNone; }
  friend bool operator==(const MixedCell&, const MixedCell&) = default;
};

// One face of a mixed cell as a half-space n.x + c >= 0 (n a unit vector, so n.x + c is the
// signed distance to the face plane) and the cell on its other side.
struct CellPlane {
  Vec3 n;
  double c = 0;
  MixedCell across;  // invalid when the face is on the hull side of an unbounded cell
};

// A point where a segment or ray crosses the skin, in order along it.
struct Crossing {
  double t = 0;  // parameter: point = origin + t (end - origin), or origin + t direction
  Point3 point;
  MixedCell cell;         // the mixed cell (patch) the crossing lies in
  bool entering = false;  // F goes from positive to negative (into the body) along the line
};

// A component of the skin surface (thesis §4.3). Each separates one component of the body
// from one component of its complement: the outer skin of a dual-complex component, or the
// skin lining one bounded void of the dual complex.
struct SkinComponent {
  enum class Kind : unsigned char { kOuter, kCavity };
  Kind kind = Kind::kOuter;
  std::uint32_t body = 0;        // component of the dual complex (Topology::component)
  std::uint32_t region = kNone;  // bounded void index (Topology::voids), kNone = unbounded
  Point3 seed;                   // a point on this component of the skin
  Vec3 normal;                   // unit outward normal there (out of the body)
  MixedCell cell;                // the patch holding the seed
};

// The quadric of a patch: Q_X(x) = y^T A y - w with y = x - centre and
// A = P/(1-s) - (I - P)/s, P the orthogonal projector onto the directions of aff(delta_X)
// (zero for a vertex, the identity for a tetrahedron).
struct PatchQuadric {
  Point3 centre;
  double weight = 0;
  double p[3][3] = {};
  Vec3 delta_part(Vec3 v) const {
    return {p[0][0] * v.x + p[0][1] * v.y + p[0][2] * v.z,
            p[1][0] * v.x + p[1][1] * v.y + p[1][2] * v.z,
            p[2][0] * v.x + p[2][1] * v.y + p[2][2] * v.z};
  }
};

// The eigenvalues (ascending) of the quadric's matrix A = P/(1-s) - (I - P)/s restricted to
// the plane orthogonal to the unit vector n: the second fundamental form of the level set of
// Q with normal n, up to the factor 2/|grad Q| (curvatures) or -1/t (height Hessians, morse).
std::array<double, 2> tangent_eigenvalues(const PatchQuadric& q, double shrink, Vec3 n);

struct SkinOptions {
  double shrink = 0.5;
};

// Wall-clock seconds of the construction's phases.
struct SkinBuildTimes {
  double triangulation = 0, dual_complex = 0, mixed_complex = 0, components = 0;
};

struct SkinStats {
  std::size_t locate_calls = 0;
  std::size_t locate_steps = 0;
  std::size_t stochastic_walks = 0;  // walks that switched to random choices
  std::size_t brute_force = 0;       // walks that fell back to examining every cell
};

class Skin {
 public:
  // Throws std::invalid_argument if shrink is not in (0,1), or a sphere is not finite or out
  // of the input range (kernel/input_range.hpp: the message is input_range_problem's).
  explicit Skin(std::span<const WeightedPoint> spheres, SkinOptions options = {});
  ~Skin();
  Skin(const Skin&) = delete;
  Skin& operator=(const Skin&) = delete;

  double shrink() const { return s_; }
  std::span<const WeightedPoint> spheres() const { return spheres_; }
  const delaunay::RegularTriangulation& triangulation() const { return *rt_; }
  const delaunay::AlphaComplex& alpha_complex() const { return *alpha_; }
  const delaunay::Subcomplex& dual_complex() const { return dual_; }
  const delaunay::Topology& dual_topology() const { return topology_; }
  std::size_t redundant() const { return redundant_; }
  // Number of mixed cells by the dimension of their Delaunay simplex.
  std::array<std::size_t, 4> mixed_cells() const;
  // Euler characteristic of the skin: twice that of the dual complex (Lemma 3.2.1).
  long long euler() const { return 2 * dual_.euler(); }
  // A length for tolerances: the diagonal of the box of the balls (at least 1e-300).
  double scale() const { return scale_; }
  // The rounding of a position in the input's coordinates: 16 ulps of the largest |coordinate|
  // of the box (0 without spheres). Far from the origin it exceeds 1e-12 scale(), and every
  // tolerance on positions must be at least this (skin/src/tolerances.hpp, kRoundingUlps).
  double rounding() const { return rounding_; }
  // The tolerance of the point location: a point violating none of a cell's half-spaces by
  // more than this is in the cell; max(1e-12 scale(), rounding()).
  double location_tolerance() const;
  Point3 box_min() const { return box_min_; }
  Point3 box_max() const { return box_max_; }

  // --- the cells (arguments must be valid cells of this skin) -----------------------------
  std::span<const std::uint32_t> cell_spheres(MixedCell c) const;  // input sphere indices
  Point3 centre(MixedCell c) const;                                // z_X
  double weight(MixedCell c) const;                                // w_X = pi_i(z_X)
  PatchQuadric quadric(MixedCell c) const;
  // The part of v parallel to aff(delta_X) (y_d above); v minus it is the nu part.
  Vec3 delta_part(MixedCell c, Vec3 v) const;
  // The half-spaces bounding mu_X (unbounded cells have fewer).
  void planes(MixedCell c, std::vector<CellPlane>& out) const;
  // min over the half-spaces of n.x + c: >= 0 inside the cell (infinity for no half-space).
  // With a floor, it may stop at the first half-space below it (and return that value).
  double margin(MixedCell c, const Point3& x,
                double floor = -std::numeric_limits<double>::infinity()) const;
  // The cells adjacent to c (faces and cofaces of its simplex).
  std::vector<MixedCell> neighbours(MixedCell c) const;
  // The vertex cell of an input sphere, invalid for a redundant sphere.
  MixedCell vertex_cell(std::uint32_t sphere) const;

  // --- point queries ---------------------------------------------------------------------
  // Safe to call from several threads at once (the opening comment). A non-finite point
  // locates nowhere (invalid cell), its value is NaN (+infinity without spheres); lines with
  // non-finite data have no crossings.
  MixedCell locate(const Point3& x) const;
  MixedCell locate(const Point3& x, MixedCell hint) const;
  // F(x), continuous, negative inside the body (docs/design.md §4 scale: equals the QP oracle).
  double value(const Point3& x) const;
  double value_in(MixedCell c, const Point3& x) const;  // the quadric of c, anywhere
  Vec3 gradient(const Point3& x) const;
  Vec3 gradient_in(MixedCell c, const Point3& x) const;
  // Both at once (the line walk polishes its roots with the two).
  double value_gradient_in(MixedCell c, const Point3& x, Vec3* gradient) const;
  Vec3 normal(const Point3& x) const;  // gradient normalised (zero at a cell centre)
  // The same from the quadric of c (the cell x lies in, e.g. a crossing's: no walk; the skin
  // is C^1, so a neighbouring cell's normal differs by rounding only).
  Vec3 normal_in(MixedCell c, const Point3& x) const;
  // The local length scale rho (thesis §2.2.3): the reciprocal of the larger principal
  // curvature of the level set of Q_X through x. For s = 1/2 it equals |x - z_X| exactly
  // (the thesis's formula, returned as such); for other s it is computed from the quadric's
  // shape operator, which on sphere patches (vertex and tetrahedron cells) is again
  // |x - z_X|.
  double local_length_scale(const Point3& x) const;
  double local_length_scale_in(MixedCell c, const Point3& x) const;

  // --- lines ---------------------------------------------------------------------------
  // Every crossing of the closed segment [a, b] with the skin, in order, found by solving
  // each traversed cell's quadric on the piece of the segment inside that cell. The number
  // of crossings has the parity of the sign change of F between a and b.
  std::vector<Crossing> intersect_segment(const Point3& a, const Point3& b) const;
  // The same, the walk to a's cell starting at a hint (any cell, ideally near a).
  std::vector<Crossing> intersect_segment(const Point3& a, const Point3& b, MixedCell hint) const {
    return intersect_segment_from(a, b, hint);
  }
  // The same into `out` (replaced), reusing its storage: for callers that walk many short
  // segments (the mesher's restricted tests), which would otherwise allocate once per walk.
  void intersect_segment(const Point3& a, const Point3& b, MixedCell hint,
                         std::vector<Crossing>& out) const;
  // Crossings of the ray origin + t direction, t >= 0 (at most max_crossings of them).
  std::vector<Crossing> intersect_ray(const Point3& origin, const Vec3& direction,
                                      std::size_t max_crossings = ~std::size_t{0},
                                      MixedCell hint = {}) const;
  // The crossing of the line through x along direction that is nearest to x.
  // A hint (any cell near x, e.g. the patch of a nearby skin point) speeds up the walks.
  std::optional<Crossing> project(const Point3& x, const Vec3& direction,
                                  MixedCell hint = {}) const;
  // A closest point of the skin to x: iterated projection along the normal until x - p is
  // normal at p. Unique and exact (to rounding) for x within the local reach, rho of the
  // foot point; farther away it is a local minimum of the distance.
  std::optional<Crossing> closest_point(const Point3& x) const;

  // --- topology ------------------------------------------------------------------------
  // One per component and per bounded void of the dual complex (b0 + b2 of them), the outer
  // skins first in body order, then the cavities in void order. A component whose seed the
  // line walk does not find is left out, so a client compares the count with b0 + b2: that
  // happens only far from the origin, where the spheres are a few ulps of their coordinates
  // (300 random spheres of radius <= 0.075 moved by 1e14: 214 of 215); in the exact local
  // frame (local_frame.hpp) of the same input the count is right.
  const std::vector<SkinComponent>& components() const { return components_; }
  // Singular points of the skin: centres z_X of mixed cells with w_X = 0 that lie in their
  // cell. w_X = 0 exactly (the kernel's exact sign for the spheres as given), or to within the
  // rounding of radii squared (|w_X| at most 1e-13 of the terms it is computed from; the unit
  // cube's corners at r = sqrt(1/2) are tangent only to 1e-16 in double). There the patch
  // degenerates to a double cone (two tangent balls) or a point (a zero-radius sphere), the
  // skin is no smooth surface, and the identities of Lemma 3.2.1 and of Morse theory need not
  // hold.
  const std::vector<MixedCell>& singular_points() const { return singular_; }
  // The body component (Topology::component numbering) of a point with F(x) < 0, found as
  // the component of a ball containing x (kNone if x is in no ball).
  std::uint32_t body_component(const Point3& x) const;
  // The sphere nearest to x in power distance (for a point of the skin: the atom it belongs
  // to), kNone without spheres or for a non-finite x.
  std::uint32_t nearest_sphere(const Point3& x) const;
  // The same with the point location started at `hint` (a patch at or next to x): the
  // surface mesher asks once per output vertex and knows each vertex's patch.
  std::uint32_t nearest_sphere(const Point3& x, MixedCell hint) const;

  std::size_t bytes() const;
  SkinStats stats() const;
  const SkinBuildTimes& build_times() const { return times_; }

 private:
  struct Impl;  // the mixed complex and the per-thread caches (skin/src/skin_impl.hpp)
  void build_complex();
  void build_grid();
  void build_components();
  void find_singular_points();
  std::uint32_t power_nearest(const Point3& x, std::uint32_t start_sphere) const;
  std::vector<Crossing> intersect_segment_from(const Point3& a, const Point3& b,
                                               MixedCell hint) const;
  std::uint32_t body_component_near(const Point3& x, MixedCell hint) const;

  double s_;
  std::vector<WeightedPoint> spheres_;
  std::unique_ptr<delaunay::RegularTriangulation> rt_;
  std::unique_ptr<delaunay::AlphaComplex> alpha_;
  delaunay::Subcomplex dual_;
  delaunay::Topology topology_;
  std::size_t redundant_ = 0;
  double scale_ = 1;
  double rounding_ = 0;
  Point3 box_min_, box_max_;
  std::unique_ptr<Impl> impl_;
  std::vector<SkinComponent> components_;
  std::vector<MixedCell> singular_;
  SkinBuildTimes times_;
};

}  // namespace skinmesh::skin
