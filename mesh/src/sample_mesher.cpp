// SPDX-License-Identifier: MIT
// The epsilon-sampling mesher (thesis Chapter 4): the driver of its parts. The algorithm and
// its bounds are described in sample_mesher.hpp; the parts are the scaffold (scaffold.hpp),
// the front and placement (sample_placement.hpp), the candidate triangles
// (candidate_triangles.hpp), the restricted Delaunay test and extraction
// (restricted_delaunay.hpp) and the output's assembly (mesh_assembly.hpp).
#include "skinmesh/mesh/sample_mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "candidate_triangles.hpp"
#include "front_edges.hpp"
#include "sample_placement.hpp"
#include "scaffold.hpp"
#include "skinmesh/base/text_fields.hpp"
#include "skinmesh/mesh/mesh_assembly.hpp"
#include "skinmesh/mesh/mesh_quality.hpp"
#include "skinmesh/mesh/restricted_delaunay.hpp"
#include "skinmesh/mesh/sample_tolerances.hpp"
#include "skinmesh/mesh/sample_triangulation.hpp"
#include "skinmesh/mesh/samples.hpp"

namespace skinmesh::mesh {

double angle_bound_deg(double gamma, double epsilon) {
  const double x = gamma * (1 - epsilon) / (2 * epsilon);
  return std::asin(std::clamp(x, -1.0, 1.0)) * 180 / M_PI;
}

using base::shortest;  // numbers in messages as given (not to_string's "0.000000")

std::string check_parameters(double gamma, double epsilon) {
  if (!(epsilon > 0 && epsilon < 0.279)) {
    return "epsilon must lie in (0, 0.279) (Theorem 4.2.1), got " + shortest(epsilon) + ".";
  }
  if (!(gamma > 0 && gamma <= epsilon / (1 + epsilon))) {
    return "gamma must lie in (0, epsilon/(1+epsilon)] = (0, " +
           shortest(epsilon / (1 + epsilon)) + "] for epsilon " + shortest(epsilon) +
           " (Theorem 4.2.2), got " + shortest(gamma) + ".";
  }
  return {};
}

std::string check_shrink(double shrink) {
  if (shrink == 0.5) return {};
  return "the shrink factor " + shortest(shrink) +
         ": the epsilon-sampling mesher is certified for the shrink factor 1/2 only (for other "
         "shrink factors the local length scale is not 1-Lipschitz, on which Chapter 4's lemmas "
         "rest: docs/thesis.md); skin-info serves every shrink factor.";
}

namespace {

// Gaps: the front can stop short (a placement discarded for a neighbouring ball on a curved or
// graded patch). A restricted triangle with circumradius at least eps/(1-eps) rho_abc (Lemma
// 4.2.1's bound) marks one, and so does, with the cover rule, one whose witness lies outside
// its vertices' gamma-balls (a hole the front did not see: those of the restricted triangles
// that are no candidates); its witness z is a skin point with no sample nearer than
// |z - a| >= gamma rho, so it is inserted when its gamma-ball is empty (checked) and the front
// then continues from it (Delaunay refinement on the restricted triangulation). Each round inserts
// the gaps found, then re-extracts around the new samples. The last round that inserts nothing
// has extracted the output: the restricted Delaunay triangulation of the samples. Returns the
// rounds.
std::size_t close_gaps(detail::SamplePlacement& placement, detail::CandidateTriangles& candidates,
                       RestrictedDelaunay& rd, const SampleSet& samples,
                       std::vector<RestrictedTriangle>& found, std::vector<GapWitness>& gaps,
                       SampleStats& stats) {
  std::size_t rounds = 0;
  std::vector<SampleTriangle> destroyed;
  for (; !gaps.empty() && rounds < tolerance::kMaxGapRounds; ++rounds) {
    const auto first = static_cast<std::uint32_t>(samples.size());
    destroyed.clear();
    candidates.start_log(&destroyed, first);
    const std::vector<GapWitness> pending = std::move(gaps);
    gaps.clear();
    std::size_t inserted = 0;
    for (const auto& [z, a] : pending) {
      if (placement.insert(z, samples.attributes[a].component, a, samples.attributes[a].cell))
        ++inserted;
      placement.drain_front();
    }
    candidates.stop_log();
    stats.gap_points += inserted;
    if (samples.size() == first) break;  // nothing changed
    rd.update(first, destroyed, &candidates, found, gaps);
  }
  return rounds;
}

// The triangles in the orientation of the skin's normal at their witnesses.
std::vector<std::array<std::uint32_t, 3>> oriented(const std::vector<RestrictedTriangle>& found) {
  std::vector<std::array<std::uint32_t, 3>> faces;
  faces.reserve(found.size());
  for (const auto& [t, flip] : found) {
    faces.push_back(flip ? std::array<std::uint32_t, 3>{t[0], t[2], t[1]}
                         : std::array<std::uint32_t, 3>{t[0], t[1], t[2]});
  }
  return faces;
}

// Algorithms 4.2 and 4.3, then the samples' restricted Delaunay triangulation as a mesh.
SampleResult run(const skin::Skin& sk, const SampleOptions& opt, SampleSink* sink) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const SamplingParameters par(opt.gamma, opt.epsilon, opt.termination == Termination::kCover);
  SampleSet samples;
  SampleStats stats;
  std::vector<std::array<std::uint32_t, 3>> faces;
  clock::time_point t1, t1x, t1b;
  {
    SampleTriangulation tri(detail::CandidateTriangles::triangulation_options());
    if (opt.scaffold) {
      const detail::Scaffold scaffold = detail::make_scaffold(sk, opt);
      if (!scaffold.points.empty()) tri.insert_scaffold(scaffold.points);
      stats.scaffold = scaffold.points.size();
      stats.scaffold_outer = scaffold.outer;
    }
    RestrictedDelaunay rd(sk, par, samples, tri);
    detail::FrontEdges front;
    detail::CandidateTriangles candidates(par, samples, tri, rd, front);
    detail::SamplePlacement placement(sk, par, opt.progress_seconds, opt.progress_label, samples, tri, candidates, front);
    if (sink) sink->restart();
    placement.set_sink(sink);

    // Per component, a seed patch, then the front until no edge is left (Algorithm 4.2, with
    // Algorithm 4.3 on each new sample's star): an even eps-sampling (Theorem 4.2.2).
    const auto& comps = sk.components();
    for (std::uint32_t k = 0; k < comps.size(); ++k) {
      if (!meshes_component(comps[k], opt.cavities)) continue;
      placement.seed(comps[k], k);
      placement.drain_front();
    }
    t1 = clock::now();

    // The samples' restricted Delaunay triangulation, and the gaps it shows closed.
    std::vector<RestrictedTriangle> found;
    std::vector<GapWitness> gaps;
    found.reserve(candidates.size() + candidates.size() / 8);  // about the output's size
    rd.extract(&candidates, found, gaps);
    t1x = clock::now();
    stats.gap_rounds = close_gaps(placement, candidates, rd, samples, found, gaps, stats);
    RestrictedDelaunay::sort(found);
    t1b = clock::now();

    faces = oriented(found);
    stats.samples = placement.inserted();
    stats.rejected = placement.rejected();
    stats.front_edges = placement.front_edges();
    stats.hole_points = placement.hole_points();
    stats.candidates = candidates.marked();
    stats.stale = candidates.stale();
    stats.restricted_tests = candidates.tests();
    stats.witnesses_reused = rd.witnesses_reused();
    stats.scaffold_cuts = rd.scaffold_cuts();
  }  // the triangulation and the front's structures go first: the mesh is built in their memory
  AssembledMesh assembled = assemble_mesh(sk, std::move(samples), std::move(faces));
  SampleResult out;
  out.mesh = std::move(assembled.mesh);
  out.components = std::move(assembled.components);
  const auto t2 = clock::now();
  stats.seconds_sampling = std::chrono::duration<double>(t1 - t0).count();
  stats.seconds_gaps = std::chrono::duration<double>(t1b - t1x).count();
  stats.seconds_extraction = std::chrono::duration<double>((t1x - t1) + (t2 - t1b)).count();
  out.stats = stats;
  out.angle_bound_deg = angle_bound_deg(opt.gamma, opt.epsilon);
  return out;
}

}  // namespace

bool meshes_component(const skin::SkinComponent& c, Cavities which) {
  const bool cavity = c.kind == skin::SkinComponent::Kind::kCavity;
  return !((which == Cavities::kRemove && cavity) || (which == Cavities::kOnly && !cavity));
}

std::size_t meshed_components(const skin::Skin& skin, Cavities which) {
  std::size_t n = 0;
  for (const skin::SkinComponent& c : skin.components()) n += meshes_component(c, which) ? 1u : 0u;
  return n;
}

// With a scaffold the result is taken only when nothing shows that the scaffold mattered: no
// test window was cut by a scaffold cell (then every verdict on a triangle of the samples is
// the one without it), and the output is a closed oriented manifold with one component per
// meshed skin component. Its triangles are restricted Delaunay for the samples alone (a
// witness nearest to a, b, c among samples and scaffold is nearest among the samples), so a
// closed surface of them, one per component, is the samples' whole restricted Delaunay
// triangulation. Otherwise the run is repeated without the scaffold.
SampleResult sample_mesh(const skin::Skin& skin, const SampleOptions& options,
                         SampleSink* sink) {
  const std::string why = check_parameters(options.gamma, options.epsilon);
  if (!why.empty()) throw std::invalid_argument(why);
  if (const std::string no = check_shrink(skin.shrink()); !no.empty()) {
    throw std::invalid_argument(no);
  }
  SampleResult r = run(skin, options, sink);
  r.topology = analyse_topology(r.mesh);
  if (r.stats.scaffold == 0) return r;
  const MeshTopology& topo = r.topology;
  if (r.stats.scaffold_cuts == 0 && topo.closed_oriented_manifold() &&
      topo.components == meshed_components(skin, options.cavities))
    return r;
  SampleOptions plain = options;
  plain.scaffold = false;
  const SampleStats first = r.stats;
  r = run(skin, plain, sink);
  r.topology = analyse_topology(r.mesh);
  r.stats.scaffold_rerun = true;
  r.stats.scaffold_cuts = first.scaffold_cuts;
  return r;
}

}  // namespace skinmesh::mesh
