// SPDX-License-Identifier: MIT
#include "skinmesh/tet/sample_stream.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace skinmesh::tet {

SampleStream::SampleStream() : thread_([this] { run(); }) {}

SampleStream::~SampleStream() {
  abandon_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SampleStream::restart() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    points_.clear();
    ++generation_;
  }
  wake_.notify_all();
}

void SampleStream::sample(std::uint32_t index, const Point3& p) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (index != points_.size())
      throw std::logic_error("sample stream: sample " + std::to_string(index) +
                             " arrived out of order");
    points_.push_back(p);
    // Woken in batches: a notification per sample would cost the mesher more than the
    // thread's waiting saves.
    wake = points_.size() % 64 == 0;
  }
  if (wake) wake_.notify_one();
}

// Takes the samples not yet inserted in batches (copied under the lock, inserted outside it);
// a restart begins a new triangulation.
void SampleStream::run() {
  try {
    std::uint64_t generation = 0;
    std::vector<Point3> batch;
    for (;;) {
      std::size_t from = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] {
          return done_ || generation_ != generation || points_.size() > inserted_;
        });
        if (generation_ != generation) {
          generation = generation_;
          inserted_ = 0;
          lock.unlock();
          dt_ = delaunay::RegularTriangulation();
          continue;
        }
        if (abandon_) return;
        if (points_.size() == inserted_) {
          if (!done_) continue;
          lock.unlock();
          // Inserted one at a time along the front, the cells lie scattered in memory; the
          // later steps walk them in space.
          dt_.compact_cells();
          return;
        }
        from = inserted_;
        batch.assign(points_.begin() + static_cast<std::ptrdiff_t>(from), points_.end());
      }
      for (const Point3& p : batch) {
        if (abandon_) return;
        (void)dt_.insert({p, 0});
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (generation_ == generation) inserted_ = from + batch.size();
    }
  } catch (...) {
    error_ = std::current_exception();
  }
}

SampleStream::Built SampleStream::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  Built out{std::move(dt_), std::move(points_)};
  dt_ = delaunay::RegularTriangulation();
  points_.clear();
  return out;
}

}  // namespace skinmesh::tet
