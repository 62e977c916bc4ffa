// SPDX-License-Identifier: MIT
// The volume mesher's working state (tet_mesher.hpp): the weighted Delaunay triangulation of
// the samples and the Steiner points, a region per cell kept through every change by the
// observer door (cell_observer.hpp), the protected facets (the surface's triangles), and the
// spatial indexes. Each step of tet_mesher.hpp is one file of tet/src working on it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "skinmesh/base/background.hpp"
#include "skinmesh/delaunay/cell_observer.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/tet_mesh.hpp"
#include "skinmesh/tet/tet_mesher.hpp"
#include "skinmesh/tet/tet_quality.hpp"
#include "spatial_index.hpp"

namespace skinmesh::tet::detail {

using delaunay::CellId;
using delaunay::RegularTriangulation;
using delaunay::Tds3;
using delaunay::VertexId;

inline constexpr std::uint32_t kNoRegion = 0;  // outside every meshed region (or infinite)

// Sorted vertex ids of a triangle, packed for hashing.
struct FacetKey {
  std::uint32_t v[3];
  friend bool operator==(const FacetKey&, const FacetKey&) = default;
};
struct FacetKeyHash {
  std::size_t operator()(const FacetKey& k) const {
    std::uint64_t h = k.v[0] * 0x9e3779b97f4a7c15ULL;
    h ^= (h >> 29) + k.v[1] * 0xbf58476d1ce4e5b9ULL;
    h ^= (h >> 31) + k.v[2] * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};
FacetKey facet_key(VertexId a, VertexId b, VertexId c);
FacetKey facet_key_of(const Tds3& tds, CellId c, int i);

// Follows the cells: their region, and whether an operation joined regions -- that is,
// removed a protected facet, since only protected facets separate regions (the steps then
// undo or refuse it).
class RegionKeeper final : public delaunay::CellObserver {
 public:
  std::vector<std::uint32_t> region;  // per cell slot
  bool broke = false;          // the dying cells had several regions
  std::vector<CellId> born;    // the cells of the last operation (for the queue)
  // While a tentative change may be undone (pumping, the clean-up's trials): the regions of
  // the cells that died in a change that joined regions (or met the hull), by vertex set, so
  // that a cell its undo brings back gets its own region again (undos come last first).
  bool remember = false;
  void forget() { memo_.clear(); }

  void cells_dying(const Tds3& tds, std::span<const CellId> dying) override;
  void cells_born(const Tds3& tds, std::span<const CellId> cells) override;
  void cells_renamed(const Tds3&) override {
    broke = true;
    forget_shapes();
  }

  struct QuadKey {
    std::uint32_t v[4];
    friend bool operator==(const QuadKey&, const QuadKey&) = default;
  };
  struct QuadHash {
    std::size_t operator()(const QuadKey& k) const {
      std::uint64_t h = 0x2545f4914f6cdd1dULL;
      for (const std::uint32_t x : k.v) h = (h ^ x) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  static QuadKey quad_key(const Tds3& tds, CellId c);

  // The shape of each cell, computed when first asked and forgotten when its slot is reborn
  // (a cell's corners never move): the steps scan the mesh and score stars many times.
  struct Shape {
    double ratio = 0;
    DihedralRange dihedral;
  };
  // How many times each slot was reborn (the refinement's queue tells stale entries by it).
  std::vector<std::uint32_t> generation;
  std::uint32_t generation_of(CellId c) const {
    return c.value < generation.size() ? generation[c.value] : 0;
  }
  mutable std::vector<Shape> shape;
  mutable std::vector<std::uint8_t> shape_known;
  void forget_shapes() { shape_known.assign(shape_known.size(), 0); }
  // The shape cache covers this many slots.
  void fit(std::size_t slots) const;

 private:
  std::uint32_t dying_region_ = kNoRegion;
  std::unordered_map<QuadKey, std::uint32_t, QuadHash> memo_;
};

// T0 against the skin's F (§5.3.1): what the comparison needs, copied at the sculpture, so
// that it runs on a second thread while the refinement changes the triangulation; and what it
// found.
struct SculptureCheck {
  struct Cell {
    std::array<std::uint32_t, 4> v;  // sphere indices (T0's corners are samples)
    bool body;                       // in the body's region
    bool meshed;                     // in a meshed region (T0 proper)
  };
  std::vector<Point3> points;  // the spheres' centres at the sculpture
  std::vector<Cell> cells;     // the finite cells after the sculpture, in slot order
  std::size_t mismatches = 0, flat_surface_mismatches = 0, filled = 0;
  std::vector<std::string> notes;
  TetQuality t0;  // VolumeState::quality() of T0, measured on the same thread
};

struct VolumeState {
  const skin::Skin* skin = nullptr;
  const mesh::SurfaceMesh* surface = nullptr;
  TetOptions options;
  RegularTriangulation dt;
  RegionKeeper keeper;
  std::unordered_set<FacetKey, FacetKeyHash> protected_facets;  // the surface triangles
  std::vector<VertexKind> kind;  // per sphere index
  std::vector<bool> meshed;      // per region id: meshed (tets output and refined)
  TetQuality t0_quality;         // T0's, from the sculpture's check (finish_sculpture_check)
  NearestPoints nearest;         // the samples (and the box's)
  BallGrid protecting;           // the skin triangles' diametral balls
  std::uint32_t boundary_vertices = 0;  // spheres 0 .. boundary_vertices-1: skin, then box
  std::vector<std::array<std::uint32_t, 3>> box_faces;   // output faces of the box (indices)
  std::vector<std::uint32_t> box_markers;
  bool box = false;
  bool voids_filled = false;  // Cavities::kRemove: the voids are part of the body
  Point3 box_lo, box_hi;  // the box, with box
  TetStats stats;
  std::unique_ptr<SculptureCheck> sculpture_check;
  std::unique_ptr<base::Background> sculpture_checking;  // (last: joined before the rest goes)

  explicit VolumeState(const delaunay::TriangulationOptions& o) : dt(o) {}

  std::uint32_t region_of(CellId c) const { return keeper.region[c.value]; }
  bool is_meshed(CellId c) const {
    const std::uint32_t r = region_of(c);
    return r < meshed.size() && meshed[r];
  }
  const Point3& point(VertexId v) const {
    return dt.sphere(RegularTriangulation::index_of(v)).p;
  }
  bool is_finite_sphere_vertex(VertexId v) const {
    return v.value >= RegularTriangulation::kFirstSphereVertex;
  }
  // The four corners of a finite cell.
  std::array<Point3, 4> corners(CellId c) const;
  // A finite cell's shape, from the keeper's cache.
  const RegionKeeper::Shape& shape(CellId c) const;
  // The shapes of these cells computed (on two threads) where the cache lacks them.
  void fill_shapes(std::span<const CellId> cells) const;
  double radius_edge(CellId c) const { return shape(c).ratio; }
  const DihedralRange& dihedrals(CellId c) const { return shape(c).dihedral; }
  // Every live finite cell of a meshed region.
  std::vector<CellId> meshed_cells() const;
  // Quality of the meshed cells, as the output will have it.
  TetQuality quality() const;
  // The kinds of the cell's vertices: how many are boundary (skin or box) vertices.
  int boundary_corners(CellId c) const;
};

// The samples' spatial indexes: the nearest sample (the surface's and the box's), and the
// surface triangles' protecting balls. They depend on the samples alone, so they are built on
// a thread of their own from the start (while the stream's triangulation is finished, and
// then beside the sculpture); take() waits for them.
struct SampleIndexes {
  NearestPoints nearest;
  BallGrid protecting;
};
class IndexBuild {
 public:
  IndexBuild(const mesh::SurfaceMesh& surface, std::span<const Point3> box_points);
  SampleIndexes take();

 private:
  SampleIndexes built_;
  base::Background thread_;  // (last: it starts once the rest is built)
};
// Step 1 (tet_sculpture.cpp): the triangulation of the samples (and the box's), the protected
// facets, the regions by flood fill, and the comparison with T0 (F at the circumcentres).
// `streamed`, if given, is a SampleStream's triangulation: adopted (the box's points then
// inserted) when its points are the surface's vertices exactly, in order; else built here.
// `indexes` were started on the same surface and box points.
void sculpt(VolumeState& s, std::span<const Point3> box_points, SampleStream::Built* streamed,
            IndexBuild& indexes);
// The comparison of T0 with F that sculpt() started on a second thread: waits for it and puts
// its counts and notes into the stats, and T0's quality into t0_quality.
void finish_sculpture_check(VolumeState& s);
// Step 2 (tet_refinement.cpp): Algorithm 5.1.
void refine(VolumeState& s);
// Steps 3 and 4 (tet_exudation.cpp): Algorithms 5.2 and 5.3, then the random insertions.
// T_n's slivers, for the report.
void count_refined_slivers(VolumeState& s);
// `first`: the first pass (what it leaves is reported); later passes pump the vertices of
// what the clean-up left, its own points included.
void exude(VolumeState& s, bool first);
// `against_skin_only`: only the cells no pumping can help (four surface corners, or a
// protected circumcentre), done before the pumping so that its points need not keep clear of
// pumped vertices.
void clean_up(VolumeState& s, bool against_skin_only);
// The cells steps 3 and 4 work on that are left (not skinny, below the target angle).
std::size_t poor_cells(const VolumeState& s);

}  // namespace skinmesh::tet::detail
