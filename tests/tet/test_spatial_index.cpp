// SPDX-License-Identifier: MIT
// The volume mesher's protecting-ball grid (tet/src/spatial_index.hpp) against a scan of every
// ball: membership (strictly inside) and the least power distance below a cap, on clustered
// balls, balls far apart (the grid is coarsened), points beyond the grid, and zero radii.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../../tet/src/spatial_index.hpp"
#include "support/test_random.hpp"

namespace {

namespace test = skinmesh::test;
using skinmesh::Point3;
using skinmesh::tet::detail::Ball;
using skinmesh::tet::detail::BallGrid;

bool scan_contains(const std::vector<Ball>& balls, const Point3& x) {
  for (const Ball& b : balls)
    if (skinmesh::squared_distance(x, b.centre) < b.squared_radius) return true;
  return false;
}

double scan_least_power(const std::vector<Ball>& balls, const Point3& x, double cap) {
  double best = cap;
  if (!(cap > 0)) return best;
  for (const Ball& b : balls)
    best = std::min(best, skinmesh::squared_distance(x, b.centre) - b.squared_radius);
  return best;
}

void expect_like_scan(const std::vector<Ball>& balls, test::Rng& rng, double spread) {
  const BallGrid grid(balls);
  ASSERT_EQ(grid.size(), balls.size());
  for (int k = 0; k < 4000; ++k) {
    Point3 x;
    if (k % 3 == 0 && !balls.empty()) {
      // Near a ball's sphere, where the answer turns.
      const Ball& b = balls[static_cast<std::size_t>(
          rng.uniform_int(0, static_cast<int>(balls.size()) - 1))];
      const double r = std::sqrt(b.squared_radius) * rng.uniform(0.9, 1.1);
      const double t = rng.uniform(0, 6.283185307179586), z = rng.uniform(-1, 1);
      const double s = std::sqrt(1 - z * z);
      x = {b.centre.x + r * s * std::cos(t), b.centre.y + r * s * std::sin(t), b.centre.z + r * z};
    } else {
      // Anywhere, beyond the grid too.
      x = {rng.uniform(-2 * spread, 2 * spread), rng.uniform(-2 * spread, 2 * spread),
           rng.uniform(-2 * spread, 2 * spread)};
    }
    ASSERT_EQ(grid.contains(x), scan_contains(balls, x))
        << "at " << x.x << " " << x.y << " " << x.z;
    const double cap = k % 5 == 0 ? spread * spread * 10 : rng.uniform(0, 4);
    EXPECT_EQ(grid.least_power(x, cap), scan_least_power(balls, x, cap));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(grid.contains({nan, 0, 0}));
}

TEST(BallGrid, AnswersAsAScanOfEveryBall) {
  test::Rng rng;
  {
    // Clustered, like surface triangles' diametral balls.
    std::vector<Ball> balls;
    for (int i = 0; i < 3000; ++i) {
      const double r = rng.uniform(0.2, 1.2);
      balls.push_back({{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)}, r * r});
    }
    expect_like_scan(balls, rng, 10);
  }
  {
    // A few small balls far apart: the grid at twice the mean radius would have ~1e15 cells.
    std::vector<Ball> balls;
    for (int i = 0; i < 50; ++i)
      balls.push_back({{rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4)},
                       rng.uniform(0.01, 1)});
    balls.push_back({{0, 0, 0}, 4});
    expect_like_scan(balls, rng, 1e4);
  }
  {
    // Zero radii and one ball.
    std::vector<Ball> balls = {{{1, 2, 3}, 0}, {{1, 2, 3}, 0}, {{-1, 0, 0}, 0}};
    expect_like_scan(balls, rng, 4);
    expect_like_scan({{{1, 1, 1}, 0.25}}, rng, 2);
  }
  const BallGrid empty;
  EXPECT_FALSE(empty.contains({0, 0, 0}));
  EXPECT_EQ(empty.least_power({0, 0, 0}, 3.0), 3.0);
}

TEST(BallGrid, RefusesNonFiniteBalls) {
  EXPECT_THROW(BallGrid({{{0, 0, std::numeric_limits<double>::infinity()}, 1}}),
               std::invalid_argument);
}

}  // namespace
