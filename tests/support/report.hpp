// SPDX-License-Identifier: MIT
// Failure reporting shared by the suites that check many inputs per test.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "skinmesh/kernel/types.hpp"

namespace skinmesh::test {

inline const char* sign_name(Sign s) {
  return s == Sign::kPositive ? "POSITIVE" : (s == Sign::kNegative ? "NEGATIVE" : "ZERO");
}

// Collects failures: the first few in full (inputs as hex floats), then only the count, so a
// systematic failure does not print 100,000 lines. `noun` names them in the final count.
class Mismatches {
 public:
  explicit Mismatches(std::string what, std::string noun = "mismatches")
      : what_(std::move(what)), noun_(std::move(noun)) {}
  void add(const std::string& detail) {
    if (++count_ <= 8) ADD_FAILURE() << what_ << ": " << detail;
  }
  int count() const { return count_; }
  ~Mismatches() { EXPECT_EQ(count_, 0) << what_ << ": " << count_ << " " << noun_ << " in total"; }
  Mismatches(const Mismatches&) = delete;
  Mismatches& operator=(const Mismatches&) = delete;

 private:
  std::string what_;
  std::string noun_;
  int count_ = 0;
};

}  // namespace skinmesh::test
