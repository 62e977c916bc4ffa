// SPDX-License-Identifier: MIT
// The Euler check of the critical points and the Morse-Smale complex of a height function
// h(x) = <d, x> on the skin surface (thesis §3.2 "Euler Characteristic", §3.3 "Construction").
//
// The complex. Its vertices are the critical points of h; its arcs are the integral lines of
// h's gradient on the surface from each saddle, two ascending (ending at maxima) and two
// descending (ending at minima); they cut every component of the skin that has a saddle into
// quadrangles min-saddle-max-saddle [Edelsbrunner, Harer, Zomorodian 2003]. A component
// without a saddle is a sphere with one minimum and one maximum and no arc (one "region").
//
// Tracing (morse_smale.cpp has the details and the reasons):
// - the direction is count_critical_points'(so tilted when the requested one has degenerate
//   critical points): every vertex is then non-degenerate and interior to its mixed cell;
// - the start directions at a saddle are the eigenvectors of the Hessian of h restricted to
//   the surface, -lambda Hess F on the tangent plane with d = lambda grad F: the eigenvector of
//   the positive eigenvalue ascends;
// - each step moves by Delta = step_factor * rho(x) (0.04 rho; the thesis's 0.2 rho is too
//   coarse: docs/thesis.md has the figures), never more than
//   near_factor times the distance to the nearest critical point (so an arc cannot jump past
//   one), along the unit gradient (Heun's predictor-corrector: the gradient at the start and at
//   the predicted point), and projects back onto the skin along the normal at the step's start
//   (Fig. 3.6); a step that leaves the surface or does not move h the arc's way is tried again
//   at half the length, up to 6 times;
// - an arc ends when it comes within end_factor * rho of an extremum of its kind; it fails when
//   it comes as close to an extremum of the other kind, leaves the surface (no crossing of the
//   normal line within Delta), stops increasing (ascending) or decreasing (descending) h, or
//   exceeds max_steps. Coming within saddle_factor * rho of a saddle (closer than the tracing
//   can resolve the side it passes on) is the degenerate case of §3.3: the arc is
//   moved sideways past it, into the quadrant between its incoming ray and the saddle's
//   outgoing ray (of the arc's kind) on its side, and the arc records that. Such an arc is an
//   integral line from saddle to saddle, so h is no Morse-Smale function: the complex is then
//   traced again for a slightly tilted direction (up to max_tilts times, 1e-3 rad first), and
//   the complex says how often.
// - joins: integral lines into one extremum converge, often several rho before it, to closer
//   than the tracing error, and their polylines cross (the thesis's failure on bumpy
//   molecules, §4.1). A step that comes within join_factor * rho (the checks' crossing
//   tolerance) of an arc of its kind traced before ends the arc's own polyline there: the arc
//   joins that one on the side its last point lies and follows it to its extremum. Not within
//   0.1 rho of either arc's saddle (where two arcs of one saddle start close together), nor
//   before the last point where the other arc passes within 0.01 rho of another saddle (arcs
//   that close may part there). The arcs are first traced without joins (witnesses), and a
//   join is refused when a witness of the other kind comes as near the step: it would lie
//   between the two. After the tracing, each arc with the arcs joined to it is a bundle
//   ordered across (those joining one arc on one side lie in the order they joined it, the
//   first innermost), and each joined arc's tail is the other's polyline moved sideways by
//   its place in the bundle times a spacing (join_offset * rho in all), back onto the skin,
//   the offset fading to zero near the extremum.
//
// The checks (check_morse_smale) do not trust the tracer: they look at the polylines and the
// indices only, and each returns sentences for what it finds wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skinmesh/morse/critical_points.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::morse {

// #min - #saddle + #max = chi(skin) for count_critical_points' direction (thesis §3.2).
struct EulerCheck {
  CriticalCounts counts;
  long long chi = 0;   // skin.euler(), 2 chi(dual complex) (Lemma 3.2.1)
  bool holds = false;
  std::string reason;  // empty when it holds, else one sentence with the counts and chi
};
EulerCheck check_euler(const skin::Skin& skin, Vec3 direction = {0, 1, 0});

enum class ArcKind : unsigned char { kAscending, kDescending };
const char* to_string(ArcKind k);

inline constexpr std::uint32_t kNoVertex = ~std::uint32_t{0};

struct MorseSmaleArc {
  std::uint32_t saddle = kNoVertex;    // index into MorseSmaleComplex::vertices
  std::uint32_t extremum = kNoVertex;  // kNoVertex when the tracing failed
  ArcKind kind = ArcKind::kAscending;
  // Skin points from the saddle to the extremum, both included (the saddle alone on failure
  // before the first step).
  std::vector<Point3> points;
  std::uint32_t perturbations = 0;  // saddles passed sideways (the degenerate case)
  std::string failure;              // empty when the arc ended at an extremum of its kind
  // An arc that came within join_factor * rho of an arc of its kind traced before follows it
  // to its extremum (see below): the arc it joined, the number of its own points (the rest is
  // the other's polyline moved sideways by `offset`, on `side` +1 left or -1 right of it seen
  // from outside along the flow). Unjoined: kNoArc, every point its own.
  static constexpr std::uint32_t kNoArc = ~std::uint32_t{0};
  std::uint32_t joined = kNoArc;
  std::uint32_t own_points = 0;
  std::uint32_t joined_at = 0;  // the index of the joined arc's point the tail starts from
  int side = 0;
  double offset = 0;
};

struct MorseSmaleOptions {
  // Delta = step_factor * rho. With the thesis's 0.2 (§3.3) the arcs cross or the regions are
  // wrong on 56 of 100 random sets; with 0.04 on 9 (docs/thesis.md has the figures).
  double step_factor = 0.04;
  double near_factor = 0.5;   // Delta <= near_factor * distance to the nearest critical point
  double start_factor = 1e-3; // first step off a saddle, times rho there
  double end_factor = 1e-4;   // an arc ends within end_factor * rho of an extremum
  double saddle_factor = 1e-3;  // an arc within saddle_factor * rho of a saddle meets it
  double pass_factor = 1e-2;  // the sideways offset past a saddle met (the degenerate case)
  double join_factor = 1e-2;  // an arc this close to one of its kind (times rho) joins it
  double join_offset = 1e-3;  // the sideways offset of a joined arc's tail, times rho
  std::size_t max_steps = 20000;
  std::size_t max_tilts = 3;  // re-tracings for tilted directions when an arc meets a saddle
};

struct MorseSmaleComplex {
  Vec3 direction;                       // the unit direction traced (count_critical_points')
  std::vector<CriticalPoint> vertices;  // the non-degenerate critical points
  std::vector<MorseSmaleArc> arcs;      // four per saddle: ascending, ascending, desc., desc.
  std::size_t failed_arcs = 0;
  std::size_t perturbations = 0;        // saddles passed sideways, summed over the arcs
  std::size_t joined_arcs = 0;          // arcs that follow an arc of their kind to its end
  std::size_t refused_joins = 0;        // joins refused for an arc of the other kind between
  std::size_t tilts = 0;                // re-tracings for tilted directions (0..max_tilts)
  std::size_t retraced_passes = 0;      // the passes of the attempts given up for a tilt
  std::size_t steps = 0;                // tracing steps over all arcs and attempts
  std::size_t shortened_steps = 0;      // steps taken only at a fraction of their length
  bool ok = false;
  std::string status;                   // "ok", or the first failed arc and why (a sentence)
};

MorseSmaleComplex morse_smale_complex(const skin::Skin& skin, Vec3 direction = {0, 1, 0},
                                      const MorseSmaleOptions& options = {});

// The number of regions the complex should have, F = sum over the components with a saddle of
// chi_c - V_c + E_c, plus one per saddle-free component; and the number found by walking the
// faces of the rotation system. Filled by check_morse_smale, with how many of its sentences are
// of each kind.
struct MorseSmaleRegions {
  long long expected = 0;
  long long walked = 0;
  long long quadrangles = 0;  // walked regions min-saddle-max-saddle
  std::size_t failed_arcs = 0;      // sentences on arcs that failed
  std::size_t crossings = 0;        // on pairs of arcs that cross
  std::size_t region_problems = 0;  // on the regions, their count and the components
};

// Sentences for what is wrong (empty: consistent):
// - an arc that failed, or ends at a vertex that is no extremum of its kind, or whose
//   polyline does not start at its saddle and end at its extremum;
// - a saddle without exactly two ascending and two descending arcs, or whose arcs do not
//   alternate ascending/descending around it (by the tangent-plane angles of their first
//   segments);
// - two arcs that cross (segments of different arcs whose projections onto the tangent plane
//   intersect and that are within the chord tolerance of each other in space; segments near a
//   shared end point, within 0.05 rho, are left out);
// - the regions: V - E + F = chi with F from walking the faces of the rotation system, and every
//   region a quadrangle min-saddle-max-saddle; a saddle-free component is one minimum and one
//   maximum without arcs.
std::vector<std::string> check_morse_smale(const skin::Skin& skin, const MorseSmaleComplex& msc,
                                           MorseSmaleRegions* regions = nullptr);

// The complex as a graph on the surface. Dart 2a runs from arc a's saddle to its extremum,
// 2a + 1 back; the rotation at a vertex lists the darts leaving it counter-clockwise seen from
// outside. rotation_system() orders them by the tangent-plane angle at which each arc leaves
// (at an extremum its last point at least 0.05 rho away), over the arcs `use` marks (empty:
// those that did not fail).
std::vector<std::vector<std::uint32_t>> rotation_system(const skin::Skin& skin,
                                                     const MorseSmaleComplex& msc,
                                                     const std::vector<char>& use = {});

// An arc's ends only; saddle == kNoVertex marks an arc that is absent.
struct ArcEnds {
  std::uint32_t saddle = kNoVertex;
  std::uint32_t extremum = kNoVertex;
  ArcKind kind = ArcKind::kAscending;
};

// The checks of check_morse_smale that need only the graph: every rotation lists darts leaving
// its vertex, each present dart once; the arcs alternate ascending/descending around each
// saddle with four; the faces walked are quadrangles min-saddle-max-saddle; V - E + F = chi
// with the saddle-free components (an isolated min and max) counted once; as many connected
// parts as the skin has components. `alive` (empty: all) marks the vertices that count. Fills
// the region counts of `tally` (expected, walked, quadrangles).
std::vector<std::string> check_regions(long long chi, std::size_t skin_components,
                                       const std::vector<CriticalKind>& kinds,
                                       const std::vector<char>& alive,
                                       const std::vector<ArcEnds>& arcs,
                                       const std::vector<std::vector<std::uint32_t>>& rotation,
                                       MorseSmaleRegions& tally);

}  // namespace skinmesh::morse
