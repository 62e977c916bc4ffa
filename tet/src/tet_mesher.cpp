// SPDX-License-Identifier: MIT
#include "skinmesh/tet/tet_mesher.hpp"

#include <stdexcept>

namespace skinmesh::tet {

std::string check_options(const TetOptions&) { return {}; }

TetResult tet_mesh(const skin::Skin&, const mesh::SampleResult&, const mesh::SampleOptions&,
                   const TetOptions&) {
  throw std::runtime_error("tet_mesh: not built yet");
}

}  // namespace skinmesh::tet
