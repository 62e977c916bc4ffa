// SPDX-License-Identifier: MIT
// The alpha complex, the dual complex K_0, its voids and Betti numbers, against independent
// oracles: the direct minimization of the power distance over each power cell (exact, GMP),
// Betti numbers by ranks of boundary matrices over GF(2), the ball-overlap graph decided
// exactly, and configurations whose topology is known from geometry.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "skinmesh/delaunay/alpha_complex.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/base/union_find.hpp"
#include "support/alpha_members.hpp"
#include "support/gmp_oracle.hpp"
#include "support/power_cell_oracle.hpp"
#include "support/test_random.hpp"
#include "support/z2_homology.hpp"

namespace skinmesh::delaunay {
namespace {

using test::Rng;

struct Built {
  RegularTriangulation rt;
  AlphaComplex ac;
  explicit Built(const std::vector<WeightedPoint>& s) : rt(), ac((rt.insert_all(s), rt)) {}
};

WeightedPoint ball(double x, double y, double z, double r) { return {{x, y, z}, r * r}; }

std::vector<WeightedPoint> cube_corners(double r) {
  std::vector<WeightedPoint> s;
  for (int i = 0; i < 8; ++i) s.push_back(ball(i & 1, (i >> 1) & 1, (i >> 2) & 1, r));
  return s;
}

// n balls of radius r on the sphere of radius big_r about c (a Fibonacci lattice).
void add_shell(std::vector<WeightedPoint>& s, Point3 c, double big_r, int n, double r) {
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1 - 2 * (i + 0.5) / n, rad = std::sqrt(1 - y * y), t = golden * i;
    s.push_back(
        ball(c.x + big_r * rad * std::cos(t), c.y + big_r * y, c.z + big_r * rad * std::sin(t), r));
  }
}

// Components of the union of the balls: union-find over the pairs of closed balls that meet
// (decided exactly).
long long overlap_components(const std::vector<WeightedPoint>& s) {
  base::UnionFind uf(s.size());
  for (std::uint32_t i = 0; i < s.size(); ++i) {
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      if (test::oracle::closed_balls_meet(s[i], s[j])) uf.unite(i, j);
    }
  }
  std::set<std::uint32_t> roots;
  for (std::uint32_t i = 0; i < s.size(); ++i) roots.insert(uf.find(i));
  return static_cast<long long>(roots.size());
}

// The Betti numbers in force at alpha on a curve.
std::array<long long, 3> curve_at(const std::vector<BettiStep>& curve, double alpha) {
  std::array<long long, 3> b{};
  for (const BettiStep& st : curve) {
    if (st.alpha > alpha) break;
    b = st.betti;
  }
  return b;
}

// Betti numbers of K_0 by three routes that must agree: union-find + Euler (topology()), the
// incremental curve, and GF(2) ranks (small inputs). Also checks that K_0 is a complex.
std::array<long long, 3> checked_betti(const AlphaComplex& ac, bool z2 = true) {
  const Subcomplex k = ac.dual_complex();
  const Topology t = ac.topology(k);
  const auto m = test::members(ac, k);
  EXPECT_EQ(test::oracle::first_missing_face(m), "") << "K_0 is not closed under faces";
  EXPECT_EQ(t.euler, k.euler());
  EXPECT_EQ(t.betti[0] - t.betti[1] + t.betti[2], t.euler);
  const auto curve = ac.betti_curve();
  EXPECT_EQ(curve_at(curve, 0.0), t.betti) << "incremental Betti numbers at alpha = 0";
  if (z2) {
    const auto b = test::oracle::z2_betti(m);
    EXPECT_EQ((std::array{b[0], b[1], b[2]}), t.betti) << "GF(2) Betti numbers";
  }
  return t.betti;
}

using B = std::array<long long, 3>;

TEST(AlphaComplex, KnownTopologies) {
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 1)}).ac), (B{1, 0, 0}));
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 1), ball(3, 0, 0, 1)}).ac), (B{2, 0, 0}));
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 1), ball(1.5, 0, 0, 1)}).ac), (B{1, 0, 0}));
  // Tangent closed balls meet (an exact tie of the orthosphere weight).
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 1), ball(2, 0, 0, 1)}).ac), (B{1, 0, 0}));
  // Three balls in a row, the outer two meeting only through the middle one.
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 1), ball(1.8, 0, 0, 1), ball(3.6, 0, 0, 1)}).ac),
            (B{1, 0, 0}));
  {
    std::vector<WeightedPoint> ring;  // neighbours 0.518 apart overlap; the hole stays open
    for (int i = 0; i < 12; ++i) {
      const double a = 2 * std::numbers::pi * i / 12;
      ring.push_back(ball(std::cos(a), std::sin(a), 0, 0.35));
    }
    Built b(ring);
    EXPECT_EQ(b.ac.dimension(), 2);
    EXPECT_EQ(checked_betti(b.ac), (B{1, 1, 0}));
  }
  // Unit cube corners: 0.75 covers the face centres (0.707) but not the centre (0.866).
  EXPECT_EQ(checked_betti(Built(cube_corners(0.75)).ac), (B{1, 0, 1}));
  EXPECT_EQ(checked_betti(Built(cube_corners(0.45)).ac), (B{8, 0, 0}));
  EXPECT_EQ(checked_betti(Built(cube_corners(0.6)).ac), (B{1, 5, 0}));  // the 12 edges
  // A ball inside another is redundant; the union is one ball.
  EXPECT_EQ(checked_betti(Built({ball(0, 0, 0, 2), ball(0.5, 0, 0, 0.5)}).ac), (B{1, 0, 0}));
  // A solid cluster: a tetrahedron of big balls.
  EXPECT_EQ(checked_betti(
                Built({ball(0, 0, 0, 1), ball(1, 0, 0, 1), ball(0, 1, 0, 1), ball(0, 0, 1, 1)}).ac),
            (B{1, 0, 0}));
}

TEST(AlphaComplex, EmptyInput) {
  Built b({});
  EXPECT_EQ(b.ac.dimension(), -1);
  const Topology t = b.ac.topology(b.ac.dual_complex(), true);
  EXPECT_EQ(t.betti, (B{0, 0, 0}));
  EXPECT_TRUE(b.ac.betti_curve().empty());
}

TEST(AlphaComplex, HollowShellHasOneCavity) {
  std::vector<WeightedPoint> s;
  const Point3 c{1, 2, 3};
  add_shell(s, c, 5, 200, 1.0);
  Built b(s);
  EXPECT_EQ(checked_betti(b.ac, false), (B{1, 0, 1}));
  const Topology t = b.ac.topology(b.ac.dual_complex(), true);
  ASSERT_EQ(t.voids.size(), 2u);
  const Void& cavity = t.voids[0];
  EXPECT_TRUE(cavity.bounded);
  EXPECT_FALSE(t.voids[1].bounded);
  ASSERT_FALSE(cavity.tetrahedra.empty());
  ASSERT_TRUE(cavity.has_interior_point);
  // Inside the shell, and outside every ball.
  EXPECT_LT(std::sqrt(squared_distance(cavity.interior_point, c)), 5 - 1);
  for (const WeightedPoint& x : s) EXPECT_GT(power_distance(cavity.interior_point, x), 0);
  // The void of K is a polytope inside the sphere of centres.
  EXPECT_GT(cavity.volume, 0);
  EXPECT_LT(cavity.volume, 4.0 / 3.0 * std::numbers::pi * 125);
}

TEST(AlphaComplex, NestedShells) {
  std::vector<WeightedPoint> s;
  add_shell(s, {0, 0, 0}, 5, 200, 1.0);
  add_shell(s, {0, 0, 0}, 10, 800, 1.0);
  Built b(s);
  EXPECT_EQ(checked_betti(b.ac, false), (B{2, 0, 2}));
  const Topology t = b.ac.topology(b.ac.dual_complex(), true);
  ASSERT_EQ(t.voids.size(), 3u);
  // The largest cavity first: the one between the shells. Both points are inside the outer
  // shell; the smaller one's inside the inner shell.
  EXPECT_GT(t.voids[0].volume, t.voids[1].volume);
  EXPECT_LT(std::sqrt(squared_distance(t.voids[1].interior_point, {0, 0, 0})), 4);
  const double r0 = std::sqrt(squared_distance(t.voids[0].interior_point, {0, 0, 0}));
  EXPECT_GT(r0, 6);
  EXPECT_LT(r0, 9);
  for (std::size_t v = 0; v < 2; ++v) {
    for (const WeightedPoint& x : s) EXPECT_GT(power_distance(t.voids[v].interior_point, x), 0);
  }
}

// Random balls: centres in a box, radii scaled so the unions range from dust to one blob.
std::vector<WeightedPoint> random_balls(Rng& rng, std::size_t n, double rmax) {
  std::vector<WeightedPoint> s;
  for (std::size_t i = 0; i < n; ++i) {
    s.push_back(ball(rng.unit(), rng.unit(), rng.unit(), rng.uniform(0.2 * rmax, rmax)));
  }
  return s;
}

TEST(AlphaComplex, ComponentsMatchTheOverlapGraph) {
  Rng rng;
  for (int trial = 0; trial < 120; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(2, 150));
    const double spacing = 1.0 / std::cbrt(static_cast<double>(n));
    const auto s = random_balls(rng, n, rng.uniform(0.2, 1.2) * spacing);
    Built b(s);
    const auto betti = checked_betti(b.ac, n <= 60);
    ASSERT_EQ(betti[0], overlap_components(s)) << "trial " << trial << ", n = " << n;
  }
}

TEST(AlphaComplex, MembershipMatchesThePowerCellDefinition) {
  Rng rng;
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(1, 12));
    const auto s = random_balls(rng, n, rng.uniform(0.15, 0.7));
    Built b(s);
    const Subcomplex k = b.ac.dual_complex();
    auto check = [&](int dim, std::size_t i, std::span<const std::uint32_t> x) {
      const auto cell = test::oracle::power_cell_min(s, x);
      ASSERT_FALSE(cell.empty) << "a simplex of D_B with an empty power cell";
      EXPECT_EQ(k.member[static_cast<std::size_t>(dim)][i] != 0, cell.min_power <= 0)
          << "trial " << trial << " dim " << dim << " simplex " << i;
      const double oracle_birth = cell.min_power.get_d();
      EXPECT_NEAR(b.ac.births(dim)[i], oracle_birth, 1e-9 * (1 + std::abs(oracle_birth)))
          << "birth, trial " << trial << " dim " << dim;
      ++checked;
    };
    for (std::size_t i = 0; i < b.ac.vertices().size(); ++i)
      check(0, i, std::span(&b.ac.vertices()[i], 1));
    for (std::size_t i = 0; i < b.ac.edges().size(); ++i) check(1, i, b.ac.edges()[i]);
    for (std::size_t i = 0; i < b.ac.triangles().size(); ++i) check(2, i, b.ac.triangles()[i]);
    for (std::size_t i = 0; i < b.ac.tetrahedra().size(); ++i) check(3, i, b.ac.tetrahedra()[i]);
  }
  EXPECT_GT(checked, 1000);
}

TEST(AlphaComplex, DegenerateCubeMembershipMatchesTheDefinition) {
  // Co-spherical corners: the triangulation is the perturbed one; the power cells of the
  // simplices it picked are still non-empty, and membership follows the definition.
  for (const double r : {0.45, 0.5, 0.6, std::sqrt(0.5), 0.75, 0.8660254037844386, 0.9}) {
    const auto s = cube_corners(r);
    Built b(s);
    const Subcomplex k = b.ac.dual_complex();
    for (std::size_t i = 0; i < b.ac.edges().size(); ++i) {
      const auto cell = test::oracle::power_cell_min(s, b.ac.edges()[i]);
      ASSERT_FALSE(cell.empty);
      EXPECT_EQ(k.member[1][i] != 0, cell.min_power <= 0) << "r = " << r << " edge " << i;
    }
    for (std::size_t i = 0; i < b.ac.triangles().size(); ++i) {
      const auto cell = test::oracle::power_cell_min(s, b.ac.triangles()[i]);
      ASSERT_FALSE(cell.empty);
      EXPECT_EQ(k.member[2][i] != 0, cell.min_power <= 0) << "r = " << r << " triangle " << i;
    }
    checked_betti(b.ac);
  }
}

TEST(AlphaComplex, AlphaComplexesAlongTheFiltration) {
  Rng rng;
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(5, 40));
    const auto s = random_balls(rng, n, 0.3);
    Built b(s);
    const auto curve = b.ac.betti_curve();
    ASSERT_FALSE(curve.empty());
    if (b.ac.dimension() == 3) {
      EXPECT_EQ(curve.back().betti, (B{1, 0, 0}));  // all of D_B: a ball
    }
    for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_LT(curve[i - 1].alpha, curve[i].alpha);
    // Faces are born no later than their cofaces.
    std::map<std::vector<std::uint32_t>, double> born;
    for (std::size_t i = 0; i < b.ac.vertices().size(); ++i)
      born[{b.ac.vertices()[i]}] = b.ac.births(0)[i];
    for (std::size_t i = 0; i < b.ac.edges().size(); ++i)
      born[{b.ac.edges()[i].begin(), b.ac.edges()[i].end()}] = b.ac.births(1)[i];
    for (std::size_t i = 0; i < b.ac.triangles().size(); ++i)
      born[{b.ac.triangles()[i].begin(), b.ac.triangles()[i].end()}] = b.ac.births(2)[i];
    for (std::size_t i = 0; i < b.ac.tetrahedra().size(); ++i)
      born[{b.ac.tetrahedra()[i].begin(), b.ac.tetrahedra()[i].end()}] = b.ac.births(3)[i];
    for (const auto& [x, birth] : born) {
      for (std::size_t drop = 0; x.size() > 1 && drop < x.size(); ++drop) {
        std::vector<std::uint32_t> face = x;
        face.erase(face.begin() + static_cast<std::ptrdiff_t>(drop));
        ASSERT_TRUE(born.count(face));
        EXPECT_LE(born[face], birth);
      }
    }
    const auto filter = b.ac.filtration();
    ASSERT_EQ(filter.size(), born.size());
    for (std::size_t i = 1; i < filter.size(); ++i) {
      EXPECT_TRUE(filter[i - 1].birth < filter[i].birth ||
                  (filter[i - 1].birth == filter[i].birth &&
                   filter[i - 1].dimension <= filter[i].dimension));
    }
    // At alphas between births: the curve (incremental), union-find + Euler, GF(2) ranks and
    // the definition (small inputs) agree.
    std::vector<double> alphas;
    for (std::size_t i = 0; i + 1 < curve.size(); ++i)
      alphas.push_back(0.5 * (curve[i].alpha + curve[i + 1].alpha));
    for (const double a : alphas) {
      const Subcomplex k = b.ac.complex_at(a);
      const auto m = test::members(b.ac, k);
      ASSERT_EQ(test::oracle::first_missing_face(m), "") << "alpha " << a;
      const Topology t = b.ac.topology(k);
      EXPECT_EQ(t.betti, curve_at(curve, a)) << "alpha " << a;
      const auto z = test::oracle::z2_betti(m);
      EXPECT_EQ((B{z[0], z[1], z[2]}), t.betti) << "alpha " << a;
      if (n <= 12) {
        const mpq_class qa(a);
        for (std::size_t i = 0; i < b.ac.triangles().size(); ++i) {
          EXPECT_EQ(k.member[2][i] != 0,
                    test::oracle::in_alpha_complex(s, b.ac.triangles()[i], qa));
        }
      }
    }
  }
}

TEST(AlphaComplex, CellPathMatchesTheSimplexPath) {
  Rng rng;
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = static_cast<std::size_t>(rng.uniform_int(5, 300));
    const auto s = random_balls(rng, n, rng.uniform(0.3, 1.0) / std::cbrt(double(n)));
    Built b(s);
    if (b.ac.dimension() != 3) continue;
    std::vector<std::vector<std::uint32_t>> tops;
    for (const auto& c : b.rt.finite_cells()) tops.push_back({c.begin(), c.end()});
    const AlphaComplex g(s, 3, tops);
    ASSERT_EQ(g.counts(), b.ac.counts());
    const Subcomplex k1 = b.ac.dual_complex(), k2 = g.dual_complex();
    // Compare simplex by simplex, matched by their vertices.
    auto compare = [&](int dim, auto simplices1, auto simplices2) {
      std::map<std::vector<std::uint32_t>, std::size_t> index;
      for (std::size_t i = 0; i < simplices2.size(); ++i)
        index[{simplices2[i].begin(), simplices2[i].end()}] = i;
      for (std::size_t i = 0; i < simplices1.size(); ++i) {
        const auto it = index.find({simplices1[i].begin(), simplices1[i].end()});
        ASSERT_NE(it, index.end());
        const auto d = static_cast<std::size_t>(dim);
        EXPECT_EQ(k1.member[d][i], k2.member[d][it->second]);
        // The same formulas, the spheres in another order: equal up to rounding.
        const double x1 = b.ac.births(dim)[i], x2 = g.births(dim)[it->second];
        EXPECT_NEAR(x1, x2, 1e-9 * (1 + std::abs(x1)));
      }
    };
    compare(1, b.ac.edges(), g.edges());
    compare(2, b.ac.triangles(), g.triangles());
    compare(3, b.ac.tetrahedra(), g.tetrahedra());
    EXPECT_EQ(b.ac.topology(k1).betti, g.topology(k2).betti);
  }
}

}  // namespace
}  // namespace skinmesh::delaunay
