// SPDX-License-Identifier: MIT
#include "spatial_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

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
  // Cells of twice the mean radius: a ball meets a few cells, a cell holds a few balls. A
  // grid with many more cells than balls (balls far apart) is coarsened.
  double sum = 0;
  Point3 lo = balls_[0].centre, hi = lo;
  for (const Ball& b : balls_) {
    const double r = std::sqrt(b.squared_radius);
    sum += r;
    lo = {std::min(lo.x, b.centre.x - r), std::min(lo.y, b.centre.y - r),
          std::min(lo.z, b.centre.z - r)};
    hi = {std::max(hi.x, b.centre.x + r), std::max(hi.y, b.centre.y + r),
          std::max(hi.z, b.centre.z + r)};
  }
  if (!std::isfinite(sum) || !std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z))
    throw std::invalid_argument("protecting balls: a centre or radius is not finite");
  origin_ = lo;
  cell_ = std::max(2 * sum / static_cast<double>(balls_.size()), 1e-300);
  const double most = 8.0 * static_cast<double>(balls_.size()) + 4096;
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell_) + 1;
    if (cells <= most) break;
    cell_ *= std::cbrt(cells / most) * 1.01;
  }
  for (int a = 0; a < 3; ++a)
    n_[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo[a]) / cell_)) + 1;
  const auto cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
  // The balls in the order of their centre's cell (a counting sort), then the cell lists.
  auto cell_of = [&](const Point3& c) {
    return static_cast<std::size_t>((index(c.x, 0) * n_[1] + index(c.y, 1)) * n_[2] +
                                    index(c.z, 2));
  };
  {
    std::vector<std::uint32_t> start(cells + 1, 0);
    for (const Ball& b : balls_) ++start[cell_of(b.centre) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<Ball> sorted(balls_.size());
    for (const Ball& b : balls_) sorted[start[cell_of(b.centre)]++] = b;
    balls_.swap(sorted);
  }
  first_.assign(cells + 1, 0);
  auto each_cell = [&](const Ball& b, auto&& f) {
    const double r = std::sqrt(b.squared_radius);
    const Point3& c = b.centre;
    visit({c.x - r, c.y - r, c.z - r}, {c.x + r, c.y + r, c.z + r}, f);
  };
  for (const Ball& b : balls_) each_cell(b, [&](std::size_t k) { ++first_[k + 1]; });
  std::partial_sum(first_.begin(), first_.end(), first_.begin());
  entries_.resize(first_.back());
  std::vector<std::uint32_t> fill(first_.begin(), first_.end() - 1);
  for (std::uint32_t i = 0; i < balls_.size(); ++i)
    each_cell(balls_[i], [&](std::size_t k) { entries_[fill[k]++] = i; });
}

std::int64_t BallGrid::index(double v, int a) const {
  const double t = std::floor((v - origin_[a]) / cell_);
  if (!(t == t)) return -1;
  if (t <= 0) return 0;
  const auto last = static_cast<double>(n_[a] - 1);
  return t >= last ? n_[a] - 1 : static_cast<std::int64_t>(t);
}

template <class F>
void BallGrid::visit(const Point3& lo, const Point3& hi, F&& f) const {
  std::int64_t i0[3], i1[3];
  for (int a = 0; a < 3; ++a) {
    // A box wholly beyond the grid on one side meets no cell.
    if (!(hi[a] >= origin_[a]) || !(lo[a] <= origin_[a] + static_cast<double>(n_[a]) * cell_))
      return;
    i0[a] = index(lo[a], a);
    i1[a] = index(hi[a], a);
    if (i0[a] < 0 || i1[a] < 0) return;
  }
  for (std::int64_t i = i0[0]; i <= i1[0]; ++i)
    for (std::int64_t j = i0[1]; j <= i1[1]; ++j)
      for (std::int64_t k = i0[2]; k <= i1[2]; ++k)
        f(static_cast<std::size_t>((i * n_[1] + j) * n_[2] + k));
}

bool BallGrid::contains(const Point3& x) const {
  if (balls_.empty()) return false;
  bool inside = false;
  visit(x, x, [&](std::size_t k) {
    for (std::uint32_t e = first_[k]; e < first_[k + 1] && !inside; ++e) {
      const Ball& b = balls_[entries_[e]];
      inside = skinmesh::squared_distance(x, b.centre) < b.squared_radius;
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
        [&](std::size_t k) {
          for (std::uint32_t e = first_[k]; e < first_[k + 1]; ++e) {
            const Ball& b = balls_[entries_[e]];
            best = std::min(best, skinmesh::squared_distance(x, b.centre) - b.squared_radius);
          }
        });
  return best;
}

}  // namespace skinmesh::tet::detail
