# SPDX-License-Identifier: MIT
# skinmesh_tet: tetrahedral meshes of the skin body and the solvent (thesis Chapter 5).
add_library(skinmesh_tet STATIC
  src/sample_stream.cpp
  src/spatial_index.cpp
  src/tet_certificate.cpp
  src/tet_exudation.cpp
  src/tet_mesh.cpp
  src/tet_mesher.cpp
  src/tet_quality.cpp
  src/tet_refinement.cpp
  src/tet_sculpture.cpp
  src/tet_io.cpp
  src/tet_io_medit_gmsh.cpp
  src/tet_io_tetgen_vtu_mcsf.cpp)
add_library(skinmesh::tet ALIAS skinmesh_tet)
target_include_directories(skinmesh_tet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skinmesh_tet
  PUBLIC skinmesh::mesh skinmesh::skin skinmesh::delaunay skinmesh::kernel
  PRIVATE skinmesh::base skinmesh::options)
