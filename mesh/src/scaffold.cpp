// SPDX-License-Identifier: MIT
// The sample mesher's scaffold (scaffold.hpp).
#include "scaffold.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "skinmesh/mesh/sample_grid.hpp"
#include "skinmesh/mesh/sample_tolerances.hpp"

namespace skinmesh::mesh::detail {

// The scaffold's grids are sized by the spheres' radii; where they differ much, one bucket
// can hold many spheres: past tolerance::kScaffoldTestsPerSphere distance tests per sphere
// the scaffold's searches give up.
using tolerance::kScaffoldTestsPerSphere;

Scaffold make_scaffold(const skin::Skin& skin, const SampleOptions& options) {
  double w_max = 0;
  for (const WeightedPoint& b : skin.spheres()) w_max = std::max(w_max, b.w);
  Scaffold s;
  for (const std::uint32_t j : scaffold_centres(skin.spheres(), options.scaffold_min_radius, w_max))
    s.points.push_back({skin.spheres()[j].p, 0});
  if (s.points.size() < 4) return {};
  const std::vector<Point3> outer =
      outer_scaffold(skin.spheres(), options.outer_scaffold_distance, std::sqrt(w_max));
  for (const Point3& q : outer) s.points.push_back({q, 0});
  s.outer = outer.size();
  return s;
}

// Only a sphere with r_k > r_j / f can exclude j, and it lies within 3 r_k of z_j; so each
// sphere is kept in the grid of its level L (the least with 2^L >= 3 r_k, cells of side 2^L)
// and j queries the 27 cells around it at the levels that can hold such spheres. Inputs with
// many large spheres on one spot could make that quadratic: past kScaffoldTestsPerSphere
// distance tests per sphere the global rule r_j >= f r_max, which implies the local one,
// decides.
std::vector<std::uint32_t> scaffold_centres(std::span<const WeightedPoint> spheres, double f,
                                            double w_max) {
  std::vector<std::uint32_t> out;
  auto global_rule = [&] {
    out.clear();
    for (std::uint32_t j = 0; j < spheres.size(); ++j) {
      if (spheres[j].w >= f * f * w_max && spheres[j].w > 0) out.push_back(j);
    }
    return out;
  };
  if (!(f > 0) || !(w_max > 0)) return global_rule();
  auto level_of = [](double r) {  // the least L with 2^L >= 3 r
    int e = 0;
    (void)std::frexp(3 * r, &e);  // 3 r = m 2^e, 1/2 <= m < 1: 2^e >= 3 r > 2^(e-1)
    return e;
  };
  struct Level {
    SampleGrid grid;
    std::vector<std::uint32_t> sphere;  // grid id -> sphere index
  };
  std::map<int, Level> levels;  // by L, a few dozen at most: radii span a few octaves
  for (std::uint32_t k = 0; k < spheres.size(); ++k) {
    if (!(spheres[k].w > 0)) continue;
    const int L = level_of(std::sqrt(spheres[k].w));
    auto [it, fresh] = levels.try_emplace(L);
    if (fresh) it->second.grid.reset(std::ldexp(1.0, L));
    it->second.grid.add(spheres[k].p, static_cast<std::uint32_t>(it->second.sphere.size()));
    it->second.sphere.push_back(k);
  }
  std::size_t budget = kScaffoldTestsPerSphere * spheres.size();
  for (std::uint32_t j = 0; j < spheres.size(); ++j) {
    if (!(spheres[j].w > 0)) continue;
    const double rj = std::sqrt(spheres[j].w);
    bool keep = true;
    // Levels holding radii above rj / f: 2^L / 3 >= r_k > rj / f.
    for (auto it = levels.lower_bound(level_of(rj / f)); keep && it != levels.end(); ++it) {
      const Level& lv = it->second;
      lv.grid.visit(spheres[j].p, std::ldexp(1.0, it->first), [&](std::uint32_t id) {
        if (budget == 0) return false;
        --budget;
        const WeightedPoint& k = spheres[lv.sphere[id]];
        const double rk = std::sqrt(k.w);
        if (rj < f * rk && squared_distance(k.p, spheres[j].p) < (2 * rk + rj) * (2 * rk + rj))
          keep = false;
        return keep;
      });
      if (budget == 0) return global_rule();
    }
    if (keep) out.push_back(j);
  }
  return out;
}

// Candidates at distance r_i + D from each sphere's centre along the 6 axes and the 8
// diagonals, taken in that order when no sphere is nearer than D (|q - z_j| >= r_j + D) and
// no point taken is within 0.6 r_max. The grid's buckets are sized by the largest sphere:
// where most spheres are far smaller, a bucket holds many of them, so the distance tests are
// counted and the points found so far are used past kScaffoldTestsPerSphere per sphere.
std::vector<Point3> outer_scaffold(std::span<const WeightedPoint> spheres, double distance,
                                   double r_max) {
  const double dist = distance * r_max;
  std::vector<Point3> out;
  if (!(dist > 0)) return out;
  const double spacing = 0.6 * r_max;
  SampleGrid near_spheres, taken;
  near_spheres.reset(r_max + dist);
  taken.reset(spacing);
  for (std::uint32_t j = 0; j < spheres.size(); ++j) near_spheres.add(spheres[j].p, j);
  const double a = 1 / std::sqrt(3.0);
  const Vec3 directions[14] = {{1, 0, 0},  {-1, 0, 0},  {0, 1, 0},   {0, -1, 0},  {0, 0, 1},
                               {0, 0, -1}, {a, a, a},   {a, a, -a},  {a, -a, a},  {a, -a, -a},
                               {-a, a, a}, {-a, a, -a}, {-a, -a, a}, {-a, -a, -a}};
  std::size_t budget = kScaffoldTestsPerSphere * spheres.size();
  for (const WeightedPoint& b : spheres) {
    if (!(b.w > 0)) continue;
    const double r = std::sqrt(b.w);
    for (const Vec3& u : directions) {
      const Point3 q = b.p + (r + dist) * u;
      bool free = true;
      near_spheres.visit(q, r_max + dist, [&](std::uint32_t j) {
        if (budget == 0) return free = false;
        --budget;
        const double rj = std::sqrt(std::max(spheres[j].w, 0.0));
        free = squared_distance(q, spheres[j].p) >=
               (rj + dist) * (rj + dist) * (1 - tolerance::kScaffoldClearance);
        return free;
      });
      if (budget == 0) return out;
      if (!free) continue;
      taken.visit(q, spacing, [&](std::uint32_t k) {
        free = squared_distance(q, out[k]) >= spacing * spacing;
        return free;
      });
      if (!free) continue;
      taken.add(q, static_cast<std::uint32_t>(out.size()));
      out.push_back(q);
    }
  }
  return out;
}

}  // namespace skinmesh::mesh::detail
