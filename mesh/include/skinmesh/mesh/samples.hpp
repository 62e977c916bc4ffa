// SPDX-License-Identifier: MIT
// The samples of an epsilon-sampling of the skin (thesis Chapter 4) and the parameters that
// govern it: what the sample mesher's parts, and the meshers built on its samples, share.
//
// A sample is split in two records: its site (position and local length scale rho), which
// the tests and the extractions read at random, 32 bytes in a row; and its attributes
// (outward normal, skin component, mixed cell), which the front and the output read.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "skinmesh/kernel/types.hpp"
#include "skinmesh/skin/skin.hpp"

namespace skinmesh::mesh {

// gamma (the gamma-balls' radius factor) and epsilon, and the factors of rho in the tests:
// the small circumradius eps/(1-eps) (Lemma 4.2.1; twice it is the reach of a witness) and
// the narrow window eps^2/2 (Lemma 4.2.2).
struct SamplingParameters {
  SamplingParameters(double gamma_, double epsilon_)
      : gamma(gamma_),
        epsilon(epsilon_),
        small(epsilon / (1 - epsilon)),
        narrow(epsilon * epsilon / 2) {}
  double gamma, epsilon;
  double small, narrow;
};

struct SampleSite {
  Point3 p;
  double rho = 0;
};
struct SampleAttributes {
  Vec3 n;                       // unit outward normal
  std::uint32_t component = 0;  // index into Skin::components()
  skin::MixedCell cell;         // its patch: a start for walks near it
};

// Samples 0, 1, 2, ... in insertion order; the two arrays are parallel.
struct SampleSet {
  std::vector<SampleSite> sites;
  std::vector<SampleAttributes> attributes;

  std::size_t size() const { return sites.size(); }
  bool empty() const { return sites.empty(); }
  // The least rho of three samples (rho_abc of the tests).
  double least_rho(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    return std::min({sites[a].rho, sites[b].rho, sites[c].rho});
  }
};

}  // namespace skinmesh::mesh
