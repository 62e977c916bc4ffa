# SPDX-License-Identifier: MIT
# The command-line programs: one thin main each.

# The version and commit that --version prints. The commit is read when CMake configures; a
# commit made since then shows until the next configure (tools/run-tests configures a fresh
# clone once).
find_package(Git QUIET)
set(SKINMESH_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _commit_status ERROR_QUIET)
  if(_commit_status EQUAL 0 AND _commit)
    set(SKINMESH_COMMIT "${_commit}")
  endif()
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/skinmesh_version.hpp @ONLY)

add_library(skinmesh_tool_version INTERFACE)
target_include_directories(skinmesh_tool_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(skin-delaunay skin_delaunay.cpp)
target_link_libraries(skin-delaunay PRIVATE skinmesh::skin skinmesh::delaunay skinmesh::options
                                            skinmesh_tool_version)
add_executable(skin-alpha skin_alpha.cpp)
target_link_libraries(skin-alpha PRIVATE skinmesh::skin skinmesh::delaunay skinmesh::options
                                         skinmesh_tool_version)
add_executable(skin-info skin_info.cpp)
target_link_libraries(skin-info PRIVATE skinmesh::morse skinmesh::skin skinmesh::delaunay
                                        skinmesh::options skinmesh_tool_version)
add_executable(skin-mesh skin_mesh.cpp)
target_link_libraries(skin-mesh PRIVATE skinmesh::mesh skinmesh::skin skinmesh::delaunay
                                        skinmesh::options skinmesh_tool_version)
add_executable(skin-tet skin_tet.cpp)
target_link_libraries(skin-tet PRIVATE skinmesh::tet skinmesh::mesh skinmesh::skin skinmesh::delaunay
                                       skinmesh::options skinmesh_tool_version)
