// SPDX-License-Identifier: MIT
// The Euler check and the Morse-Smale complex of a height function on the skin (thesis §3.3);
// the plan is in morse_smale.hpp.
#include "skinmesh/morse/morse_smale.hpp"

#include "skinmesh/base/background.hpp"
#include "skinmesh/base/cell_hash.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace skinmesh::morse {

namespace {

// The radius, times rho, at which the arcs at an extremum are ordered (leaving_angle) and inside
// which arcs sharing the vertex are not tested for crossings.
constexpr double kOrderRadius = 0.05;
// No arc joins another within this many rho of either's saddle (Tracer::join), nor before the
// last point where the other passes within kPassClearance rho of a saddle.
constexpr double kJoinClearance = 0.1;
constexpr double kPassClearance = 0.01;
// A tracing step that fails is tried again this many times, each at half the length.
constexpr int kRetries = 6;

double height(Vec3 d, const Point3& x) { return dot(d, x - Point3{}); }

Vec3 unit(Vec3 v) {
  const double l = norm(v);
  return l > 0 ? v / l : Vec3{};
}

// An orthonormal basis (t1, t2) of the plane orthogonal to the unit vector n, (t1, t2, n)
// right-handed: angles measured with it run counter-clockwise seen from outside the body.
std::array<Vec3, 2> tangent_basis(Vec3 n) {
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 t1 = unit(cross(helper, n));
  return {t1, cross(n, t1)};
}

std::string point_text(const Point3& p) {
  std::ostringstream o;
  o.precision(6);
  o << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return o.str();
}

std::string vertex_text(const MorseSmaleComplex& m, std::uint32_t v) {
  return std::string(to_string(m.vertices[v].kind)) + " " + std::to_string(v) + " at " +
         point_text(m.vertices[v].point);
}

std::string arc_text(const MorseSmaleComplex& m, std::size_t a) {
  const MorseSmaleArc& arc = m.arcs[a];
  return std::string("arc ") + std::to_string(a) + " (" + to_string(arc.kind) + " from saddle " +
         std::to_string(arc.saddle) + ")";
}

// The Hessian of h on the surface at a critical point x of cell c, as its two eigenvectors in
// the tangent plane: {ascending, descending}. On F = 0 with d = lambda grad F, a curve through
// x with velocity v has grad F . x'' = -v^T Hess F v, so h'' = d . x'' = -lambda v^T Hess F v:
// the Hessian is -lambda Hess F on the tangent plane, Hess F = 2 (I - P) - 2 s/(1-s) P
// (skin.hpp's F). Its positive eigenvalue's eigenvector ascends; at a saddle the two
// eigenvalues have opposite signs and the eigenvectors are orthogonal.
std::array<Vec3, 2> saddle_directions(const skin::Skin& skin, const CriticalPoint& cp, Vec3 d) {
  const Vec3 grad = skin.gradient_in(cp.cell, cp.point);
  const Vec3 n = unit(grad);
  const double lambda = dot(d, grad) / squared_norm(grad);
  const skin::PatchQuadric q = skin.quadric(cp.cell);
  const double s = skin.shrink();
  auto hess = [&](Vec3 u, Vec3 v) {
    const Vec3 ud = q.delta_part(u);
    return -lambda * (2 * dot(u - ud, v) - 2 * s / (1 - s) * dot(ud, v));
  };
  const auto [t1, t2] = tangent_basis(n);
  const double a = hess(t1, t1), b = hess(t1, t2), c = hess(t2, t2);
  // the larger eigenvalue of [[a, b], [b, c]] and its eigenvector, at angle phi from t1
  const double phi = 0.5 * std::atan2(2 * b, a - c);
  const Vec3 e1 = std::cos(phi) * t1 + std::sin(phi) * t2;  // eigenvalue (a+c)/2 + r
  const Vec3 e2 = cross(n, e1);
  return {e1, e2};
}

// The distance between segments [p0, p1] and [q0, q1] (clamped closest points).
double segment_distance(const Point3& p0, const Point3& p1, const Point3& q0, const Point3& q1) {
  const Vec3 u = p1 - p0, v = q1 - q0, w = p0 - q0;
  const double a = dot(u, u), b = dot(u, v), c = dot(v, v), d = dot(u, w), e = dot(v, w);
  const double den = a * c - b * b;
  double s = 0, t = 0;
  if (a <= 0 && c <= 0) return norm(w);
  if (a <= 0) {
    t = std::clamp(e / c, 0.0, 1.0);
  } else if (c <= 0) {
    s = std::clamp(-d / a, 0.0, 1.0);
  } else {
    s = den > 0 ? std::clamp((b * e - c * d) / den, 0.0, 1.0) : 0.0;
    t = (b * s + e) / c;
    if (t < 0) {
      t = 0;
      s = std::clamp(-d / a, 0.0, 1.0);
    } else if (t > 1) {
      t = 1;
      s = std::clamp((b - d) / a, 0.0, 1.0);
    }
  }
  return norm((p0 + s * u) - (q0 + t * v));
}

// The unit vector to the left of polyline p at its point k (seen from outside, along p).
Vec3 left_of(const skin::Skin& skin, const std::vector<Point3>& p, std::size_t k) {
  const Vec3 t = k + 1 < p.size() ? p[k + 1] - p[k] : p[k] - p[k - 1];
  return unit(cross(skin.normal(p[k]), t));
}

// The offset direction at point k of polyline p for a copy of it moved to the left: the
// miter of the left normals of the segments before and after k, scaled so that each moved
// segment lies parallel to its own at the full distance (at most 4 times it, at turns of more
// than about 150 degrees). Moving each point left of the next segment only would slide the
// copy of a segment that runs sideways (a joined arc's connection) along that segment, onto
// it.
Vec3 miter_left(const skin::Skin& skin, const std::vector<Point3>& p, std::size_t k) {
  if (k == 0 || k + 1 >= p.size()) return left_of(skin, p, k);
  const Vec3 n = skin.normal(p[k]);
  const Vec3 in = unit(cross(n, p[k] - p[k - 1]));
  const Vec3 out = unit(cross(n, p[k + 1] - p[k]));
  const Vec3 m = unit(in + out);
  const double c = dot(m, out);
  if (!(c > 0.25)) return norm(m) > 0 ? 4.0 * m : out;
  return m / c;
}

// The recorded arcs' polylines in chunks of kChunk segments with their bounding boxes, in a
// hash grid of cells of side g: each chunk in every cell its box meets, so that a query visits
// the chunks of the cells its own box (grown by the radius) meets, each once.
constexpr std::uint32_t kChunk = 16;
struct Chunk {
  std::uint32_t arc, first, end;  // segments [first, end) of the arc
  Point3 lo, hi;
};
class ChunkIndex {
 public:
  void set_cell(double g) { g_ = g; }
  void add(const std::vector<MorseSmaleArc>& arcs, std::uint32_t a) {
    const MorseSmaleArc& arc = arcs[a];
    if (!arc.failure.empty() || arc.extremum == kNoVertex || arc.points.size() < 2) return;
    const auto segments = static_cast<std::uint32_t>(arc.points.size() - 1);
    for (std::uint32_t f = 0; f < segments; f += kChunk) {
      Chunk c{a, f, std::min(segments, f + kChunk), arc.points[f], arc.points[f]};
      for (std::uint32_t i = f; i <= c.end; ++i) {
        const Point3& p = arc.points[i];
        c.lo = {std::min(c.lo.x, p.x), std::min(c.lo.y, p.y), std::min(c.lo.z, p.z)};
        c.hi = {std::max(c.hi.x, p.x), std::max(c.hi.y, p.y), std::max(c.hi.z, p.z)};
      }
      const auto index = static_cast<std::uint32_t>(chunks_.size());
      chunks_.push_back(c);
      stamp_.push_back(0);
      cells(c.lo, c.hi, 0, [&](std::uint64_t k) { grid_[k].push_back(index); });
    }
  }
  template <class F>
  void near(const Point3& lo, const Point3& hi, double r, F&& f) const {
    ++epoch_;
    cells(lo, hi, r, [&](std::uint64_t k) {
      const auto it = grid_.find(k);
      if (it == grid_.end()) return;
      for (const std::uint32_t i : it->second) {
        if (stamp_[i] == epoch_) continue;
        stamp_[i] = epoch_;
        const Chunk& c = chunks_[i];
        if (hi.x < c.lo.x - r || lo.x > c.hi.x + r || hi.y < c.lo.y - r || lo.y > c.hi.y + r ||
            hi.z < c.lo.z - r || lo.z > c.hi.z + r)
          continue;
        f(c);
      }
    });
  }

 private:
  template <class F>
  void cells(const Point3& lo, const Point3& hi, double r, F&& f) const {
    auto at = [&](double v) { return static_cast<long long>(std::floor(v / g_)); };
    for (long long i = at(lo.x - r); i <= at(hi.x + r); ++i)
      for (long long j = at(lo.y - r); j <= at(hi.y + r); ++j)
        for (long long k = at(lo.z - r); k <= at(hi.z + r); ++k)
          f((static_cast<std::uint64_t>(i) * 73856093u) ^ (static_cast<std::uint64_t>(j) * 19349663u) ^
            (static_cast<std::uint64_t>(k) * 83492791u));
  }
  double g_ = 1;
  std::vector<Chunk> chunks_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t epoch_ = 0;
};

class Tracer {
 public:
  Tracer(const skin::Skin& skin, MorseSmaleComplex& m, const MorseSmaleOptions& o)
      : skin_(skin), m_(m), o_(o), d_(m.direction) {
    for (const CriticalPoint& v : m_.vertices) rho_.push_back(skin.local_length_scale_in(v.cell, v.point));
    // The vertices in a uniform grid of cells four times their mean rho (every step asks for
    // the nearest one, and every recorded point for the saddles near it; the critical points
    // lie several rho apart, so smaller cells make the rings searched many: on 1aon 2x the mean
    // took 22 s, 4x 19 s).
    double sum = 0;
    for (std::uint32_t v = 0; v < m_.vertices.size(); ++v) {
      sum += rho_[v];
      if (m_.vertices[v].kind == CriticalKind::kSaddle) rho_saddle_max_ = std::max(rho_saddle_max_, rho_[v]);
    }
    cell_ = m_.vertices.empty() || !(sum > 0) ? 1.0 : 4 * sum / static_cast<double>(m_.vertices.size());
    // (a chunk spans up to kChunk steps of at most 0.2 rho)
    for (auto& c : chunks_) c.set_cell(4 * cell_);
    for (auto& c : wchunks_) c.set_cell(4 * cell_);
    for (std::uint32_t v = 0; v < m_.vertices.size(); ++v) {
      const auto c = cell_of(m_.vertices[v].point);
      grid_[key(c)].push_back(v);
      for (std::size_t k = 0; k < 3; ++k) {
        lo_[k] = v == 0 ? c[k] : std::min(lo_[k], c[k]);
        hi_[k] = v == 0 ? c[k] : std::max(hi_[k], c[k]);
      }
    }
  }

  MorseSmaleArc trace(std::uint32_t saddle, Vec3 start, ArcKind kind) {
    MorseSmaleArc arc;
    arc.saddle = saddle;
    arc.kind = kind;
    sigma_ = kind == ArcKind::kAscending ? 1.0 : -1.0;
    const CriticalPoint& s = m_.vertices[saddle];
    arc.points.push_back(s.point);
    skin::MixedCell cell = s.cell;
    const double rho0 = rho_[saddle];
    const Vec3 n0 = skin_.normal(s.point);
    // The first point: a short step along the eigenvector (the gradient vanishes at the saddle).
    const double first = std::min(o_.start_factor * rho0, 0.25 * nearest(s.point, saddle).dist);
    Point3 x;
    if (!project(s.point + first * start, n0, first, cell, x)) {
      arc.failure = "the first step off the saddle found no skin point along the normal";
      return arc;
    }
    arc.points.push_back(x);
    double hx = height(d_, x);
    for (std::size_t step = 0;; ++step) {
      if (step >= o_.max_steps) {
        arc.failure = "it exceeded " + std::to_string(o_.max_steps) + " steps at " + point_text(x);
        return arc;
      }
      const double rho = skin_.local_length_scale_in(cell, x);
      const Near near = nearest_cached(x);
      const CriticalKind want = sigma_ > 0 ? CriticalKind::kMax : CriticalKind::kMin;
      // (the start saddle is behind the arc: h is monotone along it)
      const bool near_saddle = near.v != kNoVertex && near.v != saddle &&
                               m_.vertices[near.v].kind == CriticalKind::kSaddle &&
                               near.dist <= o_.saddle_factor * std::max(rho, rho_[near.v]);
      if (near.v != kNoVertex && near.v != saddle &&
          (near_saddle || near.dist <= o_.end_factor * std::max(rho, rho_[near.v]))) {
        const CriticalKind k = m_.vertices[near.v].kind;
        if (k == want) {
          arc.extremum = near.v;
          arc.points.push_back(m_.vertices[near.v].point);
          return arc;
        }
        if (k != CriticalKind::kSaddle) {
          arc.failure = std::string("it reached a ") + to_string(k) + " (vertex " +
                        std::to_string(near.v) + ")";
          return arc;
        }
        // The degenerate case (§3.3): an integral line into a saddle t. Pass t on the side the
        // arc came from: to a point of the quadrant between t's incoming ray (towards x) and
        // its outgoing ray of the arc's kind on x's side, which flows out along that ray. The
        // offset (pass_factor rho, less than a quarter of the way to any other vertex) keeps the
        // arc apart from t's own arc on that ray, so that the two stay ordered at their common
        // extremum.
        const CriticalPoint& t = m_.vertices[near.v];
        const auto dirs = saddle_directions(skin_, t, d_);
        const Vec3 out = sigma_ > 0 ? dirs[0] : dirs[1];
        const double side = dot(x - t.point, out) >= 0 ? 1.0 : -1.0;
        const double off =
            std::min(o_.pass_factor * rho_[near.v], 0.25 * nearest(t.point, near.v).dist);
        const Vec3 in = unit(x - t.point);
        Point3 y;
        skin::MixedCell c2 = t.cell;
        if (!project(t.point + off * (side * out + 0.5 * in), skin_.normal(t.point), 2 * off, c2,
                     y) ||
            sigma_ * (height(d_, y) - hx) <= 0) {
          arc.failure = "it met saddle " + std::to_string(near.v) + " and could not pass it";
          return arc;
        }
        ++arc.perturbations;
        if (on_pass_) (*on_pass_)();
        arc.points.push_back(y);
        x = y;
        cell = c2;
        hx = height(d_, x);
        continue;
      }
      const Vec3 n = skin_.normal_in(cell, x);
      const Vec3 g1 = direction_at(x, n);
      if (!(norm(g1) > 0)) {
        arc.failure = "the gradient vanished at " + point_text(x) + ", away from every vertex";
        return arc;
      }
      // Heun: predict along the gradient at x, correct with the mean of it and the gradient at
      // the predicted skin point; both projected along the normal at x (Fig. 3.6). A step that
      // leaves the surface or does not move h the arc's way is tried again at half the length
      // (kRetries times): where the gradient turns quickly (near a saddle it passes, across a
      // thin neck) the full step overshoots.
      double delta = std::min(o_.step_factor * rho, o_.near_factor * near.dist);
      Point3 y;
      skin::MixedCell cy = cell;
      double hy = hx;
      enum class Step { kTaken, kLeft, kStopped } outcome = Step::kLeft;
      for (int attempt = 0; attempt <= kRetries; ++attempt, delta *= 0.5) {
        outcome = Step::kLeft;
        Point3 p;
        skin::MixedCell cp = cell;
        if (!project(x + delta * g1, n, delta, cp, p)) continue;
        const Vec3 g = unit(g1 + direction_at(p, skin_.normal_in(cp, p)));
        cy = cp;
        if (!(norm(g) > 0) || !project(x + delta * g, n, delta, cy, y)) continue;
        hy = height(d_, y);
        outcome = Step::kStopped;
        if (!(sigma_ * (hy - hx) > 0)) continue;
        outcome = Step::kTaken;
        if (attempt > 0) ++m_.shortened_steps;
        break;
      }
      if (outcome != Step::kTaken) {
        arc.failure = std::string(outcome == Step::kLeft ? "it left the surface"
                                  : sigma_ > 0        ? "h stopped increasing"
                                                      : "h stopped decreasing") +
                      " at " + point_text(x);
        return arc;
      }
      ++m_.steps;
      // Two integral lines into one extremum converge, often far from it, to closer than the
      // tracing can tell apart: then this arc follows the other one's polyline, on the side it
      // came from (x's, the last point farther than the join distance).
      // (Not near the arc's own saddle, where its sibling starts within the join distance in
      // the opposite direction; nor near another arc's saddle: nearest_segment.)
      if (const Hit hit = o_.join_factor > 0 && norm(y - s.point) > kJoinClearance * rho0
                              ? nearest_segment(x, y, kind, o_.join_factor * rho)
                              : Hit{};
          hit.arc != MorseSmaleArc::kNoArc) {
        if (!(w_ && nearest_in(wchunks_[kind == ArcKind::kAscending ? 1 : 0], w_->arcs, nullptr,
                               x, y, o_.join_factor * rho)
                        .arc != MorseSmaleArc::kNoArc)) {
          join(arc, x, hit);
          return arc;
        }
        ++m_.refused_joins;
      }
      arc.points.push_back(y);
      x = y;
      cell = cy;
      hx = hy;
    }
  }

 private:
  struct Near {
    std::uint32_t v = kNoVertex;
    double dist = std::numeric_limits<double>::infinity();
  };

  struct Hit {
    std::uint32_t arc = MorseSmaleArc::kNoArc;
    std::uint32_t segment = 0;
    double dist = std::numeric_limits<double>::infinity();
  };

  // The nearest segment within `radius` of the step [x, y] among the recorded arcs of `kind`,
  // or no arc. The step, not y alone: a step may cross an arc at a small angle with both ends
  // farther than `radius` from it.
  Hit nearest_segment(const Point3& x, const Point3& y, ArcKind kind, double radius) const {
    return nearest_in(chunks_[kind == ArcKind::kAscending ? 0 : 1], m_.arcs, &past_saddles_, x,
                      y, radius);
  }
  static Hit nearest_in(const ChunkIndex& chunks, const std::vector<MorseSmaleArc>& arcs,
                        const std::vector<std::uint32_t>* past, const Point3& x, const Point3& y,
                        double radius) {
    Hit best;
    const Point3 lo{std::min(x.x, y.x), std::min(x.y, y.y), std::min(x.z, y.z)};
    const Point3 hi{std::max(x.x, y.x), std::max(x.y, y.y), std::max(x.z, y.z)};
    chunks.near(lo, hi, radius, [&](const Chunk& c) {
      const auto& pts = arcs[c.arc].points;
      const std::uint32_t after = past ? (*past)[c.arc] : 0;
      for (std::uint32_t i = std::max(c.first, after); i < c.end; ++i) {
        const double d = segment_distance(x, y, pts[i], pts[i + 1]);
        // (ties to the lower arc and segment, whatever order the cells give)
        if (d <= radius && (d < best.dist || (d == best.dist && std::pair(c.arc, i) <
                                                                std::pair(best.arc, best.segment))))
          best = {c.arc, i, d};
      }
    });
    return best;
  }

 public:
  // The arcs of a tracing without joins: a join is refused where one of them of the other kind
  // comes as near the step as the arc joined (it would lie between them, which no pair of
  // integral lines into one extremum allows: the two were apart after all).
  void witnesses(const MorseSmaleComplex& w) {
    w_ = &w;
    for (std::uint32_t a = 0; a < w.arcs.size(); ++a)
      wchunks_[w.arcs[a].kind == ArcKind::kAscending ? 0 : 1].add(w.arcs, a);
  }

  // Makes arc a (traced, in m.arcs) one that later arcs may join: past its last point within
  // kJoinClearance rho of its own saddle and kPassClearance rho of another one it passes
  // near, where arcs a join distance apart may part on either side of that saddle's arcs.
  void record(std::uint32_t a) {
    if (past_saddles_.size() <= a) past_saddles_.resize(a + 1, 0);
    const MorseSmaleArc& arc = m_.arcs[a];
    if (!arc.failure.empty() || arc.extremum == kNoVertex || arc.points.size() < 2) return;
    std::uint32_t after = 0;
    const auto rings = static_cast<long long>(std::ceil(kJoinClearance * rho_saddle_max_ / cell_));
    for (std::uint32_t i = 0; i < arc.points.size(); ++i) {
      const auto c = cell_of(arc.points[i]);
      for (long long r = 0; r <= rings; ++r) {
        for_ring(c, r, [&](std::uint32_t v) {
          if (m_.vertices[v].kind != CriticalKind::kSaddle) return;
          const double clear = v == arc.saddle ? kJoinClearance : kPassClearance;
          if (norm(arc.points[i] - m_.vertices[v].point) <= clear * rho_[v]) after = i + 1;
        });
      }
    }
    past_saddles_[a] = after;
    chunks_[arc.kind == ArcKind::kAscending ? 0 : 1].add(m_.arcs, a);
  }

 private:
  // Arc `arc`, whose own points end at x (its next step came within the join distance of
  // hit's segment), joins that arc on x's side, from the point after the segment nearest x.
  // Its tail is made once every arc is traced (attach_tails), from the order of the joins.
  void join(MorseSmaleArc& arc, const Point3& x, const Hit& hit) {
    const MorseSmaleArc& parent = m_.arcs[hit.arc];
    std::uint32_t seg = hit.segment;
    double best = std::numeric_limits<double>::infinity();
    const auto segments = static_cast<std::uint32_t>(parent.points.size() - 1);
    for (std::uint32_t i = hit.segment > 4 ? hit.segment - 4 : 0;
         i < std::min(segments, hit.segment + 5); ++i) {
      const double d = segment_distance(x, x, parent.points[i], parent.points[i + 1]);
      if (d < best) best = d, seg = i;
    }
    arc.joined = hit.arc;
    arc.own_points = static_cast<std::uint32_t>(arc.points.size());
    arc.joined_at = seg + 1;
    arc.side = dot(x - parent.points[seg], left_of(skin_, parent.points, seg)) >= 0 ? 1 : -1;
    arc.extremum = parent.extremum;
    ++m_.joined_arcs;
  }

  // The nearest vertex other than `skip` (every vertex: the arcs are short in number of
  // vertices times steps for the inputs this serves; a grid would do for more).
  // The rings of grid cells around x's cell, nearest first, until a ring lies farther than
  // the best vertex found (or past the grid).
  Near nearest(const Point3& x, std::uint32_t skip) const {
    Near best;
    if (m_.vertices.empty()) return best;
    const auto c = cell_of(x);
    long long reach = 0;
    for (std::size_t k = 0; k < 3; ++k)
      reach = std::max({reach, std::abs(c[k] - lo_[k]), std::abs(c[k] - hi_[k])});
    for (long long r = 0; r <= reach; ++r) {
      if (best.v != kNoVertex && best.dist <= static_cast<double>(r - 1) * cell_) break;
      for_ring(c, r, [&](std::uint32_t v) {
        if (v == skip) return;
        const double dist = norm(m_.vertices[v].point - x);
        if (dist < best.dist || (dist == best.dist && v < best.v)) best = {v, dist};
      });
    }
    return best;
  }
  // nearest(x, kNoVertex) for the points of an arc, each a short step from the last: after a
  // search at x0 finding distance d0, the vertices within 2 d0 of x0 are kept, and a point x
  // within d0 / 2 of x0 takes its nearest among them. That is exact: x's nearest vertex lies
  // within d(x) <= d0 + |x - x0| of x, so within d0 + 2 |x - x0| <= 2 d0 of x0 (ties too). The
  // list is sorted by the distance from x0, which less |x - x0| bounds the distance from x:
  // a step looks at two or three of them, where the grid's rings took 125 hash lookups.
  Near nearest_cached(const Point3& x) const {
    if (near_valid_) {
      const double moved = norm(x - near_x0_);
      if (moved <= near_delta_) {
        // By distance from x0: a vertex at e from x0 is at least e - moved from x.
        Near best;
        for (const auto& [e, v] : near_list_) {
          if (e - moved > best.dist * (1 + 1e-9)) break;
          const double dist = norm(m_.vertices[v].point - x);
          if (dist < best.dist || (dist == best.dist && v < best.v)) best = {v, dist};
        }
        return best;
      }
    }
    const Near n0 = nearest(x, kNoVertex);
    near_valid_ = false;
    if (n0.v == kNoVertex || !std::isfinite(n0.dist)) return n0;
    // (the radius and the validity a hair conservative against the distances' rounding)
    near_x0_ = x;
    near_delta_ = 0.5 * n0.dist * (1 - 1e-9);
    const double keep = 2 * n0.dist * (1 + 1e-9) + 1e-300;
    near_list_.clear();
    // (the cells the ball's box meets: one to three per axis)
    const Vec3 half{keep, keep, keep};
    const auto lo = cell_of(x - half), hi = cell_of(x + half);
    for (long long i = lo[0]; i <= hi[0]; ++i)
      for (long long j = lo[1]; j <= hi[1]; ++j)
        for (long long k = lo[2]; k <= hi[2]; ++k) {
          const auto it = grid_.find(key({i, j, k}));
          if (it == grid_.end()) continue;
          for (const std::uint32_t v : it->second) {
            const double e = norm(m_.vertices[v].point - x);
            if (e <= keep) near_list_.emplace_back(e, v);
          }
        }
    std::sort(near_list_.begin(), near_list_.end());
    near_valid_ = true;
    return n0;
  }
  // Calls f on every vertex in the cells at Chebyshev distance r from cell c.
  template <class F>
  void for_ring(const std::array<long long, 3>& c, long long r, F&& f) const {
    for (long long i = -r; i <= r; ++i)
      for (long long j = -r; j <= r; ++j)
        for (long long k = -r; k <= r; ++k) {
          if (std::max({std::abs(i), std::abs(j), std::abs(k)}) != r) continue;
          const auto it = grid_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (it == grid_.end()) continue;
          for (const std::uint32_t v : it->second) f(v);
        }
  }
  std::array<long long, 3> cell_of(const Point3& p) const { return base::grid_cell(p, cell_); }
  static std::uint64_t key(const std::array<long long, 3>& c) { return base::cell_hash(c); }

 public:
  // Called at each saddle passed sideways (morse_smale_complex starts its tilted tracing).
  const std::function<void()>* on_pass_ = nullptr;

 private:
  // nearest_cached()'s last search: its point, the reach of its list, the list
  mutable bool near_valid_ = false;
  mutable Point3 near_x0_;
  mutable double near_delta_ = 0;
  mutable std::vector<std::pair<double, std::uint32_t>> near_list_;  // (distance from x0, vertex)

  // The unit gradient of sigma h on the surface: the projection of d onto the tangent plane,
  // g = d - (d.n) n. Lemma 3.3.1's g = V/(n.V) - n is this vector divided by n.V: the same
  // direction on the upper half of the surface, the opposite one where n.V < 0, and unbounded
  // where n.V -> 0 (the silhouette, which every arc between a minimum and a maximum crosses).
  // The projection is defined everywhere and needs no sign fix.
  Vec3 direction_at(const Point3&, Vec3 n) const { return sigma_ * unit(d_ - dot(d_, n) * n); }

  // The skin point on the line through q along n nearest to q (skin.project, the thesis's
  // projection along the previous normal), accepted within `limit` of q: a crossing farther
  // away is another part of the surface. project() rather than closest_point(): one line walk,
  // exact on the patch, and it never slides along the surface as the iterated foot point may.
  bool project(const Point3& q, Vec3 n, double limit, skin::MixedCell& cell, Point3& out) const {
    const auto c = skin_.project(q, n, cell);
    if (!c || !(norm(c->point - q) <= limit)) return false;
    out = c->point;
    cell = c->cell;
    return true;
  }

  const skin::Skin& skin_;
  MorseSmaleComplex& m_;
  const MorseSmaleOptions& o_;
  Vec3 d_;
  double sigma_ = 1;
  std::vector<double> rho_;
  double cell_ = 1;                           // the vertex grid's cell size
  double rho_saddle_max_ = 0;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
  std::array<long long, 3> lo_{}, hi_{};      // the grid's extent in cells
  std::array<ChunkIndex, 2> chunks_;          // recorded arcs: ascending, descending
  std::vector<std::uint32_t> past_saddles_;   // per arc: the first segment open to joins
  const MorseSmaleComplex* w_ = nullptr;      // witnesses (see witnesses())
  std::array<ChunkIndex, 2> wchunks_;
};

// How far a joined arc's last own point is from the segment of the arc it joined before the
// join point.
double join_distance(const MorseSmaleComplex& m, std::uint32_t a) {
  const MorseSmaleArc& arc = m.arcs[a];
  const auto& p = m.arcs[arc.joined].points;
  const Point3& x = arc.points[arc.own_points - 1];
  return segment_distance(x, x, p[arc.joined_at - 1], p[arc.joined_at]);
}

// The joined arcs' tails. The arcs joined to one arc on one side lie in the order they joined
// it: one that joins further along lies outside those that joined before (it meets them
// first, as they run alongside) and inside those that join further still. Recursively, each
// arc with the arcs joined to it is a bundle; a root (an arc that joined none) orders its
// bundle across, from left to right, and each arc gets a lane, its place counted from the
// root's (left positive). A tail is the polyline of the arc joined, from the join on, moved to
// the left (along the mitres, miter_left) by the difference of the two lanes times a spacing
// (join_offset rho at the extremum, divided by the widest lane, so that a bundle stays within
// join_offset rho), faded to zero within kOrderRadius rho of the extremum, where the polylines
// meet. Arcs are joined only to
// arcs traced before them, so the parents' polylines are complete first.
void attach_tails(const skin::Skin& skin, MorseSmaleComplex& m, const MorseSmaleOptions& o) {
  const std::size_t n = m.arcs.size();
  std::vector<std::array<std::vector<std::uint32_t>, 2>> children(n);  // right, left
  for (std::uint32_t a = 0; a < n; ++a) {
    const MorseSmaleArc& arc = m.arcs[a];
    if (arc.joined != MorseSmaleArc::kNoArc) children[arc.joined][arc.side > 0 ? 1 : 0].push_back(a);
  }
  for (auto& sides : children)
    for (auto& list : sides)
      std::sort(list.begin(), list.end(), [&](std::uint32_t x, std::uint32_t y) {
        // (two arcs that join at one point: the nearer one lies inside)
        return std::tuple(m.arcs[x].joined_at, join_distance(m, x), x) <
               std::tuple(m.arcs[y].joined_at, join_distance(m, y), y);
      });
  std::vector<long long> lane(n, 0);
  std::vector<double> spacing(n, 0);
  for (std::uint32_t r = 0; r < n; ++r) {
    if (m.arcs[r].joined != MorseSmaleArc::kNoArc) continue;
    // left to right: layout(x) = the layouts of x's left joiners, last joined (outermost)
    // first, then x, then those of its right joiners, first joined (innermost) first
    std::vector<std::uint32_t> out;
    std::function<void(std::uint32_t)> layout = [&](std::uint32_t x) {
      const auto& left = children[x][1];
      for (auto it = left.rbegin(); it != left.rend(); ++it) layout(*it);
      out.push_back(x);
      for (const std::uint32_t c : children[x][0]) layout(c);
    };
    layout(r);
    std::size_t at = 0;
    while (out[at] != r) ++at;
    long long widest = 1;
    for (std::size_t i = 0; i < out.size(); ++i) {
      lane[out[i]] = static_cast<long long>(at) - static_cast<long long>(i);
      widest = std::max(widest, std::abs(lane[out[i]]));
    }
    const std::uint32_t e = m.arcs[r].extremum;
    const double rho = e == kNoVertex ? 0 : skin.local_length_scale(m.vertices[e].point);
    for (const std::uint32_t x : out) spacing[x] = o.join_offset * rho / static_cast<double>(widest);
  }
  // Each moved point goes back onto the skin along the normal there, and is kept only where
  // h still increases along the arc (ascending; decreases, descending), so that the tail is
  // a polyline of skin points like the rest.
  for (std::uint32_t a = 0; a < n; ++a) {
    MorseSmaleArc& arc = m.arcs[a];
    if (arc.joined == MorseSmaleArc::kNoArc) continue;
    const MorseSmaleArc& parent = m.arcs[arc.joined];
    const Point3 e = m.vertices[arc.extremum].point;
    const double fade = kOrderRadius * skin.local_length_scale(e);
    const double sigma = arc.kind == ArcKind::kAscending ? 1.0 : -1.0;
    arc.offset = static_cast<double>(lane[a] - lane[arc.joined]) * spacing[a];
    for (std::size_t k = arc.joined_at; k < parent.points.size(); ++k) {
      if (k + 1 == parent.points.size()) {
        arc.points.push_back(e);
        break;
      }
      const Point3& p = parent.points[k];
      const double f = std::min(1.0, norm(p - e) / fade);
      const Point3 q = p + (arc.offset * f) * miter_left(skin, parent.points, k);
      const auto on = skin.project(q, skin.normal(p));
      if (!on || !(norm(on->point - q) <= std::abs(arc.offset) + 1e-9 * fade)) continue;
      if (!(sigma * (height(m.direction, on->point) - height(m.direction, arc.points.back())) > 0))
        continue;
      arc.points.push_back(on->point);
    }
  }
}

// ---- the checks ---------------------------------------------------------------------------

double orient2(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

// Whether the projections of the segments onto the plane of (t1, t2) properly intersect.
bool cross_in_plane(const Point3& p0, const Point3& p1, const Point3& q0, const Point3& q1,
                    Vec3 t1, Vec3 t2) {
  const Point3 o = p0;
  auto xy = [&](const Point3& p) { return std::array<double, 2>{dot(p - o, t1), dot(p - o, t2)}; };
  const auto a = xy(p0), b = xy(p1), c = xy(q0), d = xy(q1);
  const double o1 = orient2(a[0], a[1], b[0], b[1], c[0], c[1]);
  const double o2 = orient2(a[0], a[1], b[0], b[1], d[0], d[1]);
  const double o3 = orient2(c[0], c[1], d[0], d[1], a[0], a[1]);
  const double o4 = orient2(c[0], c[1], d[0], d[1], b[0], b[1]);
  return ((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 &&
         o4 != 0;
}

// The arcs that cross. Tolerances, relative to rho at the segments: integral lines never meet,
// and a polyline of chords of length <= 0.2 rho (the thesis's step; ours are shorter) lies
// within a sag of (0.2 rho)^2 / (8 rho) = 0.005 rho of its curve; so two arcs cross when
// segments of theirs come within twice that sag, 0.01 rho, and their projections onto the
// tangent plane intersect. Left out: the pairs of segments both within kOrderRadius of a
// vertex the two arcs share (arcs into one extremum converge along one eigenvector and may
// merge numerically there; outside that disk the rotation system orders them, leaving_angle).
void check_crossings(const skin::Skin& skin, const MorseSmaleComplex& m,
                     std::vector<std::string>& out) {
  struct Seg {
    std::uint32_t arc, index;
    Point3 p, q;
    double rho;
  };
  std::vector<Seg> segs;
  double rho_cap = 0;  // the largest finite rho of a point (a flat point's is infinite)
  for (std::uint32_t a = 0; a < m.arcs.size(); ++a) {
    const auto& pts = m.arcs[a].points;
    // rho once per point, each walk starting at the cell of the point before
    std::vector<double> rho(pts.size());
    skin::MixedCell cell;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      cell = skin.locate(pts[i], cell);
      rho[i] = cell.valid() ? skin.local_length_scale_in(cell, pts[i]) : 0;
      if (std::isfinite(rho[i])) rho_cap = std::max(rho_cap, rho[i]);
    }
    for (std::uint32_t i = 0; i + 1 < pts.size(); ++i)
      segs.push_back({a, i, pts[i], pts[i + 1], std::max(rho[i], rho[i + 1])});
  }
  // (an infinite rho counts as the largest finite one: the boxes and cells below stay finite)
  double longest = 0;
  for (Seg& S : segs) {
    if (!std::isfinite(S.rho)) S.rho = rho_cap;
    longest = std::max(longest, norm(S.q - S.p) + 0.01 * S.rho);
  }
  if (segs.empty() || !(longest > 0) || !std::isfinite(longest)) return;
  // The candidate pairs: segments whose boxes, grown by 0.01 rho, overlap. Each segment is
  // entered in the grid cells its grown box covers (at most 3 per axis, cells of the longest
  // segment's size), and a pair is taken in the cell of the lower corner of the two boxes'
  // intersection only, so once; the pairs are then tested in order.
  const double h = longest;
  struct Box {
    Point3 lo, hi;
  };
  std::vector<Box> box(segs.size());
  struct Entry {
    std::array<std::int64_t, 3> cell;
    std::uint32_t seg;
  };
  auto cell_of = [&](double c) { return static_cast<std::int64_t>(std::floor(c / h)); };
  std::vector<Entry> entries;
  for (std::uint32_t k = 0; k < segs.size(); ++k) {
    const Seg& S = segs[k];
    const double g = 0.01 * S.rho;
    Box& b = box[k];
    b.lo = {std::min(S.p.x, S.q.x) - g, std::min(S.p.y, S.q.y) - g, std::min(S.p.z, S.q.z) - g};
    b.hi = {std::max(S.p.x, S.q.x) + g, std::max(S.p.y, S.q.y) + g, std::max(S.p.z, S.q.z) + g};
    for (std::int64_t i = cell_of(b.lo.x); i <= cell_of(b.hi.x); ++i)
      for (std::int64_t j = cell_of(b.lo.y); j <= cell_of(b.hi.y); ++j)
        for (std::int64_t l = cell_of(b.lo.z); l <= cell_of(b.hi.z); ++l)
          entries.push_back({{i, j, l}, k});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return x.cell != y.cell ? x.cell < y.cell : x.seg < y.seg;
  });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t g0 = 0; g0 < entries.size();) {
    std::size_t g1 = g0 + 1;
    while (g1 < entries.size() && entries[g1].cell == entries[g0].cell) ++g1;
    for (std::size_t x = g0; x < g1; ++x)
      for (std::size_t y = x + 1; y < g1; ++y) {
        const std::uint32_t s1 = entries[x].seg, s2 = entries[y].seg;
        if (segs[s1].arc == segs[s2].arc) continue;
        const Box &b1 = box[s1], &b2 = box[s2];
        if (b1.hi.x < b2.lo.x || b2.hi.x < b1.lo.x || b1.hi.y < b2.lo.y || b2.hi.y < b1.lo.y ||
            b1.hi.z < b2.lo.z || b2.hi.z < b1.lo.z)
          continue;
        const std::array<std::int64_t, 3> owner{cell_of(std::max(b1.lo.x, b2.lo.x)),
                                                cell_of(std::max(b1.lo.y, b2.lo.y)),
                                                cell_of(std::max(b1.lo.z, b2.lo.z))};
        if (owner == entries[g0].cell) pairs.emplace_back(s1, s2);  // (s1 < s2: sorted)
      }
    g0 = g1;
  }
  std::sort(pairs.begin(), pairs.end());
  auto shared = [&](std::uint32_t a, std::uint32_t b) {
    const MorseSmaleArc &x = m.arcs[a], &y = m.arcs[b];
    std::vector<std::uint32_t> v;
    for (const std::uint32_t i : {x.saddle, x.extremum})
      for (const std::uint32_t j : {y.saddle, y.extremum})
        if (i == j && i != kNoVertex) v.push_back(i);
    return v;
  };
  std::unordered_map<std::uint64_t, char> pairs_reported;
  for (const auto& [s, t] : pairs) {
    const Seg& A = segs[s];
    const Seg& B = segs[t];
    const double rho = std::min(A.rho, B.rho);
    const double dist = segment_distance(A.p, A.q, B.p, B.q);
    if (dist > 0.01 * rho) continue;
    // segments at a shared vertex: touching there is the complex's structure
    bool near_shared = false;
    for (const std::uint32_t v : shared(A.arc, B.arc)) {
      const Point3 pv = m.vertices[v].point;
      const double r = kOrderRadius * skin.local_length_scale(pv);
      auto near = [&](const Seg& S) { return norm(S.p - pv) <= r || norm(S.q - pv) <= r; };
      near_shared = near_shared || (near(A) && near(B));
    }
    if (near_shared) continue;
    const Point3 mid = A.p + 0.5 * (A.q - A.p);
    const auto [t1, t2] = tangent_basis(skin.normal(mid));
    if (!cross_in_plane(A.p, A.q, B.p, B.q, t1, t2)) continue;
    const std::uint64_t pk = (static_cast<std::uint64_t>(A.arc) << 32) | B.arc;
    if (pairs_reported.count(pk)) continue;
    pairs_reported[pk] = 1;
    std::ostringstream o;
    o.precision(3);
    o << arc_text(m, A.arc) << " and " << arc_text(m, B.arc) << " cross near "
      << point_text(mid) << " (segments " << A.index << " and " << B.index
      << ", " << dist / rho << " rho apart";
    for (const std::uint32_t v : shared(A.arc, B.arc)) {
      const Point3 pv = m.vertices[v].point;
      o << "; " << norm(mid - pv) / skin.local_length_scale(pv) << " rho from their "
        << to_string(m.vertices[v].kind) << " " << v;
    }
    o << ").";
    out.push_back(o.str());
  }
}

// The tangent-plane angle at vertex v of the arc a leaving it: at a saddle its first segment;
// at an extremum the arc's last point at distance >= r from it, walking back from the end
// (the arcs into an extremum converge along one eigenvector, so their last segments alone
// may not order them).
double leaving_angle(const skin::Skin& skin, const MorseSmaleComplex& m, std::size_t a,
                     std::uint32_t v) {
  const MorseSmaleArc& arc = m.arcs[a];
  const Point3 pv = m.vertices[v].point;
  Point3 q = pv;
  if (v == arc.saddle) {
    q = arc.points.size() > 1 ? arc.points[1] : pv;
  } else {
    const double r = kOrderRadius * skin.local_length_scale(pv);
    for (std::size_t i = arc.points.size(); i-- > 0;) {
      q = arc.points[i];
      if (norm(q - pv) >= r) break;
    }
  }
  const auto [t1, t2] = tangent_basis(skin.normal(pv));
  const Vec3 u = q - pv;
  return std::atan2(dot(u, t2), dot(u, t1));
}

}  // namespace

const char* to_string(ArcKind k) { return k == ArcKind::kAscending ? "ascending" : "descending"; }

EulerCheck check_euler(const skin::Skin& skin, Vec3 direction) {
  EulerCheck e;
  e.counts = count_critical_points(skin, direction);
  e.chi = skin.euler();
  e.holds = e.counts.euler() == e.chi;
  if (!e.holds) {
    std::ostringstream o;
    o << "#min - #saddle + #max = " << e.counts.min << " - " << e.counts.saddle << " + "
      << e.counts.max << " = " << e.counts.euler() << " differs from the skin's Euler characteristic "
      << e.chi << (e.counts.perturbed ? " (direction tilted past degenerate points)" : "") << ".";
    e.reason = o.str();
  }
  return e;
}

namespace {

// `points`: the candidates of `direction`, count_critical_points's settled one.
// `stop`, when set, ends the tracing early (at the next saddle) with an unfinished complex
// (the speculative tilted tracing of morse_smale_complex, once it is not needed).
MorseSmaleComplex trace_once(const skin::Skin& skin, Vec3 direction,
                             const std::vector<CriticalPoint>& points,
                             const MorseSmaleOptions& options, const MorseSmaleComplex* witnesses,
                             const std::atomic<bool>* stop = nullptr,
                             const std::function<void()>* on_pass = nullptr) {
  MorseSmaleComplex m;
  m.direction = direction;
  for (const CriticalPoint& p : points)
    if (!p.degenerate) m.vertices.push_back(p);
  Tracer tracer(skin, m, options);
  tracer.on_pass_ = on_pass;
  if (witnesses) tracer.witnesses(*witnesses);
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
    if (m.vertices[v].kind != CriticalKind::kSaddle) continue;
    if (stop && stop->load(std::memory_order_relaxed)) return m;
    const auto dirs = saddle_directions(skin, m.vertices[v], m.direction);
    const std::array<std::pair<Vec3, ArcKind>, 4> starts = {{{dirs[0], ArcKind::kAscending},
                                                            {-dirs[0], ArcKind::kAscending},
                                                            {dirs[1], ArcKind::kDescending},
                                                            {-dirs[1], ArcKind::kDescending}}};
    for (const auto& [dir, kind] : starts) {
      m.arcs.push_back(tracer.trace(v, dir, kind));
      tracer.record(static_cast<std::uint32_t>(m.arcs.size() - 1));
    }
  }
  attach_tails(skin, m, options);
  for (const MorseSmaleArc& a : m.arcs) m.perturbations += a.perturbations;
  return m;
}

// Twice: without joins (the witnesses), then with them.
MorseSmaleComplex trace_all(const skin::Skin& skin, Vec3 requested,
                            const MorseSmaleOptions& options,
                            const std::atomic<bool>* stop = nullptr,
                            const std::function<void()>* on_pass = nullptr) {
  // (the critical points scanned once for both tracings)
  std::vector<CriticalPoint> points;
  const Vec3 direction = count_critical_points(skin, requested, points).direction;
  if (!(options.join_factor > 0))
    return trace_once(skin, direction, points, options, nullptr, stop, on_pass);
  MorseSmaleOptions plain = options;
  plain.join_factor = 0;
  const MorseSmaleComplex w = trace_once(skin, direction, points, plain, nullptr, stop, on_pass);
  MorseSmaleComplex m = trace_once(skin, direction, points, options, &w, stop, on_pass);
  m.steps += w.steps;
  return m;
}

}  // namespace

MorseSmaleComplex morse_smale_complex(const skin::Skin& skin, Vec3 direction,
                                      const MorseSmaleOptions& options) {
  const Vec3 requested = unit(direction);
  // An arc into a saddle is an integral line from saddle to saddle: h is then no Morse-Smale
  // function, which "can be easily fulfilled by a small perturbation of the Morse function"
  // (§3.3). Passing the saddle sideways alone makes the arc run along the other saddle's own arc
  // (the same integral line in the limit), which no rotation system orders; so the complex is
  // traced again for directions tilted by 1e-3, 4e-3, 1.6e-2 rad (irrational-looking axes), and
  // only the last attempt keeps its sideways passes.
  const Vec3 tilts[] = {{0.3826834324, -0.5411961001, 0.7487190315},
                        {-0.6324555320, 0.1601281538, 0.7579367497},
                        {0.8164965809, 0.4472135955, -0.3651483717}};
  // The first tilted tracing starts on the second core as soon as the requested one passes a
  // saddle sideways, beside it, and is stopped should the requested one end with no such pass
  // (its second tracing, with the joins, decides): the same complexes as one after the other,
  // in about the time of one where a tilt is needed (1aon: 15.6 s of the sweep's 55 for the
  // two in turn), and no second thread where none is (started at once, it slowed 1acb's
  // tracing by a sixth, sharing the machine).
  double size = 1e-3;
  std::optional<MorseSmaleComplex> first_tilt;
  std::atomic<bool> stop{false};
  MorseSmaleComplex m;
  {
    std::optional<base::Background> speculative;
    const std::function<void()> start = [&] {
      if (speculative || options.max_tilts == 0) return;
      speculative.emplace([&] {
        first_tilt = trace_all(skin, unit(requested + size * tilts[0]), options, &stop);
      });
    };
    try {
      m = trace_all(skin, requested, options, nullptr, &start);
    } catch (...) {
      stop = true;
      throw;  // (the destructor joins the speculative tracing)
    }
    if (m.perturbations == 0) stop = true;
    if (speculative) speculative->wait();
  }
  for (std::size_t k = 0; k < options.max_tilts && k < 3 && m.perturbations > 0; ++k) {
    const std::size_t passes = m.perturbations;
    MorseSmaleComplex t = k == 0 && first_tilt
                              ? std::move(*first_tilt)
                              : trace_all(skin, unit(requested + size * tilts[k]), options);
    t.tilts = k + 1;
    t.retraced_passes = m.retraced_passes + passes;
    t.steps += m.steps;
    m = std::move(t);
    size *= 4;
  }
  m.status = "ok";
  for (std::size_t a = 0; a < m.arcs.size(); ++a) {
    if (m.arcs[a].failure.empty()) continue;
    if (m.failed_arcs++ == 0)
      m.status = arc_text(m, a) + " failed: " + m.arcs[a].failure + ".";
  }
  if (m.failed_arcs > 1) m.status += " (" + std::to_string(m.failed_arcs) + " arcs failed)";
  m.ok = m.failed_arcs == 0;
  return m;
}

std::vector<std::vector<std::uint32_t>> rotation_system(const skin::Skin& skin,
                                                     const MorseSmaleComplex& m,
                                                     const std::vector<char>& use) {
  std::vector<std::vector<std::pair<double, std::uint32_t>>> around(m.vertices.size());
  for (std::uint32_t a = 0; a < m.arcs.size(); ++a) {
    if (a < use.size() ? !use[a] : !m.arcs[a].failure.empty()) continue;
    around[m.arcs[a].saddle].push_back({leaving_angle(skin, m, a, m.arcs[a].saddle), 2 * a});
    around[m.arcs[a].extremum].push_back({leaving_angle(skin, m, a, m.arcs[a].extremum), 2 * a + 1});
  }
  std::vector<std::vector<std::uint32_t>> out(m.vertices.size());
  for (std::size_t v = 0; v < around.size(); ++v) {
    std::sort(around[v].begin(), around[v].end());
    for (const auto& [angle, dart] : around[v]) out[v].push_back(dart);
  }
  return out;
}

std::vector<std::string> check_regions(long long chi, std::size_t skin_components,
                                       const std::vector<CriticalKind>& kinds,
                                       const std::vector<char>& alive,
                                       const std::vector<ArcEnds>& arcs,
                                       const std::vector<std::vector<std::uint32_t>>& around,
                                       MorseSmaleRegions& tally) {
  std::vector<std::string> out;
  const std::size_t V = kinds.size();
  auto is_alive = [&](std::size_t v) { return alive.empty() || alive[v] != 0; };
  auto present = [&](std::size_t a) { return arcs[a].saddle != kNoVertex; };
  auto arc_words = [&](std::size_t a) {
    return std::string("arc ") + std::to_string(a) + " (" + to_string(arcs[a].kind) +
           " from saddle " + std::to_string(arcs[a].saddle) + ")";
  };
  const std::size_t darts = 2 * arcs.size();
  std::vector<std::uint32_t> next_ccw(darts, kNoVertex);  // at the dart's tail
  auto tail = [&](std::uint32_t dart) {
    const ArcEnds& a = arcs[dart / 2];
    return dart % 2 ? a.extremum : a.saddle;
  };
  for (std::uint32_t v = 0; v < V; ++v) {
    const auto& r = around[v];
    bool own = is_alive(v) || r.empty();
    for (const std::uint32_t d : r) own = own && d < darts && present(d / 2) && tail(d) == v;
    if (!own) {
      out.push_back("the rotation at vertex " + std::to_string(v) +
                    " lists a dart that does not leave it (or the vertex is gone).");
      continue;
    }
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (next_ccw[r[i]] != kNoVertex) out.push_back("a dart is listed twice in the rotations.");
      next_ccw[r[i]] = r[(i + 1) % r.size()];
    }
    if (kinds[v] == CriticalKind::kSaddle && r.size() == 4) {
      bool alternate = true;
      for (std::size_t i = 0; i < 4; ++i)
        alternate = alternate && arcs[r[i] / 2].kind != arcs[r[(i + 1) % 4] / 2].kind;
      if (!alternate)
        out.push_back("the arcs around saddle " + std::to_string(v) +
                      " do not alternate ascending/descending in the tangent plane.");
    }
  }
  for (std::uint32_t e = 0; e < darts; ++e) {
    if (present(e / 2) && next_ccw[e] == kNoVertex) {
      out.push_back(arc_words(e / 2) + " is missing from the rotation at one of its ends.");
      return out;
    }
  }
  // Faces: after dart u -> v, the dart leaving v next clockwise after v -> u, i.e. the face on
  // the left of each dart (angles counter-clockwise seen from outside).
  std::vector<std::uint32_t> prev_ccw(darts, kNoVertex);
  for (std::uint32_t e = 0; e < darts; ++e)
    if (next_ccw[e] != kNoVertex) prev_ccw[next_ccw[e]] = e;
  std::vector<char> used(darts, 0);
  long long walked = 0, quads = 0;
  std::size_t bad_faces = 0;
  std::string first_bad;
  for (std::uint32_t e0 = 0; e0 < darts; ++e0) {
    if (!present(e0 / 2) || used[e0]) continue;
    std::vector<std::uint32_t> face;
    for (std::uint32_t e = e0; !used[e]; e = prev_ccw[e ^ 1u]) {
      used[e] = 1;
      face.push_back(e);
    }
    ++walked;
    bool quad = face.size() == 4;
    if (quad) {
      // tails in order; saddles alternate with extrema, so one min and one max among them
      std::array<CriticalKind, 4> k{};
      for (std::size_t i = 0; i < 4; ++i) k[i] = kinds[tail(face[i])];
      const int o = k[0] == CriticalKind::kSaddle ? 1 : 0;
      quad = k[static_cast<std::size_t>(1 - o)] == CriticalKind::kSaddle &&
             k[static_cast<std::size_t>(3 - o)] == CriticalKind::kSaddle &&
             k[static_cast<std::size_t>(o)] != k[static_cast<std::size_t>(o + 2)];
    }
    if (quad) {
      ++quads;
    } else if (bad_faces++ == 0) {
      std::string words;
      for (const std::uint32_t e : face)
        words += std::string(words.empty() ? "" : "-") + to_string(kinds[tail(e)]);
      first_bad = "a region bounded by " + std::to_string(face.size()) + " arc sides (" + words +
                  ", starting at " + arc_words(face[0] / 2) +
                  ") is no quadrangle min-saddle-max-saddle";
    }
  }
  if (bad_faces > 0)
    out.push_back(first_bad + (bad_faces > 1 ? " (" + std::to_string(bad_faces) + " such regions)." : "."));

  // Components: those of the graph of vertices and arcs, and the saddle-free ones (an isolated
  // minimum and maximum each). V - E + F = chi summed over the components.
  std::vector<std::uint32_t> comp(V);
  std::iota(comp.begin(), comp.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (comp[x] != x) x = comp[x] = comp[comp[x]];
    return x;
  };
  long long E = 0, live = 0;
  std::vector<char> touched(V, 0);
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    if (!present(a)) continue;
    ++E;
    touched[arcs[a].saddle] = touched[arcs[a].extremum] = 1;
    comp[find(arcs[a].saddle)] = find(arcs[a].extremum);
  }
  long long iso_min = 0, iso_max = 0, iso_saddle = 0, graph_components = 0;
  for (std::uint32_t v = 0; v < V; ++v) {
    if (!is_alive(v)) continue;
    ++live;
    if (!touched[v]) {
      const CriticalKind k = kinds[v];
      (k == CriticalKind::kMin ? iso_min : k == CriticalKind::kMax ? iso_max : iso_saddle) += 1;
    } else if (find(v) == v) {
      ++graph_components;
    }
  }
  const long long pairs = std::min(iso_min, iso_max);
  if (iso_min != iso_max || iso_saddle > 0)
    out.push_back("the vertices without arcs (" + std::to_string(iso_min) + " min, " +
                  std::to_string(iso_saddle) + " saddle, " + std::to_string(iso_max) +
                  " max) do not pair into saddle-free components of one min and one max.");
  const long long expected = chi - live + E + pairs;
  if (walked + pairs != expected)
    out.push_back("V - E + F = " + std::to_string(live) + " - " + std::to_string(E) + " + " +
                  std::to_string(walked + pairs) + " (regions walked, saddle-free components " +
                  "counted once) differs from chi = " + std::to_string(chi) + ".");
  if (graph_components + pairs != static_cast<long long>(skin_components))
    out.push_back("the complex has " + std::to_string(graph_components) +
                  " connected parts with arcs and " + std::to_string(pairs) +
                  " saddle-free ones, the skin " + std::to_string(skin_components) + " components.");
  tally.expected = expected;
  tally.walked = walked + pairs;
  tally.quadrangles = quads + pairs;
  return out;
}

std::vector<std::string> check_morse_smale(const skin::Skin& skin, const MorseSmaleComplex& m,
                                           MorseSmaleRegions* regions) {
  std::vector<std::string> out;
  MorseSmaleRegions tally;
  const std::size_t V = m.vertices.size();
  // The arcs' ends.
  std::vector<std::array<int, 2>> at_saddle(V, {0, 0});  // ascending, descending
  std::vector<char> good(m.arcs.size(), 0);
  for (std::size_t a = 0; a < m.arcs.size(); ++a) {
    const MorseSmaleArc& arc = m.arcs[a];
    if (arc.saddle >= V || m.vertices[arc.saddle].kind != CriticalKind::kSaddle) {
      out.push_back(arc_text(m, a) + " does not start at a saddle.");
      continue;
    }
    const bool up = arc.kind == ArcKind::kAscending;
    ++at_saddle[arc.saddle][up ? 0 : 1];
    if (!arc.failure.empty()) {
      out.push_back(arc_text(m, a) + " failed: " + arc.failure + ".");
      ++tally.failed_arcs;
      continue;
    }
    const CriticalKind want = up ? CriticalKind::kMax : CriticalKind::kMin;
    if (arc.extremum >= V || m.vertices[arc.extremum].kind != want) {
      out.push_back(arc_text(m, a) + " ends at " +
                    (arc.extremum < V ? vertex_text(m, arc.extremum) : std::string("no vertex")) +
                    ", not at a " + to_string(want) + ".");
      continue;
    }
    if (arc.points.size() < 2 || !(arc.points.front() == m.vertices[arc.saddle].point) ||
        !(arc.points.back() == m.vertices[arc.extremum].point)) {
      out.push_back(arc_text(m, a) + "'s polyline does not run from its saddle to its extremum.");
      continue;
    }
    good[a] = 1;
  }
  for (std::uint32_t v = 0; v < V; ++v) {
    if (m.vertices[v].kind != CriticalKind::kSaddle) continue;
    if (at_saddle[v][0] != 2 || at_saddle[v][1] != 2)
      out.push_back("saddle " + std::to_string(v) + " has " + std::to_string(at_saddle[v][0]) +
                    " ascending and " + std::to_string(at_saddle[v][1]) +
                    " descending arcs, not 2 and 2.");
  }
  const std::size_t before_crossings = out.size();
  check_crossings(skin, m, out);
  tally.crossings = out.size() - before_crossings;

  // The rotation system: at each vertex the arcs by the angle at which they leave it.
  std::vector<ArcEnds> ends(m.arcs.size());
  for (std::size_t a = 0; a < m.arcs.size(); ++a)
    if (good[a]) ends[a] = {m.arcs[a].saddle, m.arcs[a].extremum, m.arcs[a].kind};
  std::vector<CriticalKind> kinds(V);
  for (std::uint32_t v = 0; v < V; ++v) kinds[v] = m.vertices[v].kind;
  const std::vector<std::vector<std::uint32_t>> around = rotation_system(skin, m, good);
  const std::size_t before_regions = out.size();
  for (std::string& sentence :
       check_regions(skin.euler(), skin.components().size(), kinds, {}, ends, around, tally))
    out.push_back(std::move(sentence));
  tally.region_problems = out.size() - before_regions;
  if (regions) *regions = tally;
  return out;
}

}  // namespace skinmesh::morse
