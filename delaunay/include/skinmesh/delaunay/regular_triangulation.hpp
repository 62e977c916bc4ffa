// SPDX-License-Identifier: MIT
// The regular (weighted Delaunay) triangulation of a set of spheres in 3D (thesis §2.1.3;
// Edelsbrunner and Shah, "Incremental topological flipping works for regular triangulations",
// Algorithmica 15, 1996), built incrementally on the combinatorial structure of tds.hpp.
//
// Uniqueness. Every decision is an exact predicate of the kernel, and ties are broken by the
// Devillers-Teillaud weight perturbation keyed by the input index (predicates.hpp), so the
// triangulation is the regular triangulation of the perturbed weights: one answer for every
// input, whatever the insertion order or the locator.
//
// Insertion. A new sphere p is located (a cell whose orthosphere p conflicts with), and if it
// conflicts with none it is redundant and recorded as such. Otherwise, by default
// (Insertion::kCavity), the cells in conflict with p -- connected, and star-shaped from p in the
// lifted sense -- are replaced by the cone from p over the boundary of their union
// (Tds3::cone): the composite of the 1-4, 2-3, 3-2 and 4-1 flips that Edelsbrunner and Shah's
// algorithm performs, which Insertion::kFlips performs one by one (see there). A vertex all of
// whose cells conflict with p drops out: it becomes redundant (the 4-1 flips).
// Conflict with an infinite cell (the hull facet f = abc seen from outside) means p lies
// strictly beyond f, or on its plane and closer than orthogonal to the smallest orthosphere of
// a, b, c (the 4-point power test), as in Devillers and Teillaud.
//
// Lower dimensions. Centres spanning k < 3 dimensions (one sphere, collinear or coplanar
// centres, the first spheres of any input) get the regular triangulation of their k-flat. It
// is stored as a 3-sphere all the same: the triangulated k-sphere (the k-simplices and the
// infinite ones) joined with 3 - k pairs of virtual vertices (T_j, B_j), j = k+1..3, so that
// every cell is one k-simplex and one virtual vertex of each remaining pair, and the same
// combinatorial structure, cavity operation and validity check serve every dimension. Conflict
// depends on the k-simplex only: the power test in the flat (5-, 4-, 3- or 2-point, perturbed)
// or, for an infinite simplex, "beyond its hull face in the flat, or on it and in conflict".
// The first sphere off the flat raises the dimension: T_{k+1} is renamed the new vertex,
// B_{k+1} the infinite vertex, and the cells holding both B_{k+1} and the infinite vertex
// collapse (Tds3::raise_dimension); no sphere becomes redundant by that (an off-flat centre
// can always be separated from the flat's lower hull by tilting). In dimensions below 3 a
// conflicting cell is found by scanning the cells (fine for the small and the planar inputs
// that stay there; a huge wholly coplanar input is slow).
//
// Weight changes (sliver exudation pumps vertices, thesis Alg. 5.3): raising the weight of a
// sphere lowers its lifted point; the cells that change are its star and the cells its new
// sphere conflicts with, and they are replaced by the cone from it over the boundary of their
// union (a vertex can become hidden; a redundant sphere can become a vertex). The change is
// recorded -- the cells removed, the cells created, the states changed -- so that undo()
// restores the triangulation exactly (the same cells, neighbours and states; cell ids may
// differ). Lowering a weight is done by undoing, in reverse order.
//
// Not in this version: flips at the hull or across a zero orientation (Insertion::kFlips
// leaves those facets to one re-coning, counted as a fallback).
//
// Locators: a remembering stochastic walk (Devillers, Pion and Teillaud, "Walking in a
// triangulation", 2002) from a hint cell, or the history DAG (every cell destroyed by an
// insertion points to the cells that replaced it) descended from the first cells, finished by
// the walk when the descent leaves the region it knows.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "skinmesh/delaunay/spatial_sort.hpp"
#include "skinmesh/delaunay/tds.hpp"
#include "skinmesh/kernel/constructions.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/kernel/types.hpp"

namespace skinmesh::delaunay {

enum class Locator { kWalk, kDag };

// How a sphere enters a 3-dimensional triangulation (both give the same, unique result):
//   kCavity  the conflict region replaced by one cone (Tds3::cone): the fast path;
//   kFlips   Edelsbrunner and Shah's algorithm: split the cell (1-4), facet (2-6) or edge
//            (n-2n) that holds the centre, then flip non-regular link facets by 2-3, 3-2 and
//            4-1 flips (a 4-1 flip hides a vertex). A facet whose flip would involve the
//            infinite vertex or a zero orientation (degenerate input), or that no flip can fix
//            yet, is left; if any remain when no flip applies, the star and the cells still in
//            conflict are re-coned exactly as in kCavity (counted as a fallback).
enum class Insertion { kCavity, kFlips };

struct TriangulationOptions {
  Locator locator = Locator::kWalk;
  InsertionOrder order = InsertionOrder::kBrioHilbert;
  std::uint64_t seed = 0;  // for the random orders and the stochastic walk
  Insertion insertion = Insertion::kCavity;
};

struct TriangulationStats {
  std::uint64_t inserted = 0;
  std::uint64_t redundant_on_arrival = 0;
  std::uint64_t hidden_later = 0;  // vertices made redundant by a later sphere
  std::uint64_t cavities = 0;      // insertions by cavity retriangulation
  std::uint64_t raises = 0;        // insertions that raised the dimension
  // Insertion::kFlips: local operations by kind, and fallbacks to a cavity.
  std::uint64_t flip14 = 0, flip23 = 0, flip32 = 0, flip41 = 0, split_facet = 0, split_edge = 0;
  std::uint64_t flip_fallbacks = 0;
  std::uint64_t cells_created = 0;
  std::uint64_t cells_destroyed = 0;
  std::uint64_t walk_steps = 0;
  std::uint64_t dag_steps = 0;
  std::uint64_t dag_max_depth = 0;  // the longest descent from a root to a live cell
};

class RegularTriangulation {
 public:
  enum class State : unsigned char { kPending, kVertex, kRedundant };

  // Vertex ids: 0 is the infinite vertex, 1..6 the virtual vertices T1, B1, T2, B2, T3, B3 of
  // the lower-dimensional representation, sphere i is vertex i + 7.
  static constexpr std::uint32_t kFirstSphereVertex = 7;
  static bool is_virtual(VertexId v) { return v.value >= 1 && v.value < kFirstSphereVertex; }

  explicit RegularTriangulation(TriangulationOptions options = {});

  // Inserts every sphere, in the order the options ask for. Indices are input positions.
  void insert_all(std::span<const WeightedPoint> spheres);
  // Appends one sphere and inserts it; a hint cell (live) starts the walk there.
  std::uint32_t insert(const WeightedPoint& sphere, std::optional<CellId> hint = std::nullopt);
  // The client told of every cell that insertions, flips, weight changes, undos and dimension
  // raises destroy and make (cell_observer.hpp; FacetMarks keeps a mark per triangle), or
  // none. With Insertion::kCavity in three dimensions an insertion is one cone: one report of
  // its conflict region dying, then one of the new vertex's star being born.
  void set_observer(CellObserver* observer) { tds_.set_observer(observer); }
  // Inserts a sphere unless `veto` objects: it sees the conflict region (the cells the sphere
  // would replace, still intact) and the index the sphere would get, before anything
  // changes. Returns the index, or nothing when vetoed or when the sphere would be redundant
  // (then it is not appended either). Dimension 3 only. (The volume mesher refuses a
  // circumcentre whose insertion would remove a protected facet, thesis Algorithm 5.1.)
  using InsertionVeto = std::function<bool(std::span<const CellId> region, std::uint32_t index)>;
  std::optional<std::uint32_t> insert_unless(const WeightedPoint& sphere,
                                             std::optional<CellId> hint,
                                             const InsertionVeto& veto);
  // Inside a veto (or preview_weight()'s `look`) only: the conflict region's boundary, each
  // facet as a region cell and the index of its corner opposite the facet (the cell across
  // lies outside the region), every facet once. The cone would join the new vertex to them.
  std::span<const Tds3::Facet> conflict_boundary() const { return boundary_; }

  // Renumbers the cells in the order of their corner first on the Hilbert curve of the centres
  // (dimension 3; not with the DAG locator, whose history names cells), dropping the dead
  // slots: for a triangulation built in an order that left neighbouring cells far apart in
  // memory (one point at a time along a mesher's front). The complex is unchanged.
  void compact_cells();

  // ---- access -------------------------------------------------------------------------------
  const Tds3& tds() const { return tds_; }
  int dimension() const { return dimension_; }  // of the centres' affine hull; -1 when empty
  std::size_t size() const { return spheres_.size(); }
  const WeightedPoint& sphere(std::uint32_t index) const { return spheres_[index]; }
  State state(std::uint32_t index) const { return state_[index]; }
  // The vertex of input index i, and back.
  static VertexId vertex_of(std::uint32_t index) { return VertexId{index + kFirstSphereVertex}; }
  static std::uint32_t index_of(VertexId v) { return v.value - kFirstSphereVertex; }
  const TriangulationStats& stats() const { return stats_; }

  // The finite cells as input-index quadruples in the cells' (positive) vertex order (empty
  // below dimension 3).
  std::vector<std::array<std::uint32_t, 4>> finite_cells() const;
  // The finite simplices of the top dimension (tetrahedra, triangles, edges or the single
  // vertex), each as sorted input indices, in increasing order.
  std::vector<std::vector<std::uint32_t>> finite_simplices() const;
  std::size_t redundant_count() const;
  // Bytes held (cells, vertices, history, spheres, scratch space: capacity, not size). After
  // insert_all the scratch space is released and unused capacity returned.
  std::size_t bytes() const;

  // ---- the power diagram, dual to the triangulation (dimension 3) ---------------------------
  // The orthosphere of a finite cell: its centre is the power vertex (the point of equal power
  // distance to the cell's four spheres, thesis §2.1.3), its weight the squared radius.
  kernel::Orthosphere orthosphere(CellId c) const;
  // The power edge dual to facet i of cell c: the segment between the two cells' power
  // vertices, or for a hull facet the ray from the finite cell's power vertex along the
  // facet's outward normal (`ray` true, `direction` not normalized).
  struct PowerEdge {
    Point3 from;
    Point3 to;       // the other end (segment)
    Vec3 direction;  // (ray)
    bool ray = false;
  };
  PowerEdge power_edge(CellId c, int i) const;
  // The power cell of a vertex: its power vertices (one per incident finite cell) and one
  // face per incident edge -- the polygon of the power vertices of the cells around that edge,
  // in rotation order. A vertex on the hull has an unbounded cell: the faces of its hull edges
  // are open polygons (their ends continue as rays), marked `bounded = false`.
  struct PowerFace {
    std::uint32_t neighbour;             // the sphere across the face
    std::vector<std::uint32_t> corners;  // indices into PowerCell::vertices, in order
    bool bounded = true;
  };
  struct PowerCell {
    std::vector<Point3> vertices;
    std::vector<CellId> cells;  // the cell of each power vertex
    std::vector<PowerFace> faces;
    bool bounded = true;
  };
  PowerCell power_cell(std::uint32_t index) const;
  // The cells, the facets (cell, index of the opposite vertex; one side of each) and the
  // adjacent spheres (edges) incident to a vertex; the infinite vertex is left out of the last.
  std::vector<CellId> incident_cells(std::uint32_t index) const;
  std::vector<Tds3::Facet> incident_facets(std::uint32_t index) const;
  std::vector<std::uint32_t> adjacent_spheres(std::uint32_t index) const;

  // ---- weight changes (dimension 3) -------------------------------------------------------
  struct WeightChange {
    std::uint32_t index = 0;
    double old_weight = 0;
    std::vector<std::array<VertexId, 4>> removed;  // the cells replaced, as they were
    std::size_t created = 0;  // how many cells replaced them (all incident to the sphere)
    std::vector<std::pair<std::uint32_t, State>> states;  // spheres whose state changed, before
  };
  // Raises the weight of sphere `index` to `weight` (not below the current one) and restores
  // regularity. Throws std::logic_error below dimension 3 or for a lower weight.
  // A redundant sphere is located from `hint` (live) when given, as insert() does.
  WeightChange raise_weight(std::uint32_t index, double weight,
                            std::optional<CellId> hint = std::nullopt);
  // Undoes a change; changes must be undone in reverse order.
  void undo(const WeightChange& change);
  // What raise_weight(index, weight) would replace, before anything changes: `look` sees the
  // vertex's star and the cells its heavier sphere conflicts with (reached from the star),
  // and conflict_boundary() their boundary, over which the raise would cone the vertex (each
  // new cell the region cell's corners with the vertex in place of the one opposite the
  // facet). Nothing changes. Dimension 3; `index` a vertex; `weight` not below its own.
  using WeightPreview = std::function<void(std::span<const CellId> region)>;
  void preview_weight(std::uint32_t index, double weight, const WeightPreview& look);

  // ---- checking -----------------------------------------------------------------------------
  // The exact validity check: the combinatorial one of Tds3; every finite cell positively
  // oriented; every facet locally regular by the exact perturbed power test (which for a hull
  // facet is local convexity of the hull); every redundant sphere conflicts with no cell that
  // contains its centre; every sphere is a vertex, redundant, or pending only while the
  // triangulation has no cells. On failure `why` says what and where.
  bool is_valid(std::string* why = nullptr) const;

  // True when sphere q (by input index) is closer than orthogonal to cell c's orthosphere
  // (perturbed); for an infinite cell, when q lies beyond its hull facet (see above).
  bool in_conflict(CellId c, std::uint32_t q) const;

 private:
  void insert_index(std::uint32_t index, std::optional<CellId> hint);
  void insert_3d(std::uint32_t index, std::optional<CellId> hint);
  void insert_flat(std::uint32_t index);
  void start(std::uint32_t index);
  bool in_flat(std::uint32_t index) const;
  void raise(std::uint32_t index);
  void recone(std::uint32_t index, const std::vector<CellId>& seed, WeightChange* record);
  void grow_region(std::uint32_t index, const std::vector<CellId>& seed, WeightChange* record);
  void cone_region(std::uint32_t index, WeightChange* record);
  void drop_region();
  void insert_by_flips(std::uint32_t index, CellId holder);
  bool in_conflict_flat(const Tds3::Cell& cell, CellId c, std::uint32_t q) const;
  bool flat_is_valid(std::string* why) const;
  CellId locate(std::uint32_t index, std::optional<CellId> hint);
  CellId walk(std::uint32_t index, CellId start);
  CellId walk_from(std::uint32_t index, CellId start, std::uint64_t& rng,
                   std::uint64_t* steps) const;
  CellId descend_dag(std::uint32_t index);
  bool contains_closure(CellId c, std::uint32_t q) const;
  Sign facet_side(CellId c, int i, const Point3& p) const;
  void release_scratch();

  TriangulationOptions options_;
  Tds3 tds_;
  std::vector<WeightedPoint> spheres_;
  std::vector<State> state_;
  std::uint32_t flat_[3] = {0, 0, 0};  // spheres spanning the current flat (dimension >= 0..2)
  int line_axis_ = 0;                  // dimension 1: an axis along which the line varies
  kernel::Axis plane_drop_ = kernel::Axis::kZ;  // dimension 2: a projection keeping the plane
  std::vector<CellId> roots_;                   // the first cells (DAG roots)
  CellId last_cell_ = kNoCell;
  int dimension_ = -1;
  bool all_weights_zero_ = true;  // then the in-sphere path decides conflicts
  std::uint64_t rng_state_;
  TriangulationStats stats_;
  // Scratch space of insertion, kept between insertions.
  std::vector<CellId> region_, created_;
  std::vector<CellId> left_;  // cells the region's search tested and left
  std::vector<Tds3::Facet> boundary_;
  std::vector<VertexId> touched_;
  std::vector<CellId> preview_seed_;  // preview_weight()'s star
};

}  // namespace skinmesh::delaunay
