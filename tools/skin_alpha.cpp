// SPDX-License-Identifier: MIT
// skin-alpha: the dual complex of a union of balls (alpha = 0) or an alpha complex, its
// components, voids and Betti numbers (thesis §2.1.4, §4.3).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <set>
#include <string>

#include "cli.hpp"
#include "skinmesh/base/huge_heap.hpp"
#include "skinmesh/delaunay/alpha_complex.hpp"
#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "sphere_input.hpp"

namespace {

constexpr const char* kTool = "skin-alpha";

constexpr const char* kUsage = R"(usage: skin-alpha INPUT [options]
       skin-alpha --random N [--seed S] [options]

The dual complex K of the union of the balls (the alpha complex at alpha = 0, decided by
exact predicates), its components, voids (cavities) and Betti numbers b0, b1, b2. The skin
body has the topology of K; every component and every void of K is a component of the skin.

)";

constexpr const char* kOptions =
    R"(--alpha A        the alpha complex at A instead: A is added to every squared radius
                 (A = 0 is the union of the balls); from the double birth values
--voids          list every void: its tetrahedra, volume, a point in it, bounded or not
--betti-curve    the Betti numbers along the whole alpha filtration (Delfinado-Edelsbrunner)
--json           print one JSON object on stdout
--help           this text

Exit status: 0 success, 1 failure of the algorithm (with the reason), 2 bad input or usage.
)";

std::string point_json(const skinmesh::Point3& p) {
  using skinmesh::cli::json_number;
  return skinmesh::cli::json_array({json_number(p.x), json_number(p.y), json_number(p.z)});
}

template <std::size_t N, class T>
std::string array_json(const std::array<T, N>& a) {
  std::vector<std::string> items;
  for (const T& x : a) items.push_back(skinmesh::cli::json_number(x));
  return skinmesh::cli::json_array(items);
}

}  // namespace

int main(int argc, char** argv) {
  skinmesh::base::use_huge_page_heap();  // (huge_heap.hpp: fewer page faults)
  using namespace skinmesh;
  namespace d = skinmesh::delaunay;
  cli::SphereInput in;
  bool json = false, list_voids = false, curve = false;
  std::optional<double> alpha;
  cli::parse_options(argc, argv, kTool, cli::SphereInput::help_text(kUsage, kOptions),
                     [&](const std::string& a, auto&& value) {
                       if (a == "--json") {
                         json = true;
                       } else if (a == "--voids") {
                         list_voids = true;
                       } else if (a == "--betti-curve") {
                         curve = true;
                       } else if (a == "--alpha") {
                         alpha = cli::parse_finite(kTool, "--alpha", value());
                       } else {
                         return in.parse(kTool, a, value);
                       }
                       return true;
                     });
  const std::vector<WeightedPoint> spheres = in.load(kTool);
  const bool progress = spheres.size() > 200000;

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (progress) std::cerr << kTool << ": triangulating " << spheres.size() << " spheres...\n";
  d::RegularTriangulation rt;
  rt.insert_all(spheres);
  const auto t1 = clock::now();
  if (progress) std::cerr << kTool << ": alpha filtration and dual complex...\n";
  const d::AlphaComplex ac(rt);
  const d::Subcomplex k = alpha ? ac.complex_at(*alpha) : ac.dual_complex();
  const d::Topology topo = ac.topology(k, list_voids);
  const auto t2 = clock::now();
  std::vector<d::BettiStep> steps;
  if (curve) {
    if (progress) std::cerr << kTool << ": Betti numbers along the filtration...\n";
    steps = ac.betti_curve();
  }
  const auto t3 = clock::now();
  auto secs = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto all = ac.counts();
  const std::array<std::size_t, 4> in_k = k.counts;
  const long long bounded_voids = topo.betti[2];

  if (json) {
    cli::JsonObject o;
    o.number("spheres", spheres.size())
        .number("dimension", rt.dimension())
        .number("redundant", rt.redundant_count())
        .number("alpha", alpha.value_or(0.0))
        .string("membership", alpha && *alpha != 0 ? "birth values" : "exact")
        .add("delaunay_simplices", array_json(all))
        .add("simplices", array_json(in_k))
        .number("euler", topo.euler)
        .add("betti", array_json(topo.betti))
        .number("components", topo.betti[0])
        .number("voids", bounded_voids);
    if (list_voids) {
      std::vector<std::string> items;
      for (const d::Void& v : topo.voids) {
        cli::JsonObject vo;
        vo.boolean("bounded", v.bounded)
            .number("tetrahedron_count", v.tetrahedra.size())
            .number("volume", v.volume)
            .add("interior_point", v.has_interior_point ? point_json(v.interior_point) : "null");
        if (v.bounded) {
          std::vector<std::string> tets;
          std::set<std::uint32_t> lining;
          for (const std::uint32_t c : v.tetrahedra) {
            tets.push_back(array_json(ac.tetrahedra()[c]));
            for (const std::uint32_t s : ac.tetrahedra()[c]) lining.insert(s);
          }
          std::vector<std::string> ids;
          for (const std::uint32_t s : lining) ids.push_back(cli::json_number(s));
          vo.add("tetrahedra", cli::json_array(tets)).add("spheres", cli::json_array(ids));
        }
        items.push_back(vo.text());
      }
      o.add("void_list", cli::json_array(items));
    }
    if (curve) {
      std::vector<std::string> items;
      for (const d::BettiStep& s : steps) {
        cli::JsonObject so;
        so.number("alpha", s.alpha).add("betti", array_json(s.betti));
        items.push_back(so.text());
      }
      o.add("betti_curve", cli::json_array(items));
    }
    o.number("seconds_triangulation", secs(t0, t1))
        .number("seconds_alpha", secs(t1, t2))
        .number("seconds_betti_curve", secs(t2, t3))
        .number("seconds", secs(t0, t3));
    std::cout << o.text() << "\n";
  } else {
    std::cout << "spheres          " << spheres.size() << " (" << rt.redundant_count()
              << " redundant), dimension " << rt.dimension() << "\n"
              << "alpha            " << alpha.value_or(0.0)
              << (alpha && *alpha != 0 ? " (from birth values)" : " (exact)") << "\n"
              << "Delaunay         " << all[0] << " vertices, " << all[1] << " edges, " << all[2]
              << " triangles, " << all[3] << " tetrahedra\n"
              << "complex K        " << in_k[0] << " vertices, " << in_k[1] << " edges, " << in_k[2]
              << " triangles, " << in_k[3] << " tetrahedra\n"
              << "euler            " << topo.euler << "\n"
              << "betti            " << topo.betti[0] << " " << topo.betti[1] << " "
              << topo.betti[2] << "\n"
              << "voids            " << bounded_voids << "\n";
    if (list_voids) {
      for (std::size_t i = 0; i < topo.voids.size(); ++i) {
        const d::Void& v = topo.voids[i];
        if (v.bounded) {
          std::cout << "  void " << i + 1 << ": ";
        } else {
          std::cout << "  outside (with the pockets open to it): ";
        }
        std::cout << v.tetrahedra.size() << " tetrahedra, volume " << v.volume;
        if (v.has_interior_point) {
          std::cout << ", point (" << v.interior_point.x << ", " << v.interior_point.y << ", "
                    << v.interior_point.z << ")";
        }
        std::cout << "\n";
      }
    }
    if (curve) {
      std::cout << "betti curve      alpha b0 b1 b2 (from alpha on, up to the next row)\n";
      for (const d::BettiStep& s : steps) {
        std::cout << "  " << s.alpha << " " << s.betti[0] << " " << s.betti[1] << " " << s.betti[2]
                  << "\n";
      }
    }
    std::cout << "seconds          " << secs(t0, t3) << " (triangulation " << secs(t0, t1)
              << ", alpha " << secs(t1, t2) << ")\n";
  }
  return 0;
}
