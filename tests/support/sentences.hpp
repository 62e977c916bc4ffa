// SPDX-License-Identifier: MIT
// The checks' sentences in the tests: all of them in one message, and whether one names a thing.
#pragma once

#include <string>
#include <vector>

namespace skinmesh::test {

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

inline bool any_contains(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) != std::string::npos) return true;
  return false;
}

}  // namespace skinmesh::test
