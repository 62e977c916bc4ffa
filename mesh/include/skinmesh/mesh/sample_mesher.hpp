// SPDX-License-Identifier: MIT
// The epsilon-sampling skin mesher with a restricted union of balls (thesis Chapter 4,
// Algorithms 4.2 and 4.3).
//
// Samples P on the skin carry gamma-balls of radius gamma rho(p). Per skin component, from a
// seed patch of two triangles, a front of candidate-triangle edges is advanced: for a front
// edge ab the new point is placed on the tangent plane at a, across ab from its candidate
// triangle, at (1+sqrt 3)/2 times the distance from ab's midpoint to the corner point m where
// the gamma-circles of a and b meet (§4.4.2), and projected onto the skin along a's normal. A
// point inside the restricted union of balls (within gamma rho(p) of a sample p) or whose own
// ball is not empty is discarded. Accepted points are inserted into the Delaunay
// triangulation of the samples with a hint cell at a (§4.4.3); the triangles of the new
// point's star are candidates when their circumradius is below eps/(1-eps) rho_abc (Lemma
// 4.2.1) and their Voronoi edge meets the skin at z with |o - z| < eps^2/2 rho_abc (Lemma
// 4.2.2), rho_abc the least rho of the three vertices (Algorithm 4.3; the long-edge shortcut
// rejects a triangle with an edge longer than 2 eps/(1-eps) rho_abc at once). A candidate
// whose witness lies outside its vertices' gamma-balls bridges a hole in the restricted union
// of balls that no front edge sees: with Termination::kCover (the default) the front takes its
// witness as the next sample. When no front edge or hole remains, and the restricted triangles
// show no gap, the restricted union of balls covers the skin (Algorithm 4.2's stopping rule)
// and the samples are an even eps-sampling (Theorem 4.2.2: gamma <= eps/(1+eps)), and
// the output is their restricted Delaunay triangulation: the Delaunay triangles whose Voronoi
// edge meets the skin (homeomorphic to the skin for eps < 0.279, Theorem 4.2.1), each
// oriented by the skin's outward normal at that crossing. The minimum angle is at least
// arcsin(gamma (1-eps) / (2 eps)) (19.98 degrees for the defaults gamma = 0.15, eps = 0.18).
//
// docs/design.md §4's slips are followed: an eps-sampling has a sample within eps rho(x) of
// every skin point x (at most, not at least), and empty gamma-balls give |a - b| >= gamma rho_ab.
//
// The parts, reusable by the other meshers: the samples and their parameters (samples.hpp),
// their triangulation (sample_triangulation.hpp), the gamma-ball grid (sample_grid.hpp), the
// restricted Delaunay test and extraction (restricted_delaunay.hpp) and the output's assembly
// (mesh_assembly.hpp); the scaffold, the front and the candidate triangles are private to it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skinmesh/mesh/mesh_assembly.hpp"  // ComponentSummary
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh {

enum class Cavities { kKeep, kRemove, kOnly };

// When the sampling stops (thesis Algorithm 4.2). kCover, the thesis's rule: when the
// restricted union of gamma-balls covers the skin, checked at the witnesses of the restricted
// triangles (the restricted Voronoi vertices, the skin points farthest from the samples near
// them): each lies within gamma rho_max of its triangle's vertices or could not be a sample
// (its gamma-ball not empty, or inside another sample's). kEpsilon: when no front edge is left
// and no restricted triangle breaks Lemma 4.2.1's bound eps/(1-eps) rho_abc; an
// eps-sampling with the same guarantees, but holes up to 1.46 gamma rho (the defaults) stay
// bridged by candidates no front edge sees, and more triangles are skinny (about 6% of a
// molecule's below 30 degrees, against 0.3% with the cover).
enum class Termination { kCover, kEpsilon };

// Whether `which` meshes skin component c, and how many of the skin's components it meshes
// (each becomes one closed mesh component).
bool meshes_component(const skin::SkinComponent& c, Cavities which);
std::size_t meshed_components(const skin::Skin& skin, Cavities which);

struct SampleOptions {
  double gamma = 0.15;
  double epsilon = 0.18;
  Cavities cavities = Cavities::kKeep;
  Termination termination = Termination::kCover;
  // Seconds between progress lines on stderr (samples, candidates, the front); 0: none.
  double progress_seconds = 0;
  std::string progress_label = "skin-mesh";  // the tool's name that begins each progress line
  // Insert the centres of the larger spheres (radius at least 3/4 of the largest near them)
  // into the samples' Delaunay triangulation before the first sample: they lie deep inside
  // the body (at least 3/4 of the nearby shrunk radii from the skin), where their Voronoi cells
  // do not reach the parts of the samples' Voronoi edges that the tests look at, and they
  // cut the large tetrahedra spanning the body that each insertion would otherwise destroy
  // and rebuild. The output is the same restricted Delaunay triangulation of the
  // samples, in less time (scaffold.hpp). The result is checked (sample_mesh()), and the run
  // repeated without the scaffold if it fails.
  bool scaffold = true;
  // The radius, as a fraction of the largest among the spheres near it (those k with
  // |z_k - z| < 2 r_k + r), from which a sphere's centre joins the scaffold (for experiments
  // and tests: below about 3/4 the scaffold may come near the skin and trigger the repeat).
  double scaffold_min_radius = 0.75;
  // With the scaffold, points outside the body too: around each sphere, in 14 directions, at
  // this distance (a fraction of the largest sphere radius) beyond its surface, kept when no
  // sphere is nearer than that and no kept point within 0.6 of the largest radius. The body
  // lies in the union of the spheres, so they are at least this far from the skin; they cut
  // the large tetrahedra outside it (fewer cells made per sample and fewer star triangles to
  // test; scaffold.hpp). 0: none. The same check applies
  // (for experiments and tests: at about 1/4 the points come near the skin's test windows
  // and trigger the repeat).
  double outer_scaffold_distance = 0.5;
};

// The angle bound the theory gives for gamma and epsilon, in degrees.
double angle_bound_deg(double gamma, double epsilon);
// Empty when (gamma, epsilon) satisfy the theory (0 < eps < 0.279, 0 < gamma <= eps/(1+eps)),
// otherwise the reason.
std::string check_parameters(double gamma, double epsilon);

struct SampleStats {
  std::size_t samples = 0;      // points inserted
  std::size_t rejected = 0;     // placements discarded (inside the union or ball not empty)
  std::size_t front_edges = 0;  // front edges processed
  std::size_t candidates = 0;   // candidate triangles marked during the run
  std::size_t stale = 0;        // candidates removed because they stopped being Delaunay
  std::size_t restricted_tests = 0;
  // output tests answered by the candidate's own test (its two cells unchanged since)
  std::size_t witnesses_reused = 0;
  std::size_t hole_points = 0;  // points the front inserted at holes' witnesses (kCover)
  std::size_t gap_points = 0;   // points inserted at witnesses of too large triangles (and,
                                // with kCover, of holes the front did not see)
  std::size_t gap_rounds = 0;
  std::size_t scaffold = 0;        // scaffold points inserted: sphere centres and outer points
  std::size_t scaffold_outer = 0;  // of them outside the body (outer_scaffold_distance)
  std::size_t scaffold_cuts = 0;   // tests whose window a scaffold cell cut (then: rerun)
  bool scaffold_rerun = false;     // the scaffold's run was not certified; this one has none
  double seconds_sampling = 0, seconds_gaps = 0, seconds_extraction = 0;
};

struct SampleResult {
  SurfaceMesh mesh;
  MeshTopology topology;  // analyse_topology(mesh), computed once (the run checks it)
  std::vector<ComponentSummary> components;
  SampleStats stats;
  double angle_bound_deg = 0;
};

// Empty for the shrink factor 1/2, otherwise the reason the mesher refuses it: Chapter 4's
// lemmas rest on rho being 1-Lipschitz and Theorem 4.2.1 on s = 1/2; for other s the Lipschitz
// constant of rho = 1/kappa_max exceeds 1 at the necks (docs/thesis.md).
std::string check_shrink(double shrink);

// Told of every sample as the mesher inserts it, on the mesher's thread: sample(i, p) after
// samples 0 .. i-1, and restart() before each run (the repeat without the scaffold begins
// again at sample 0). The output's vertices are the samples its triangles use, in this order.
// (The volume mesher builds the samples' own Delaunay triangulation meanwhile on a second
// thread: tet/sample_stream.hpp.)
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void restart() = 0;
  virtual void sample(std::uint32_t index, const Point3& p) = 0;
};

// Throws std::invalid_argument when check_parameters() or check_shrink() objects.
SampleResult sample_mesh(const skin::Skin& skin, const SampleOptions& options = {},
                         SampleSink* sink = nullptr);

}  // namespace skinmesh::mesh
