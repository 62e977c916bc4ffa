// SPDX-License-Identifier: MIT
// Protecting spheres and the contraction of noisy saddle-extremum pairs (thesis §3.3, Fig. 3.8);
// the plan is in simplify.hpp.
#include "skinmesh/morse/simplify.hpp"

#include "skinmesh/base/cell_hash.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace skinmesh::morse {

namespace {

double distance(const Point3& a, const Point3& b) { return norm(a - b); }

bool meet(const MorseSmaleComplex& m, const std::vector<double>& radius, std::uint32_t u,
          std::uint32_t v) {
  return distance(m.vertices[u].point, m.vertices[v].point) < radius[u] + radius[v];
}

// The pairs of live vertices whose spheres meet, by a hash grid of cells twice the largest
// radius (a meeting pair lies in neighbouring cells).
std::vector<std::pair<std::uint32_t, std::uint32_t>> meeting_pairs(
    const MorseSmaleComplex& m, const std::vector<double>& radius, const std::vector<char>& alive) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  double rmax = 0;
  for (std::size_t v = 0; v < radius.size(); ++v)
    if (alive[v]) rmax = std::max(rmax, radius[v]);
  if (!(rmax > 0)) return out;
  const double cell = 2 * rmax;
  auto coord = [&](double x) { return static_cast<long long>(std::floor(x / cell)); };
  auto key = [](long long i, long long j, long long k) { return base::cell_hash(i, j, k); };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::uint32_t v = 0; v < radius.size(); ++v) {
    if (!alive[v]) continue;
    const Point3& p = m.vertices[v].point;
    grid[key(coord(p.x), coord(p.y), coord(p.z))].push_back(v);
  }
  for (std::uint32_t v = 0; v < radius.size(); ++v) {
    if (!alive[v]) continue;
    const Point3& p = m.vertices[v].point;
    const long long i = coord(p.x), j = coord(p.y), k = coord(p.z);
    for (long long di = -1; di <= 1; ++di)
      for (long long dj = -1; dj <= 1; ++dj)
        for (long long dk = -1; dk <= 1; ++dk) {
          const auto it = grid.find(key(i + di, j + dj, k + dk));
          if (it == grid.end()) continue;
          for (const std::uint32_t u : it->second) {
            // hash collisions may list a far cell: the distance test decides
            if (u > v && meet(m, radius, u, v)) out.push_back({v, u});
          }
        }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

CriticalCounts count_live(const MorseSmaleComplex& m, const std::vector<char>& alive) {
  CriticalCounts c;
  c.direction = m.direction;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (!alive[v]) continue;
    switch (m.vertices[v].kind) {
      case CriticalKind::kMin: ++c.min; break;
      case CriticalKind::kSaddle: ++c.saddle; break;
      case CriticalKind::kMax: ++c.max; break;
    }
  }
  return c;
}

namespace {

struct Candidate {
  double closeness;  // distance over the sum of the radii: below 1, the spheres meet
  std::uint32_t saddle, arc, extremum;  // the arc's extremum when queued
  friend bool operator>(const Candidate& x, const Candidate& y) {
    return std::tie(x.closeness, x.saddle, x.arc) > std::tie(y.closeness, y.saddle, y.arc);
  }
};

}  // namespace

SimplifiedComplex simplify_morse_smale(const skin::Skin& skin, const MorseSmaleComplex& m,
                                       double protecting_factor,
                                       const std::vector<std::string>* checked) {
  SimplifiedComplex s;
  const std::size_t V = m.vertices.size();
  s.alive.assign(V, 1);
  s.before = count_live(m, s.alive);
  s.after = s.before;
  const std::vector<std::string> problems = checked ? *checked : check_morse_smale(skin, m);
  if (!problems.empty()) {
    s.status = "the traced Morse-Smale complex is not consistent: " + problems.front();
    return s;
  }
  s.radius.resize(V);
  for (std::size_t v = 0; v < V; ++v)
    s.radius[v] = protecting_factor * skin.local_length_scale_in(m.vertices[v].cell, m.vertices[v].point);
  s.arcs.resize(m.arcs.size());
  for (std::uint32_t a = 0; a < m.arcs.size(); ++a)
    s.arcs[a] = {m.arcs[a].saddle, m.arcs[a].extremum, m.arcs[a].kind, {a}, m.arcs[a].points};
  s.rotation = rotation_system(skin, m);
  s.meeting_before = meeting_pairs(m, s.radius, s.alive).size();

  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  auto offer = [&](std::uint32_t a) {
    const SimplifiedArc& arc = s.arcs[a];
    const double d = distance(m.vertices[arc.saddle].point, m.vertices[arc.extremum].point);
    const double sum = s.radius[arc.saddle] + s.radius[arc.extremum];
    if (d < sum) queue.push({d / sum, arc.saddle, a, arc.extremum});
  };
  for (std::uint32_t a = 0; a < s.arcs.size(); ++a) offer(a);
  // The arcs of saddle x: its darts' arcs (even darts leave the saddle).
  auto arcs_of = [&](std::uint32_t x) {
    std::vector<std::uint32_t> out;
    for (const std::uint32_t d : s.rotation[x]) out.push_back(d / 2);
    return out;
  };
  auto erase_dart = [&](std::uint32_t v, std::uint32_t dart) {
    auto& r = s.rotation[v];
    r.erase(std::remove(r.begin(), r.end(), dart), r.end());
  };
  while (!queue.empty()) {
    const Candidate top = queue.top();
    queue.pop();
    const std::uint32_t a = top.saddle, id = top.arc;
    SimplifiedArc& arc = s.arcs[id];
    if (!s.alive[a] || arc.saddle != a) continue;                       // gone
    const std::uint32_t b = arc.extremum;
    if (b != top.extremum) continue;  // extended to another extremum since it was queued
    std::uint32_t id2 = kNoVertex;
    std::vector<std::uint32_t> others;  // a's arcs of the other kind
    for (const std::uint32_t x : arcs_of(a)) {
      if (x == id) continue;
      if (s.arcs[x].kind == arc.kind) {
        id2 = x;
      } else {
        others.push_back(x);
      }
    }
    if (id2 == kNoVertex || others.size() != 2)
      throw std::logic_error("simplify_morse_smale: a saddle without 2 + 2 arcs");
    if (s.arcs[id2].extremum == b) {
      ++s.refused;
      continue;
    }
    const std::uint32_t c = s.arcs[id2].extremum;
    // The darts at b after a's, counter-clockwise, take the place of a's dart at c.
    const auto& rb = s.rotation[b];
    const auto at_b = std::find(rb.begin(), rb.end(), 2 * id + 1);
    std::vector<std::uint32_t> moved;
    for (std::size_t k = 1; k < rb.size(); ++k)
      moved.push_back(rb[(static_cast<std::size_t>(at_b - rb.begin()) + k) % rb.size()]);
    auto& rc = s.rotation[c];
    const auto at_c = std::find(rc.begin(), rc.end(), 2 * id2 + 1);
    if (at_b == rb.end() || at_c == rc.end())
      throw std::logic_error("simplify_morse_smale: an arc missing from its extremum's rotation");
    const auto pos = rc.erase(at_c);
    rc.insert(pos, moved.begin(), moved.end());
    // Their polylines run on from b back to a and on to c.
    const SimplifiedArc& back = s.arcs[id];
    const SimplifiedArc& on = s.arcs[id2];
    for (const std::uint32_t d : moved) {
      SimplifiedArc& g = s.arcs[d / 2];
      g.extremum = c;
      g.points.insert(g.points.end(), back.points.rbegin() + 1, back.points.rend());
      g.points.insert(g.points.end(), on.points.begin() + 1, on.points.end());
      g.pieces.push_back(id);
      g.pieces.push_back(id2);
    }
    for (const std::uint32_t x : others) erase_dart(s.arcs[x].extremum, 2 * x + 1);
    for (const std::uint32_t x : {id, id2, others[0], others[1]}) {
      s.arcs[x].saddle = s.arcs[x].extremum = kNoVertex;
      s.arcs[x].points.clear();
      s.arcs[x].pieces.clear();
    }
    s.rotation[a].clear();
    s.rotation[b].clear();
    s.alive[a] = s.alive[b] = 0;
    ++(m.vertices[b].kind == CriticalKind::kMin ? s.contracted_min : s.contracted_max);
    for (const std::uint32_t d : moved) offer(d / 2);
  }

  // What still meets: shrink (beyond the thesis, simplify.hpp).
  const auto left = meeting_pairs(m, s.radius, s.alive);
  s.meeting_after = left.size();
  std::vector<double> shrunk = s.radius;
  for (const auto& [u, v] : left) {
    const double d = distance(m.vertices[u].point, m.vertices[v].point);
    const double sum = s.radius[u] + s.radius[v];
    // Strictly below the share of the distance, so that the pair no longer meets.
    constexpr double kMargin = 1 - 1e-9;
    shrunk[u] = std::min(shrunk[u], kMargin * d * s.radius[u] / sum);
    shrunk[v] = std::min(shrunk[v], kMargin * d * s.radius[v] / sum);
  }
  for (std::size_t v = 0; v < V; ++v) if (shrunk[v] < s.radius[v]) ++s.shrunk;
  s.radius = std::move(shrunk);
  s.after = count_live(m, s.alive);

  const std::vector<std::string> wrong = check_simplified(skin, m, s);
  s.ok = wrong.empty();
  s.status = s.ok ? "ok" : wrong.front();
  return s;
}

std::vector<std::string> check_simplified(const skin::Skin& skin, const MorseSmaleComplex& m,
                                          const SimplifiedComplex& s,
                                          MorseSmaleRegions* regions) {
  std::vector<std::string> out;
  const std::size_t V = m.vertices.size();
  if (s.alive.size() != V || s.radius.size() != V || s.rotation.size() != V ||
      s.arcs.size() != m.arcs.size()) {
    out.push_back("the simplified complex's arrays do not match the traced complex.");
    return out;
  }
  std::vector<CriticalKind> kinds(V);
  for (std::size_t v = 0; v < V; ++v) kinds[v] = m.vertices[v].kind;
  std::vector<ArcEnds> ends(s.arcs.size());
  std::vector<std::array<int, 2>> at_saddle(V, {0, 0});
  for (std::size_t a = 0; a < s.arcs.size(); ++a) {
    const SimplifiedArc& arc = s.arcs[a];
    if (arc.saddle == kNoVertex) continue;
    const std::string name = "simplified arc " + std::to_string(a);
    if (arc.saddle >= V || !s.alive[arc.saddle] || kinds[arc.saddle] != CriticalKind::kSaddle) {
      out.push_back(name + " does not start at a live saddle.");
      continue;
    }
    const bool up = arc.kind == ArcKind::kAscending;
    const CriticalKind want = up ? CriticalKind::kMax : CriticalKind::kMin;
    if (arc.extremum >= V || !s.alive[arc.extremum] || kinds[arc.extremum] != want) {
      out.push_back(name + " does not end at a live " + to_string(want) + ".");
      continue;
    }
    if (arc.points.size() < 2 || !(arc.points.front() == m.vertices[arc.saddle].point) ||
        !(arc.points.back() == m.vertices[arc.extremum].point)) {
      out.push_back(name + "'s polyline does not run from its saddle to its extremum.");
      continue;
    }
    ++at_saddle[arc.saddle][up ? 0 : 1];
    ends[a] = {arc.saddle, arc.extremum, arc.kind};
  }
  for (std::size_t v = 0; v < V; ++v) {
    if (s.alive[v] && kinds[v] == CriticalKind::kSaddle && (at_saddle[v][0] != 2 || at_saddle[v][1] != 2))
      out.push_back("simplified saddle " + std::to_string(v) + " has " + std::to_string(at_saddle[v][0]) +
                    " ascending and " + std::to_string(at_saddle[v][1]) + " descending arcs, not 2 and 2.");
  }
  MorseSmaleRegions tally;
  for (std::string& sentence :
       check_regions(skin.euler(), skin.components().size(), kinds, s.alive, ends, s.rotation, tally))
    out.push_back(std::move(sentence));
  const auto left = meeting_pairs(m, s.radius, s.alive);
  if (!left.empty())
    out.push_back(std::to_string(left.size()) + " pairs of protecting spheres still meet (vertices " +
                  std::to_string(left.front().first) + " and " + std::to_string(left.front().second) + ").");
  if (regions) *regions = tally;
  return out;
}

std::vector<char> contract_by_arc_ends(const skin::Skin& skin, const MorseSmaleComplex& m,
                                       double protecting_factor) {
  const std::size_t V = m.vertices.size();
  std::vector<char> alive(V, 1);
  std::vector<double> radius(V);
  for (std::size_t v = 0; v < V; ++v)
    radius[v] = protecting_factor * skin.local_length_scale_in(m.vertices[v].cell, m.vertices[v].point);
  // Per arc its present extremum; per saddle its arcs; per extremum the arcs ending there.
  std::vector<std::uint32_t> end(m.arcs.size());
  std::vector<std::vector<std::uint32_t>> of_saddle(V), into(V);
  for (std::uint32_t a = 0; a < m.arcs.size(); ++a) {
    end[a] = m.arcs[a].extremum;
    if (m.arcs[a].saddle < V) of_saddle[m.arcs[a].saddle].push_back(a);
    if (end[a] < V) into[end[a]].push_back(a);
  }
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  auto offer = [&](std::uint32_t a) {
    const std::uint32_t x = m.arcs[a].saddle, b = end[a];
    if (x >= V || b >= V) return;
    const double d = distance(m.vertices[x].point, m.vertices[b].point);
    const double sum = radius[x] + radius[b];
    if (d < sum) queue.push({d / sum, x, a, b});
  };
  for (std::uint32_t a = 0; a < m.arcs.size(); ++a) offer(a);
  while (!queue.empty()) {
    const Candidate top = queue.top();
    queue.pop();
    const std::uint32_t a = top.saddle, id = top.arc, b = top.extremum;
    if (!alive[a] || end[id] != b) continue;  // gone, or extended since it was queued
    std::uint32_t id2 = kNoVertex;
    for (const std::uint32_t x : of_saddle[a])
      if (x != id && m.arcs[x].kind == m.arcs[id].kind) id2 = x;
    if (id2 == kNoVertex || end[id2] >= V || end[id2] == b) continue;
    const std::uint32_t c = end[id2];
    for (const std::uint32_t x : of_saddle[a]) end[x] = kNoVertex;  // a's arcs go with it
    std::vector<std::uint32_t> moved;
    for (const std::uint32_t x : into[b])
      if (end[x] == b) moved.push_back(x);
    for (const std::uint32_t x : moved) {
      end[x] = c;
      into[c].push_back(x);
    }
    into[b].clear();
    alive[a] = alive[b] = 0;
    for (const std::uint32_t x : moved) offer(x);
  }
  return alive;
}

}  // namespace skinmesh::morse
