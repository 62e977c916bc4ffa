// SPDX-License-Identifier: MIT
// The member simplices of a subcomplex of an alpha complex, in the form the GF(2) homology
// oracle takes (header only: the suites that use it link the delaunay module).
#pragma once

#include "skinmesh/delaunay/alpha_complex.hpp"
#include "support/z2_homology.hpp"

namespace skinmesh::test {

inline oracle::SimplicialComplex members(const delaunay::AlphaComplex& ac,
                                         const delaunay::Subcomplex& k) {
  oracle::SimplicialComplex out;
  for (std::size_t i = 0; i < ac.vertices().size(); ++i)
    if (k.member[0][i]) out.vertices.push_back(ac.vertices()[i]);
  for (std::size_t i = 0; i < ac.edges().size(); ++i)
    if (k.member[1][i]) out.edges.push_back(ac.edges()[i]);
  for (std::size_t i = 0; i < ac.triangles().size(); ++i)
    if (k.member[2][i]) out.triangles.push_back(ac.triangles()[i]);
  for (std::size_t i = 0; i < ac.tetrahedra().size(); ++i)
    if (k.member[3][i]) out.tetrahedra.push_back(ac.tetrahedra()[i]);
  return out;
}

}  // namespace skinmesh::test
