// SPDX-License-Identifier: MIT
// The two spatial queries of the volume mesher: the distance from a point to the nearest
// sample (d'(x) of thesis §5.3.1, the refinement's priority) and membership in the union of
// the protecting balls (§5.3.1: the surface triangles' diametral balls), with the least power
// distance from a point to them (the pumping bound of §5.3.3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::tet::detail {

// A static kd-tree (median splits on the widest axis) over points.
class NearestPoints {
 public:
  NearestPoints() = default;
  explicit NearestPoints(std::span<const Point3> points);
  bool empty() const { return points_.empty(); }
  // The squared distance to the nearest point (infinity when there is none), or `bound` when
  // no point is nearer than sqrt(bound) (a known point's distance prunes the search).
  double squared_distance(const Point3& x,
                          double bound = std::numeric_limits<double>::infinity()) const;

 private:
  struct Node {
    std::uint32_t begin, end;  // range in order_
    int axis;                  // -1 for a leaf
    double split;
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);
  void search(std::uint32_t node, const Point3& x, double& best) const;

  std::vector<Point3> points_;  // in tree order
  std::vector<Node> nodes_;     // children of node k: left k + 1, right `right_[k]`
  std::vector<std::uint32_t> right_;
};

struct Ball {
  Point3 centre;
  double squared_radius = 0;
};

// Balls bucketed on a uniform grid over their bounding box (each ball in every cell its
// bounding box meets), stored flat: one offset per grid cell into one array of ball indices,
// the balls renumbered in the grid's order so that a cell's balls lie together. (A hash map of
// per-cell vectors made each query a hash, a pointer chase and scattered balls: contains() was
// 4-10% of the refinement's and the clean-up's time on 1ACB.)
class BallGrid {
 public:
  BallGrid() = default;
  explicit BallGrid(std::vector<Ball> balls);
  std::size_t size() const { return balls_.size(); }
  // Whether x lies strictly inside one of the balls.
  bool contains(const Point3& x) const;
  // min over the balls of |x - c|^2 - r^2 among those that can be below `cap` (the others are
  // not looked at), or `cap` when none is.
  double least_power(const Point3& x, double cap) const;

 private:
  // The grid cells the box [lo, hi] meets, clamped to the grid (none when it misses it).
  template <class F>
  void visit(const Point3& lo, const Point3& hi, F&& f) const;
  // The grid coordinate of v along axis a, clamped to [0, n_[a] - 1] (NaN gives -1).
  std::int64_t index(double v, int a) const;

  std::vector<Ball> balls_;
  double cell_ = 1;
  Point3 origin_;
  std::int64_t n_[3] = {0, 0, 0};
  std::vector<std::uint32_t> first_;  // grid cell k's balls: entries_[first_[k] .. first_[k+1])
  std::vector<std::uint32_t> entries_;
};

}  // namespace skinmesh::tet::detail
