#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# skin-tet as a user runs it: the JSON contract (contract_skin_tet.py), every volume format
# written and read back by meshio (tet_meshio_read.py), the regions of --box, the exit codes
# and messages of skin-mesh's rules (usage 2, refused input 1, nothing written but on exit 0, an
# existing file left as it was), standard output, determinism and the local frame.
# Usage: test_skin_tet.sh PATH/TO/skin-tet
source "$(dirname "$0")/harness.sh"
reader="$harness_dir/tet_meshio_read.py"
# Debian's python3-meshio lives beside the system interpreter, which may not be the first
# python3 on the PATH (test_mesh_formats.sh).
py=
for p in python3 /usr/bin/python3; do
  if "$p" -c 'import meshio, numpy' 2>/dev/null; then py=$p; break; fi
done
[ -n "$py" ] || bad "python3-meshio is missing: install Debian's python3-meshio (apt-get install python3-meshio)"
printf '1 2 3 1.5\n' >"$dir/one.xyzr"
printf '0 0 0 1\n1.5 0 0 1\n' >"$dir/two.xyzr"
printf '0 0 0 1\n2 0 0 1\n' >"$dir/tangent.xyzr"
# The cube corners: an outer skin and a cavity's (skin-mesh's test).
for x in 0 1; do for y in 0 1; do for z in 0 1; do echo "$x $y $z 0.75"; done; done; done >"$dir/cube.xyzr"

jrun one 'j["regions"][0]["name"] == "body"' 'len(j["regions"]) == 1' 'j["surface"]["euler"] == 2' \
  'j["vertices"] > j["surface"]["vertices"]' 'j["protected_skips"] >= 0' \
  'abs(j["volume"] - 4 / 3 * math.pi * 1.125 ** 1.5) < 0.03 * j["volume"]' \
  'j["input"].endswith("one.xyzr")' 'j["output"] is None' -- "$dir/one.xyzr"
jrun two 'len(j["regions"]) == 1' 'j["surface"]["components"] == 1' -- "$dir/two.xyzr"
# Without a box the cavity is no region: the body lies between the two skins, and its volume
# is the surface's enclosed volume, the cavity's counted negative (the contract).
jrun cube 'j["surface"]["components"] == 2' 'len(j["regions"]) == 1' 'j["surface"]["euler"] == 4' -- "$dir/cube.xyzr"
# --cavities remove fills the void: one skin, one region, and the void's cells (circumcentres
# outside the skin, in the body's region) counted as filled, not as sculpture mismatches.
jrun cube_filled 'j["surface"]["components"] == 1' 'len(j["regions"]) == 1' \
  'j["sculpture_mismatches"] == 0' 'j["sculpture_filled"] > 0' 'j["cavities"] == "remove"' \
  -- "$dir/cube.xyzr" --cavities remove
# A molecule (pymol-data's, a required package of the set-up): its radii from the table.
pept=/usr/share/pymol/data/demo/pept.pdb
if [ -r "$pept" ]; then
  jrun pept 'j["format"] == "pdb"' 'j["probe"] == 1.4' 'j["atoms_read"] == 107' 'j["skinny_left"] == 0' -- "$pept"
else
  bad "pept: $pept is missing (install pymol-data)"
fi
jrun no_exude 'not j["exude"]' 'j["pumped_vertices"] == 0' -- "$dir/two.xyzr" --no-exude
jrun no_cleanup 'not j["cleanup"]' 'j["cleanup_points"] == 0' -- "$dir/two.xyzr" --no-cleanup
jrun ratio 'j["ratio"] == 2' 'j["skinny_left"] > 0 or j["radius_edge_max"] <= 2' -- "$dir/two.xyzr" --ratio 2
jrun sliver_angle 'j["sliver_angle_deg"] == 3' -- "$dir/two.xyzr" --sliver-angle=3
# The solvent: a box 3 beyond the molecule, the body and the solvent filling it: its volume
# lies between the skin's bounding box grown by 3 and the balls' grown by 3 (skin radius r/sqrt 2).
jrun box 'sorted(r["name"] for r in j["regions"]) == ["body", "solvent"]' 'j["box"] == 3' \
  'j["box_vertices"] > 0 and j["box_triangles"] > 0' \
  '(2.8 + 6) * (1.3 + 6) ** 2 < sum(r["volume"] for r in j["regions"]) < (3.5 + 6) * (2 + 6) ** 2' \
  -- "$dir/two.xyzr" --box 3
json_checks "$(dirname "$0")/contract_skin_tet.py"

# Usage errors: exit 2 with the option named, nothing written.
for bad_args in "--ratio 0.5:radius-edge bound must be a number above 1" "--ratio abc:--ratio" \
                "--sliver-angle 100:sliver angle must be between" "--sliver-angle 0:sliver angle" \
                "--improve-angle 80:angle to improve to" "--box -1:--box" "--fast:unknown option" \
                "--gamma 0.2:gamma" "--cavities some:--cavities" "--termination all:--termination"; do
  args=${bad_args%%:*} msg=${bad_args#*:}
  # shellcheck disable=SC2086
  check "usage $args" 2 "$msg" -- "$dir/one.xyzr" $args -o "$dir/usage.mesh"
done
check cavities_only 2 "has no body to mesh" -- "$dir/cube.xyzr" --cavities only -o "$dir/usage.mesh"
check missing 2 "nope.xyzr" -- "$dir/nope.xyzr" -o "$dir/usage.mesh"
check no_input 2 "give either an INPUT file or --random N" -- -o "$dir/usage.mesh"
check extension 2 "unknown tetrahedral mesh format" -- "$dir/one.xyzr" -o "$dir/m.off"
check stdout_needs_format 2 "needs --output-format" -- "$dir/one.xyzr" -o -
check stdout_tetgen 2 "cannot go to standard output" -- "$dir/one.xyzr" -o - --output-format node
check unwritable_missing_dir 2 "does not exist" -- "$dir/one.xyzr" -o "$dir/none/m.mesh"
mkdir -p "$dir/adir.mesh"
check unwritable_is_directory 2 "it is a directory" -- "$dir/one.xyzr" -o "$dir/adir.mesh"
check shrink 2 "certified for the shrink factor 1/2 only" -- "$dir/one.xyzr" --shrink 0.3 -o "$dir/usage.mesh"
check option_equals_no_value 2 "--quiet takes no value" -- "$dir/one.xyzr" --quiet=yes
[ ! -e "$dir/usage.mesh" ] && [ ! -e "$dir/none" ] && ok || bad "usage errors: a file was written"
"$tool" --help | grep -q -- '--sliver-angle' && ok || bad "--help mentions --sliver-angle"
"$tool" --version | grep -Eq '^skin-tet [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]{7,}|unknown)\)' && ok ||
  bad "--version: $("$tool" --version)"

# Every format, on one sphere and on two, written whole and read back by meshio with the
# tetrahedra, regions and markers the report gives (tet_meshio_read.py, which also wants every
# tetrahedron positively oriented in the coordinates read). expect JSON: the reader's arguments
# from the report: the counts, the regions, the markers (1 + k for skin component k, 101..106
# for the box's sides) and, for a format that stores them (not .msh or .m), the vertex kinds
# (0 interior, 1 skin, 2 box).
expect() {
  python3 - "$1" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
ext = sys.argv[2]
s = j["surface"]
markers = list(range(1, s["components"] + 1)) + (list(range(101, 107)) if j["box_vertices"] else [])
kinds = ([0] if j["vertices"] > s["vertices"] + j["box_vertices"] else []) + [1] + ([2] if j["box_vertices"] else [])
print(" ".join(["--vertices", str(j["vertices"]), "--tets", str(j["tets"]), "--faces", str(j["faces"]),
                "--regions", ",".join(str(r["region"]) for r in j["regions"]),
                "--markers", ",".join(map(str, markers))] +
               ([] if ext in ("msh", "m") else ["--kinds", ",".join(map(str, kinds))])))
PY
}
for set in one two; do
  for ext in mesh msh node vtu m; do
    name="${set}_$ext"
    if ! "$tool" "$dir/$set.xyzr" -o "$dir/$name.$ext" --json >"$dir/$name.json" 2>"$dir/$name.err"; then
      bad "write $name"; cat "$dir/$name.err"; continue
    fi
    [ -s "$dir/$name.$ext" ] && ok || bad "write $name: no file"
    [ "$ext" = node ] && { [ -s "$dir/$name.ele" ] && [ -s "$dir/$name.face" ] && ok || bad "$name: .ele and .face"; }
    if [ ! -r "$reader" ] || [ -z "$py" ]; then
      echo "skip $name read-back: no $reader or no meshio"
    else
      # shellcheck disable=SC2046
      "$py" "$reader" "$dir/$name.$ext" $(expect "$dir/$name.json" "$ext") >"$dir/$name.read" 2>&1 && ok ||
        { bad "$name: meshio's reading"; cat "$dir/$name.read"; }
    fi
  done
done
# Gmsh itself, where it is installed (Debian's gmsh, the second reader; not a requirement):
# it reads the .msh and checks it (-check: coherence, duplicate nodes, a warning for each
# tetrahedron of negative or zero volume), with nothing but Info and every element counted.
gmsh_check() {  # FILE JSON
  local want log
  want=$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["tets"] + j["faces"])' "$2")
  log=$(cd "$dir" && HOME="$dir" gmsh "$1" -check -nt 1 2>&1)
  if [ $? -eq 0 ] && ! grep -qE 'Error|Warning' <<<"$log" && grep -q "^Info    : $want elements$" <<<"$log"; then ok
  else bad "gmsh -check $1 (want $want elements):"; echo "$log" | grep -vE '^Info' | head -5; fi
}
if command -v gmsh >/dev/null 2>&1; then
  gmsh_check "$dir/one_msh.msh" "$dir/one_msh.json"
  gmsh_check "$dir/two_msh.msh" "$dir/two_msh.json"
else
  echo "skip gmsh -check: no gmsh on the PATH"
fi
head -n 1 "$dir/one_mesh.mesh" | grep -q MeshVersionFormatted && ok || bad "MEDIT header"
grep -q '^\$MeshFormat' "$dir/one_msh.msh" && grep -q '^4.1 0 8' "$dir/one_msh.msh" && ok || bad "Gmsh 4.1 ASCII header"
ls "$dir" | grep -qi 'tmp' && bad "a temporary file was left behind" || ok

# A refused input exits 1 with the reason and leaves an existing file as it was; so does a
# usage error.
cp "$dir/two_mesh.mesh" "$dir/good.mesh"
check failed_run_keeps_file 1 "the skin is singular" -- "$dir/tangent.xyzr" -o "$dir/good.mesh"
cmp -s "$dir/good.mesh" "$dir/two_mesh.mesh" && ok || bad "failed_run_keeps_file: the existing file changed"
check usage_keeps_file 2 "radius-edge bound" -- "$dir/two.xyzr" --ratio 0.5 -o "$dir/good.mesh"
cmp -s "$dir/good.mesh" "$dir/two_mesh.mesh" && ok || bad "usage_keeps_file: the existing file changed"
check refused_json 1 "the skin is singular" -- "$dir/tangent.xyzr" --json
[ ! -s "$dir/out" ] && ok || bad "refused_json: a report was printed for a refused input"

# -o -: a one-file format on standard output, the report on standard error; the same bytes as
# the file.
if "$tool" "$dir/two.xyzr" -o - --output-format mesh --json >"$dir/stdout.mesh" 2>"$dir/stdout.err"; then
  cmp -s "$dir/stdout.mesh" "$dir/two_mesh.mesh" && grep -q '"certified": true' "$dir/stdout.err" && ok ||
    bad "-o -: the file's bytes on stdout, the report on stderr"
else
  bad "-o -: exit status"; cat "$dir/stdout.err"
fi

# Deterministic: two runs write the same bytes (the two-sphere file was written above).
"$tool" "$dir/two.xyzr" -o "$dir/again.mesh" >/dev/null 2>&1 && cmp -s "$dir/again.mesh" "$dir/two_mesh.mesh" && ok ||
  bad "determinism: two runs differ"
"$tool" "$dir/two.xyzr" --box 3 -o "$dir/box1.msh" --json >"$dir/box1.json" 2>/dev/null &&
  "$tool" "$dir/two.xyzr" --box 3 -o "$dir/box2.msh" >/dev/null 2>&1 && cmp -s "$dir/box1.msh" "$dir/box2.msh" && ok ||
  bad "determinism: two --box runs differ"
command -v gmsh >/dev/null 2>&1 && gmsh_check "$dir/box1.msh" "$dir/box1.json"
if [ -r "$reader" ] && [ -n "$py" ]; then
  "$tool" "$dir/two.xyzr" --box 3 -o "$dir/box.vtu" --json >"$dir/box.json" 2>"$dir/box.err" &&
    "$py" "$reader" "$dir/box.vtu" $(expect "$dir/box.json" vtu) >"$dir/box.read" 2>&1 && ok ||
    { bad "box: meshio's reading of the .vtu"; cat "$dir/box.err" "$dir/box.read"; }
fi

# The local frame: the same spheres translated by 2^40 (every coordinate exact) are the same
# problem there, so --local-frame writes the same bytes; in the input's coordinates the mesh
# is certified on the rounded vertices or refused (exit 1, nothing written).
python3 - "$dir/near.xyzr" "$dir/far.xyzr" <<'PY'
import sys
t = 2.0 ** 40
pts = [(0.0, 0.0, 0.0, 1.0), (1.5, 0.25, 0.0, 1.0)]
open(sys.argv[1], "w").write("".join("%r %r %r %r\n" % p for p in pts))
open(sys.argv[2], "w").write("".join("%r %r %r %r\n" % (x + t, y - t, z + t, r) for x, y, z, r in pts))
PY
jrun far_near 'j["local_frame"]["output"]' -- "$dir/near.xyzr" --local-frame -o "$dir/near.mesh"
jrun far_far 'j["local_frame"]["offset"][0] > 1e12' -- "$dir/far.xyzr" --local-frame -o "$dir/far.mesh"
json_checks "$(dirname "$0")/contract_skin_tet.py"
cmp -s "$dir/near.mesh" "$dir/far.mesh" && ok || bad "local frame: the meshes differ"
"$tool" "$dir/far.xyzr" -o "$dir/far_abs.mesh" >/dev/null 2>"$dir/far.err"; st=$?
if [ $st -eq 0 ]; then [ -s "$dir/far_abs.mesh" ] && ok || bad "far: exit 0 without the file"
elif [ $st -eq 1 ] && grep -q "not certified" "$dir/far.err" && [ ! -e "$dir/far_abs.mesh" ]; then ok
else bad "far: status $st"; cat "$dir/far.err"; fi

# Progress lines and the totals with a short interval; --quiet silences both.
"$tool" "$dir/two.xyzr" --progress 1e-4 >/dev/null 2>"$dir/progress.err"
grep -q "^skin-tet: done: [0-9]* tetrahedra, [0-9]* vertices in " "$dir/progress.err" && ok ||
  { bad "progress: no totals line"; cat "$dir/progress.err"; }
"$tool" "$dir/two.xyzr" --progress 1e-4 --quiet >/dev/null 2>"$dir/quiet.err"
[ ! -s "$dir/quiet.err" ] && ok || { bad "progress: --quiet printed"; cat "$dir/quiet.err"; }
check progress_zero 2 "--progress needs a positive number of seconds" -- "$dir/one.xyzr" --progress 0
# The human report.
check_out text 0 "certified        yes" -- "$dir/two.xyzr"

finish skin-tet
