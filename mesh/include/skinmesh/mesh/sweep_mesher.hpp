// SPDX-License-Identifier: MIT
// The sweeping mesher of the thesis's Chapter 3 (§3.4, Algorithms 3.1-3.3), first part: the
// initialization (the critical points, the Morse-Smale complex and its contraction of noisy
// pairs, morse/simplify.hpp) and an advancing front that sweeps each skin component from its
// minima upwards, always from the lowest front vertex.
//
// The front is the set of boundary edges of the partial mesh, each directed as its triangle
// has it (counter-clockwise seen from outside), so that the unmeshed surface lies on its right;
// the front edges form loops, each edge knowing the next. A vertex may lie on the front more
// than once (after two fronts touched there). The operations:
// - creation (§3.4.2): at each minimum left after the contraction, a bowl of six triangles
//   whose other vertices are the points of the tangent disk of radius r = 0.208 rho at 60
//   degrees, projected onto the skin along the normal;
// - creep: at the lowest front vertex v, between its front neighbours u (before) and w
//   (after), the unmeshed angle at v (counter-clockwise from u to w in the tangent plane) is
//   split into n = round(angle / 60 degrees) parts, the n - 1 new vertices at distance r(v)
//   projected onto the skin, and the fan of n triangles added; for an angle below 75 degrees
//   (the wing of §3.4.2) the single triangle (v, u, w);
// - bridge and seal, in the general form of an advancing front's merge: when another front
//   vertex z lies within 1.3 r of v inside the unmeshed angle at v (and v inside the one at
//   z), or a new vertex of the fan would come within r/2 of z (and v lies at most 30 degrees
//   outside z's angle), the triangle (v, z, w) or (v, u, z) joins the two places of the front,
//   which merges two loops (a bridge at a saddle) or splits one; a loop of three edges is
//   closed by its triangle (the seal at a maximum);
// - a fan must also leave the rest of the front uncovered: no front vertex inside one of its
//   triangles and no front edge across one (in v's tangent plane, for the front on v's side of
//   the skin); a covered vertex is joined as a near one is, and otherwise v waits;
// - a departure whose fan would come within r/2 of a front it cannot join is put off, its
//   priority raised by r (at most 3 times per vertex): the front around it moves first;
// - the joins that change the front's topology (bridges: two loops merged, or one split into
//   two of more than 8 edges each) are counted with their distance to the nearest saddle left
//   after the contraction, in its protecting radii (the thesis bridges only inside them);
// - a slit, a place whose two front edges leave its vertex in nearly the same direction, the
//   triangles there overlapping a little (their angles and the places' open angles sum to
//   about 4 pi: the tangent plane reads the slit's angle as a full turn), is closed as soon as
//   an operation leaves it: the nearer of its two neighbours splits the triangle on the other
//   one's front edge in two.
// The complex serves only to place the bowls: they start at the minima contract_by_arc_ends leaves
// (morse/simplify.hpp; on a consistent complex the contraction's own), while a second thread
// checks the complex and contracts it with its regions for the report. After the sweep and the
// quality pass (surface_improve.hpp), the local refinement by flips, contractions and insertions
// to Conditions [L] and [U] (§3.4.4; surface_refine.hpp), on the closed mesh. With
// refine_in_sweep (off by default, an experiment: docs/thesis.md) the same refinement also runs
// during the sweep, as the thesis has it: after each step on its new triangles, with the
// front's edges never flipped, its vertices never removed, and an insertion beyond the front
// splitting the front edge instead when that edge is at least two disk radii long (else the
// triangle waits until the edge has left the front). With
// hold_at_saddles (off by default, an experiment: docs/thesis.md) the thesis's rule at saddles:
// a departure vertex inside the protecting sphere of a saddle not yet bridged waits until the
// front reaches the sphere from another side, then the two sides are joined there. The mesher
// returns its mesh and the caller certifies it (mesh_certificate.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/surface_mesh.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh {

struct SweepOptions {
  Vec3 direction{0, 1, 0};    // the height (count_critical_points tilts it when degenerate)
  double disk_factor = 0.208; // the tangent disks' radius, times rho (§3.4.3)
  std::size_t max_triangles = 50'000'000;
  // When set, no bowl starts at a minimum it accepts (the fallback's components).
  std::function<bool(const Point3&)> skip_seed;
  // The thesis's rule at saddles: the front waits in a saddle's protecting sphere until it
  // reaches it from another side, and bridges there.
  bool hold_at_saddles = false;
  // The thesis's refinement during the sweep (§3.4.4): after each step, the stacks on its new
  // triangles, with the front's edges not flipped and front-edge splits for insertions beyond
  // the front. The refinement after the sweep, on the closed mesh, runs either way.
  bool refine_in_sweep = false;
};

struct SweepResult {
  SurfaceMesh mesh;  // positions, normals, rho and triangles
  bool ok = false;   // the sweep closed every front (the mesh is still to be certified)
  std::string status;  // "ok" or why the sweep stopped
  morse::CriticalCounts before, after;  // the critical points before and after contraction
  std::size_t contracted_pairs = 0;
  // Whether the traced Morse-Smale complex (and its contraction) checked; when not, the
  // bowls start at every minimum and complex_status says what was wrong.
  bool complex_consistent = false;
  std::string complex_status;
  std::size_t creations = 0, creeps = 0, wings = 0, joins = 0, seals = 0;
  std::size_t postponed = 0;  // departures put off because the fan would collide
  std::size_t covers = 0;     // fans that would have covered a front edge or vertex
  std::size_t slits = 0;      // places of about zero angle closed by a split (close_slit)
  // The joins that merge two loops of the front or split one into two of more than 8 edges
  // each (bridges), those of them within 1 and 2 protecting radii of a saddle left after the
  // contraction, and the farthest, in protecting radii of its nearest such saddle (infinite
  // when none is left).
  std::size_t bridges = 0, bridges_within_1 = 0, bridges_within_2 = 0;
  double bridge_farthest = 0;
  // The thesis's rule at saddles: departures held in a protecting sphere (counted each time),
  // the bridges made there between two sides, and the saddles given up (the queue ran empty
  // with a front still waiting there).
  bool saddle_hold = false;  // the rule was on (SweepOptions::hold_at_saddles)
  std::size_t holds = 0, bridges_held = 0, saddles_released = 0;
  std::size_t bridges_in_sphere = 0;  // bridges whose new edge meets a saddle's sphere
  // Each bridge's new edge, from the departure vertex v to the front vertex z it joined (the
  // positions when joined; the quality pass moves vertices later).
  std::vector<std::array<Point3, 2>> bridge_segments;
  std::size_t flips = 0, moves = 0;  // the quality moves after the sweep (surface_improve.hpp)
  // The local refinement after them (§3.4.4): its operations, whether its stacks ran empty,
  // whether it was undone (undo_refinement: its mesh had intersecting triangles), and the
  // edges and triangles that fail Conditions [L] and [U] in the mesh returned. When none
  // fails, the least angle is above arcsin(1 / Q^2) = 21.54 degrees (surface_refine.hpp).
  std::size_t refine_flips = 0, contractions = 0, insertions = 0;
  // With refine_in_sweep: the refinement's operations during the sweep, the insertions among
  // them made as a split of a front edge, the insertions that waited for the front to pass
  // (their front edge too short to split), and whether its stacks always ran empty.
  bool refine_in_sweep = false;
  std::size_t sweep_refine_flips = 0, sweep_contractions = 0, sweep_insertions = 0;
  std::size_t front_splits = 0;
  std::size_t sweep_waits = 0;  // insertions that waited for a front edge to leave the front
  std::size_t sweep_refine_stalls = 0;  // steps whose stacks reached the operation limit
  bool sweep_refine_finished = false;   // no step did
  bool refine_finished = false, refine_undone = false;
  std::size_t short_edges = 0, large_triangles = 0;
  // The mesh before the refinement, kept for undo_refinement. The refinement's operations are
  // checked against the skin's normals only, not for intersections: the caller's certificate
  // searches those (once, on the mesh it certifies) and gives the refinement up when they exist.
  std::optional<SurfaceMesh> unrefined;
  bool conditions_hold() const { return ok && short_edges == 0 && large_triangles == 0; }
  // Where the front stopped, when it stopped at a place (a collision, a front left open).
  std::optional<Point3> failed_at;
  // sweep_mesh_or_sample: the components (the sample mesher's numbering, skin::Skin's) meshed by
  // the sample mesher instead, each with the reason the sweep gave up on it.
  std::vector<std::uint32_t> fallback_components;
  std::vector<std::string> fallback_reasons;
  // Wall-clock seconds of the phases: the critical points, complex and contraction; the
  // front; the quality pass; the refinement.
  double seconds_complex = 0, seconds_front = 0, seconds_improve = 0, seconds_refine = 0;
};

SweepResult sweep_mesh(const skin::Skin& skin, const SweepOptions& options = {});

// The mesh before the refinement back in place of the refined one (whose triangles a
// certificate found intersecting), refine_undone set and the Conditions recounted on it;
// false when there is none to go back to (no refinement ran, or it was undone already).
bool undo_refinement(SweepResult& r);

// arcsin(1 / Q^2) in degrees for Q = 1.65 (21.54): the least angle of a mesh in which
// Conditions [L] and [U] hold everywhere (SweepResult::conditions_hold).
double sweep_angle_bound_deg();

// skin-mesh --fallback sample (beyond the thesis): the sweep, and where it stops, the sample
// mesher's mesh of the component it stopped in. That component is the one of the sample
// mesher's vertex nearest to where the front stopped; the sweep is run again without the bowls
// in it (its fronts never reach another component), until it finishes or every component it
// started on has fallen back. A finished sweep whose triangles intersect (exactly,
// find_self_intersections) has the components of those triangles fall back the same way. A
// whole that is not a closed oriented manifold with the skin's components and Euler
// characteristic is the sample mesher's for every component. Its intersection search is the one
// undo_refinement needs: a refined mesh whose triangles intersect is undone before any component
// falls back, and the result keeps no unrefined mesh. The mesh is the sweep's components and the sample mesher's
// others, each component's vertices and triangles together (the caller certifies it as a
// whole). ok is false only when the sample mesher itself fails (it throws then).
SweepResult sweep_mesh_or_sample(const skin::Skin& skin, const SweepOptions& options,
                                 const SampleOptions& sample_options);

}  // namespace skinmesh::mesh
