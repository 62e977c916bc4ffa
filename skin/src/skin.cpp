// SPDX-License-Identifier: MIT
// The mixed complex, its half-spaces, point location and the pointwise queries; formulas and
// conventions in skin.hpp.
#include "skinmesh/skin/skin.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "skin_impl.hpp"
#include "skinmesh/kernel/input_range.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "tolerances.hpp"

namespace skinmesh::skin {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The binary exponent of the largest component of the vectors (0 if none is finite and
// positive). The cell frames and half-spaces below form Gram determinants (degree 4) and
// tetrahedron volumes (degree 3) of edge vectors, which overflow or underflow long before
// their squares do: they are formed from the edges scaled by 2^-exponent, exactly (powers of
// two), and the result scaled back, so that input scaled by 2^k gives the same cells scaled by
// 2^k, bit for bit (kernel/input_range.hpp).
// Within 2^+-128 the edges are used as they are (0): their terms of degree 4 lie within
// 2^+-520, where scaling by a power of two commutes with every operation, so the result is the
// scaled evaluation's without its cost (frames are built per cell visited).
int exponent_of(std::span<const Vec3> v) {
  double m = 0;
  for (const Vec3& x : v) m = std::max({m, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  if (!(m > 0) || !std::isfinite(m)) return 0;
  const int e = std::ilogb(m);
  return e < -128 || e > 128 ? e : 0;
}

Vec3 ldexp(Vec3 v, int e) {
  return e == 0 ? v : Vec3{std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)};
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Construction

Skin::Skin(std::span<const WeightedPoint> spheres, SkinOptions options)
    : s_(options.shrink), spheres_(spheres.begin(), spheres.end()) {
  if (!(s_ > 0 && s_ < 1)) throw std::invalid_argument("skin: the shrink factor must lie in (0,1)");
  for (const WeightedPoint& b : spheres_) {
    if (!std::isfinite(b.p.x) || !std::isfinite(b.p.y) || !std::isfinite(b.p.z) ||
        !std::isfinite(b.w))
      throw std::invalid_argument("skin: a sphere with a non-finite centre or weight");
  }
  // Beyond the input range the squares the skin forms overflow or underflow, and its answers
  // would be wrong without a sign of it (kernel/input_range.hpp).
  if (const std::string why = input_range_problem(spheres_); !why.empty())
    throw std::invalid_argument("skin: " + why);
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = clock::now();
  rt_ = std::make_unique<delaunay::RegularTriangulation>();
  rt_->insert_all(spheres_);
  redundant_ = rt_->redundant_count();
  const auto t1 = clock::now();
  alpha_ = std::make_unique<delaunay::AlphaComplex>(*rt_);
  dual_ = alpha_->dual_complex();
  topology_ = alpha_->topology(dual_, /*list_voids=*/true);

  box_min_ = {kInf, kInf, kInf};
  box_max_ = {-kInf, -kInf, -kInf};
  for (const WeightedPoint& b : spheres_) {
    const double r = b.w > 0 ? std::sqrt(b.w) : 0;
    box_min_ = {std::min(box_min_.x, b.p.x - r), std::min(box_min_.y, b.p.y - r),
                std::min(box_min_.z, b.p.z - r)};
    box_max_ = {std::max(box_max_.x, b.p.x + r), std::max(box_max_.y, b.p.y + r),
                std::max(box_max_.z, b.p.z + r)};
  }
  scale_ = spheres_.empty() ? 1 : std::max(norm(box_max_ - box_min_), tolerance::kMinLength);

  impl_ = std::make_unique<Impl>();
  // The rounding of the coordinates: kRoundingUlps ulps of the largest |coordinate| of the box.
  const double m = std::max({std::abs(box_min_.x), std::abs(box_min_.y), std::abs(box_min_.z),
                             std::abs(box_max_.x), std::abs(box_max_.y), std::abs(box_max_.z)});
  rounding_ =
      spheres_.empty() ? 0 : tolerance::kRoundingUlps * std::numeric_limits<double>::epsilon() * m;
  impl_->tol = std::max(tolerance::kLocate * scale_, rounding_);
  const auto t2 = clock::now();
  build_complex();
  build_grid();
  const auto t3 = clock::now();
  build_components();
  find_singular_points();
  const auto t4 = clock::now();
  times_ = {secs(t0, t1), secs(t1, t2), secs(t2, t3), secs(t3, t4)};
}

// w_X = 0 by the exact sign of the orthosphere weight of X's spheres (for a vertex w_X = -w_i,
// exact in double), or |w_X| within rounding of zero (tolerance::kSingularRounding: weights are
// rounded squares of radii, so tangent-in-intent balls are tangent only to 1e-16); and z_X in its
// cell up to the location tolerance. The exact sign is asked of every cell: a float test of
// |w_X| before it would need a bound on the error of the computed orthosphere, which thin
// simplices do not have (the predicates' own filter decides almost every cell in double).
void Skin::find_singular_points() {
  const auto counts = alpha_->counts();
  const auto& b = spheres_;
  for (std::uint8_t d = 0; d < 4; ++d) {
    for (std::uint32_t i = 0; i < counts[d]; ++i) {
      const MixedCell c{d, i};
      const auto x = cell_spheres(c);
      const Sign sign = d == 0   ? (b[x[0]].w == 0 ? Sign::kZero : Sign::kPositive)
                        : d == 1 ? kernel::orthosphere_weight_sign(b[x[0]], b[x[1]])
                        : d == 2
                            ? kernel::orthosphere_weight_sign(b[x[0]], b[x[1]], b[x[2]])
                            : kernel::orthosphere_weight_sign(b[x[0]], b[x[1]], b[x[2]], b[x[3]]);
      bool singular = sign == Sign::kZero;
      if (!singular) {
        const double terms = std::max(squared_distance(centre(c), b[x[0]].p) + std::abs(b[x[0]].w),
                                      tolerance::kSingularTermsFloor * scale_ * scale_);
        singular = std::abs(weight(c)) <= tolerance::kSingularRounding * terms;
      }
      if (singular && margin(c, centre(c)) >= -impl_->tol) singular_.push_back(c);
    }
  }
}

Skin::~Skin() = default;

std::array<std::size_t, 4> Skin::mixed_cells() const { return alpha_->counts(); }

double Skin::location_tolerance() const { return impl_->tol; }

void Skin::build_complex() {
  Impl& m = *impl_;
  const delaunay::AlphaComplex& ac = *alpha_;
  const auto verts = ac.vertices();
  const auto edges = ac.edges();
  const auto tris = ac.triangles();
  const auto tets = ac.tetrahedra();

  m.vertex_of_sphere.assign(spheres_.size(), kNone);
  for (std::uint32_t v = 0; v < verts.size(); ++v) m.vertex_of_sphere[verts[v]] = v;

  for (int d = 0; d < 4; ++d) {
    const std::size_t n = ac.counts()[static_cast<std::size_t>(d)];
    auto& z = m.centre[static_cast<std::size_t>(d)];
    auto& w = m.weight[static_cast<std::size_t>(d)];
    z.resize(n);
    w.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const kernel::Orthosphere o = ac.orthosphere(d, i);
      z[i] = o.centre;
      w[i] = o.weight;
    }
  }

  // Vertex -> edges (cofaces of the vertex cells), with the far end as link sphere. Offsets
  // into the per-simplex arrays are taken in size_t.
  {
    Impl::Cofaces& cf = m.cofaces[0];
    cf.offset.assign(verts.size() + 1, 0);
    for (const auto& e : edges) {
      ++cf.offset[m.vertex_of_sphere[e[0]] + 1];
      ++cf.offset[m.vertex_of_sphere[e[1]] + 1];
    }
    for (std::size_t r = 0; r < verts.size(); ++r) cf.offset[r + 1] += cf.offset[r];
    cf.entry.resize(cf.offset.back());
    std::vector<std::uint32_t> pos(cf.offset.begin(), cf.offset.end() - 1);
    m.faces[1].resize(2 * edges.size());
    for (std::uint32_t i = 0; i < edges.size(); ++i) {
      const std::uint32_t a = m.vertex_of_sphere[edges[i][0]];
      const std::uint32_t b = m.vertex_of_sphere[edges[i][1]];
      cf.entry[pos[a]++] = {i, edges[i][1]};
      cf.entry[pos[b]++] = {i, edges[i][0]};
      // facet opposite vertex 0 is vertex 1 and vice versa
      m.faces[1][2 * std::size_t{i}] = b;
      m.faces[1][2 * std::size_t{i} + 1] = a;
    }
  }
  auto edge_of = [&](std::uint32_t sa, std::uint32_t sb) -> std::uint32_t {
    const std::uint32_t a = m.vertex_of_sphere[sa];
    const Impl::Cofaces& cf = m.cofaces[0];
    for (std::uint32_t k = cf.offset[a]; k < cf.offset[a + 1]; ++k) {
      if (cf.entry[k].link == sb) return cf.entry[k].cell;
    }
    throw std::logic_error("skin: a triangle edge missing from the complex");
  };
  {
    Impl::Cofaces& cf = m.cofaces[1];
    cf.offset.assign(edges.size() + 1, 0);
    m.faces[2].resize(3 * tris.size());
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      const auto& t = tris[i];
      const std::size_t at = 3 * std::size_t{i};
      m.faces[2][at + 0] = edge_of(t[1], t[2]);
      m.faces[2][at + 1] = edge_of(t[0], t[2]);
      m.faces[2][at + 2] = edge_of(t[0], t[1]);
      for (std::size_t k = 0; k < 3; ++k) ++cf.offset[m.faces[2][at + k] + 1];
    }
    for (std::size_t r = 0; r < edges.size(); ++r) cf.offset[r + 1] += cf.offset[r];
    cf.entry.resize(cf.offset.back());
    std::vector<std::uint32_t> pos(cf.offset.begin(), cf.offset.end() - 1);
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t e = m.faces[2][3 * std::size_t{i} + k];
        cf.entry[pos[e]++] = {i, tris[i][k]};
      }
    }
  }
  {
    Impl::Cofaces& cf = m.cofaces[2];
    const auto tc = ac.triangle_cofaces();
    cf.offset.assign(tris.size() + 1, 0);
    cf.entry.reserve(4 * tets.size());
    m.faces[3].assign(4 * tets.size(), kNone);
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
      cf.offset[i + 1] = cf.offset[i];
      if (i >= tc.size()) continue;  // below dimension 3 triangles have no cofaces
      for (const std::uint32_t T : tc[i]) {
        if (T == delaunay::kOutside) continue;
        const auto& tv = tets[T];
        const auto& t = tris[i];
        std::size_t k = 0;
        while (k < 4 && (tv[k] == t[0] || tv[k] == t[1] || tv[k] == t[2])) ++k;
        if (k == 4) throw std::logic_error("skin: a triangle coface without an apex");
        m.faces[3][4 * std::size_t{T} + k] = i;
        cf.entry.push_back({T, tv[k]});
        ++cf.offset[i + 1];
      }
    }
  }
  for (const std::uint32_t f : m.faces[3]) {
    if (f == kNone) throw std::logic_error("skin: a tetrahedron facet missing from the complex");
  }
}

void Skin::build_grid() {
  Impl& m = *impl_;
  const auto verts = alpha_->vertices();
  if (verts.empty()) return;
  Point3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (const std::uint32_t s : verts) {
    const Point3& p = spheres_[s].p;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const int g =
      std::clamp(static_cast<int>(std::cbrt(static_cast<double>(verts.size()) / 2.0)), 1, 256);
  m.grid_n = g;
  m.grid_lo = lo;
  const double ext = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, tolerance::kMinLength});
  m.grid_inv_h = g / (ext * (1 + tolerance::kGridWiden));
  const std::size_t cells =
      static_cast<std::size_t>(g) * static_cast<std::size_t>(g) * static_cast<std::size_t>(g);
  m.grid.assign(cells, kNone);
  for (std::uint32_t v = 0; v < verts.size(); ++v) m.grid[m.bucket(spheres_[verts[v]].p)] = v;
  // Fill empty buckets from their neighbours along each axis, both ways.
  const auto G = static_cast<std::size_t>(g);
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t stride = axis == 0 ? 1 : (axis == 1 ? G : G * G);
    for (int dir = 0; dir < 2; ++dir) {
      for (std::size_t idx = 0; idx < cells; ++idx) {
        const std::size_t i = dir == 0 ? idx : cells - 1 - idx;
        const std::size_t coord = (i / stride) % G;
        if (m.grid[i] != kNone) continue;
        if (dir == 0 && coord > 0) m.grid[i] = m.grid[i - stride];
        if (dir == 1 && coord + 1 < G) m.grid[i] = m.grid[i + stride];
      }
    }
  }
}

std::size_t Skin::Impl::bucket(const Point3& p) const {
  auto coord = [&](double v, double lo) {
    const double c = std::floor((v - lo) * grid_inv_h);
    if (!(c >= 0)) return std::size_t{0};
    return std::min(static_cast<std::size_t>(c), static_cast<std::size_t>(grid_n - 1));
  };
  const auto G = static_cast<std::size_t>(grid_n);
  return coord(p.x, grid_lo.x) + G * (coord(p.y, grid_lo.y) + G * coord(p.z, grid_lo.z));
}

// ---------------------------------------------------------------------------------------
// Cell geometry

std::span<const std::uint32_t> Skin::cell_spheres(MixedCell c) const {
  switch (c.dim) {
    case 0:
      return {&alpha_->vertices()[c.index], 1};
    case 1:
      return alpha_->edges()[c.index];
    case 2:
      return alpha_->triangles()[c.index];
    default:
      return alpha_->tetrahedra()[c.index];
  }
}

Point3 Skin::centre(MixedCell c) const { return impl_->centre[c.dim][c.index]; }
double Skin::weight(MixedCell c) const { return impl_->weight[c.dim][c.index]; }

MixedCell Skin::vertex_cell(std::uint32_t sphere) const {
  if (sphere >= impl_->vertex_of_sphere.size()) return {};
  const std::uint32_t v = impl_->vertex_of_sphere[sphere];
  return v == kNone ? MixedCell{} : MixedCell{0, v};
}

// A reference into the per-thread cache, not a copy (a copy cost as much as the patch's value).
const Skin::Impl::Frame& Skin::Impl::frame(const Skin& skin, MixedCell c) const {
  struct Cached {
    std::uint64_t skin = 0;  // Impl::id; 0 is no Skin's
    MixedCell cell;
    Frame frame;
  };
  thread_local Cached last;
  if (last.skin != id || !(last.cell == c)) {
    last.frame = build_frame(skin, c);
    last.cell = c;
    last.skin = id;
  }
  return last.frame;
}

Skin::Impl::Frame Skin::Impl::build_frame(const Skin& skin, MixedCell c) const {
  Frame f;
  f.dim = c.dim;
  const auto ids = skin.cell_spheres(c);
  const auto& sp = skin.spheres_;
  f.v0 = sp[ids[0]].p;
  f.z = centre[c.dim][c.index];
  f.w = weight[c.dim][c.index];
  const int d = c.dim;
  if (d == 0 || d == 3) return f;  // P_delta = 0 or the identity
  Vec3 e[3];
  for (int k = 1; k <= d; ++k) e[k - 1] = sp[ids[static_cast<std::size_t>(k)]].p - f.v0;
  // The dual basis has degree -1: from the scaled edges e 2^-x it comes out as dual 2^x.
  const int x = exponent_of(std::span<const Vec3>(e, static_cast<std::size_t>(d)));
  for (int a = 0; a < d; ++a) {
    f.edge[a] = e[a];
    e[a] = ldexp(e[a], -x);
  }
  double g[3][3] = {};
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) g[a][b] = dot(e[a], e[b]);
  double gi[3][3] = {};
  if (d == 1) {
    gi[0][0] = 1 / g[0][0];
  } else {
    const double det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    gi[0][0] = g[1][1] / det;
    gi[1][1] = g[0][0] / det;
    gi[0][1] = gi[1][0] = -g[0][1] / det;
  }
  // Dual basis: grad lambda_k (k >= 1) = sum_n gi[k][n] e_n; P_delta v = sum_k grad_k (e_k . v).
  for (int a = 0; a < d; ++a) {
    Vec3 s{};
    for (int b = 0; b < d; ++b) s = s + gi[a][b] * e[b];
    f.dual[a] = ldexp(s, -x);
  }
  return f;
}

Vec3 Skin::Impl::Frame::delta_part(Vec3 v) const {
  if (dim == 0) return {};
  if (dim == 3) return v;
  Vec3 r{};
  for (int a = 0; a < dim; ++a) r = r + dot(edge[a], v) * dual[a];
  return r;
}

PatchQuadric Skin::quadric(MixedCell c) const {
  const Impl::Frame& f = impl_->frame(*this, c);
  PatchQuadric q;
  q.centre = f.z;
  q.weight = f.w;
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int j = 0; j < 3; ++j) {
    const Vec3 col = f.delta_part(axes[j]);
    q.p[0][j] = col.x;
    q.p[1][j] = col.y;
    q.p[2][j] = col.z;
  }
  return q;
}

Vec3 Skin::delta_part(MixedCell c, Vec3 v) const { return impl_->frame(*this, c).delta_part(v); }

// The half-spaces of the last cells asked for are kept per thread (a small direct-mapped
// cache): the walks of the mesher start again and again in the few cells around a new sample.
std::span<const CellPlane> Skin::Impl::planes(const Skin& skin, MixedCell c) const {
  struct Slot {
    std::uint64_t skin = 0;  // Impl::id; 0 is no Skin's
    MixedCell cell;
    std::vector<CellPlane> planes;
  };
  static constexpr std::size_t kSlots = 256;
  thread_local std::array<Slot, kSlots> cache;
  Slot& slot = cache[(c.index * 4u + c.dim) % kSlots];
  if (slot.skin != id || !(slot.cell == c)) {
    slot.planes.clear();
    compute_planes(skin, c, slot.planes);
    slot.cell = c;
    slot.skin = id;
  }
  return slot.planes;
}

template <class F>
void Skin::Impl::for_each_plane(const Skin& skin, MixedCell c, F&& fn) const {
  for (const CellPlane& p : planes(skin, c)) {
    if (!fn(p)) return;
  }
}

void Skin::Impl::compute_planes(const Skin& skin, MixedCell c, std::vector<CellPlane>& out) const {
  const Impl& m = *this;
  const Frame& f = m.frame(skin, c);
  const auto ids = skin.cell_spheres(c);
  const auto& sp = skin.spheres_;
  const double s = skin.s_;
  // Facets of delta_X: lambda_k(p) >= 0 with p = z + P_delta(x - z)/(1-s).
  if (c.dim >= 1) {
    Vec3 grads[4];
    if (c.dim == 3) {
      // Barycentric gradients of a tetrahedron from its facet normals.
      // Degree -1, from the scaled edges as the frame's dual basis.
      const Point3 p[4] = {sp[ids[0]].p, sp[ids[1]].p, sp[ids[2]].p, sp[ids[3]].p};
      const Vec3 edges[3] = {p[1] - p[0], p[2] - p[0], p[3] - p[0]};
      const int x = exponent_of(edges);
      const Vec3 e1 = ldexp(edges[0], -x), e2 = ldexp(edges[1], -x), e3 = ldexp(edges[2], -x);
      const double det = dot(e1, cross(e2, e3));
      grads[1] = ldexp(cross(e2, e3) / det, -x);
      grads[2] = ldexp(cross(e3, e1) / det, -x);
      grads[3] = ldexp(cross(e1, e2) / det, -x);
    } else {
      for (int a = 0; a < c.dim; ++a) grads[a + 1] = f.dual[a];
    }
    grads[0] = Vec3{};
    for (int a = 1; a <= c.dim; ++a) grads[0] = grads[0] - grads[a];
    const std::uint32_t* facet =
        &m.faces[c.dim][static_cast<std::size_t>(c.index) * static_cast<std::size_t>(c.dim + 1)];
    for (int k = 0; k <= c.dim; ++k) {
      const Vec3 gk = grads[k];
      const double len = norm(gk);
      const double lz = (k == 0 ? 1.0 : 0.0) + dot(gk, f.z - f.v0);  // lambda_k(z_X)
      const Vec3 n = gk / len;
      // signed distance of x to the face: ((1-s) lambda_k(z) + g.(x - z)) / |g|
      out.push_back(CellPlane{n, (1 - s) * lz / len - dot(n, f.z - Point3{}),
                              MixedCell{static_cast<std::uint8_t>(c.dim - 1), facet[k]}});
    }
  }
  // Link vertices: pi_j(q) - pi_i(q) >= 0 with q = z + P_nu(x - z)/s.
  if (c.dim <= 2) {
    const Impl::Cofaces& cf = m.cofaces[c.dim];
    const WeightedPoint& bi = sp[ids[0]];
    for (std::uint32_t k = cf.offset[c.index]; k < cf.offset[c.index + 1]; ++k) {
      const WeightedPoint& bj = sp[cf.entry[k].link];
      const Vec3 dij = bi.p - bj.p;
      const Vec3 u = dij - f.delta_part(dij);
      const double len = norm(u);
      const double g = squared_distance(f.z, bj.p) - bj.w - f.w;  // pi_j(z) - w_X
      const Vec3 n = u / len;
      out.push_back(CellPlane{n, s * g / (2 * len) - dot(n, f.z - Point3{}),
                              MixedCell{static_cast<std::uint8_t>(c.dim + 1), cf.entry[k].cell}});
    }
  }
}

void Skin::planes(MixedCell c, std::vector<CellPlane>& out) const {
  out.clear();
  impl_->for_each_plane(*this, c, [&](const CellPlane& p) {
    out.push_back(p);
    return true;
  });
}

double Skin::margin(MixedCell c, const Point3& x, double floor) const {
  double best = kInf;
  impl_->for_each_plane(*this, c, [&](const CellPlane& p) {
    best = std::min(best, dot(p.n, x - Point3{}) + p.c);
    return best >= floor;
  });
  return best;
}

std::vector<MixedCell> Skin::neighbours(MixedCell c) const {
  std::vector<CellPlane> buf;
  planes(c, buf);
  std::vector<MixedCell> out;
  out.reserve(buf.size());
  for (const CellPlane& p : buf) out.push_back(p.across);
  return out;
}

// ---------------------------------------------------------------------------------------
// Location

MixedCell Skin::locate(const Point3& x) const { return locate(x, MixedCell{}); }

MixedCell Skin::locate(const Point3& x, MixedCell hint) const {
  const Impl& m = *impl_;
  if (m.grid.empty() || !std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
    return {};
  m.n_locate.fetch_add(1, std::memory_order_relaxed);
  const bool usable = hint.valid() && hint.dim < 4 && hint.index < alpha_->counts()[hint.dim];
  MixedCell cur = usable ? hint : MixedCell{0, m.grid[m.bucket(x)]};
  std::uint64_t rng = 0x9e3779b97f4a7c15ull;
  for (int step = 0; step < tolerance::kMaxSteps; ++step) {
    double worst = -m.tol;
    MixedCell pick;
    std::size_t violated = 0;
    const bool greedy = step < tolerance::kGreedySteps;
    m.for_each_plane(*this, cur, [&](const CellPlane& p) {
      const double v = dot(p.n, x - Point3{}) + p.c;
      if (v < -m.tol) {
        ++violated;
        if (greedy) {
          if (v < worst) {
            worst = v;
            pick = p.across;
          }
        } else {
          // Reservoir choice among the violated half-spaces: a stochastic walk.
          rng ^= rng << 13;
          rng ^= rng >> 7;
          rng ^= rng << 17;
          if (rng % violated == 0) pick = p.across;
        }
      }
      return true;
    });
    if (!pick.valid()) {
      m.n_steps.fetch_add(static_cast<std::size_t>(step), std::memory_order_relaxed);
      return cur;
    }
    if (step == tolerance::kGreedySteps) m.n_stochastic.fetch_add(1, std::memory_order_relaxed);
    cur = pick;
  }
  // Fall back to every cell: the one x violates least.
  m.n_brute.fetch_add(1, std::memory_order_relaxed);
  MixedCell best;
  double best_margin = -kInf;
  const auto counts = alpha_->counts();
  for (std::uint8_t d = 0; d < 4; ++d) {
    for (std::uint32_t i = 0; i < counts[d]; ++i) {
      const double mg = margin({d, i}, x);
      if (mg > best_margin) {
        best_margin = mg;
        best = {d, i};
      }
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------
// Values

// The quadric of c at x and its gradient: with r = x - z_X split into its delta and nu parts,
// Q = |r_nu|^2 - s/(1-s) |r_delta|^2 + s w_X and grad Q = 2 r_nu - 2s/(1-s) r_delta.
double Skin::value_gradient_in(MixedCell c, const Point3& x, Vec3* gradient) const {
  const Impl::Frame& f = impl_->frame(*this, c);
  const Vec3 r = x - f.z;
  const Vec3 rd = f.delta_part(r);
  const Vec3 rn = r - rd;
  const double k = s_ / (1 - s_);
  if (gradient) *gradient = 2.0 * rn - (2 * k) * rd;
  return squared_norm(rn) - k * squared_norm(rd) + s_ * f.w;
}

double Skin::value_in(MixedCell c, const Point3& x) const {
  return value_gradient_in(c, x, nullptr);
}

Vec3 Skin::gradient_in(MixedCell c, const Point3& x) const {
  Vec3 g;
  value_gradient_in(c, x, &g);
  return g;
}

double Skin::value(const Point3& x) const {
  const MixedCell c = locate(x);
  if (c.valid()) return value_in(c, x);
  return impl_->grid.empty() ? kInf : std::numeric_limits<double>::quiet_NaN();
}

Vec3 Skin::gradient(const Point3& x) const {
  const MixedCell c = locate(x);
  return c.valid() ? gradient_in(c, x) : Vec3{};
}

Vec3 Skin::normal(const Point3& x) const {
  const Vec3 g = gradient(x);
  const double len = norm(g);
  return len > 0 ? g / len : Vec3{};
}

Vec3 Skin::normal_in(MixedCell c, const Point3& x) const {
  const Vec3 g = gradient_in(c, x);
  const double len = norm(g);
  return len > 0 ? g / len : Vec3{};
}

double Skin::local_length_scale_in(MixedCell c, const Point3& x) const {
  const Impl::Frame& f = impl_->frame(*this, c);
  const Vec3 r = x - f.z;
  if (s_ == 0.5 || c.dim == 0 || c.dim == 3) return norm(r);
  // The level set of Q through x: its shape operator is the Hessian 2A restricted to the
  // tangent plane, over |grad Q| = |2Ay|.
  const PatchQuadric q = quadric(c);
  const Vec3 rd = q.delta_part(r);
  const Vec3 grad = (2 / (1 - s_)) * rd - (2 / s_) * (r - rd);
  const double gl = norm(grad);
  if (gl == 0) return 0;
  const auto e = tangent_eigenvalues(q, s_, grad / gl);
  const double kmax = 2 * std::max(std::abs(e[0]), std::abs(e[1])) / gl;
  return kmax > 0 ? 1 / kmax : kInf;
}

std::array<double, 2> tangent_eigenvalues(const PatchQuadric& q, double shrink, Vec3 n) {
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 t1 = cross(n, helper);
  t1 = t1 / norm(t1);
  const Vec3 t2 = cross(n, t1);
  auto form = [&](Vec3 u, Vec3 v) {
    const Vec3 ud = q.delta_part(u);
    return dot(ud, v) / (1 - shrink) - dot(u - ud, v) / shrink;
  };
  const double m11 = form(t1, t1), m12 = form(t1, t2), m22 = form(t2, t2);
  const double mean = (m11 + m22) / 2;
  const double disc = std::sqrt(std::max(0.0, (m11 - m22) * (m11 - m22) / 4 + m12 * m12));
  return {mean - disc, mean + disc};
}

double Skin::local_length_scale(const Point3& x) const {
  const MixedCell c = locate(x);
  return c.valid() ? local_length_scale_in(c, x) : 0;
}

// ---------------------------------------------------------------------------------------
// Body components

std::uint32_t Skin::power_nearest(const Point3& x, std::uint32_t start) const {
  const Impl& m = *impl_;
  std::uint32_t cur = start;
  double best = power_distance(x, spheres_[cur]);
  for (;;) {
    const std::uint32_t v = m.vertex_of_sphere[cur];
    std::uint32_t next = cur;
    const Impl::Cofaces& cf = m.cofaces[0];
    for (std::uint32_t k = cf.offset[v]; k < cf.offset[v + 1]; ++k) {
      const std::uint32_t j = cf.entry[k].link;
      const double p = power_distance(x, spheres_[j]);
      if (p < best) {
        best = p;
        next = j;
      }
    }
    if (next == cur) return cur;
    cur = next;
  }
}

std::uint32_t Skin::body_component(const Point3& x) const { return body_component_near(x, {}); }

std::uint32_t Skin::nearest_sphere(const Point3& x) const { return nearest_sphere(x, {}); }

std::uint32_t Skin::nearest_sphere(const Point3& x, MixedCell hint) const {
  const MixedCell c = locate(x, hint);
  return c.valid() ? power_nearest(x, cell_spheres(c)[0]) : kNone;
}

std::uint32_t Skin::body_component_near(const Point3& x, MixedCell hint) const {
  const MixedCell c = locate(x, hint);
  if (!c.valid()) return kNone;
  const std::uint32_t j = power_nearest(x, cell_spheres(c)[0]);
  if (power_distance(x, spheres_[j]) > 0) return kNone;
  return topology_.component[j];
}

std::size_t Skin::bytes() const {
  const Impl& m = *impl_;
  std::size_t b = spheres_.capacity() * sizeof(WeightedPoint) + rt_->bytes() + alpha_->bytes();
  for (int d = 0; d < 4; ++d) {
    b += m.centre[static_cast<std::size_t>(d)].capacity() * sizeof(Point3) +
         m.weight[static_cast<std::size_t>(d)].capacity() * sizeof(double) +
         m.faces[static_cast<std::size_t>(d)].capacity() * sizeof(std::uint32_t);
  }
  for (const auto& cf : m.cofaces)
    b += cf.offset.capacity() * sizeof(std::uint32_t) + cf.entry.capacity() * sizeof(Impl::Link);
  b += m.vertex_of_sphere.capacity() * sizeof(std::uint32_t) +
       m.grid.capacity() * sizeof(std::uint32_t);
  for (const auto& k : dual_.member) b += k.capacity();
  b += topology_.component.capacity() * sizeof(std::uint32_t);
  for (const auto& v : topology_.voids) b += v.tetrahedra.capacity() * sizeof(std::uint32_t);
  return b;
}

SkinStats Skin::stats() const {
  const Impl& m = *impl_;
  return {m.n_locate.load(std::memory_order_relaxed), m.n_steps.load(std::memory_order_relaxed),
          m.n_stochastic.load(std::memory_order_relaxed),
          m.n_brute.load(std::memory_order_relaxed)};
}

}  // namespace skinmesh::skin
