// SPDX-License-Identifier: MIT
// The samples' Delaunay triangulation, built on a second thread while the epsilon-sampling
// mesher makes them (step 1 of tet_mesher.hpp needs it, and the surface mesher uses one core):
// skin-tet passes a SampleStream to mesh::sample_mesh() as its sink and then to tet_mesh(),
// which adopts the triangulation when its points are exactly the surface mesh's vertices in
// order (every sample used by a triangle, the usual case), and otherwise builds it from the
// vertices as without a stream.
//
// The triangulation is the same simplicial complex either way: without weights, with the
// perturbation keyed by the point indices (kernel/predicates.hpp), the perturbed Delaunay
// triangulation of the points does not depend on the order they are inserted in. Only the
// cells' numbering differs, which the later steps read (their ties), so the mesh made with a
// stream is not the mesh made without one; each run is deterministic (the samples are
// inserted in the mesher's order, whatever the threads' timing).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "skinmesh/delaunay/regular_triangulation.hpp"
#include "skinmesh/kernel/types.hpp"
#include "skinmesh/mesh/sample_mesher.hpp"

namespace skinmesh::tet {

class SampleStream final : public mesh::SampleSink {
 public:
  // Starts the thread (it waits for samples). Destroyed before finish() (the surface mesher
  // failed), it stops without inserting the samples left.
  SampleStream();
  SampleStream(const SampleStream&) = delete;
  SampleStream& operator=(const SampleStream&) = delete;
  ~SampleStream() override;

  void restart() override;
  void sample(std::uint32_t index, const Point3& p) override;

  // Waits until every sample seen is inserted, and hands over the triangulation (sphere i is
  // sample i, weight 0) and the samples' points; at most once. Rethrows what the thread threw.
  struct Built {
    delaunay::RegularTriangulation dt;
    std::vector<Point3> points;
  };
  Built finish();

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Point3> points_;     // this run's samples, in order (guarded)
  std::uint64_t generation_ = 0;   // restarts (guarded)
  bool done_ = false;              // finish() or the destructor (guarded)
  std::atomic<bool> abandon_{false};  // the destructor before finish(): stop at once
  std::size_t inserted_ = 0;       // samples the thread has inserted (guarded)
  delaunay::RegularTriangulation dt_;  // the thread's until it stops
  std::exception_ptr error_;
  std::thread thread_;  // (last: it starts once the rest is built)
};

}  // namespace skinmesh::tet
