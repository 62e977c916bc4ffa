# SPDX-License-Identifier: MIT
# skinmesh_morse: critical points of height functions on the skin surface.
add_library(skinmesh_morse STATIC
  src/critical_points.cpp
  src/morse_smale.cpp
  src/simplify.cpp)
add_library(skinmesh::morse ALIAS skinmesh_morse)
target_include_directories(skinmesh_morse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skinmesh_morse PUBLIC skinmesh::skin PRIVATE skinmesh::options)
