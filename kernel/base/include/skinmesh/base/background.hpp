// SPDX-License-Identifier: MIT
// A task on a second thread while the caller goes on (the machine has two cores; the volume
// mesher and skin-tet run independent steps side by side). wait() joins it and rethrows what
// it threw; the destructor joins it too, so a return or an exception of the caller never
// leaves it running on the caller's locals (its exception is then dropped: the caller is
// already failing).
#pragma once

#include <exception>
#include <thread>
#include <utility>

namespace skinmesh::base {

class Background {
 public:
  template <class F>
  explicit Background(F&& task)
      : thread_([this, task = std::forward<F>(task)]() mutable {
          try {
            task();
          } catch (...) {
            error_ = std::current_exception();
          }
        }) {}
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    if (thread_.joinable()) thread_.join();
  }

  void wait() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::exception_ptr error_;  // (declared first: set by the thread, which starts last)
  std::thread thread_;
};

}  // namespace skinmesh::base
