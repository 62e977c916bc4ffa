# SPDX-License-Identifier: MIT
# Compiler settings shared by every skinmesh target: warnings (errors in CI builds), sanitizers,
# and the floating-point contract the exact kernel relies on.
add_library(skinmesh_options INTERFACE)
add_library(skinmesh::options ALIAS skinmesh_options)

target_compile_options(skinmesh_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
  -Wnon-virtual-dtor -Woverloaded-virtual
  # Expansion arithmetic (two_sum, Dekker's split) is exact only if every operation is rounded
  # on its own: no fused multiply-add contraction, no fast-math.
  -ffp-contract=off -fno-fast-math)
if(SKINMESH_WERROR)
  target_compile_options(skinmesh_options INTERFACE -Werror)
endif()
if(SKINMESH_SANITIZE)
  target_compile_options(skinmesh_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(skinmesh_options INTERFACE -fsanitize=address,undefined)
endif()
