// SPDX-License-Identifier: MIT
#include "skinmesh/tet/tet_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>

#include "skinmesh/base/background.hpp"
#include "skinmesh/base/text_fields.hpp"
#include "skinmesh/kernel/predicates.hpp"
#include "skinmesh/mesh/mesh_geometry.hpp"
#include "skinmesh/tet/tet_quality.hpp"

namespace skinmesh::tet {
namespace {

using Tri = std::array<std::uint32_t, 3>;
using base::shortest;

Tri sorted(Tri t) {
  std::sort(t.begin(), t.end());
  return t;
}

// b is a, read from another corner (the same orientation).
bool same_orientation(const Tri& a, const Tri& b) {
  for (std::size_t r = 0; r < 3; ++r) {
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  }
  return false;
}

std::string tri_text(const Tri& t) {
  std::string out = "(";  // appended, not "(" + ...: GCC 12's -Wrestrict misfires on that
  for (std::size_t i = 0; i < 3; ++i) out.append(i ? ", " : "").append(std::to_string(t[i]));
  return out.append(")");
}

// One kind of failure: counted, the first instance named, one sentence in the end.
class Tally {
 public:
  Tally(std::string one, std::string many) : one_(std::move(one)), many_(std::move(many)) {}
  void add(const std::string& instance) {
    if (count_++ == 0) first_ = instance;
  }
  // The tally of a later part of the same check (its first instance comes after this one's).
  void absorb(const Tally& later) {
    if (count_ == 0) first_ = later.first_;
    count_ += later.count_;
  }
  void report(std::vector<std::string>& out) const {
    if (count_ == 1) out.push_back(one_ + ": " + first_);
    if (count_ > 1) out.push_back(std::to_string(count_) + " " + many_ + ", the first " + first_);
  }

 private:
  std::string one_, many_, first_;
  std::size_t count_ = 0;
};

bool near(double x, double y, double relative) {
  if (x == y) return true;  // infinities too
  return std::abs(x - y) <= relative * std::max(std::abs(x), std::abs(y));
}

double signed_volume(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6;
}

// A triangle of a tetrahedron, oriented counter-clockwise seen from outside it.
// Element by element (std::array's operators go through memcmp, a call per comparison of the
// sort that dominates the certificate).
bool key_less(const Tri& x, const Tri& y) {
  if (x[0] != y[0]) return x[0] < y[0];
  if (x[1] != y[1]) return x[1] < y[1];
  return x[2] < y[2];
}
bool key_equal(const Tri& x, const Tri& y) { return x[0] == y[0] && x[1] == y[1] && x[2] == y[2]; }

// No default member initializers: an array of them is made without writing it (each range
// of the facet checks fills its own part).
struct Facet {
  Tri key;  // sorted
  Tri outward;
  std::uint32_t tet;
  std::uint32_t apex;  // the tetrahedron's fourth vertex
};

}  // namespace

std::vector<std::string> certify_tets(const TetMesh& mesh, const mesh::SurfaceMesh& surface,
                                      const TetResult& result, double ratio,
                                      double sliver_angle_deg) {
  std::vector<std::string> failures;
  const TetMesh& built = result.mesh;
  try {
    mesh.validate();
    built.validate();
    surface.validate();
  } catch (const std::invalid_argument& e) {
    failures.push_back(e.what());
    return failures;  // the rest would index out of range
  }
  // The written mesh is the built one, its vertices (and weights) moved and scaled.
  if (mesh.vertex_count() != built.vertex_count() || mesh.kind != built.kind ||
      mesh.weights.size() != built.weights.size() || mesh.tets != built.tets ||
      mesh.tet_region != built.tet_region || mesh.faces != built.faces ||
      mesh.face_marker != built.face_marker) {
    failures.push_back("the mesh is not the one the mesher built, its vertices moved");
    return failures;
  }
  const std::vector<Point3>& p = mesh.positions;
  const bool rounded =
      &mesh != &built && (mesh.positions != built.positions || mesh.weights != built.weights);
  auto wp = [](const TetMesh& m, std::uint32_t v) {
    return WeightedPoint{m.positions[v], m.weights.empty() ? 0.0 : m.weights[v]};
  };
  // Five weightless points on the in-sphere polynomial, the power test's with zero weights
  // (the same exact sign, a cheaper filter): most facets of a pumped mesh are such.
  auto regular = [&](const TetMesh& m, const std::array<std::uint32_t, 4>& c, std::uint32_t e) {
    const WeightedPoint a = wp(m, c[0]), b = wp(m, c[1]), f = wp(m, c[2]), d = wp(m, c[3]),
                        x = wp(m, e);
    if (a.w == 0 && b.w == 0 && f.w == 0 && d.w == 0 && x.w == 0)
      return kernel::insphere(a.p, b.p, f.p, d.p, x.p) != Sign::kPositive;
    return kernel::power_test(a, b, f, d, x) != Sign::kPositive;
  };

  // The conformity and regularity checks on the facets (most of the work) are split by the
  // facets' least vertex into two ranges: the lower one runs on a thread of its own while the
  // rest is checked here, the upper one here after that (a triangle's copies share their
  // least vertex, so each group lies in one range). The failures keep their place in the list.
  //
  // The triangles of the tetrahedra, grouped by their vertex sets: sorted by key, then
  // tetrahedron. They are placed straight into buckets by their least vertex (a counting sort,
  // in one array), then each bucket is sorted: the order of one sort of the whole in a
  // fraction of its time (the sort was a third of the certificate).
  const auto faces_of = [&](std::size_t t, auto&& f) {
    const auto& [a, b, c, d] = mesh.tets[t];
    // Outward for orient3d(a, b, c, d) > 0: each face seen from the side away from its apex.
    f(Tri{b, c, d}, a);
    f(Tri{a, d, c}, b);
    f(Tri{a, b, d}, c);
    f(Tri{a, c, b}, d);
  };
  std::vector<std::size_t> start(mesh.vertex_count() + 1, 0);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    faces_of(t, [&](const Tri& f, std::uint32_t) { ++start[std::min({f[0], f[1], f[2]}) + 1]; });
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) start[v + 1] += start[v];
  // Not value-initialized: each range's thread writes (and faults in) its own part.
  const std::unique_ptr<Facet[]> facets(new Facet[4 * mesh.tets.size()]);
  // The faces list, by vertex set (then number): the facets' groups meet them in order.
  std::vector<std::pair<Tri, std::size_t>> face_keys;
  face_keys.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    face_keys.emplace_back(sorted(mesh.faces[f]), f);
  std::sort(face_keys.begin(), face_keys.end(), [](const auto& x, const auto& y) {
    return !key_equal(x.first, y.first) ? key_less(x.first, y.first) : x.second < y.second;
  });
  std::vector<unsigned char> face_seen(mesh.faces.size(), 0);  // (bytes: both ranges write)

  struct FacetTallies {
    Tally crowded{"a triangle lies in more than two tetrahedra",
                  "triangles lie in more than two tetrahedra"};
    Tally same_side{"two tetrahedra lie on the same side of their common triangle",
                    "pairs of tetrahedra lie on the same side of their common triangle"};
    Tally unlisted{"a boundary or interface triangle is not among the faces",
                   "boundary or interface triangles are not among the faces"};
    Tally inner{"a face lies inside one region", "faces lie inside one region"};
    Tally irregular{"a triangle between two tetrahedra is not locally regular (exact power test)",
                    "triangles between two tetrahedra are not locally regular (exact power test)"};
    Tally tipped{
        "a triangle between two tetrahedra is locally regular as built but not in the "
        "written coordinates (--local-frame writes the mesh as built)",
        "triangles between two tetrahedra are locally regular as built but not in the "
        "written coordinates (--local-frame writes the mesh as built)"};
    Tally skin_side{"a skin face is not counter-clockwise seen from outside region 1",
                    "skin faces are not counter-clockwise seen from outside region 1"};
    Tally box_side{"a box face is not a boundary triangle counter-clockwise seen from outside",
                   "box faces are not boundary triangles counter-clockwise seen from outside"};
    void absorb(const FacetTallies& later) {
      crowded.absorb(later.crowded);
      same_side.absorb(later.same_side);
      unlisted.absorb(later.unlisted);
      inner.absorb(later.inner);
      irregular.absorb(later.irregular);
      tipped.absorb(later.tipped);
      skin_side.absorb(later.skin_side);
      box_side.absorb(later.box_side);
    }
    void report(std::vector<std::string>& out) const {
      crowded.report(out);
      same_side.report(out);
      unlisted.report(out);
      inner.report(out);
      irregular.report(out);
      tipped.report(out);
      skin_side.report(out);
      box_side.report(out);
    }
  };
  // The facets whose least vertex lies in [lo, hi).
  auto facet_range = [&](std::uint32_t lo, std::uint32_t hi, FacetTallies& tally) {
    if (lo >= hi) return;
    std::vector<std::size_t> fill(start.begin() + lo, start.begin() + hi);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const auto tt = static_cast<std::uint32_t>(t);
      faces_of(t, [&](const Tri& f, std::uint32_t apex) {
        const std::uint32_t least = std::min({f[0], f[1], f[2]});
        if (least >= lo && least < hi) facets[fill[least - lo]++] = {sorted(f), f, tt, apex};
      });
    }
    fill = {};
    for (std::size_t v = lo; v < hi; ++v)
      std::sort(facets.get() + start[v], facets.get() + start[v + 1],
                [](const Facet& x, const Facet& y) {
                  return !key_equal(x.key, y.key) ? key_less(x.key, y.key) : x.tet < y.tet;
                });
    // The first face whose least vertex is lo (a sorted key's first).
    std::size_t next_face = static_cast<std::size_t>(
        std::partition_point(face_keys.begin(), face_keys.end(),
                             [&](const auto& k) { return k.first[0] < lo; }) -
        face_keys.begin());
    const std::size_t end = start[hi];
    for (std::size_t i = start[lo]; i < end;) {
      std::size_t j = i;
      while (j < end && key_equal(facets[j].key, facets[i].key)) ++j;
      const Facet& f = facets[i];
      const std::size_t n = j - i;
      while (next_face < face_keys.size() && key_less(face_keys[next_face].first, f.key))
        ++next_face;
      const bool is_face =
          next_face < face_keys.size() && key_equal(face_keys[next_face].first, f.key);
      const std::size_t listed = is_face ? face_keys[next_face].second : 0;
      if (is_face) face_seen[listed] = 1;
      if (n > 2) {
        tally.crowded.add(tri_text(f.key));
      } else if (n == 2) {
        const Facet& g = facets[i + 1];
        const Tri reversed{g.outward[0], g.outward[2], g.outward[1]};
        if (!same_orientation(f.outward, reversed)) tally.same_side.add(tri_text(f.key));
        // On the mesh as built (the mesher's claim) and as written (the file's): the move to
        // the input's coordinates rounds each coordinate once, which may tip a facet of nearly
        // co-spherical vertices either way.
        const auto& c = mesh.tets[f.tet];
        if (!regular(built, c, g.apex)) {
          tally.irregular.add(tri_text(f.key));
        } else if (rounded && !regular(mesh, c, g.apex)) {
          tally.tipped.add(tri_text(f.key));
        }
        const bool interface = mesh.tet_region[f.tet] != mesh.tet_region[g.tet];
        if (interface && !is_face) tally.unlisted.add(tri_text(f.key));
        if (!interface && is_face) tally.inner.add("face " + std::to_string(listed));
      } else if (!is_face) {
        tally.unlisted.add(tri_text(f.key));
      }
      if (is_face && n <= 2) {
        const std::size_t k = listed;
        const Tri& face = mesh.faces[k];
        if (mesh.face_marker[k] < kBoxMarker) {
          // Counter-clockwise seen from outside region 1: outward of a region-1 tetrahedron,
          // inward of any other.
          for (std::size_t m = i; m < j; ++m) {
            const bool body = mesh.tet_region[facets[m].tet] == kBodyRegion;
            if (same_orientation(face, facets[m].outward) != body) {
              tally.skin_side.add("face " + std::to_string(k));
              break;
            }
          }
        } else if (n != 1 || !same_orientation(face, f.outward)) {
          tally.box_side.add("face " + std::to_string(k));
        }
      }
      i = j;
    }
  };
  // The split: the lower range takes about four fifths of the facets (this thread has the
  // rest of the certificate to check first; with two thirds it did 0.65 s of CPU on 1IYE
  // where the other did 0.42 s).
  std::uint32_t split = 0;
  {
    const std::size_t share = start.back() - start.back() / 5;
    while (split < mesh.vertex_count() && start[split] < share) ++split;
  }
  FacetTallies lower, upper;
  base::Background facet_worker([&] { facet_range(0, split, lower); });

  // Orientation, exact.
  Tally inverted("a tetrahedron is not positively oriented",
                 "tetrahedra are not positively oriented");
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& c = mesh.tets[t];
    if (kernel::orient3d(p[c[0]], p[c[1]], p[c[2]], p[c[3]]) != Sign::kPositive) {
      inverted.add("tetrahedron " + std::to_string(t));
    }
  }
  inverted.report(failures);

  // The vertices: the surface's first, in its order.
  const std::size_t ns = surface.vertex_count();
  if (mesh.vertex_count() < ns) {
    failures.push_back("the mesh has " + std::to_string(mesh.vertex_count()) +
                       " vertices, fewer than the surface's " + std::to_string(ns));
    return failures;
  }
  Tally moved("a surface vertex is not the mesh's vertex of the same number",
              "surface vertices are not the mesh's vertices of the same number");
  Tally kinds("a vertex has the wrong kind", "vertices have the wrong kind");
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    if (i < ns && !(p[i] == surface.positions[i])) moved.add("vertex " + std::to_string(i));
    if ((i < ns) != (mesh.kind[i] == VertexKind::kSkin)) {
      kinds.add("vertex " + std::to_string(i) +
                (i < ns ? " is the surface's but not of kind skin"
                        : " is of kind skin but not the surface's"));
    }
  }
  moved.report(failures);
  kinds.report(failures);

  const std::size_t facet_place = failures.size();


  // The skin faces are the surface's triangles; the box faces lie on the box.
  std::map<Tri, std::size_t> triangle_of;
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    triangle_of.emplace(sorted(surface.triangles[t]), t);
  }
  Point3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Point3 hi{-lo.x, -lo.y, -lo.z};
  bool box = false;
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    if (mesh.kind[i] != VertexKind::kBox) continue;
    box = true;
    lo = {std::min(lo.x, p[i].x), std::min(lo.y, p[i].y), std::min(lo.z, p[i].z)};
    hi = {std::max(hi.x, p[i].x), std::max(hi.y, p[i].y), std::max(hi.z, p[i].z)};
  }
  Tally not_surface("a skin face is not a triangle of the surface",
                    "skin faces are not triangles of the surface");
  Tally flipped("a skin face is the surface's triangle reversed",
                "skin faces are the surface's triangles reversed");
  Tally marker("a face has the wrong marker", "faces have the wrong marker");
  Tally off_box("a box face does not lie on its side of the box",
                "box faces do not lie on their sides of the box");
  std::size_t skin_faces = 0;
  for (std::size_t k = 0; k < mesh.faces.size(); ++k) {
    const Tri& face = mesh.faces[k];
    const std::uint32_t m = mesh.face_marker[k];
    if (m < kBoxMarker) {
      ++skin_faces;
      const auto it = triangle_of.find(sorted(face));
      if (it == triangle_of.end()) {
        not_surface.add("face " + std::to_string(k) + " " + tri_text(face));
        continue;
      }
      if (!same_orientation(face, surface.triangles[it->second])) {
        flipped.add("face " + std::to_string(k));
      }
      const std::uint32_t want =
          surface.has_component() ? skin_marker(surface.component[face[0]]) : skin_marker(0);
      if (m != want) {
        marker.add("face " + std::to_string(k) + " has " + std::to_string(m) +
                   " where its skin "
                   "component's is " +
                   std::to_string(want));
      }
    } else if (m < kBoxMarker + 6) {
      const int axis = static_cast<int>((m - kBoxMarker) / 2);
      const double side = (m - kBoxMarker) % 2 ? hi[axis] : lo[axis];
      bool on = box;
      for (const std::uint32_t v : face)
        on = on && mesh.kind[v] == VertexKind::kBox && p[v][axis] == side;
      if (!on) off_box.add("face " + std::to_string(k));
    } else {
      marker.add("face " + std::to_string(k) + " has " + std::to_string(m) +
                 ", neither a skin's nor a box side's");
    }
  }
  not_surface.report(failures);
  flipped.report(failures);
  marker.report(failures);
  off_box.report(failures);
  if (skin_faces != surface.triangle_count()) {
    failures.push_back("the mesh has " + std::to_string(skin_faces) +
                       " skin faces where the surface has " +
                       std::to_string(surface.triangle_count()) + " triangles");
  }

  // Volumes: region 1 is the body the surface encloses; with a box all of them fill it.
  std::map<std::uint32_t, std::pair<std::size_t, double>> regions;  // tets, volume
  double total = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& c = mesh.tets[t];
    const double v = signed_volume(p[c[0]], p[c[1]], p[c[2]], p[c[3]]);
    auto& r = regions[mesh.tet_region[t]];
    ++r.first;
    r.second += v;
    total += v;
  }
  const double body = regions.count(kBodyRegion) ? regions[kBodyRegion].second : 0.0;
  const double enclosed = mesh::orientation_volume(surface);
  if (!near(body, enclosed, 1e-9)) {
    failures.push_back("the body's tetrahedra have the volume " + shortest(body) +
                       " where the surface encloses " + shortest(enclosed));
  }
  if (box) {
    const double box_volume = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    if (!near(total, box_volume, 1e-9)) {
      failures.push_back("the tetrahedra have the volume " + shortest(total) +
                         " where the box has " + shortest(box_volume));
    }
  }

  // The report's numbers, measured again on the mesh as built (in its units).
  regions.clear();
  for (std::size_t t = 0; t < built.tets.size(); ++t) {
    const auto& c = built.tets[t];
    auto& r = regions[built.tet_region[t]];
    ++r.first;
    r.second += signed_volume(built.positions[c[0]], built.positions[c[1]], built.positions[c[2]],
                              built.positions[c[3]]);
  }
  for (const RegionSummary& s : result.regions) {
    const auto it = regions.find(s.region);
    const std::size_t tets = it == regions.end() ? 0 : it->second.first;
    const double volume = it == regions.end() ? 0.0 : it->second.second;
    if (tets != s.tets || !near(volume, s.volume, 1e-9)) {
      failures.push_back("the report gives region " + std::to_string(s.region) + " " +
                         std::to_string(s.tets) + " tetrahedra of volume " + shortest(s.volume) +
                         " where the mesh has " + std::to_string(tets) + " of volume " +
                         shortest(volume));
    }
  }
  for (const auto& [region, r] : regions) {
    const bool listed = std::any_of(result.regions.begin(), result.regions.end(),
                                    [&](const RegionSummary& s) { return s.region == region; });
    if (!listed) failures.push_back("the report does not list region " + std::to_string(region));
  }
  const TetQuality q = measure(built, ratio, sliver_angle_deg);
  const TetQuality& claim = result.final;
  auto count_claim = [&](const char* what, std::size_t claimed, std::size_t found) {
    if (claimed != found) {
      failures.push_back(std::string("the report gives ") + std::to_string(claimed) + " " + what +
                         " where the mesh has " + std::to_string(found));
    }
  };
  auto measure_claim = [&](const char* what, double claimed, double found) {
    if (!near(claimed, found, 1e-9)) {
      failures.push_back(std::string("the report gives the ") + what + " " + shortest(claimed) +
                         " where the mesh's is " + shortest(found));
    }
  };
  count_claim("tetrahedra", claim.tets, q.tets);
  count_claim("skinny tetrahedra", claim.skinny, q.skinny);
  count_claim("slivers", claim.slivers, q.slivers);
  count_claim("slivers left", result.stats.slivers_left, q.slivers);
  if (claim.radius_edge_histogram != q.radius_edge_histogram) {
    failures.push_back("the report's radius-edge histogram is not the mesh's");
  }
  if (claim.dihedral_histogram != q.dihedral_histogram) {
    failures.push_back("the report's dihedral histogram is not the mesh's");
  }
  measure_claim("largest radius-edge ratio", claim.radius_edge_max, q.radius_edge_max);
  measure_claim("smallest dihedral angle", claim.min_dihedral_deg, q.min_dihedral_deg);
  measure_claim("largest dihedral angle", claim.max_dihedral_deg, q.max_dihedral_deg);
  measure_claim("volume", claim.volume, q.volume);
  if (q.skinny > result.stats.skinny_left) {
    failures.push_back(std::to_string(q.skinny) + " tetrahedra have a radius-edge ratio above " +
                       shortest(ratio) + ", more than the " +
                       std::to_string(result.stats.skinny_left) +
                       " the refinement left for their protected circumcentres");
  }
  facet_range(split, static_cast<std::uint32_t>(mesh.vertex_count()), upper);
  facet_worker.wait();
  std::vector<std::string> facet_failures;
  Tally repeated("a face is listed twice", "faces are listed more than once");
  std::vector<std::size_t> repeats;  // every listing of a vertex set but its first
  for (std::size_t k = 1; k < face_keys.size(); ++k) {
    if (key_equal(face_keys[k].first, face_keys[k - 1].first))
      repeats.push_back(face_keys[k].second);
  }
  std::sort(repeats.begin(), repeats.end());
  for (const std::size_t f : repeats) repeated.add("face " + std::to_string(f));
  repeated.report(facet_failures);
  lower.absorb(upper);
  lower.report(facet_failures);
  Tally stray("a face is no triangle of a tetrahedron", "faces are no triangles of a tetrahedron");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!face_seen[f]) stray.add("face " + std::to_string(f));
  }
  stray.report(facet_failures);
  failures.insert(failures.begin() + static_cast<std::ptrdiff_t>(facet_place),
                  facet_failures.begin(), facet_failures.end());
  return failures;
}

}  // namespace skinmesh::tet
