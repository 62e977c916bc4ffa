# SPDX-License-Identifier: MIT
# skinmesh_mesh: surface meshes (indexed storage), quality and topology statistics, file formats.
file(GLOB mesh_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skinmesh_mesh STATIC ${mesh_sources})
add_library(skinmesh::mesh ALIAS skinmesh_mesh)
target_include_directories(skinmesh_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skinmesh_mesh
  PUBLIC skinmesh::skin skinmesh::delaunay skinmesh::kernel
  PRIVATE skinmesh::options)
