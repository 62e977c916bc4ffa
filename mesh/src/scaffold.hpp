// SPDX-License-Identifier: MIT
// The sample mesher's scaffold (SampleOptions::scaffold): points inserted into the samples'
// Delaunay triangulation before the first sample, far from the skin, that cut the large
// tetrahedra spanning the body and the space around it, which each insertion would otherwise
// destroy and rebuild. Triangles with a scaffold vertex are never samples' triangles
// (SampleTriangulation::is_sample_vertex), and the result is certified (sample_mesh()).
//
// Inside: the centres of the larger spheres. A sphere's centre z lies at depth at least its
// shrunk radius sqrt(s) r inside the body (the body holds every shrunk ball: F(x) <=
// |x - z|^2 - s r^2 by the definition of F, docs/design.md §4). On the sphere patches the local
// length scale is a shrunk radius sqrt(s) r_k, and the tests look only at points y within about
// (eps / (1 - eps) + eps^2 / 2) rho < rho / 4 of a triangle's vertices, near the skin. With
// r >= 3/4 r_k, z is farther than 3/4 rho from the patches of sphere k, and such a y is
// nearer to the vertices than to z: z changes no verdict there. Only spheres k with
// |z_k - z| < 2 r_k + r can have such y near z (the patch of k lies within sqrt(s) r_k of
// z_k, its tests within a quarter of that beyond), so the rule is local: r at least 3/4 of
// the largest radius among those spheres (scaffold_centres). Elsewhere rho can exceed the
// shrunk radii (the concave patches of a large void), so the argument is not a proof; the
// result is certified instead (no test window cut by a scaffold cell, and one closed
// manifold per component) and the run repeated without the scaffold when it is not.
//
// Outside (outer_scaffold): the tetrahedra there span the concavities and the space around
// the molecule, and most of them are destroyed and rebuilt by each insertion nearby. The body
// lies in the union of the spheres (a convex combination's power function is the same
// combination of the spheres' ones, so where it is negative one of theirs is; and shrinking a
// ball keeps it inside), so a point at least D from every sphere is at least D from the skin;
// with D = r_max / 2 it is farther than the tests look (about rho / 4 beyond the vertices, rho
// at most sqrt(s) r_max on the sphere patches), and the same certificate covers the rest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh::detail {

struct Scaffold {
  std::vector<WeightedPoint> points;  // weight 0: the centres, then the outer points
  std::size_t outer = 0;              // of them outside the body
};

// The scaffold for the skin's spheres and the options' radius fraction and outer distance;
// none when fewer than 4 centres qualify (no gain; and the start of tiny inputs stays as it
// was).
Scaffold make_scaffold(const skin::Skin& skin, const SampleOptions& options);

// The spheres whose centres join the scaffold, in input order: radius r_j > 0 and at least
// f times the radius of every sphere k with |z_k - z_j| < 2 r_k + r_j; w_max the largest
// weight.
std::vector<std::uint32_t> scaffold_centres(std::span<const WeightedPoint> spheres, double f,
                                            double w_max);
// The outer points at `distance` from the spheres (r_max the largest radius).
std::vector<Point3> outer_scaffold(std::span<const WeightedPoint> spheres, double distance,
                                   double r_max);

}  // namespace skinmesh::mesh::detail
