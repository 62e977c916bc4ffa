// SPDX-License-Identifier: MIT
// The tetrahedral mesher of the skin body (thesis Chapter 5), on the epsilon-sampling mesher's
// output (sample_mesher.hpp): its vertices are the samples P, its triangles their restricted
// Delaunay triangulation.
//
//  1. Sculpture (§5.3.1). The Delaunay triangulation D_P of the samples; every surface
//     triangle must be one of its facets (a restricted Delaunay triangle is). T0 = the
//     tetrahedra whose circumcentre lies inside the body (F < 0). The surface triangles are
//     the protected facets; the tetrahedra are grouped by flood fill across the facets that
//     are not protected, and each group takes the region its protected facets' sides give
//     (tet_mesh.hpp). The boundary of T0 is compared with the surface, triangle for triangle:
//     each difference is reported with its reason (Lemma 5.3.1: a tetrahedron between a
//     triangle and the skin is a flat one with four surface vertices); the output's regions
//     are the flood fill's, whose boundary is the surface mesh by construction.
//  2. Prioritized Delaunay refinement (Algorithm 5.1). A tetrahedron of a meshed region is
//     skinny when r/l > c. The skinny tetrahedron whose circumcentre t has the largest
//     d'(t) = the distance to the nearest sample (Dey et al.'s approximation of the distance
//     to the skin) is taken from a max-priority queue (stale entries skipped); t is inserted
//     unless it lies in the protecting region (the union of the surface triangles' diametral
//     balls: the smallest ball through each triangle, of radius R_abc < eps/(1-eps) rho_abc by
//     Lemma 4.2.1) or outside the meshed regions, or its insertion would remove a protected
//     facet (never seen; checked on every insertion). Theorem 5.3.1 bounds the result by
//     c <= 2 eps / (gamma (1 - eps)).
//  3. Sliver exudation by pumping (Algorithms 5.2 and 5.3, Cheng, Dey, Edelsbrunner, Facello
//     and Teng, "Sliver exudation", J. ACM 47, 2000). For each interior vertex x of a sliver
//     (r/l <= c, minimum dihedral below the sliver angle) the weight w_x (a squared radius) is
//     raised through the critical weights of its star in increasing order -- each the weight
//     at which x's sphere becomes orthogonal to the orthosphere of a link triangle and the
//     tetrahedron across it, so that the triangulation flips -- within [0, (omega N(x))^2],
//     N(x) the distance to the nearest other vertex (the thesis writes both w^2 <= omega N and
//     w <= omega N; Cheng et al.'s condition is on the radius, w^2 <= (omega N)^2 with
//     omega < 1/2, which keeps the spheres disjoint: so no vertex is hidden), and kept at the
//     weight that maximizes the least dihedral angle of the star with no skinny tetrahedron;
//     the triangulation's weight change and undo do the flips exactly. No weight may bring x's
//     sphere closer than orthogonal to a protecting sphere (then every protected facet stays
//     regular). Slivers with four surface vertices (Lemma 5.3.1's) have no vertex to pump:
//     counted apart.
//  4. Beyond the thesis: the slivers left (and every tetrahedron below improve_angle_deg, which
//     step 3 leaves alone, and the skinny ones step 2 had to leave) are removed by inserting a
//     point chosen at random in
//     a small ball around the circumcentre (Li and Teng, "Generating well-shaped Delaunay
//     meshes in 3D", SODA 2001: a random point of the "picking region" kills the sliver
//     without making a new small one), accepted only when its star has no poor and no skinny
//     tetrahedron, it keeps every protected facet and it stays 2 sqrt(w) away from every
//     pumped vertex; the triangulation stays weighted Delaunay. The last few get up to six
//     circumcentres of the skinny cells such a point leaves, kept or undone with it; and a
//     point whose conflict region would cross the skin (or a box face) may enter with a
//     negative weight, the largest that keeps the region on its side (beyond Li and Teng: the
//     flat tetrahedra of four surface vertices no weight-0 point removes); after a round
//     that removed nothing, a star with poor cells is kept when all its cells beat the cell
//     it removes, and its poor cells go to the next round. The
//     cells against the skin,
//     which no pumping can help, are cleaned before step 3; the rest after it, and what is
//     left is pumped and cleaned once more (docs/thesis.md).
//
// With a box (BoxOptions), the samples of the box's faces (box_sampling.hpp) join P, the box is
// the hull of the triangulation, its triangles are protected too, and every region is meshed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/skin.hpp"
#include "skinmesh/tet/sample_stream.hpp"
#include "skinmesh/tet/tet_mesh.hpp"
#include "skinmesh/tet/tet_quality.hpp"

namespace skinmesh::tet {

struct TetOptions {
  double ratio = 1.5;             // c: skinny when r/l > c (Algorithm 5.1)
  double sliver_angle_deg = 5;    // a sliver: r/l <= c and minimum dihedral below this
  // Steps 3 and 4 work on every tetrahedron (not skinny) whose least dihedral angle is below
  // max(sliver angle, this): beyond the thesis, which stops at its slivers (the issue's
  // target is 10 degrees, aiming at 15).
  double improve_angle_deg = 15;
  double pump_omega = 0.4;        // pumped radius at most omega N(x), omega < 1/2
  bool exude = true;              // step 3
  bool cleanup = true;            // step 4
  double box_margin = 0;          // > 0: also the solvent in a box this far beyond the skin
  double progress_seconds = 0;    // seconds between progress lines on stderr; 0: none
  std::uint64_t seed = 1;         // of step 4's random points (the result is deterministic)
  // A bound on the Steiner points of step 2, as a multiple of the sample count (a safety net:
  // Theorem 5.3.1 proves termination).
  double max_steiner_factor = 200;
};

// Empty when the options are meaningful, otherwise the reason (c > 1, 0 < angle < 90,
// 0 < omega < 1/2, margin >= 0 and finite).
std::string check_options(const TetOptions& options);

struct TetStats {
  std::size_t surface_vertices = 0, surface_triangles = 0;
  // Step 1's triangulation was the one a SampleStream built beside the surface mesher.
  bool streamed_triangulation = false;
  std::size_t box_vertices = 0, box_triangles = 0;  // in the output (the grid's and those added)
  // Sculpture: tetrahedra whose circumcentre's side (F) disagrees with their region, and why.
  std::size_t sculpture_mismatches = 0;
  std::size_t sculpture_flat_surface_mismatches = 0;  // of them: four surface vertices
  std::vector<std::string> sculpture_notes;           // the first few, one sentence each
  // With the voids filled (Cavities::kRemove): the body's cells whose circumcentre lies
  // outside the skin, in the voids (not compared).
  std::size_t sculpture_filled = 0;
  // Refinement.
  std::size_t steiner_points = 0;      // circumcentres inserted inside
  std::size_t box_points = 0;          // circumcentres beyond the box, inserted on it
  std::size_t protected_skips = 0;     // circumcentres in the protecting region
  std::size_t outside_skips = 0;       // circumcentres outside the meshed regions
  std::size_t veto_skips = 0;          // insertions that would have removed a protected facet
  std::size_t skinny_left = 0;         // skinny tetrahedra in the output (the refinement left
                                       // them, their circumcentre protected; step 4 failed too)
  double theorem_bound = 0;            // 2 eps / (gamma (1 - eps)), Theorem 5.3.1
  // Exudation.
  std::size_t slivers_refined = 0;           // slivers of T_n
  std::size_t slivers_surface = 0;           // of them with four surface vertices
  std::size_t pumped_vertices = 0;           // output vertices with a weight > 0
  std::size_t pump_flips = 0;                // weight changes tried
  std::size_t slivers_after_pumping = 0;
  std::size_t cleanup_points = 0;            // points inserted by step 4
  std::size_t cleanup_weighted = 0;          // of them with a negative weight (see step 4)
  std::size_t cleanup_trials = 0;            // points step 4 tried (bounded)
  std::size_t slivers_left = 0;              // in the output
  std::size_t slivers_left_surface = 0;      // of them with four surface vertices
  double seconds_sculpture = 0, seconds_refinement = 0, seconds_exudation = 0,
         seconds_cleanup = 0;
};

struct RegionSummary {
  std::uint32_t region = 0;
  std::size_t tets = 0;
  double volume = 0;          // the sum of its tetrahedra's volumes
  std::uint32_t void_index = 0;  // for a cavity region: the void (alpha_complex.hpp order)
};

struct TetResult {
  TetMesh mesh;
  TetQuality t0, refined, final;  // T0, T_n, the output (the thesis's T-hat_n)
  TetStats stats;
  std::vector<RegionSummary> regions;
};

// Throws std::invalid_argument for bad options and std::runtime_error (with the reason) when
// a step cannot be carried out: a surface triangle that is not a Delaunay facet, a region the
// surface does not close, the Steiner bound reached. `stream`, if given, is the sink the
// surface mesher was run with (sample_stream.hpp): its triangulation is finished and used.
TetResult tet_mesh(const skin::Skin& skin, const mesh::SampleResult& surface,
                   const mesh::SampleOptions& surface_options, const TetOptions& options = {},
                   SampleStream* stream = nullptr);

}  // namespace skinmesh::tet
