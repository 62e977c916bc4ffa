// SPDX-License-Identifier: MIT
#include "spatial_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace skinmesh::tet::detail {

NearestPoints::NearestPoints(std::span<const Point3> points)
    : points_(points.begin(), points.end()) {
  if (points_.empty()) return;
  nodes_.reserve(2 * points_.size() / 8 + 2);
  build(0, static_cast<std::uint32_t>(points_.size()));
}

std::uint32_t NearestPoints::build(std::uint32_t begin, std::uint32_t end) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({begin, end, -1, 0});
  right_.push_back(0);
  if (end - begin <= 8) return id;
  Point3 lo = points_[begin], hi = points_[begin];
  for (std::uint32_t i = begin; i < end; ++i) {
    const Point3& p = points_[i];
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 extent = hi - lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                   [axis](const Point3& a, const Point3& b) { return a[axis] < b[axis]; });
  nodes_[id].axis = axis;
  nodes_[id].split = points_[mid][axis];
  build(begin, mid);
  const std::uint32_t r = build(mid, end);
  right_[id] = r;
  return id;
}

void NearestPoints::search(std::uint32_t node, const Point3& x, double& best) const {
  const Node& n = nodes_[node];
  if (n.axis < 0) {
    for (std::uint32_t i = n.begin; i < n.end; ++i)
      best = std::min(best, skinmesh::squared_distance(x, points_[i]));
    return;
  }
  const double d = x[n.axis] - n.split;
  const std::uint32_t near = d < 0 ? node + 1 : right_[node];
  const std::uint32_t far = d < 0 ? right_[node] : node + 1;
  search(near, x, best);
  if (d * d < best) search(far, x, best);
}

double NearestPoints::squared_distance(const Point3& x, double bound) const {
  double best = bound;
  if (!points_.empty()) search(0, x, best);
  return best;
}

BallGrid::BallGrid(std::vector<Ball> balls) : balls_(std::move(balls)) {
  if (balls_.empty()) return;
  // Cells of twice the mean radius: a ball meets a few cells, a cell holds a few balls.
  double sum = 0;
  origin_ = balls_[0].centre;
  for (const Ball& b : balls_) {
    sum += std::sqrt(b.squared_radius);
    origin_ = {std::min(origin_.x, b.centre.x), std::min(origin_.y, b.centre.y),
               std::min(origin_.z, b.centre.z)};
  }
  cell_ = std::max(2 * sum / static_cast<double>(balls_.size()), 1e-300);
  for (std::uint32_t i = 0; i < balls_.size(); ++i) {
    const double r = std::sqrt(balls_[i].squared_radius);
    const Point3& c = balls_[i].centre;
    visit({c.x - r, c.y - r, c.z - r}, {c.x + r, c.y + r, c.z + r},
          [&](std::int64_t k) { cells_[k].push_back(i); });
  }
}

std::int64_t BallGrid::key(std::int64_t i, std::int64_t j, std::int64_t k) const {
  return ((i & 0x1fffff) << 42) | ((j & 0x1fffff) << 21) | (k & 0x1fffff);
}

template <class F>
void BallGrid::visit(const Point3& lo, const Point3& hi, F&& f) const {
  auto index = [&](double v, double o) {
    return static_cast<std::int64_t>(std::floor((v - o) / cell_));
  };
  const std::int64_t i0 = index(lo.x, origin_.x), i1 = index(hi.x, origin_.x);
  const std::int64_t j0 = index(lo.y, origin_.y), j1 = index(hi.y, origin_.y);
  const std::int64_t k0 = index(lo.z, origin_.z), k1 = index(hi.z, origin_.z);
  for (std::int64_t i = i0; i <= i1; ++i)
    for (std::int64_t j = j0; j <= j1; ++j)
      for (std::int64_t k = k0; k <= k1; ++k) f(key(i, j, k));
}

bool BallGrid::contains(const Point3& x) const {
  if (balls_.empty()) return false;
  bool inside = false;
  visit(x, x, [&](std::int64_t k) {
    const auto it = cells_.find(k);
    if (it == cells_.end()) return;
    for (const std::uint32_t b : it->second) {
      if (skinmesh::squared_distance(x, balls_[b].centre) < balls_[b].squared_radius) {
        inside = true;
        return;
      }
    }
  });
  return inside;
}

double BallGrid::least_power(const Point3& x, double cap) const {
  double best = cap;
  if (balls_.empty() || !(cap > 0)) return best;
  // A ball with power below cap has |x - c| < sqrt(cap + r^2); the ball's cells cover its
  // extent, so the balls that reach within sqrt(cap) of x are in the cells that box meets.
  const double reach = std::sqrt(cap);
  // A reach of many cells (a vertex far out in a large box) would visit more cells than there
  // are balls: then every ball is looked at once instead.
  const double span = 2 * reach / cell_ + 2;
  if (span * span * span > static_cast<double>(balls_.size())) {
    for (const Ball& b : balls_)
      best = std::min(best, skinmesh::squared_distance(x, b.centre) - b.squared_radius);
    return best;
  }
  visit({x.x - reach, x.y - reach, x.z - reach}, {x.x + reach, x.y + reach, x.z + reach},
        [&](std::int64_t k) {
          const auto it = cells_.find(k);
          if (it == cells_.end()) return;
          for (const std::uint32_t b : it->second) {
            const double p = skinmesh::squared_distance(x, balls_[b].centre) - balls_[b].squared_radius;
            best = std::min(best, p);
          }
        });
  return best;
}

}  // namespace skinmesh::tet::detail
