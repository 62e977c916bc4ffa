// SPDX-License-Identifier: MIT
// The sample mesher's front and point placement (thesis Algorithm 4.2, §4.4): per skin
// component a seed patch of two triangles (seed()), then the front's edges are taken one by
// one (drain_front()): for a front edge ab the new point is placed on the tangent plane at a,
// across ab from its candidate triangles, at (1+sqrt 3)/2 times the distance from ab's midpoint
// to the corner point where the gamma-circles of a and b meet (§4.4.2), and projected onto the
// skin along a's normal. A point inside the restricted union of balls (within gamma rho(p) of
// a sample p) or whose own ball is not empty is discarded (ball_free(), on a SampleGrid);
// an accepted one is inserted into the samples' triangulation with a hint cell at a (§4.4.3)
// and its star tested for candidates (candidate_triangles.hpp).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "candidate_triangles.hpp"
#include "front_edges.hpp"
#include "skinmesh/mesh/sample_grid.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"
#include "skinmesh/mesh/sample_triangulation.hpp"
#include "skinmesh/mesh/samples.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh::detail {

class SamplePlacement {
 public:
  SamplePlacement(const skin::Skin& skin, const SamplingParameters& parameters, double progress_seconds,
                  std::string progress_label,
                  SampleSet& samples, SampleTriangulation& triangulation,
                  CandidateTriangles& candidates, FrontEdges& front);
  // Told of each sample inserted (sample_mesher.hpp), if set.
  void set_sink(SampleSink* sink) { sink_ = sink; }

  // Two seed triangles around skin component `index`'s seed point (§4.4.1, Fig. 4.6).
  void seed(const skin::SkinComponent& c, std::uint32_t index);
  // Processes front edges and holes until none is left.
  void drain_front();
  // Adds p (on the skin) as a sample of `component` when its gamma-ball is empty and it lies
  // in no sample's, inserted with a hint cell at sample `near`; false when it is not added.
  // hint_holds_p: p is a crossing found in hint_cell (Skin::project), which holds it up to
  // the rounding of the walk; its location would only confirm it.
  bool insert(const Point3& p, std::uint32_t component, std::uint32_t near,
              skin::MixedCell hint_cell = {}, bool hint_holds_p = false);

  std::size_t inserted() const { return inserted_; }
  std::size_t rejected() const { return rejected_; }
  std::size_t front_edges() const { return front_edges_; }
  std::size_t hole_points() const { return hole_points_; }  // inserted at holes' witnesses

 private:
  std::uint32_t nearest(const Point3& x, std::uint32_t start) const;
  bool ball_free(const Point3& v, double rho_v, double slack = 1) const;
  Vec3 oriented_normal(const SampleTriangle& t) const;
  void process(std::uint32_t a, std::uint32_t b);
  void progress();

  const skin::Skin& sk_;
  const SamplingParameters& par_;
  SampleSet& samples_;
  SampleSink* sink_ = nullptr;
  SampleTriangulation& tri_;
  CandidateTriangles& candidates_;
  FrontEdges& front_;
  SampleGrid grid_;                   // the samples, for ball_free()
  std::vector<SampleTriangle> tris_;  // process()'s candidates at the edge
  std::size_t inserted_ = 0, rejected_ = 0, front_edges_ = 0, hole_points_ = 0;
  double progress_seconds_;
  std::string progress_label_;
  std::chrono::steady_clock::time_point last_progress_ = std::chrono::steady_clock::now();
};

}  // namespace skinmesh::mesh::detail
