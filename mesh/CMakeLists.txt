# SPDX-License-Identifier: MIT
# skinmesh_mesh: surface meshes (indexed storage), quality and topology statistics, file formats.
add_library(skinmesh_mesh STATIC
  src/candidate_triangles.cpp
  src/half_edges.cpp
  src/mesh_assembly.cpp
  src/mesh_certificate.cpp
  src/mesh_geometry.cpp
  src/mesh_io.cpp
  src/mesh_io_read_ply.cpp
  src/mesh_io_read_text.cpp
  src/mesh_io_write.cpp
  src/mesh_io_write_msms.cpp
  src/mesh_io_write_vtk.cpp
  src/mesh_topology.cpp
  src/restricted_delaunay.cpp
  src/sample_mesher.cpp
  src/sample_placement.cpp
  src/scaffold.cpp
  src/self_intersections.cpp
  src/size_estimate.cpp
  src/surface_improve.cpp
  src/surface_refine.cpp
  src/surface_mesh.cpp
  src/sweep_fallback.cpp
  src/sweep_mesher.cpp)
add_library(skinmesh::mesh ALIAS skinmesh_mesh)
target_include_directories(skinmesh_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skinmesh_mesh
  PUBLIC skinmesh::morse skinmesh::skin skinmesh::delaunay skinmesh::kernel
  PRIVATE skinmesh::options)
