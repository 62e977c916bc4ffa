// SPDX-License-Identifier: MIT
#include "support/tet_oracle.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "support/gmp_oracle.hpp"

namespace skinmesh::test {
namespace {

using LD = long double;
using Tri = std::array<std::uint32_t, 3>;
using tet::TetMesh;

constexpr LD kEps = std::numeric_limits<LD>::epsilon();

std::string str(std::size_t i) { return std::to_string(i); }
std::string tri_str(const Tri& t) {
  std::string s = "(";  // appended, not "(" + ...: GCC 12's -Wrestrict misfires on that
  s += str(t[0]);
  s += ", ";
  s += str(t[1]);
  s += ", ";
  s += str(t[2]);
  s += ")";
  return s;
}
std::string tet_str(const TetMesh& m, std::size_t t) {
  const auto& c = m.tets[t];
  return "tetrahedron " + str(t) + " (" + str(c[0]) + ", " + str(c[1]) + ", " + str(c[2]) + ", " +
         str(c[3]) + "; region " + str(m.tet_region[t]) + ")";
}

Sign sign_ld(LD x) { return x > 0 ? Sign::kPositive : (x < 0 ? Sign::kNegative : Sign::kZero); }

// ---- exact signs: a long double filter, gmp_oracle below it ---------------------------------
//
// Each entry is a difference of doubles (one rounding: relative error <= eps) or a lifted
// term (a few roundings, relative to the sum of the magnitudes of its parts); the determinant
// then adds three or four products and a handful of sums. Its error is below 40 eps times the
// permanent of the magnitudes; the filter trusts it beyond 256 eps (and never at zero).

}  // namespace

Sign exact_orient3d(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3* p[3] = {&b, &c, &d};
  LD m[3][3], am[3][3];
  for (int i = 0; i < 3; ++i) {
    m[i][0] = static_cast<LD>(p[i]->x) - static_cast<LD>(a.x);
    m[i][1] = static_cast<LD>(p[i]->y) - static_cast<LD>(a.y);
    m[i][2] = static_cast<LD>(p[i]->z) - static_cast<LD>(a.z);
    for (int j = 0; j < 3; ++j) am[i][j] = std::fabs(m[i][j]);
  }
  const LD det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const LD perm = am[0][0] * (am[1][1] * am[2][2] + am[1][2] * am[2][1]) +
                  am[0][1] * (am[1][0] * am[2][2] + am[1][2] * am[2][0]) +
                  am[0][2] * (am[1][0] * am[2][1] + am[1][1] * am[2][0]);
  if (std::fabs(det) > 256 * kEps * perm) return sign_ld(det);
  return oracle::orient3d(a, b, c, d);
}

// -sign det of the 5 x 5 rows (1, p, |p|^2 - w): subtracting e's row and then 2 e.(p - e) (a
// combination of the coordinate columns) from the lifts leaves det of the 4 x 4 rows
// (p_i - e, |p_i - e|^2 - w_i + w_e), the cofactor of e's 1.
Sign exact_power_test(const WeightedPoint& a, const WeightedPoint& b, const WeightedPoint& c,
                      const WeightedPoint& d, const WeightedPoint& e) {
  const WeightedPoint* p[4] = {&a, &b, &c, &d};
  LD m[4][4], am[4][4];
  for (int i = 0; i < 4; ++i) {
    m[i][0] = static_cast<LD>(p[i]->p.x) - static_cast<LD>(e.p.x);
    m[i][1] = static_cast<LD>(p[i]->p.y) - static_cast<LD>(e.p.y);
    m[i][2] = static_cast<LD>(p[i]->p.z) - static_cast<LD>(e.p.z);
    const LD sq = m[i][0] * m[i][0] + m[i][1] * m[i][1] + m[i][2] * m[i][2];
    m[i][3] = sq - static_cast<LD>(p[i]->w) + static_cast<LD>(e.w);
    for (int j = 0; j < 3; ++j) am[i][j] = std::fabs(m[i][j]);
    am[i][3] = sq + std::fabs(static_cast<LD>(p[i]->w)) + std::fabs(static_cast<LD>(e.w));
  }
  // Laplace expansion along columns (0, 1).
  const auto s = [&](const LD(&x)[4][4], int i, int j, bool abs) {
    return abs ? x[i][0] * x[j][1] + x[j][0] * x[i][1] : x[i][0] * x[j][1] - x[j][0] * x[i][1];
  };
  const auto t = [&](const LD(&x)[4][4], int i, int j, bool abs) {
    return abs ? x[i][2] * x[j][3] + x[j][2] * x[i][3] : x[i][2] * x[j][3] - x[j][2] * x[i][3];
  };
  const LD det = s(m, 0, 1, false) * t(m, 2, 3, false) - s(m, 0, 2, false) * t(m, 1, 3, false) +
                 s(m, 0, 3, false) * t(m, 1, 2, false) + s(m, 1, 2, false) * t(m, 0, 3, false) -
                 s(m, 1, 3, false) * t(m, 0, 2, false) + s(m, 2, 3, false) * t(m, 0, 1, false);
  const LD perm = s(am, 0, 1, true) * t(am, 2, 3, true) + s(am, 0, 2, true) * t(am, 1, 3, true) +
                  s(am, 0, 3, true) * t(am, 1, 2, true) + s(am, 1, 2, true) * t(am, 0, 3, true) +
                  s(am, 1, 3, true) * t(am, 0, 2, true) + s(am, 2, 3, true) * t(am, 0, 1, true);
  if (std::fabs(det) > 256 * kEps * perm) return -sign_ld(det);
  return oracle::power_test(a, b, c, d, e);
}

namespace {

// ---- exact integers: every coordinate times one power of two --------------------------------

struct Dyadic {
  std::int64_t m = 0;  // x = m 2^e, m odd (or x = 0)
  int e = 0;
};

Dyadic decompose(double x) {
  if (x == 0.0) return {};
  int e = 0;
  const double f = std::frexp(x, &e);
  auto m = static_cast<std::int64_t>(std::ldexp(f, 53));
  e -= 53;
  const int tz = std::countr_zero(static_cast<std::uint64_t>(m < 0 ? -m : m));
  return {m / (std::int64_t{1} << tz), e + tz};
}

// positions[i] = P[i] 2^E with integer P (E the least exponent of any coordinate's last bit).
struct IntPoints {
  std::vector<std::array<mpz_class, 3>> p;
  int e = 0;
};

IntPoints integer_points(const std::vector<Point3>& positions) {
  std::vector<std::array<Dyadic, 3>> d(positions.size());
  int e_min = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    d[i] = {decompose(positions[i].x), decompose(positions[i].y), decompose(positions[i].z)};
    for (const Dyadic& x : d[i])
      if (x.m != 0) e_min = std::min(e_min, x.e);
  }
  if (e_min == std::numeric_limits<int>::max()) e_min = 0;
  IntPoints out;
  out.e = e_min;
  out.p.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      mpz_class& r = out.p[i][k];
      mpz_set_si(r.get_mpz_t(), static_cast<long>(d[i][k].m));
      if (d[i][k].m != 0)
        mpz_mul_2exp(r.get_mpz_t(), r.get_mpz_t(), static_cast<mp_bitcnt_t>(d[i][k].e - e_min));
    }
  }
  return out;
}

// x y z of three integer vectors: det of the rows x, y, z.
void triple(mpz_class& out, const std::array<mpz_class, 3>& x, const std::array<mpz_class, 3>& y,
            const std::array<mpz_class, 3>& z, mpz_class& tmp) {
  out = 0;
  tmp = y[1] * z[2] - y[2] * z[1];
  out += x[0] * tmp;
  tmp = y[2] * z[0] - y[0] * z[2];
  out += x[1] * tmp;
  tmp = y[0] * z[1] - y[1] * z[0];
  out += x[2] * tmp;
}

// sum * 2^(power * E) / 6, rounded once.
double scaled_sixth(const mpz_class& sum, int e, int power) {
  mpq_class q(sum, 6);
  const long shift = static_cast<long>(e) * power;
  if (shift >= 0) {
    mpz_mul_2exp(q.get_num_mpz_t(), q.get_num_mpz_t(), static_cast<mp_bitcnt_t>(shift));
  } else {
    mpz_mul_2exp(q.get_den_mpz_t(), q.get_den_mpz_t(), static_cast<mp_bitcnt_t>(-shift));
  }
  q.canonicalize();
  return q.get_d();
}

// ---- the triangles of the tetrahedra ---------------------------------------------------------

Tri sorted(Tri t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Face k of tetrahedron (a, b, c, d), opposite vertex k, oriented away from it (for a positive
// tetrahedron): (b, c, d), (a, d, c), (a, b, d), (a, c, b).
Tri outward_face(const std::array<std::uint32_t, 4>& c, int k) {
  switch (k) {
    case 0:
      return {c[1], c[2], c[3]};
    case 1:
      return {c[0], c[3], c[2]};
    case 2:
      return {c[0], c[1], c[3]};
    default:
      return {c[0], c[2], c[1]};
  }
}

struct Use {
  Tri key;  // sorted
  std::uint32_t tet;
  std::uint32_t apex;  // the vertex of the tetrahedron off the triangle
  int local;           // which face of the tetrahedron
};

std::vector<Use> triangle_uses(const TetMesh& m) {
  std::vector<Use> uses;
  uses.reserve(4 * m.tets.size());
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    for (int k = 0; k < 4; ++k) {
      uses.push_back({sorted(outward_face(m.tets[t], k)), static_cast<std::uint32_t>(t),
                      m.tets[t][static_cast<std::size_t>(k)], k});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
    return x.key != y.key ? x.key < y.key : x.tet < y.tet;
  });
  return uses;
}

// The range of `uses` with this key.
std::pair<std::size_t, std::size_t> uses_of(const std::vector<Use>& uses, const Tri& key) {
  const auto lo = std::lower_bound(uses.begin(), uses.end(), key,
                                   [](const Use& u, const Tri& k) { return u.key < k; });
  auto hi = lo;
  while (hi != uses.end() && hi->key == key) ++hi;
  return {static_cast<std::size_t>(lo - uses.begin()), static_cast<std::size_t>(hi - uses.begin())};
}

WeightedPoint weighted(const TetMesh& m, std::uint32_t v) {
  return {m.positions[v], m.weights.empty() ? 0.0 : m.weights[v]};
}

bool is_skin_marker(std::uint32_t marker) { return marker >= 1 && marker < tet::kBoxMarker; }
bool is_box_marker(std::uint32_t marker) {
  return marker >= tet::kBoxMarker && marker < tet::kBoxMarker + 6;
}

double coord(const Point3& p, int axis) { return axis == 0 ? p.x : (axis == 1 ? p.y : p.z); }

// ---- long double vectors for the quality measures -------------------------------------------

struct V {
  LD x = 0, y = 0, z = 0;
};
V sub(const Point3& p, const Point3& q) {
  return {static_cast<LD>(p.x) - static_cast<LD>(q.x), static_cast<LD>(p.y) - static_cast<LD>(q.y),
          static_cast<LD>(p.z) - static_cast<LD>(q.z)};
}
V operator-(const V& a, const V& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V operator+(const V& a, const V& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator*(LD s, const V& a) { return {s * a.x, s * a.y, s * a.z}; }
LD dotv(const V& a, const V& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V crossv(const V& a, const V& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
LD normv(const V& a) { return std::sqrt(dotv(a, a)); }

}  // namespace

// ---- the checks -----------------------------------------------------------------------------

std::string tets_positively_oriented(const TetMesh& m) {
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto& c = m.tets[t];
    const Sign s =
        exact_orient3d(m.positions[c[0]], m.positions[c[1]], m.positions[c[2]], m.positions[c[3]]);
    if (s != Sign::kPositive) {
      return tet_str(m, t) + (s == Sign::kZero ? " is flat" : " is negatively oriented");
    }
  }
  return {};
}

std::string tets_conform(const TetMesh& m) {
  const std::vector<Use> uses = triangle_uses(m);
  const bool with_box = std::any_of(m.kind.begin(), m.kind.end(),
                                    [](tet::VertexKind k) { return k == tet::VertexKind::kBox; }) ||
                        std::any_of(m.face_marker.begin(), m.face_marker.end(), is_box_marker);

  // 1. At most two tetrahedra per triangle, two on opposite sides; collect the boundary and
  //    interface triangles, and the outward boundary (used once) for the cycle check.
  std::vector<std::pair<Tri, std::size_t>> faces;  // sorted, with their index
  for (std::size_t f = 0; f < m.faces.size(); ++f) faces.push_back({sorted(m.faces[f]), f});
  std::sort(faces.begin(), faces.end());
  const auto face_of = [&](const Tri& key) -> const std::pair<Tri, std::size_t>* {
    const auto at =
        std::lower_bound(faces.begin(), faces.end(), std::pair<Tri, std::size_t>{key, 0});
    return at != faces.end() && at->first == key ? &*at : nullptr;
  };
  std::vector<Tri> boundary;
  // Per edge of the outward boundary: (min, max) and +1 / -1 as it runs up or down.
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, int>> edges;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    const Tri& k = uses[i].key;
    const auto& p = m.positions;
    if (j - i > 2) {
      return "triangle " + tri_str(k) + " belongs to " + str(j - i) + " tetrahedra (" +
             tet_str(m, uses[i].tet) + ", " + tet_str(m, uses[i + 1].tet) + ", " +
             tet_str(m, uses[i + 2].tet) + ")";
    }
    if (j - i == 2) {
      const Sign s0 = exact_orient3d(p[k[0]], p[k[1]], p[k[2]], p[uses[i].apex]);
      const Sign s1 = exact_orient3d(p[k[0]], p[k[1]], p[k[2]], p[uses[i + 1].apex]);
      if (s0 == Sign::kZero || s1 == Sign::kZero || s0 == s1) {
        return tet_str(m, uses[i].tet) + " and " + tet_str(m, uses[i + 1].tet) +
               " lie on the same side of their common triangle " + tri_str(k) + " (they overlap)";
      }
      if (m.tet_region[uses[i].tet] != m.tet_region[uses[i + 1].tet]) boundary.push_back(k);
    } else {
      boundary.push_back(k);
      const Tri f = outward_face(m.tets[uses[i].tet], uses[i].local);
      if (with_box) {
        const auto* at = face_of(k);
        const bool box = at != nullptr && is_box_marker(m.face_marker[at->second]);
        if (!box) {
          return "triangle " + tri_str(k) + " of " + tet_str(m, uses[i].tet) +
                 " has no tetrahedron on its other side but is not a box face (with a box, the "
                 "box is the hull)";
        }
      }
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t u = f[static_cast<std::size_t>(e)],
                            v = f[static_cast<std::size_t>((e + 1) % 3)];
        edges.push_back({{std::min(u, v), std::max(u, v)}, u < v ? 1 : -1});
      }
    }
    i = j;
  }
  // The boundary of a sum of tetrahedra is a cycle: every directed edge meets its reverse.
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int sum = 0;
    while (j < edges.size() && edges[j].first == edges[i].first) sum += edges[j++].second;
    if (sum != 0) {
      return "the triangles used by one tetrahedron do not close up at edge (" +
             str(edges[i].first.first) + ", " + str(edges[i].first.second) + ")";
    }
    i = j;
  }

  // 2. They are exactly the faces, each once.
  for (std::size_t f = 1; f < faces.size(); ++f) {
    if (faces[f].first == faces[f - 1].first) {
      return "faces " + str(faces[f - 1].second) + " and " + str(faces[f].second) +
             " are the same triangle " + tri_str(faces[f].first);
    }
  }
  std::sort(boundary.begin(), boundary.end());
  {
    std::size_t a = 0, b = 0;
    while (a < boundary.size() || b < faces.size()) {
      if (b == faces.size() || (a < boundary.size() && boundary[a] < faces[b].first)) {
        const auto [lo, hi] = uses_of(uses, boundary[a]);
        return "triangle " + tri_str(boundary[a]) + " of " + tet_str(m, uses[lo].tet) +
               (hi - lo == 1 ? " (no tetrahedron on its other side)"
                             : " (between regions " + str(m.tet_region[uses[lo].tet]) + " and " +
                                   str(m.tet_region[uses[lo + 1].tet]) + ")") +
               " is not among the faces";
      }
      if (a == boundary.size() || faces[b].first < boundary[a]) {
        const auto [lo, hi] = uses_of(uses, faces[b].first);
        return "face " + str(faces[b].second) + " " + tri_str(m.faces[faces[b].second]) +
               " (marker " + str(m.face_marker[faces[b].second]) + ") is " +
               (hi == lo ? "no triangle of a tetrahedron"
                         : "inside region " + str(m.tet_region[uses[lo].tet]));
      }
      ++a;
      ++b;
    }
  }

  // 3. Markers and orientations.
  Point3 lo = m.positions.empty() ? Point3{} : m.positions[0], hi = lo;
  for (const Point3& p : m.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Tri& t = m.faces[f];
    const std::uint32_t marker = m.face_marker[f];
    const std::string name = "face " + str(f) + " " + tri_str(t) + " (marker " + str(marker) + ")";
    const auto [ulo, uhi] = uses_of(uses, sorted(t));
    std::size_t inner = uhi;  // the tetrahedron its normal must point away from
    if (is_skin_marker(marker)) {
      for (std::size_t u = ulo; u < uhi; ++u)
        if (m.tet_region[uses[u].tet] == tet::kBodyRegion) inner = u;
      if (inner == uhi) return name + " is a skin face without a body (region 1) tetrahedron";
    } else if (is_box_marker(marker)) {
      if (uhi - ulo != 1) return name + " is a box face with tetrahedra on both sides";
      inner = ulo;
      const int axis = static_cast<int>(marker - tet::kBoxMarker) / 2;
      const double plane = (marker - tet::kBoxMarker) % 2 == 0 ? coord(lo, axis) : coord(hi, axis);
      for (const std::uint32_t v : t) {
        if (coord(m.positions[v], axis) != plane)
          return name + " has vertex " + str(v) + " off its box plane";
      }
    } else {
      return name + " has a marker that is neither a skin component's nor a box face's";
    }
    const auto& p = m.positions;
    if (exact_orient3d(p[t[0]], p[t[1]], p[t[2]], p[uses[inner].apex]) != Sign::kNegative) {
      return name + " is not oriented away from " + tet_str(m, uses[inner].tet);
    }
  }

  // 4. Each skin component's faces closed, and the box's (every edge on an even number of
  //    them: the skin separates, the box encloses), and each box plane covered once.
  std::vector<std::pair<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>>> face_edges;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Tri& t = m.faces[f];
    const std::uint32_t group = is_box_marker(m.face_marker[f]) ? 0 : m.face_marker[f];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = t[static_cast<std::size_t>(e)],
                          v = t[static_cast<std::size_t>((e + 1) % 3)];
      face_edges.push_back({group, {std::min(u, v), std::max(u, v)}});
    }
  }
  std::sort(face_edges.begin(), face_edges.end());
  for (std::size_t i = 0; i < face_edges.size();) {
    std::size_t j = i;
    while (j < face_edges.size() && face_edges[j] == face_edges[i]) ++j;
    if ((j - i) % 2 != 0) {
      const auto [group, e] = face_edges[i];
      return "edge (" + str(e.first) + ", " + str(e.second) + ") is on " + str(j - i) +
             (group == 0 ? " box faces" : " faces of marker " + str(group)) +
             " (an odd number: they are not closed)";
    }
    i = j;
  }
  if (std::any_of(m.face_marker.begin(), m.face_marker.end(), is_box_marker)) {
    const IntPoints ip = integer_points(m.positions);
    std::size_t ilo[3] = {0, 0, 0}, ihi[3] = {0, 0, 0};
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      for (int k = 0; k < 3; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        if (ip.p[v][kk] < ip.p[ilo[k]][kk]) ilo[k] = v;
        if (ip.p[v][kk] > ip.p[ihi[k]][kk]) ihi[k] = v;
      }
    }
    mpz_class area[6], tmp;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      if (!is_box_marker(m.face_marker[f])) continue;
      const std::uint32_t face = m.face_marker[f] - tet::kBoxMarker;
      const auto k = static_cast<std::size_t>(face / 2), u = (k + 1) % 3, v = (k + 2) % 3;
      const auto& a = ip.p[m.faces[f][0]];
      const auto& b = ip.p[m.faces[f][1]];
      const auto& c = ip.p[m.faces[f][2]];
      // Component k of (b - a) x (c - a): twice the area projected along axis k, signed.
      tmp = (b[u] - a[u]) * (c[v] - a[v]) - (b[v] - a[v]) * (c[u] - a[u]);
      area[face] += tmp;
    }
    static const char* kNames[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
    for (std::size_t face = 0; face < 6; ++face) {
      const std::size_t k = face / 2, u = (k + 1) % 3, v = (k + 2) % 3;
      mpz_class want =
          2 * (ip.p[ihi[u]][u] - ip.p[ilo[u]][u]) * (ip.p[ihi[v]][v] - ip.p[ilo[v]][v]);
      if (face % 2 == 0) want = -want;
      if (area[face] != want) {
        return std::string("the ") + kNames[face] +
               " box faces do not cover their rectangle once (area " +
               std::to_string(scaled_sixth(area[face] * 3, ip.e, 2)) + " of " +
               std::to_string(scaled_sixth(want * 3, ip.e, 2)) + ")";
      }
    }
  }
  return {};
}

std::string boundary_is_surface(const TetMesh& m, const mesh::SurfaceMesh& s) {
  const std::size_t n = s.vertex_count();
  if (m.vertex_count() < n) return "the tet mesh has fewer vertices than the surface";
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    if (i < n) {
      const Point3& a = m.positions[i];
      const Point3& b = s.positions[i];
      if (std::bit_cast<std::uint64_t>(a.x) != std::bit_cast<std::uint64_t>(b.x) ||
          std::bit_cast<std::uint64_t>(a.y) != std::bit_cast<std::uint64_t>(b.y) ||
          std::bit_cast<std::uint64_t>(a.z) != std::bit_cast<std::uint64_t>(b.z)) {
        return "vertex " + str(i) + " is not the surface's vertex " + str(i);
      }
      if (m.kind[i] != tet::VertexKind::kSkin) return "vertex " + str(i) + " is not of kind kSkin";
    } else if (m.kind[i] == tet::VertexKind::kSkin) {
      return "vertex " + str(i) + " is of kind kSkin but not a surface vertex";
    }
  }
  // Canonical rotation: the least vertex first, the cyclic order kept.
  const auto rotated = [](const Tri& t) {
    const std::size_t k =
        static_cast<std::size_t>(std::min_element(t.begin(), t.end()) - t.begin());
    return Tri{t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  };
  std::vector<std::pair<Tri, std::size_t>> skin, surf;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (is_skin_marker(m.face_marker[f])) skin.push_back({rotated(m.faces[f]), f});
  for (std::size_t t = 0; t < s.triangle_count(); ++t) surf.push_back({rotated(s.triangles[t]), t});
  std::sort(skin.begin(), skin.end());
  std::sort(surf.begin(), surf.end());
  std::size_t a = 0, b = 0;
  while (a < skin.size() || b < surf.size()) {
    if (b == surf.size() || (a < skin.size() && skin[a].first < surf[b].first)) {
      const Tri& t = skin[a].first;
      const bool reversed = std::binary_search(
          surf.begin(), surf.end(), std::pair<Tri, std::size_t>{rotated({t[0], t[2], t[1]}), 0},
          [](const auto& x, const auto& y) { return x.first < y.first; });
      return "skin face " + str(skin[a].second) + " " + tri_str(m.faces[skin[a].second]) +
             (reversed ? " is a surface triangle turned over" : " is no surface triangle");
    }
    if (a == skin.size() || surf[b].first < skin[a].first) {
      return "surface triangle " + str(surf[b].second) + " " +
             tri_str(s.triangles[surf[b].second]) + " is no skin face (or is turned over)";
    }
    if (s.has_component()) {
      const std::uint32_t want = tet::skin_marker(s.component[s.triangles[surf[b].second][0]]);
      if (m.face_marker[skin[a].second] != want) {
        return "skin face " + str(skin[a].second) + " has marker " +
               str(m.face_marker[skin[a].second]) + ", its surface component's is " + str(want);
      }
    }
    ++a;
    ++b;
  }
  return {};
}

std::string locally_regular(const TetMesh& m) {
  const std::vector<Use> uses = triangle_uses(m);
  for (std::size_t i = 0; i + 1 < uses.size(); ++i) {
    if (uses[i].key != uses[i + 1].key) continue;
    const auto& c = m.tets[uses[i].tet];
    const WeightedPoint a = weighted(m, c[0]), b = weighted(m, c[1]), cc = weighted(m, c[2]),
                        d = weighted(m, c[3]), e = weighted(m, uses[i + 1].apex);
    const Sign orient = exact_orient3d(a.p, b.p, cc.p, d.p);
    if (orient * exact_power_test(a, b, cc, d, e) == Sign::kPositive) {
      return "vertex " + str(uses[i + 1].apex) + " of " + tet_str(m, uses[i + 1].tet) +
             " is closer than orthogonal to the orthosphere of " + tet_str(m, uses[i].tet) +
             " across their triangle " + tri_str(uses[i].key) +
             (m.weights.empty() ? " (Delaunay)" : " (weighted)");
    }
  }
  return {};
}

std::map<std::uint32_t, double> region_volumes(const TetMesh& m) {
  const IntPoints ip = integer_points(m.positions);
  std::map<std::uint32_t, mpz_class> sums;
  mpz_class det, tmp;
  std::array<mpz_class, 3> u, v, w;
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const auto& c = m.tets[t];
    for (std::size_t k = 0; k < 3; ++k) {
      u[k] = ip.p[c[1]][k] - ip.p[c[0]][k];
      v[k] = ip.p[c[2]][k] - ip.p[c[0]][k];
      w[k] = ip.p[c[3]][k] - ip.p[c[0]][k];
    }
    triple(det, u, v, w, tmp);
    sums[m.tet_region[t]] += det;
  }
  std::map<std::uint32_t, double> out;
  for (const auto& [region, sum] : sums) out[region] = scaled_sixth(sum, ip.e, 3);
  return out;
}

double enclosed_volume_by_faces(const TetMesh& m, const std::set<std::uint32_t>& markers) {
  const IntPoints ip = integer_points(m.positions);
  mpz_class sum, det, tmp;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (!markers.contains(m.face_marker[f])) continue;
    const auto& t = m.faces[f];
    triple(det, ip.p[t[0]], ip.p[t[1]], ip.p[t[2]], tmp);
    sum += det;
  }
  return scaled_sixth(sum, ip.e, 3);
}

long double radius_edge(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const V u = sub(b, a), v = sub(c, a), w = sub(d, a);
  const LD den = 2 * dotv(u, crossv(v, w));
  if (den == 0) return std::numeric_limits<LD>::infinity();
  const V num = dotv(u, u) * crossv(v, w) + dotv(v, v) * crossv(w, u) + dotv(w, w) * crossv(u, v);
  const LD r = normv(num) / std::fabs(den);
  const LD l = std::min({normv(u), normv(v), normv(w), normv(v - u), normv(w - u), normv(w - v)});
  const LD q = r / l;
  return std::isfinite(q) ? q : std::numeric_limits<LD>::infinity();
}

long double min_dihedral_deg(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const Point3* p[4] = {&a, &b, &c, &d};
  LD best = 180;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      int k = -1, l = -1;
      for (int x = 0; x < 4; ++x)
        if (x != i && x != j) (k < 0 ? k : l) = x;
      const V e = sub(*p[j], *p[i]);
      const LD ee = dotv(e, e);
      const V x = sub(*p[k], *p[i]), y = sub(*p[l], *p[i]);
      const V xp = x - (dotv(x, e) / ee) * e, yp = y - (dotv(y, e) / ee) * e;
      const LD ang = std::atan2(normv(crossv(xp, yp)), dotv(xp, yp)) * 180 / std::numbers::pi_v<LD>;
      best = std::min(best, ang);
    }
  }
  return best;
}

}  // namespace skinmesh::test
