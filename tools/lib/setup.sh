# SPDX-License-Identifier: MIT
# Shared set-up of the README's two commands: check the system packages, install what is
# missing (as root, with apt-get), configure and build the release preset. Sourced, not run.

# The Debian packages the build needs, with a file each installs (to check without dpkg).
# zlib1g-dev: .gz input (skin/src/gzip_io.cpp). pymol-data: real structures for the tests
# (docs/design.md §6) and python3-meshio: the independent reader of the mesh files in the tests,
# both architecture-independent; gmsh: the second independent reader of the volume meshes
# (its -check of the .msh files, tests/tet/test_tet_io.cpp).
SKINMESH_PACKAGES=(cmake ninja-build g++ pkg-config libgmp-dev libmpfr-dev libgtest-dev libbenchmark-dev
                   zlib1g-dev pymol-data python3-meshio gmsh)

skinmesh_root() { cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd; }

skinmesh_missing_packages() {
  local missing=() p
  for p in "${SKINMESH_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  printf '%s\n' "${missing[@]}"
}

skinmesh_install_packages() {
  local missing
  mapfile -t missing < <(skinmesh_missing_packages)
  [ "${#missing[@]}" -eq 0 ] && return 0
  [ -z "${missing[0]}" ] && return 0
  if [ "$(id -u)" -eq 0 ]; then
    echo "skinmesh: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2 && apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2 || {
      echo "skinmesh: apt-get install failed for: ${missing[*]}" >&2
      exit 2
    }
  else
    echo "skinmesh: missing packages: ${missing[*]}" >&2
    echo "install them with:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 2
  fi
}

# Configure (once) and build a preset; quiet unless something fails.
skinmesh_build() {
  local preset=$1 root log
  root=$(skinmesh_root)
  log=$(mktemp)
  cd "$root" || exit 2
  if [ ! -f "build/$preset/build.ninja" ]; then
    if ! cmake --preset "$preset" >"$log" 2>&1; then
      cat "$log" >&2; rm -f "$log"; exit 2
    fi
  fi
  echo "skinmesh: building ($preset)..." >&2
  if ! cmake --build --preset "$preset" >"$log" 2>&1; then
    cat "$log" >&2; rm -f "$log"; exit 2
  fi
  rm -f "$log"
}
