// SPDX-License-Identifier: MIT
// The quality of tetrahedra (thesis §5.1): the radius-edge ratio r/l (circumradius over the
// shortest edge; a tetrahedron is skinny when r/l > c) and the six dihedral angles (a sliver
// has r/l <= c and a minimum dihedral angle below a bound), with the thesis's histograms:
// r/l in [0,1) [1,1.5) [1.5,2) [2,3) [3,inf), minimum dihedral in degrees in [0,5) [5,10)
// [10,20) [20,30) [30,inf) (Tables 5.1 and 5.2). Measured in double on the Euclidean
// tetrahedron (a weighted mesh is measured as the shape it is, not by its orthosphere).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/tet/tet_mesh.hpp"

namespace skinmesh::tet {

// The circumcentre in double by the closed form on the offsets from a (cheap: the measures and
// the refinement's insertion points need no more), or the kernel's scaled construction when
// that overflows; not finite for a flat tetrahedron.
Point3 tet_circumcentre(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
// Circumradius over shortest edge; infinity for a degenerate (flat) tetrahedron.
double radius_edge_ratio(const Point3& a, const Point3& b, const Point3& c, const Point3& d);
// The six dihedral angles in degrees, at edges ab, ac, ad, bc, bd, cd.
std::array<double, 6> dihedral_angles_deg(const Point3& a, const Point3& b, const Point3& c,
                                          const Point3& d);
struct DihedralRange {
  double min_deg = 0, max_deg = 0;
};
DihedralRange dihedral_range_deg(const Point3& a, const Point3& b, const Point3& c,
                                 const Point3& d);
// dihedral_range_deg(...).min_deg alone (the same value, one arc cosine).
double min_dihedral_deg(const Point3& a, const Point3& b, const Point3& c, const Point3& d);

inline constexpr std::array<double, 5> kRadiusEdgeBins = {0, 1, 1.5, 2, 3};
inline constexpr std::array<double, 5> kDihedralBins = {0, 5, 10, 20, 30};

struct TetQuality {
  std::size_t tets = 0;
  double radius_edge_max = 0;
  double min_dihedral_deg = 0;  // over every tetrahedron (180 when there are none)
  double max_dihedral_deg = 0;
  std::array<std::size_t, 5> radius_edge_histogram{};
  std::array<std::size_t, 5> dihedral_histogram{};  // of each tetrahedron's minimum
  std::size_t skinny = 0;   // r/l > ratio bound
  std::size_t slivers = 0;  // r/l <= ratio bound and minimum dihedral below the sliver angle
  double volume = 0;        // the sum of the tetrahedra's volumes
};

// The statistics gathered one tetrahedron at a time (measure_tets, and the volume mesher on
// the shapes it keeps per cell): the same figures for the same tetrahedra in the same order.
class QualityTally {
 public:
  QualityTally(double ratio_bound, double sliver_angle_deg);
  // One tetrahedron: its radius-edge ratio, its dihedral range, its corners (for the volume).
  void add(double ratio, const DihedralRange& range, const Point3& a, const Point3& b,
           const Point3& c, const Point3& d);
  const TetQuality& result() const { return q_; }

 private:
  TetQuality q_;
  double ratio_bound_, sliver_angle_deg_;
  double compensation_ = 0;  // Kahan: the certificate compares volumes to 1e-9
};

// The statistics of the tetrahedra given (by vertex ids into `positions`).
// The tetrahedra's volume alone, summed as measure_tets sums it (the same value).
double measure_volume(std::span<const Point3> positions,
                      std::span<const std::array<std::uint32_t, 4>> tets);

TetQuality measure_tets(std::span<const Point3> positions,
                        std::span<const std::array<std::uint32_t, 4>> tets, double ratio_bound,
                        double sliver_angle_deg);
inline TetQuality measure(const TetMesh& mesh, double ratio_bound, double sliver_angle_deg) {
  return measure_tets(mesh.positions, mesh.tets, ratio_bound, sliver_angle_deg);
}

}  // namespace skinmesh::tet
