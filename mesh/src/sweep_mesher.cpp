// SPDX-License-Identifier: MIT
// The sweeping mesher (thesis §3.4); the plan is in sweep_mesher.hpp.
#include "skinmesh/mesh/sweep_mesher.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "skinmesh/base/background.hpp"
#include "skinmesh/base/cell_hash.hpp"
#include "skinmesh/base/flat_map.hpp"
#include "skinmesh/morse/morse_smale.hpp"
#include "skinmesh/morse/simplify.hpp"
#include "skinmesh/mesh/self_intersections.hpp"
#include "surface_improve.hpp"
#include "surface_refine.hpp"

namespace skinmesh::mesh {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWingAngle = 75 * kPi / 180;  // below it the front angle is closed by one triangle
constexpr double kJoinReach = 1.3;             // times r: another front vertex this near is joined
constexpr double kClearance = 0.5;             // times r: a new vertex keeps this far from the front
constexpr double kJoinSlack = 30 * kPi / 180;  // a collision's join: v this far outside z's angle
constexpr int kPostpone = 3;  // a departure is put off at most this often
constexpr std::uint32_t kNone = ~std::uint32_t{0};
constexpr double kSplitFront = 2.0;  // times r: a front edge this long may be split (may_split)
constexpr int kQualityRounds = 2;  // of the quality pass after the sweep (surface_improve.hpp)

Vec3 unit(Vec3 v) {
  const double l = norm(v);
  return l > 0 ? v / l : Vec3{};
}

double min_angle(const Point3& a, const Point3& b, const Point3& c) {
  auto angle = [](const Point3& p, const Point3& q, const Point3& r) {
    const Vec3 u = q - p, v = r - p;
    return std::atan2(norm(cross(u, v)), dot(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// atan2(y, x) to within 2.1e-4 radians (a polynomial for atan on [0, 1], the octants by
// symmetry), for the angle sums slit() compares with 3 pi: a vertex's triangles and places
// miss the true sum by far less than the pi between 2 pi and 4 pi, at a fraction of atan2's
// cost (the sums are kept for every triangle).
double rough_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay);
  if (!(hi > 0)) return 0;
  const double a = std::min(ax, ay) / hi, s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = kPi / 2 - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

struct Vertex {
  Point3 p;
  Vec3 n;
  double rho = 0;
  skin::MixedCell cell;
  std::array<Vec3, 2> t;  // the tangent plane's basis (Sweep::basis)
};

struct Edge {
  std::uint32_t a = kNone, b = kNone;  // directed as its triangle has it
  std::uint32_t prev = kNone, next = kNone;
  std::uint32_t tri = kNone;  // that triangle (kept without refine_in_sweep only: Sweep::tri_of)
  std::uint32_t waits = kNone;  // refine_in_sweep: its list in Sweep::wait_lists_, if any
};

class Sweep final : public detail::FrontHooks {
 public:
  Sweep(const skin::Skin& skin, const SweepOptions& o, SweepResult& r) : skin_(skin), o_(o), r_(r) {
    if (o_.refine_in_sweep) refiner_ = std::make_unique<detail::LocalRefiner>(skin_, r_.mesh, this);
  }

  // `seeds`: per vertex of the complex, whether a minimum there starts a bowl.
  bool run(const morse::MorseSmaleComplex& msc, const std::vector<char>& seeds) {
    double rsum = 0;
    std::size_t minima = 0;
    for (std::size_t v = 0; v < msc.vertices.size(); ++v) {
      if (!seeds[v] || msc.vertices[v].kind != morse::CriticalKind::kMin) continue;
      rsum += o_.disk_factor * skin_.local_length_scale_in(msc.vertices[v].cell, msc.vertices[v].point);
      ++minima;
    }
    // The front grid's cells: three disk radii (at the minima, on average), so that the widest
    // search, covered()'s 3 r, looks at 3 x 3 x 3 cells where the radii are near that average.
    cell_ = minima > 0 && rsum > 0 ? 3 * rsum / static_cast<double>(minima) : 1.0;
    for (std::size_t v = 0; v < msc.vertices.size(); ++v) {
      const morse::CriticalPoint& c = msc.vertices[v];
      if (!seeds[v] || c.kind != morse::CriticalKind::kSaddle) continue;
      saddles_.push_back({c.point, o_.disk_factor * skin_.local_length_scale_in(c.cell, c.point)});
    }
    saddle_state_.assign(saddles_.size(), kOpen);
    waiting_.assign(saddles_.size(), {});
    for (std::uint32_t k = 0; o_.hold_at_saddles && k < saddles_.size(); ++k) {
      const auto& [p, radius] = saddles_[k];
      const Vec3 half{radius, radius, radius};
      const auto lo = cell_of(p - half), hi = cell_of(p + half);
      for (long long i = lo[0]; i <= hi[0]; ++i)
        for (long long j = lo[1]; j <= hi[1]; ++j)
          for (long long l = lo[2]; l <= hi[2]; ++l)
            saddle_grid_.emplace(key({i, j, l})).first->push_back(k);
    }
    for (std::size_t v = 0; v < msc.vertices.size(); ++v) {
      if (!seeds[v] || msc.vertices[v].kind != morse::CriticalKind::kMin) continue;
      if (o_.skip_seed && o_.skip_seed(msc.vertices[v].point)) continue;
      if (!create(msc.vertices[v])) return fail_at(msc.vertices[v].point);
    }
    while (true) {
      if (queue_.empty() && !release()) break;
      const auto [h, v] = queue_.top();
      queue_.pop();
      const std::uint32_t e = out_edge(v);
      if (e == kNone || h != priority_[v]) continue;
      touched_.clear();
      step_start_ = static_cast<std::uint32_t>(r_.mesh.triangles.size());
      replaced_.clear();
      if (hold(v, e)) {
        close_slits();
        refine_step();
        continue;
      }
      const bool ok = advance(v, e);
      close_slits();
      if (!ok) return fail_at(verts_[v].p);
      refine_step();
      if (r_.mesh.triangles.size() > o_.max_triangles) {
        r_.status = "the sweep made more than " + std::to_string(o_.max_triangles) + " triangles";
        return false;
      }
    }
    for (std::size_t v = 0; v < out_.size(); ++v) {
      if (!out_[v].empty()) {
        r_.status = "a front was left open";
        return fail_at(verts_[v].p);
      }
    }
    return true;
  }

  bool fail_at(const Point3& p) {
    r_.failed_at = p;
    return false;
  }

  // The mesh's positions, normals and rho (with refine_in_sweep, there already: the dead
  // triangles and the vertices without one go).
  void fill(SurfaceMesh& m) {
    if (refiner_) {
      refiner_->compact();
      const detail::RefineCounts& c = refiner_->counts();
      r_.sweep_refine_flips = c.flips;
      r_.sweep_contractions = c.contractions;
      r_.sweep_insertions = c.insertions;
      r_.front_splits = c.front_splits;
      r_.sweep_waits = c.waits;
      r_.sweep_refine_finished = r_.sweep_refine_stalls == 0;
      return;
    }
    for (const Vertex& v : verts_) {
      m.positions.push_back(v.p);
      m.normals.push_back(v.n);
      m.rho.push_back(v.rho);
    }
  }

 private:
  double height(std::uint32_t v) const { return dot(o_.direction, verts_[v].p - Point3{}); }
  double radius(std::uint32_t v) const { return o_.disk_factor * verts_[v].rho; }

  // A vertex of the sweep's (with refine_in_sweep, into the mesh too, for the refinement).
  std::uint32_t add_vertex(const Point3& p, skin::MixedCell cell) {
    const std::uint32_t id = record(p, cell);
    if (refiner_) {
      r_.mesh.positions.push_back(p);
      r_.mesh.normals.push_back(verts_[id].n);
      r_.mesh.rho.push_back(verts_[id].rho);
      refiner_->vertex_added();
    }
    enter(id);
    return id;
  }
  // The sweep's record of a vertex: its skin data, tangent basis and front state.
  std::uint32_t record(const Point3& p, skin::MixedCell cell) {
    Vertex v;
    v.p = p;
    v.cell = cell;
    v.n = skin_.normal_in(cell, p);
    v.rho = skin_.local_length_scale_in(cell, p);
    const Vec3 helper = std::abs(v.n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 t1 = unit(cross(helper, v.n));
    v.t = {t1, cross(v.n, t1)};
    verts_.push_back(v);
    out_.emplace_back();
    priority_.push_back(0);
    postponed_.push_back(0);
    meshed_.push_back(0);
    const auto id = static_cast<std::uint32_t>(verts_.size() - 1);
    in_grid_.push_back(0);
    std::uint32_t in = kNone;
    if (const auto* list = saddle_grid_.find(key(cell_of(p)))) {
      for (const std::uint32_t k : *list)
        if (norm(p - saddles_[k].first) <= saddles_[k].second) {
          in = k;
          break;
        }
    }
    in_saddle_.push_back(in);
    return id;
  }

  // The thesis's rule at a saddle (§3.4.2, Algorithm 3.3): a departure vertex inside the
  // protecting sphere of a saddle not yet bridged waits there (the thesis marks its triangle
  // red) until the front reaches the sphere from another side; then the two sides are joined
  // there (the bridge). Another side is a front vertex in the sphere more than kNotch edges
  // from v along the front either way (or on another loop), in v's open angle, with v not
  // far outside its own. True when v was held or bridged (the caller then goes on with the
  // next departure).
  bool hold(std::uint32_t v, std::uint32_t vw) {
    const std::uint32_t s = in_saddle_[v];
    if (!o_.hold_at_saddles || s == kNone || saddle_state_[s] != kOpen) return false;
    const std::uint32_t uv = edges_[vw].prev;
    const std::uint32_t u = edges_[uv].a, w = edges_[vw].b;
    side_.clear();
    for (std::uint32_t e = vw, k = 0; k < kNotch; ++k, e = edges_[e].next) side_.push_back(edges_[e].b);
    for (std::uint32_t e = uv, k = 0; k < kNotch; ++k, e = edges_[e].prev) side_.push_back(edges_[e].a);
    const double au = angle_at(v, verts_[u].p);
    const double open = ccw(au, angle_at(v, verts_[w].p));
    // The nearest such vertex, chosen as a collision's join partner is (offer()).
    Obstacle other;
    near(saddles_[s].first, saddles_[s].second, [&](std::uint32_t z) {
      if (std::find(side_.begin(), side_.end(), z) == side_.end()) offer(other, z, v, u, w, au, open);
    });
    if (other.z != kNone && join(v, u, w, uv, vw, other.z, other.place)) {
      ++r_.bridges_held;
      settle(s, kBridged);
      return true;
    }
    waiting_[s].push_back(v);
    ++r_.holds;
    return true;
  }

  // The saddle's sphere is open to the front again: bridged there (or near it, by a join),
  // or given up; its waiting vertices go back into the queue.
  void settle(std::uint32_t s, char state) {
    saddle_state_[s] = state;
    for (const std::uint32_t x : waiting_[s])
      if (!out_[x].empty()) push(x);
    waiting_[s].clear();
    waiting_[s].shrink_to_fit();
  }

  // With the queue empty and fronts still waiting at saddles, the other side did not come
  // (or could not be joined): the saddle with the lowest waiting vertex is given up, and its
  // front goes on as anywhere else. False when nothing waits.
  bool release() {
    std::uint32_t pick = kNone;
    double lowest = std::numeric_limits<double>::infinity();
    for (std::uint32_t s = 0; s < waiting_.size(); ++s) {
      if (saddle_state_[s] != kOpen) continue;
      for (const std::uint32_t x : waiting_[s])
        if (!out_[x].empty() && height(x) < lowest) lowest = height(x), pick = s;
    }
    if (pick == kNone) return false;
    ++r_.saddles_released;
    settle(pick, kReleased);
    return !queue_.empty();
  }

  // The tangent-plane basis at v, (t1, t2, n) right-handed: angles counter-clockwise seen from
  // outside (made once per vertex, in add_vertex).
  const std::array<Vec3, 2>& basis(std::uint32_t v) const { return verts_[v].t; }
  double angle_at(std::uint32_t v, const Point3& x) const {
    const auto& [t1, t2] = basis(v);
    const Vec3 d = x - verts_[v].p;
    return std::atan2(dot(d, t2), dot(d, t1));
  }
  // The counter-clockwise angle from direction a to direction b, in (0, 2 pi].
  static double ccw(double a, double b) {
    double d = b - a;
    while (d <= 0) d += 2 * kPi;
    while (d > 2 * kPi) d -= 2 * kPi;
    return d;
  }

  std::optional<skin::Crossing> onto_skin(std::uint32_t v, const Point3& q) const {
    const auto c = skin_.project(q, verts_[v].n, verts_[v].cell);
    if (!c || !(norm(c->point - q) <= radius(v))) return std::nullopt;
    return c;
  }

  std::uint32_t new_edge(std::uint32_t a, std::uint32_t b) {
    // (Every front edge is made just after its triangle.)
    edges_.push_back({a, b, kNone, kNone, static_cast<std::uint32_t>(r_.mesh.triangles.size() - 1)});
    const auto id = static_cast<std::uint32_t>(edges_.size() - 1);
    out_[a].push_back(id);
    enter(a);
    return id;
  }
  // An edge leaves the front: out of its tail's list (the lists hold the front edges only).
  void kill(std::uint32_t e) {
    auto& o = out_[edges_[e].a];
    o.erase(std::remove(o.begin(), o.end(), e), o.end());
    // The insertions that waited for this edge to leave the front may go on.
    if (const std::uint32_t w = edges_[e].waits; w != kNone) {
      pending_.insert(pending_.end(), wait_lists_[w].begin(), wait_lists_[w].end());
      wait_lists_[w].clear();
      free_lists_.push_back(w);
      edges_[e].waits = kNone;
    }
  }
  void link(std::uint32_t x, std::uint32_t y) {
    edges_[x].next = y;
    edges_[y].prev = x;
  }
  // The triangle of front edge e (the refinement during the sweep changes the triangles, and
  // its stars know them; otherwise the edge keeps it).
  std::uint32_t tri_of(std::uint32_t e) const {
    return refiner_ ? refiner_->side(edges_[e].a, edges_[e].b) : edges_[e].tri;
  }
  std::uint32_t out_edge(std::uint32_t v) const { return out_[v].empty() ? kNone : out_[v].front(); }
  std::uint32_t find_edge(std::uint32_t a, std::uint32_t b) const {
    for (const std::uint32_t e : out_[a])
      if (edges_[e].b == b) return e;
    return kNone;
  }
  void push(std::uint32_t v) {
    priority_[v] = height(v);
    queue_.push({priority_[v], v});
  }
  // A departure vertex whose fan would collide with a front it cannot join waits until the
  // front around it has moved (up to kPostpone times in all, each a disk radius higher).
  bool postpone(std::uint32_t v) {
    if (postponed_[v] >= kPostpone) return false;
    ++postponed_[v];
    priority_[v] = height(v) + postponed_[v] * radius(v);
    queue_.push({priority_[v], v});
    ++r_.postponed;
    return true;
  }

  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (refiner_) {
      refiner_->add_triangle({a, b, c});
    } else {
      r_.mesh.triangles.push_back({a, b, c});
    }
    count_angles(r_.mesh.triangles.back(), 1);
  }

  // ---- the local refinement during the sweep (refine_in_sweep; §3.4.4) ---------------------
  // After each step, its new triangles (those it changed, and those whose insertion waited for
  // a front edge the step took off the front) go onto the refinement's stacks, which are popped
  // until empty (surface_refine.hpp, with this front as its FrontHooks): the front edges are
  // not flipped, no front vertex is removed, and an insertion beyond the front splits the front
  // edge instead (may_split), whose new vertex joins the queue, or waits for the front to pass.
  void refine_step() {
    if (!refiner_) return;
    std::size_t pushed = 0;
    const auto push_slot = [&](std::uint32_t t) {
      refiner_->push_triangle(t);
      ++pushed;
    };
    for (auto t = step_start_; t < r_.mesh.triangles.size(); ++t) push_slot(t);
    for (const std::uint32_t t : replaced_) push_slot(t);
    for (const std::uint32_t t : pending_)
      if (refiner_->alive(t)) push_slot(t);
    pending_.clear();
    // At most 20 operations per triangle pushed (and 320), as after the sweep. Cheng et al.'s
    // termination is for a closed mesh; here an insertion, the flips after it and a
    // contraction of the new vertex's edge can come back where they started (set 15 of seed
    // 1, with no front edge split: the stacks grew until memory ran short). A step that
    // reaches the limit leaves its stacks to the refinement after the sweep.
    if (!refiner_->run(20 * (pushed + 16))) {
      refiner_->clear();
      ++r_.sweep_refine_stalls;
    }
  }
  bool on_front(std::uint32_t v) const override { return !out_[v].empty(); }
  // A front edge is split only when both halves keep a disk radius (the fans' edge length):
  // shorter front edges crowd the front, and the fans beside them collide (splitting every
  // front edge an insertion asked for stopped a third of the random sets so).
  bool may_split(std::uint32_t a, std::uint32_t b) const override {
    return find_edge(a, b) != kNone &&
           norm(verts_[b].p - verts_[a].p) >= kSplitFront * std::max(radius(a), radius(b));
  }
  void wait_for(std::uint32_t a, std::uint32_t b, std::uint32_t t) override {
    const std::uint32_t e = find_edge(a, b);
    if (e == kNone) return;
    if (edges_[e].waits == kNone) {
      if (free_lists_.empty()) {
        edges_[e].waits = static_cast<std::uint32_t>(wait_lists_.size());
        wait_lists_.emplace_back();
      } else {
        edges_[e].waits = free_lists_.back();
        free_lists_.pop_back();
      }
    }
    wait_lists_[edges_[e].waits].push_back(t);
  }
  void vertex_added(std::uint32_t v, const skin::Crossing& c) override {
    // (The refinement's vertex v is the mesh's last, and so the sweep's.)
    if (record(c.point, c.cell) != v) throw std::logic_error("sweep: the refinement's vertex out of step");
  }
  void front_split(std::uint32_t a, std::uint32_t b, std::uint32_t m) override {
    const std::uint32_t e = find_edge(a, b);  // (may_split found it)
    if (e == kNone) throw std::logic_error("sweep: the refinement split an edge not on the front");
    const std::uint32_t am = new_edge(a, m), mb = new_edge(m, b);
    link(edges_[e].prev, am);
    link(am, mb);
    link(mb, edges_[e].next);
    kill(e);
    push(m);
  }
  void triangle_changed(const std::array<std::uint32_t, 3>& t, double sign) override {
    count_angles(t, sign);
  }
  // A triangle's angles added to (sign 1) or taken from (-1) its corners' sums, and its
  // corners noted for close_slits().
  void count_angles(const std::array<std::uint32_t, 3>& t, double sign) {
    for (std::size_t k = 0; k < 3; ++k)
      meshed_[t[k]] += sign * turn(t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
    touched_.insert(touched_.end(), t.begin(), t.end());
  }
  // The signed angle at a of triangle (a, b, c) in a's tangent plane, in (-pi, pi].
  double turn(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    const auto& [t1, t2] = basis(a);
    const Vec3 x = verts_[b].p - verts_[a].p, y = verts_[c].p - verts_[a].p;
    const double x1 = dot(x, t1), x2 = dot(x, t2), y1 = dot(y, t1), y2 = dot(y, t2);
    return rough_atan2(x1 * y2 - x2 * y1, x1 * y1 + x2 * y2);
  }
  // The place of v whose open angle reads about a full turn too wide (a slit: its two front
  // edges leave v in nearly the same direction, the second a little clockwise of the first,
  // so the tangent plane reads almost 2 pi where the true angle is about 0), or kNone. The
  // triangles' angles at v and its places' open angles then sum to about 4 pi, not 2 pi.
  std::uint32_t slit(std::uint32_t v) const {
    // With one place, whose open angle is at most 2 pi, the sum passes 3 pi only when the
    // triangles' angles pass pi: most front vertices are passed over here.
    if (out_[v].size() == 1 && meshed_[v] < kPi) return kNone;
    double total = meshed_[v], widest = -1;
    std::uint32_t place = kNone;
    for (const std::uint32_t e : out_[v]) {
      const double t = turn(v, edges_[edges_[e].prev].a, edges_[e].b);
      const double open = t > 0 ? t : t + 2 * kPi;  // from u counter-clockwise to w
      total += open;
      if (open > widest) widest = open, place = e;
    }
    return total > 3 * kPi ? place : kNone;
  }

  // The front's u -> v -> w becomes u -> w (a wing, a slit closed): uw, just made, takes the
  // place of uv and vw.
  void shortcut(std::uint32_t uv, std::uint32_t vw, std::uint32_t uw) {
    link(edges_[uv].prev, uw);
    link(uw, edges_[vw].next);
    kill(uv);
    kill(vw);
    zip(uw);
    push(edges_[uw].a);
    push(edges_[uw].b);
  }

  // A new front edge a -> b that meets a live b -> a: the two are no front any more, and
  // the loops are linked past them.
  void zip(std::uint32_t ab) {
    const std::uint32_t ba = find_edge(edges_[ab].b, edges_[ab].a);
    if (ba == kNone) return;
    const std::uint32_t P = edges_[ab].prev, Q = edges_[ab].next;
    const std::uint32_t R = edges_[ba].prev, S = edges_[ba].next;
    kill(ab);
    kill(ba);
    if (Q == ba && P == ba) return;  // a loop of the two
    if (Q == ba) {
      link(P, S);
    } else if (S == ab) {
      link(R, Q);
    } else {
      link(P, S);
      link(R, Q);
    }
  }

  bool create(const morse::CriticalPoint& m) {
    const std::uint32_t c = add_vertex(m.point, m.cell);
    const auto [t1, t2] = basis(c);  // (a copy: add_vertex grows verts_)
    std::array<std::uint32_t, 6> ring{};
    for (int k = 0; k < 6; ++k) {
      const double a = k * kPi / 3;
      const Point3 q = m.point + radius(c) * (std::cos(a) * t1 + std::sin(a) * t2);
      const auto on = onto_skin(c, q);
      if (!on) {
        r_.status = "the bowl at a minimum found no skin point along the normal";
        return false;
      }
      ring[static_cast<std::size_t>(k)] = add_vertex(on->point, on->cell);
    }
    std::array<std::uint32_t, 6> e{};
    for (std::size_t k = 0; k < 6; ++k) {
      triangle(c, ring[k], ring[(k + 1) % 6]);
      e[k] = new_edge(ring[k], ring[(k + 1) % 6]);
    }
    for (std::size_t k = 0; k < 6; ++k) link(e[k], e[(k + 1) % 6]);
    for (const std::uint32_t v : ring) push(v);
    ++r_.creations;
    return true;
  }

  // How far (radians) the direction to x lies outside the unmeshed angle at front vertex z
  // (counter-clockwise from its incoming edge's tail to its outgoing edge's head), at the place
  // of z on the front where it is least (0 inside: the first such place), and that place's
  // outgoing edge.
  double outside_open_angle(std::uint32_t z, const Point3& x, std::uint32_t& place) const {
    double best = std::numeric_limits<double>::infinity();
    for (const std::uint32_t e : out_[z]) {
      const std::uint32_t y = edges_[edges_[e].prev].a, t = edges_[e].b;
      const double ay = angle_at(z, verts_[y].p);
      const double open = ccw(ay, angle_at(z, verts_[t].p));
      const double ax = ccw(ay, angle_at(z, x));
      const double out = ax < open ? 0.0 : std::min(ax - open, 2 * kPi - ax);
      if (out < best) best = out, place = e;
    }
    return best;
  }

  // The grid holds the front's vertices: a vertex enters it when made and whenever it gets a
  // front edge, and leaves it when a search finds it without one (the meshed vertices, most
  // of them, would otherwise be passed over in every search).
  void enter(std::uint32_t v) {
    if (in_grid_[v]) return;
    in_grid_[v] = 1;
    grid_.emplace(key(cell_of(verts_[v].p))).first->push_back(v);
  }

  // Front vertices within `reach` of x.
  template <class F>
  void near(const Point3& x, double reach, F&& f) const {
    // The cells the box of the ball meets (a search of 0.5 r looks at one to eight cells
    // three mean radii wide, where rings of whole cells around x's took 27).
    const Vec3 half{reach, reach, reach};
    const auto lo = cell_of(x - half), hi = cell_of(x + half);
    for (long long i = lo[0]; i <= hi[0]; ++i)
      for (long long j = lo[1]; j <= hi[1]; ++j)
        for (long long k = lo[2]; k <= hi[2]; ++k) {
          std::vector<std::uint32_t>* found = grid_.find(key({i, j, k}));
          if (!found) continue;
          std::vector<std::uint32_t>& cell = *found;
          std::size_t kept = 0;
          for (std::size_t q = 0; q < cell.size(); ++q) {
            const std::uint32_t z = cell[q];
            if (out_[z].empty()) {
              in_grid_[z] = 0;
              continue;
            }
            cell[kept++] = z;
          }
          cell.resize(kept);
          for (const std::uint32_t z : cell)
            if (norm(verts_[z].p - x) <= reach) f(z);
        }
  }

  // Front vertices whose vertex or front edge the triangle (v, a, b) would cover, seen in v's
  // tangent plane: a front vertex strictly inside it, or a front edge crossing one of its
  // sides (edges sharing a corner with it are tested against the opposite side only). The
  // new vertices' clearance alone misses a front passing between them (an edge of 1.3 r has
  // its midpoint 0.65 r from its ends; an equilateral fan triangle of side r, its centre
  // 0.58 r from its corners), and fronts that have passed each other are found only later,
  // as a collision no join can mend. `ia`, `ib`: a's and b's vertex ids (kNone if new).
  // `around`: the front vertices within 3 r of v (near(), gathered once per fan).
  template <class F>
  void covered(std::uint32_t v, const Point3& a, std::uint32_t ia, const Point3& b,
               std::uint32_t ib, const std::vector<std::uint32_t>& around, F&& f) const {
    const auto& [t1, t2] = basis(v);
    const Point3& o = verts_[v].p;
    using P2 = std::array<double, 2>;
    const auto flat = [&](const Point3& x) {
      const Vec3 d = x - o;
      return P2{dot(d, t1), dot(d, t2)};
    };
    const double r = radius(v);
    const P2 tri[3] = {P2{0, 0}, flat(a), flat(b)};
    const std::uint32_t ids[3] = {v, ia, ib};
    const auto orient = [](const P2& p, const P2& q, const P2& x) {
      return (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]);
    };
    const double area = orient(tri[0], tri[1], tri[2]);
    if (!(std::abs(area) > 0)) return;
    const double eps = 1e-9 * r * r;
    const double sgn = area > 0 ? 1.0 : -1.0;
    const auto inside = [&](const P2& x) {
      for (int k = 0; k < 3; ++k)
        if (!(sgn * orient(tri[k], tri[(k + 1) % 3], x) > eps)) return false;
      return true;
    };
    const auto cross = [&](const P2& p, const P2& q, const P2& x, const P2& y) {
      const double a1 = orient(p, q, x), a2 = orient(p, q, y);
      const double b1 = orient(x, y, p), b2 = orient(x, y, q);
      return ((a1 > eps && a2 < -eps) || (a1 < -eps && a2 > eps)) &&
             ((b1 > eps && b2 < -eps) || (b1 < -eps && b2 > eps));
    };
    const auto corner = [&](std::uint32_t z) {
      for (int k = 0; k < 3; ++k)
        if (ids[k] == z) return k;
      return -1;
    };
    const Vec3 n = verts_[v].n;
    const auto on_sheet = [&](std::uint32_t z) {
      return dot(verts_[z].n, n) > 0 && std::abs(dot(verts_[z].p - o, n)) <= r;
    };
    for (const std::uint32_t z : around) {
      if (!on_sheet(z)) continue;
      const int cz = corner(z);
      const P2 pz = flat(verts_[z].p);
      if (cz < 0 && inside(pz)) {
        f(z);
        continue;
      }
      for (const std::uint32_t e : out_[z]) {
        const std::uint32_t t = edges_[e].b;
        const int ct = corner(t);
        if (cz >= 0 && ct >= 0) continue;  // a side of the triangle, or the front edge on it
        const P2 pt = flat(verts_[t].p);
        bool hit = false;
        if (cz < 0 && ct < 0) {
          for (int k = 0; k < 3 && !hit; ++k) hit = cross(pz, pt, tri[k], tri[(k + 1) % 3]);
        } else {
          // One end is a corner c: the edge covers the triangle when it leaves c into it
          // (its other end inside, or across the side opposite c).
          const int c = cz >= 0 ? cz : ct;
          const P2& free_end = cz >= 0 ? pt : pz;
          hit = inside(free_end) || cross(pz, pt, tri[(c + 1) % 3], tri[(c + 2) % 3]);
        }
        if (hit) {
          f(cz < 0 ? z : t);
          break;
        }
      }
    }
  }

  // A front vertex in the way of v's fan (too near a new vertex, or covered by a triangle),
  // and of those the one to join: the nearest in v's open angle (from direction au, `open`
  // wide) with v at most kJoinSlack outside its own.
  struct Obstacle {
    bool clear = true;
    std::uint32_t z = kNone, place = kNone;
    double d = std::numeric_limits<double>::infinity();
  };
  void offer(Obstacle& o, std::uint32_t z, std::uint32_t v, std::uint32_t u, std::uint32_t w,
             double au, double open) const {
    if (z == u || z == w || z == v) return;
    o.clear = false;
    std::uint32_t place = kNone;
    if (!(ccw(au, angle_at(v, verts_[z].p)) < open) ||
        !(outside_open_angle(z, verts_[v].p, place) < kJoinSlack))
      return;
    const double d = norm(verts_[z].p - verts_[v].p);
    if (d < o.d) o.d = d, o.z = z, o.place = place;
  }

  // around_: the front vertices within 3 r of v, for covered().
  void gather_around(std::uint32_t v) {
    around_.clear();
    near(verts_[v].p, 3 * radius(v), [&](std::uint32_t z) { around_.push_back(z); });
  }

  // Whether the wing's triangle (v, u, w) would cover a front vertex or edge (covered()), as
  // a fan's must not: such a wing is left to the creep, whose fan then joins what it covers
  // or waits (with --saddle-hold, set 194 of seed 3 along y: a wing covered a front vertex,
  // and a later fan collided there).
  bool wing_covers(std::uint32_t v, std::uint32_t u, std::uint32_t w) {
    gather_around(v);
    bool hit = false;
    covered(v, verts_[u].p, u, verts_[w].p, w, around_, [&](std::uint32_t z) {
      if (z != u && z != v && z != w) hit = true;
    });
    return hit;
  }

  bool advance(std::uint32_t v, std::uint32_t vw) {
    const std::uint32_t uv = edges_[vw].prev;
    const std::uint32_t u = edges_[uv].a, w = edges_[vw].b;
    // A loop of three edges: the seal.
    const std::uint32_t wx = edges_[vw].next;
    if (edges_[wx].next == uv) {
      triangle(v, u, w);
      kill(uv);
      kill(vw);
      kill(wx);
      ++r_.seals;
      return true;
    }
    // A slit close_slits() could not close when it was made.
    if (const std::uint32_t s = slit(v); s != kNone && close_slit(v, s)) return true;
    const double au = angle_at(v, verts_[u].p);
    const double open = ccw(au, angle_at(v, verts_[w].p));
    const double r = radius(v);
    // Another place of the front near v, in the open angle: join it.
    std::uint32_t best = kNone, best_place = kNone;
    double best_d = std::numeric_limits<double>::infinity();
    near(verts_[v].p, kJoinReach * r, [&](std::uint32_t z) {
      if (z == u || z == v || z == w) return;
      std::uint32_t place = kNone;
      if (!(ccw(au, angle_at(v, verts_[z].p)) < open) ||
          outside_open_angle(z, verts_[v].p, place) != 0)
        return;
      const double d = norm(verts_[z].p - verts_[v].p);
      if (d < best_d) best_d = d, best = z, best_place = place;
    });
    if (best != kNone) {
      if (join(v, u, w, uv, vw, best, best_place)) return true;
      if (postpone(v)) return true;
      r_.status = "a join would turn its triangle over (fronts meet at a fold)";
      return false;
    }
    if (open < kWingAngle && faces_out(v, u, w) && !wing_covers(v, u, w)) {
      // The wing: one triangle closes the angle.
      triangle(v, u, w);
      shortcut(uv, vw, new_edge(u, w));
      ++r_.wings;
      return true;
    }
    // The creep: a fan of n triangles, the new vertices at distance r.
    const int n = std::max(2, static_cast<int>(std::lround(open / (kPi / 3))));
    const auto [t1, t2] = basis(v);  // (a copy: add_vertex grows verts_)
    std::vector<skin::Crossing> points;
    for (int k = 1; k < n; ++k) {
      const double a = au + open * k / n;
      const Point3 q = verts_[v].p + r * (std::cos(a) * t1 + std::sin(a) * t2);
      const auto on = onto_skin(v, q);
      if (!on) {
        r_.status = "a creep step found no skin point along the normal";
        return false;
      }
      // A new vertex too near another place of the front: join v to that place instead,
      // when v lies in its open angle or not far outside it.
      Obstacle hit;
      near(on->point, kClearance * r, [&](std::uint32_t z) { offer(hit, z, v, u, w, au, open); });
      if (!hit.clear) {
        if (hit.z != kNone && join(v, u, w, uv, vw, hit.z, hit.place)) return true;
        if (postpone(v)) return true;
        r_.status = "a new vertex came within " + std::to_string(kClearance) +
                    " r of a front it could not join (fronts collide outside a join)";
        return false;
      }
      points.push_back(*on);
    }
    {
      // The fan's triangles must not cover the front (see covered()): join a front vertex
      // they cover, as for a collision, or wait.
      std::vector<Point3> ps{verts_[u].p};
      std::vector<std::uint32_t> is{u};
      for (const skin::Crossing& c : points) ps.push_back(c.point), is.push_back(kNone);
      ps.push_back(verts_[w].p);
      is.push_back(w);
      Obstacle hit;
      gather_around(v);
      for (std::size_t k = 0; k + 1 < ps.size(); ++k)
        covered(v, ps[k], is[k], ps[k + 1], is[k + 1], around_,
                [&](std::uint32_t z) { offer(hit, z, v, u, w, au, open); });
      if (!hit.clear) {
        ++r_.covers;
        if (hit.z != kNone && join(v, u, w, uv, vw, hit.z, hit.place)) return true;
        if (postpone(v)) return true;
        r_.status = "a fan would cover a front it could not join (fronts collide outside a join)";
        return false;
      }
    }
    std::vector<std::uint32_t> fan{u};
    for (const skin::Crossing& c : points) fan.push_back(add_vertex(c.point, c.cell));
    fan.push_back(w);
    std::vector<std::uint32_t> fe;
    for (std::size_t k = 0; k + 1 < fan.size(); ++k) {
      triangle(v, fan[k], fan[k + 1]);
      fe.push_back(new_edge(fan[k], fan[k + 1]));
    }
    link(edges_[uv].prev, fe.front());
    for (std::size_t k = 0; k + 1 < fe.size(); ++k) link(fe[k], fe[k + 1]);
    link(fe.back(), edges_[vw].next);
    kill(uv);
    kill(vw);
    zip(fe.front());
    zip(fe.back());
    for (const std::uint32_t x : fan) push(x);
    ++r_.creeps;
    return true;
  }

  // The slits the last operation left at the corners of its triangles, closed at once: left
  // until their vertex is the lowest, the front elsewhere comes up to them first and joins or
  // covers them as if they were open by a full turn (random set 43 of seed 3).
  void close_slits() {
    std::vector<std::uint32_t>& corners = corners_;  // (the two buffers trade places)
    for (int round = 0; round < 4 && !touched_.empty(); ++round) {
      corners.swap(touched_);
      touched_.clear();
      std::sort(corners.begin(), corners.end());
      corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
      for (const std::uint32_t x : corners) {
        if (out_[x].empty()) continue;
        const std::uint32_t s = slit(x);
        if (s == kNone) continue;
        close_slit(x, s);
      }
    }
  }

  // A slit at v's place u -> v -> w (slit()): the triangles at v overlap by the small angle
  // from w counter-clockwise to u. The nearer of u and w lies inside the triangle on the other
  // one's front edge, near that edge: that triangle is split there in two, which closes the
  // slit. The front loses u -> v and v -> w and gains u -> w, as for a wing, but no triangle
  // with an angle of about 0 at v is made. False (nothing changed) when a new triangle would
  // not face out.
  bool close_slit(std::uint32_t v, std::uint32_t vw) {
    const std::uint32_t uv = edges_[vw].prev;
    const std::uint32_t u = edges_[uv].a, w = edges_[vw].b;
    const bool u_nearer = norm(verts_[u].p - verts_[v].p) <= norm(verts_[w].p - verts_[v].p);
    // The triangle split, (v, w, s) or (u, v, s), and its third corner s.
    const std::uint32_t a = u_nearer ? v : u, b = u_nearer ? w : v;  // the split edge a -> b
    const std::uint32_t t = tri_of(u_nearer ? vw : uv);
    if (t == kNone) return false;
    const auto old = r_.mesh.triangles[t];
    std::uint32_t s = kNone;
    for (std::size_t k = 0; k < 3; ++k)
      if (old[k] == a && old[(k + 1) % 3] == b) s = old[(k + 2) % 3];
    const std::uint32_t m = u_nearer ? u : w;  // the point the edge is split at
    if (s == kNone || s == m) return false;
    if (!faces_out(a, m, s) || !faces_out(m, b, s)) return false;
    count_angles(old, -1);
    if (refiner_) {
      refiner_->replace_triangle(t, {a, m, s});
      replaced_.push_back(t);
    } else {
      r_.mesh.triangles[t] = {a, m, s};
    }
    count_angles(r_.mesh.triangles[t], 1);
    triangle(m, b, s);
    // The edge b -> s, if on the front, is now in the new triangle.
    if (const std::uint32_t bs = find_edge(b, s); bs != kNone)
      edges_[bs].tri = static_cast<std::uint32_t>(r_.mesh.triangles.size() - 1);
    // The front edge u -> w lies in (u, w, s): the new triangle when u is the nearer, the one
    // kept in place when w is.
    const std::uint32_t uw = new_edge(u, w);
    if (!u_nearer) edges_[uw].tri = t;
    shortcut(uv, vw, uw);
    push(v);
    ++r_.slits;
    return true;
  }

  // The triangle (v, u, z) or (v, z, w), whichever has the larger least angle: it joins the
  // two places of the front at v and z (two loops merge, or one splits).
  // Whether triangle (a, b, c) faces the way the skin's normals at its corners do (a triangle
  // turned over is a fold the certificate cannot see: consistently oriented, intersecting
  // nothing, but covering the skin twice there).
  bool faces_out(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    const Vec3 n = cross(verts_[b].p - verts_[a].p, verts_[c].p - verts_[a].p);
    for (const std::uint32_t x : {a, b, c})
      if (!(dot(n, verts_[x].n) > 0)) return false;
    return true;
  }

  // Whether a new triangle's angle at front vertex c, counter-clockwise from its corner `from`
  // to its corner `to`, lies in the open angle of c's place whose incoming edge comes from a
  // and whose outgoing edge goes to b (a triangle (c, x, y) takes its angle at c from x to y),
  // in that order: 0 at a, the open angle's width at b. A join's triangle that reaches past
  // the open angle at its third corner z (in random set r2-054 (seed 2), u 0.1 degrees beyond
  // z's outgoing edge) leaves z a place whose angle, a slit, reads as a full turn in the
  // tangent plane, and a later fan at that place covers the mesh (docs/thesis.md).
  bool within_open_angle(std::uint32_t c, std::uint32_t a, std::uint32_t b, std::uint32_t from,
                         std::uint32_t to) const {
    const double aa = angle_at(c, verts_[a].p);
    const double open = ccw(aa, angle_at(c, verts_[b].p));
    const auto at = [&](std::uint32_t x) {
      return x == a ? 0.0 : x == b ? open : ccw(aa, angle_at(c, verts_[x].p));
    };
    const double p = at(from), q = at(to);
    return p < q && q <= open;
  }

  // Counts a join that changes the front's topology beyond closing a notch (a bridge: two
  // loops merge, or one splits into two of more than kNotch edges each), and whether it is
  // within one or two protecting radii of a saddle left after the contraction: the thesis
  // bridges only inside a saddle's protecting sphere (§3.4.2), this front wherever two of its
  // places meet, and this tells how far apart the two are. The two loops are walked in step
  // from v's place and z's until one walk meets the other's start or comes back to its own,
  // so the cost is the smaller part's length (a notch's few edges, for most joins).
  static constexpr std::size_t kNotch = 8;
  void note_bridge(std::uint32_t v, std::uint32_t vw, std::uint32_t zt) {
    std::uint32_t a = vw, b = zt;
    std::size_t steps = 0;
    bool merge = false;
    while (true) {
      a = edges_[a].next;
      b = edges_[b].next;
      ++steps;
      if (a == zt || b == vw) break;      // one loop: the join splits it
      if (a == vw || b == zt) {           // two loops: the join merges them
        merge = true;
        break;
      }
    }
    if (!merge && steps <= kNotch) return;
    ++r_.bridges;
    double nearest = std::numeric_limits<double>::infinity();
    std::uint32_t at = kNone;
    bool in_sphere = false;
    const Point3& pv = verts_[v].p;
    const Vec3 vz = verts_[edges_[zt].a].p - pv;
    for (std::uint32_t k = 0; k < saddles_.size(); ++k) {
      const auto& [c, radius] = saddles_[k];
      const double d = norm(pv - c) / radius;
      if (d < nearest) nearest = d, at = k;
      // The join's new edge v z through the sphere: the two sides joined across it.
      const double t = std::clamp(dot(c - pv, vz) / std::max(dot(vz, vz), 1e-300), 0.0, 1.0);
      in_sphere |= norm(pv + t * vz - c) <= radius;
    }
    r_.bridges_in_sphere += in_sphere;
    r_.bridge_segments.push_back({pv, verts_[edges_[zt].a].p});
    // A bridge this near a saddle is its topological change: the front waiting there goes on.
    if (at != kNone && nearest <= 2 && saddle_state_[at] == kOpen) settle(at, kBridged);
    if (nearest <= 1) ++r_.bridges_within_1;
    if (nearest <= 2) ++r_.bridges_within_2;
    r_.bridge_farthest = std::max(r_.bridge_farthest, nearest);
  }

  // False (nothing changed) when neither triangle faces out and keeps within the open angles
  // of its corners' places.
  bool join(std::uint32_t v, std::uint32_t u, std::uint32_t w, std::uint32_t uv, std::uint32_t vw,
            std::uint32_t z, std::uint32_t zt) {
    const std::uint32_t yz = edges_[zt].prev;
    const std::uint32_t y = edges_[yz].a, t = edges_[zt].b;
    const std::uint32_t x = edges_[edges_[uv].prev].a, q = edges_[edges_[vw].next].b;
    // (At v both triangles keep within its open angle: the callers take z inside it.)
    const bool left_out = faces_out(v, u, z) && within_open_angle(u, x, v, z, v) &&
                          within_open_angle(z, y, t, v, u);
    const bool right_out = faces_out(v, z, w) && within_open_angle(w, v, q, v, z) &&
                           within_open_angle(z, y, t, w, v);
    if (!left_out && !right_out) return false;
    note_bridge(v, vw, zt);
    const double left = min_angle(verts_[v].p, verts_[u].p, verts_[z].p);
    const double right = min_angle(verts_[v].p, verts_[z].p, verts_[w].p);
    if (left_out && (left >= right || !right_out)) {
      // (v, u, z): new front edges u -> z and z -> v.
      triangle(v, u, z);
      const std::uint32_t uz = new_edge(u, z), zv = new_edge(z, v);
      link(edges_[uv].prev, uz);
      link(uz, zt);
      link(yz, zv);
      link(zv, vw);
      kill(uv);
      zip(uz);
      zip(zv);
    } else {
      // (v, z, w): new front edges v -> z and z -> w.
      triangle(v, z, w);
      const std::uint32_t vz = new_edge(v, z), zw = new_edge(z, w);
      link(uv, vz);
      link(vz, zt);
      link(yz, zw);
      link(zw, edges_[vw].next);
      kill(vw);
      zip(vz);
      zip(zw);
    }
    push(u);
    push(v);
    push(w);
    push(z);
    ++r_.joins;
    return true;
  }

  std::array<long long, 3> cell_of(const Point3& p) const { return base::grid_cell(p, cell_); }
  static std::uint64_t key(const std::array<long long, 3>& c) { return base::cell_hash(c); }

  const skin::Skin& skin_;
  const SweepOptions& o_;
  SweepResult& r_;
  std::vector<Vertex> verts_;
  std::vector<Edge> edges_;
  std::vector<std::vector<std::uint32_t>> out_;  // per vertex, its front edges
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue_;
  std::vector<double> priority_;  // per vertex: its live queue entry's priority
  std::vector<int> postponed_;    // per vertex: how often it waited
  std::vector<double> meshed_;    // per vertex: its triangles' angles there (turn())
  std::vector<std::uint32_t> touched_;  // the corners of the triangles made since cleared
  std::vector<std::uint32_t> corners_;  // close_slits()'s corners of a round
  double cell_ = 1;
  // The front's vertices by grid cell (near() drops the meshed ones: mutable).
  struct KeyHash {
    std::uint64_t operator()(std::uint64_t k) const { return base::mix64(k); }
  };
  mutable base::FlatMap<std::uint64_t, std::vector<std::uint32_t>, KeyHash> grid_;
  mutable std::vector<char> in_grid_;  // per vertex: whether grid_ lists it
  std::vector<std::uint32_t> around_;  // advance()'s front vertices near v (reused)
  // The saddles left after the contraction, with their protecting radii (note_bridge, hold),
  // each saddle by the grid cells its sphere's box meets, its state and its waiting vertices,
  // and per vertex the saddle whose sphere it lies in (kNone if none).
  std::vector<std::pair<Point3, double>> saddles_;
  static constexpr char kOpen = 0, kBridged = 1, kReleased = 2;
  std::vector<char> saddle_state_;
  std::vector<std::vector<std::uint32_t>> waiting_;
  base::FlatMap<std::uint64_t, std::vector<std::uint32_t>, KeyHash> saddle_grid_;
  std::vector<std::uint32_t> in_saddle_;
  std::vector<std::uint32_t> side_;  // hold()'s front vertices near v's place
  // refine_in_sweep: the refinement of the partial mesh (r_.mesh, kept with the vertices as
  // they are made), the first triangle slot of the step and the slots the step changed.
  // (A pointer: GCC 12 with the sanitizers sees an optional's vectors as maybe uninitialized.)
  std::unique_ptr<detail::LocalRefiner> refiner_;
  std::uint32_t step_start_ = 0;
  std::vector<std::uint32_t> replaced_;
  // The triangles whose insertion waits for a front edge (by Edge::waits; lists reused once
  // free), and those whose edge has left the front, for the next refine_step.
  std::vector<std::vector<std::uint32_t>> wait_lists_;
  std::vector<std::uint32_t> free_lists_, pending_;
};

}  // namespace

double sweep_angle_bound_deg() {
  return std::asin(1 / (detail::kConditionQ * detail::kConditionQ)) * 180 / kPi;
}

SweepResult sweep_mesh(const skin::Skin& skin, const SweepOptions& options) {
  SweepResult r;
  using clock = std::chrono::steady_clock;
  auto since = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  auto t = clock::now();
  const morse::EulerCheck euler = morse::check_euler(skin, options.direction);
  if (!euler.holds) {
    r.status = euler.reason;
    return r;
  }
  const morse::MorseSmaleComplex msc = morse::morse_smale_complex(skin, options.direction);
  // The front needs the complex only for where to start: one bowl per minimum left after the
  // contraction. contract_by_arc_ends pairs the noisy minima with their saddles from the arcs'
  // ends alone; on a consistent complex it leaves exactly the vertices the contraction with
  // its regions leaves (morse/simplify.hpp; tested), and on one that is not (the thesis's
  // failure on bumpy surfaces, §4.1), whose regions cannot be simplified, the front started at
  // the minima it leaves still covers each component (its lowest point is among them). So the
  // front starts from those at once, while the second core checks the complex and contracts it
  // with its regions (simplify_morse_smale: the crossings, the rotation system, the regions)
  // for the report; should the two ever leave different minima, the front is run again from
  // the contraction's.
  std::vector<char> seeds = morse::contract_by_arc_ends(skin, msc);
  morse::SimplifiedComplex simple;
  base::Background checking([&] { simple = morse::simplify_morse_smale(skin, msc); });
  SweepOptions o = options;
  o.direction = msc.direction;
  r.seconds_complex = since(t);
  t = clock::now();
  const auto run_front = [&] {
    r.saddle_hold = o.hold_at_saddles;
    r.refine_in_sweep = o.refine_in_sweep;
    Sweep sweep(skin, o, r);
    r.ok = sweep.run(msc, seeds);
    sweep.fill(r.mesh);
  };
  run_front();
  checking.wait();
  if (simple.ok && simple.alive != seeds) {
    const double complex_seconds = r.seconds_complex;
    r = SweepResult{};
    r.seconds_complex = complex_seconds;
    seeds = simple.alive;
    run_front();
  }
  r.before = simple.before;
  r.complex_consistent = simple.ok;
  r.complex_status = simple.status;
  if (simple.ok) {
    r.after = simple.after;
    r.contracted_pairs = simple.contracted_min + simple.contracted_max;
  } else {
    r.after = morse::count_live(msc, seeds);
    r.contracted_pairs = r.before.saddle - r.after.saddle;  // (one saddle per pair)
  }
  r.seconds_front = since(t);
  if (r.ok) {
    t = clock::now();
    // Two rounds of flips and moves: on the 100 random sets and 24 structure files, eight gave
    // the same least angles (0.06 degrees lower on average, as low as 23.3 against 24.2) and
    // the refinement's Conditions on 114 inputs against 116, in 37% more time.
    const detail::ImproveCounts c = detail::improve_surface(skin, r.mesh, kQualityRounds);
    r.flips = c.flips;
    r.moves = c.moves;
    r.seconds_improve = since(t);
    t = clock::now();
    // The local refinement (§3.4.4, surface_refine.hpp), after the quality pass, whose moves
    // and flips would not keep the Conditions. Its operations are checked for the skin's
    // normals only; the mesh before it is kept, for the caller whose certificate finds the
    // refined mesh's triangles intersecting (undo_refinement), so that the refinement never
    // costs a certificate and the triangles are searched once.
    r.unrefined = r.mesh;
    const detail::RefineCounts rc = detail::refine_to_conditions(skin, r.mesh);
    r.refine_flips = rc.flips;
    r.contractions = rc.contractions;
    r.insertions = rc.insertions;
    r.refine_finished = rc.finished;
    r.seconds_refine = since(t);
    const detail::ConditionCheck cc = detail::check_conditions(r.mesh);
    r.short_edges = cc.short_edges;
    r.large_triangles = cc.large_triangles;
    r.status = "ok";
  }
  return r;
}

bool undo_refinement(SweepResult& r) {
  if (!r.unrefined) return false;
  r.mesh = std::move(*r.unrefined);
  r.unrefined.reset();
  r.refine_undone = true;
  const detail::ConditionCheck cc = detail::check_conditions(r.mesh);
  r.short_edges = cc.short_edges;
  r.large_triangles = cc.large_triangles;
  return true;
}

}  // namespace skinmesh::mesh
