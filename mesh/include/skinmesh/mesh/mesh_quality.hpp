// SPDX-License-Identifier: MIT
// Quality and validity of surface meshes, the independent output checks of docs/design.md §6
// (they know nothing of how a mesh was made): angles, the minimum-angle histogram and the
// enclosed volume (mesh_geometry.hpp), combinatorial topology (mesh_topology.hpp) and exact
// self-intersections (self_intersections.hpp).
#pragma once

#include "skinmesh/mesh/mesh_geometry.hpp"
#include "skinmesh/mesh/mesh_topology.hpp"
#include "skinmesh/mesh/self_intersections.hpp"
