#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# skin-mesh as a user runs it: the JSON keys of docs/design.md §5, every output format written
# whole (and only whole), the topology a sphere's and a cavity's mesh must have, the angle
# bound, parameter checks against the theory, and exit codes with messages.
# Usage: test_skin_mesh.sh PATH/TO/skin-mesh
source "$(dirname "$0")/harness.sh"
printf '1 2 3 1.5\n' >"$dir/one.xyzr"
printf '0 0 0 1\n1.5 0 0 1\n' >"$dir/two.xyzr"
{ pdbline ATOM 1 " N" ALA 1 0 0 0 N; pdbline ATOM 2 " CA" ALA 1 1.5 0 0 C; } >"$dir/mol.pdb"
python3 - "$dir/cube.xyzr" <<'PY'
import sys
with open(sys.argv[1], "w") as f:
    for x in (0, 1):
        for y in (0, 1):
            for z in (0, 1):
                f.write("%d %d %d 0.75\n" % (x, y, z))
PY

jrun one 'j["components"] == 1' 'j["euler"] == 2' 'j["min_angle_deg"] >= j["angle_bound_deg"]' \
  'abs(j["angle_bound_deg"] - 19.978) < 0.01' 'j["closed"] and j["manifold"] and j["oriented"]' -- "$dir/one.xyzr"
jrun two 'j["components"] == 1' 'j["euler"] == 2' -- "$dir/two.xyzr"
jrun memory 'j["peak_memory_bytes"] > 0' 'abs(j["bytes_per_vertex"] * j["vertices"] - j["peak_memory_bytes"]) < 1e-6 * j["peak_memory_bytes"]' \
  '0 < j["start_memory_bytes"] <= j["peak_memory_bytes"]' \
  'abs(j["job_bytes_per_vertex"] * j["vertices"] - (j["peak_memory_bytes"] - j["start_memory_bytes"])) < 1e-6 * j["peak_memory_bytes"]' \
  'j["candidates"] >= j["triangles"] - j["gap_points"]' 'j["front_edges"] > 0' \
  '0 < j["witnesses_reused"] <= j["triangles"]' -- "$dir/two.xyzr"
jrun cube 'j["components"] == 2' 'j["euler"] == 4' \
  'sorted(c["kind"] for c in j["component_list"]) == ["cavity", "outer"]' -- "$dir/cube.xyzr"
jrun cube-remove 'j["components"] == 1' 'j["component_list"][0]["kind"] == "outer"' -- "$dir/cube.xyzr" --cavities remove
jrun cube-only 'j["components"] == 1' 'j["component_list"][0]["kind"] == "cavity"' -- "$dir/cube.xyzr" --cavities only
jrun cube-scaffold 'j["scaffold"] - j["scaffold_outer"] == 8' 'j["scaffold_outer"] > 0' 'not j["scaffold_rerun"]' 'j["scaffold_cuts"] == 0' 'j["euler"] == 4' -- "$dir/cube.xyzr"
jrun cube-plain 'j["scaffold"] == 0' 'not j["scaffold_rerun"]' 'j["euler"] == 4' 'j["components"] == 2' -- "$dir/cube.xyzr" --no-scaffold
jrun coarser 'abs(j["angle_bound_deg"] - 13.004) < 0.01' 'j["min_angle_deg"] >= j["angle_bound_deg"]' -- "$dir/one.xyzr" --gamma 0.15 --epsilon 0.25

json_checks "$(dirname "$0")/contract_skin_mesh.py"

# Regression (issue 16): --probe 1e200 aborted the tool (an uncaught exception of the skin on
# the infinite weights); it is bad input, exit 2 with the file and line, and nothing written.
check probe_overflow 2 "its square overflows" -- "$dir/mol.pdb" --probe 1e200 -o "$dir/probe.ply"
[ ! -e "$dir/probe.ply" ] && ok || bad "probe_overflow: a file was written"

# Every format: written whole, nothing else left in the directory.
for ext in off ply obj stl vtk; do
  if "$tool" "$dir/two.xyzr" -o "$dir/m.$ext" >/dev/null 2>"$dir/err" && [ -s "$dir/m.$ext" ]; then ok; else bad "write .$ext"; cat "$dir/err"; fi
done
head -c 3 "$dir/m.off" | grep -q OFF && ok || bad "OFF header"
head -c 3 "$dir/m.ply" | grep -q ply && ok || bad "PLY header"
grep -q 'binary_little_endian' "$dir/m.ply" && ok || bad "PLY is binary"
grep -q 'property double nx' "$dir/m.ply" && ok || bad "PLY has normals, in double"
tri=$("$tool" "$dir/two.xyzr" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["triangles"])')
stl=$(python3 -c 'import struct,sys; d=open(sys.argv[1],"rb").read(); print(struct.unpack("<I", d[80:84])[0], len(d) == 84 + 50 * struct.unpack("<I", d[80:84])[0])' "$dir/m.stl")
[ "$stl" = "$tri True" ] && ok || bad "STL triangle count '$stl' vs $tri"
"$tool" "$dir/two.xyzr" -o "$dir/msms.vert" >/dev/null 2>&1 && [ -s "$dir/msms.vert" ] && [ -s "$dir/msms.face" ] && ok || bad "MSMS writes .vert and .face"
ls "$dir" | grep -qi 'tmp' && bad "a temporary file was left behind" || ok

# --algorithm sweep (Chapter 3, in part): certified meshes of a sphere, the peanut (along y with
# its two saddles, along x without), the ring (a torus) and the hollow cube (a cavity), with the
# critical points before and after the contraction; the 2nd of tools/morse-table's random
# sets, where a fan would cover another front (fronts passing each other unseen, which
# stopped the sweep with a collision before the fans were checked for it), is certified; so is
# the 98th, whose traced Morse-Smale complex crosses itself (its bowls then start where the
# arcs' ends leave minima). The 45th set of seed 2 swept along z leaves a slit, which is
# closed (its sweep stops where a fan would cover the front without the closing). No random set is known
# where the sweep stops any more (the 87th of seed 2 along z, the last used here, collided
# until slits were closed), so its failure is shown with the triangle limit: the covering
# set's front makes more triangles than --max-triangles, set just above the estimate (the
# sample mesher's) that the limit is first checked against. It exits 1 with the reason and
# the advice and leaves an existing file as it was; with --fallback sample every component is
# the sample mesher's, as the report says, and the whole is certified. The report's sweep
# phases (sweep.seconds) are the four docs/tools.md names, each within the run; the bridges
# of the two spheres lie within two protecting radii of a saddle, one at least per saddle,
# each across a saddle's protecting sphere; with --saddle-hold (the thesis's rule) made from
# inside one, and no saddle given up.
sw='j["algorithm"] == "sweep" and j["certified"] and j["closed"] and j["manifold"] and j["oriented"] and not j["self_intersections"]'
jrun sweep_one "$sw" 'j["components"] == 1 and j["euler"] == 2' 'j["sweep"]["creations"] == 1' \
  'j["sweep"]["refinement"]["conditions_hold"] and abs(j["angle_bound_deg"] - 21.5498) < 1e-3 and j["min_angle_deg"] >= j["angle_bound_deg"]' \
  -- "$dir/one.xyzr" --algorithm sweep
check_out sweep_bound_text 0 "Conditions [L] and [U] hold" -- "$dir/one.xyzr" --algorithm sweep
jrun sweep_two "$sw" 'j["euler"] == 2' 'j["sweep"]["critical_points"] == {"min": 2, "saddle": 2, "max": 2}' \
  'sorted(j["sweep"]["seconds"]) == ["complex", "front", "improve", "refine"] and all(0 <= v <= j["seconds"] for v in j["sweep"]["seconds"].values())' \
  'j["sweep"]["bridges"] >= j["sweep"]["critical_points_simplified"]["saddle"] > 0' \
  'j["sweep"]["bridges_within_2_radii"] == j["sweep"]["bridges"] and j["sweep"]["bridge_farthest_radii"] <= 2' \
  'j["sweep"]["bridges_in_sphere"] == j["sweep"]["bridges"] and j["sweep"]["saddle_hold"] is False and j["sweep"]["bridges_held"] == j["sweep"]["holds"] == j["sweep"]["saddles_released"] == 0' \
  -- "$dir/two.xyzr" --algorithm sweep
jrun sweep_two_hold "$sw" 'j["sweep"]["saddle_hold"] is True and j["sweep"]["bridges_in_sphere"] == j["sweep"]["bridges"] > 0' \
  '0 < j["sweep"]["bridges_held"] <= j["sweep"]["bridges"] and j["sweep"]["saddles_released"] == 0' \
  -- "$dir/two.xyzr" --algorithm sweep --saddle-hold
# With --refine-in-sweep (the thesis's refinement during the sweep, §3.4.4) the report counts
# its operations, some of them splits of a front edge, and the mesh is certified as ever; by
# default the refinement runs on the closed mesh alone and the report says so.
jrun sweep_two_refine "$sw" 'j["sweep"]["refinement_in_sweep"]["on"] is True and j["sweep"]["refinement_in_sweep"]["finished"]' \
  'j["sweep"]["refinement_in_sweep"]["insertions"] >= j["sweep"]["refinement_in_sweep"]["front_splits"] > 0' \
  'j["sweep"]["refinement"]["conditions_hold"] and j["min_angle_deg"] >= j["angle_bound_deg"]' \
  -- "$dir/two.xyzr" --algorithm sweep --refine-in-sweep
jrun sweep_two_no_refine "$sw" 'j["sweep"]["refinement_in_sweep"] == {"on": False, "flips": 0, "contractions": 0, "insertions": 0, "front_splits": 0, "waits": 0, "stalls": 0, "finished": False}' \
  -- "$dir/two.xyzr" --algorithm sweep
jrun sweep_two_x "$sw" 'j["euler"] == 2' 'j["sweep"]["critical_points"] == {"min": 1, "saddle": 0, "max": 1}' -- "$dir/two.xyzr" --algorithm sweep --height-axis x
python3 -c '
import math
for k in range(12):
    a = 2 * math.pi * k / 12
    print(3 * math.cos(a), 3 * math.sin(a), 0, 1)' >"$dir/ring.xyzr"
jrun sweep_ring "$sw" 'j["components"] == 1 and j["euler"] == 0' -- "$dir/ring.xyzr" --algorithm sweep
jrun sweep_cube "$sw" 'j["components"] == 2 and j["euler"] == 4' \
  'sorted(c["kind"] for c in j["component_list"]) == ["cavity", "outer"]' -- "$dir/cube.xyzr" --algorithm sweep
jrun sample_no_sweep 'j["algorithm"] == "sample" and j["sweep"] is None' -- "$dir/one.xyzr"
python3 - "$dir" <<'PY'
import random, sys
def sets(seed, wanted):
    rng = random.Random(seed)
    for k in range(1, max(wanted) + 1):
        n = rng.randint(20, 100)
        side = 1.1 * n ** (1 / 3)
        rows = ["%r %r %r %r\n" % (rng.uniform(0, side), rng.uniform(0, side),
                                    rng.uniform(0, side), rng.uniform(0.4, 1.0)) for _ in range(n)]
        if k in wanted:
            open("%s/%s.xyzr" % (sys.argv[1], wanted[k]), "w").writelines(rows)
sets(1, {2: "covering", 98: "crossing"})
sets(2, {45: "slit"})
PY
jrun sweep_covering "$sw" 'j["sweep"]["covers"] > 0 and j["sweep"]["complex_consistent"]' -- "$dir/covering.xyzr" --algorithm sweep
jrun sweep_crossing "$sw" 'not j["sweep"]["complex_consistent"] and "not consistent" in j["sweep"]["complex_problem"]' \
  'j["sweep"]["fallback"] == []' -- "$dir/crossing.xyzr" --algorithm sweep
jrun sweep_slit "$sw" 'j["sweep"]["slits"] > 0 and j["sweep"]["refinement"]["conditions_hold"]' \
  -- "$dir/slit.xyzr" --algorithm sweep --height-axis z
limit=$("$tool" "$dir/covering.xyzr" --algorithm sweep --json 2>/dev/null | python3 -c '
import json, sys
j = json.load(sys.stdin)
s = j["sweep"]["refinement"]
front = j["triangles"] - 2 * s["insertions"] + 2 * s["contractions"]  # (flips keep the count)
limit = int(j["estimated_triangles"]) + 1
print(limit if front > limit else 0)')
if [ "${limit:-0}" -gt 0 ]; then
  ok
  echo "keep" >"$dir/kept.off"
  check sweep_fails 1 "use --algorithm sample" -- "$dir/covering.xyzr" --algorithm sweep --max-triangles "$limit" -o "$dir/kept.off"
  [ "$(cat "$dir/kept.off")" = keep ] && ok || bad "sweep_fails: the existing file was changed"
  jrun sweep_fallback "$sw" 'len(j["sweep"]["fallback"]) == j["components"] >= 1' \
    'all("more than" in f["reason"] for f in j["sweep"]["fallback"]) and j["euler"] == j["skin_euler"]' \
    -- "$dir/covering.xyzr" --algorithm sweep --max-triangles "$limit" --fallback sample
  check_out sweep_fallback_text 0 "meshed by the sample mesher" -- "$dir/covering.xyzr" --algorithm sweep --max-triangles "$limit" --fallback sample
else
  bad "sweep_fails: the covering set's front no longer makes more triangles than its estimate (limit '$limit'); another input is needed"
fi
check fallback_alone 2 "--fallback needs --algorithm sweep" -- "$dir/one.xyzr" --fallback sample
check saddle_hold_alone 2 "--saddle-hold needs --algorithm sweep" -- "$dir/one.xyzr" --saddle-hold
check refine_in_sweep_alone 2 "--refine-in-sweep needs --algorithm sweep" -- "$dir/one.xyzr" --refine-in-sweep
check fallback_bad 2 "--fallback needs sample" -- "$dir/one.xyzr" --algorithm sweep --fallback sweep
check sweep_cavities 2 "--cavities" -- "$dir/cube.xyzr" --algorithm sweep --cavities remove
check height_alone 2 "--height-axis" -- "$dir/one.xyzr" --height-axis x
check height_bad 2 "--height-axis" -- "$dir/one.xyzr" --algorithm sweep --height-axis w
check algorithm 2 "--algorithm" -- "$dir/one.xyzr" --algorithm fast
check epsilon 2 "epsilon" -- "$dir/one.xyzr" --epsilon 0.3
check gamma 2 "gamma" -- "$dir/one.xyzr" --gamma 0.2
check gamma-text 2 "--gamma" -- "$dir/one.xyzr" --gamma abc
check cavities 2 "--cavities" -- "$dir/one.xyzr" --cavities some
check extension 2 "unknown mesh format" -- "$dir/one.xyzr" -o "$dir/m.xyz"
check missing 2 "nope.xyzr" -- "$dir/nope.xyzr"
check unknown 2 "unknown option" -- "$dir/one.xyzr" --fast
"$tool" "$dir/one.xyzr" -o "$dir/no/such/dir/m.off" >/dev/null 2>&1; [ $? -ne 0 ] && [ ! -e "$dir/no" ] && ok || bad "writing into a missing directory fails and creates nothing"
"$tool" --help | grep -q -- '--epsilon' && ok || bad "--help mentions --epsilon"

# tools/mesh-table: a header and one row per file, its figures those of skin-mesh --json.
table="$(dirname "$0")/../../tools/mesh-table"
if "$table" --skin-mesh "$tool" "$dir/one.xyzr" "$dir/cube.xyzr" >"$dir/table" 2>"$dir/err"; then
  rows=$(grep -c '^| [a-z]*\.xyzr |' "$dir/table")
  tri_table=$(grep '^| cube.xyzr |' "$dir/table" | cut -d'|' -f5 | tr -d ' ')
  tri_json=$("$tool" "$dir/cube.xyzr" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["triangles"])')
  [ "$rows" = 2 ] && [ "$tri_table" = "$tri_json" ] && ok || { bad "mesh-table rows $rows, triangles '$tri_table' vs $tri_json"; cat "$dir/table"; }
else
  bad "mesh-table exit status"; cat "$dir/err"
fi
# --repeat: the same row from two runs (medians of the timings), the mesh compared between runs.
if "$table" --skin-mesh "$tool" --repeat 2 "$dir/cube.xyzr" >"$dir/table2" 2>"$dir/err"; then
  tri_table=$(grep '^| cube.xyzr |' "$dir/table2" | cut -d'|' -f5 | tr -d ' ')
  grep -q 'median of 2' "$dir/table2" && [ "$tri_table" = "$tri_json" ] && ok ||
    { bad "mesh-table --repeat 2: triangles '$tri_table' vs $tri_json"; cat "$dir/table2"; }
else
  bad "mesh-table --repeat 2 exit status"; cat "$dir/err"
fi
"$table" --skin-mesh "$tool" --repeat 0 "$dir/cube.xyzr" >/dev/null 2>"$dir/err"
[ $? -eq 2 ] && grep -q -- '--repeat' "$dir/err" && ok || bad "mesh-table --repeat 0: exit 2 naming the option"
"$table" --skin-mesh "$tool" "$dir/nope.xyzr" >/dev/null 2>"$dir/err"
[ $? -eq 2 ] && grep -q 'nope.xyzr' "$dir/err" && ok || bad "mesh-table on a missing file: exit 2 naming it"

# ---- Regressions of issue 16: exit 0 means a certified mesh, and nothing is written otherwise.
# The shrink factors the mesher cannot guarantee are refused (exit 2, the reason, no file):
# Chapter 4's lemmas rest on a 1-Lipschitz rho, which holds for s = 1/2 only (docs/thesis.md).
# The grid over the unit sets and two molecules (pymol-data's, a required package of the set-up).
printf '0 0 0 0.75\n0 0 0 0.75\n' >"$dir/dup.xyzr"
for s in 0.1 0.2 0.3 0.35 0.4 0.45 0.55 0.6 0.7 0.8 0.9 0.99; do
  for set in one two cube dup; do
    check "shrink_${s}_$set" 2 "certified for the shrink factor 1/2 only" -- "$dir/$set.xyzr" --shrink "$s" -o "$dir/shrink.ply"
  done
done
for mol in /usr/share/pymol/data/demo/pept.pdb /usr/share/pymol/data/demo/il2.pdb; do
  [ -r "$mol" ] || { bad "shrink: $mol is missing (install pymol-data)"; continue; }
  for s in 0.1 0.3 0.45 0.7 0.9; do
    check "shrink_${s}_$(basename "$mol")" 2 "certified for the shrink factor 1/2 only" -- "$mol" --shrink "$s" -o "$dir/shrink.ply"
  done
done
jrun shrink_half_pept 'j["certified"]' 'j["euler"] == j["skin_euler"]' -- /usr/share/pymol/data/demo/pept.pdb --shrink 0.5
# --shrink 1e-6 on the cube corners ran for ever; it is refused like every s but 1/2.
check shrink_1e-6_never_ends 2 "certified for the shrink factor 1/2 only" -- "$dir/cube.xyzr" --shrink 1e-6
[ ! -e "$dir/shrink.ply" ] && ok || bad "shrink: a refused run wrote a file"
for set in one two cube dup; do
  jrun "shrink_half_$set" 'j["certified"]' 'j["euler"] == j["skin_euler"]' 'j["min_angle_deg"] >= j["angle_bound_deg"]' -- "$dir/$set.xyzr" --shrink 0.5
done
# A failed run leaves an existing file as it was: two tangent balls make a singular skin, which
# is refused before meshing (exit 1), and the good PLY written before is untouched.
printf '0 0 0 1\n2 0 0 1\n' >"$dir/tangent.xyzr"
"$tool" "$dir/two.xyzr" -o "$dir/good.ply" >/dev/null 2>&1
cp "$dir/good.ply" "$dir/good.copy"
check failed_run_keeps_file 1 "the skin is singular" -- "$dir/tangent.xyzr" -o "$dir/good.ply"
cmp -s "$dir/good.ply" "$dir/good.copy" && ok || bad "failed_run_keeps_file: the existing file changed"
# The singular skin is decided before meshing: a 5^3 lattice of balls one ulp from tangent.
python3 - "$dir/lattice.xyzr" <<'PY'
import sys
r = (1.0).hex()
r = float.fromhex("0x1.fffffffffffffp-1")  # the double below 1: one ulp from tangent at spacing 2
with open(sys.argv[1], "w") as f:
    for x in range(5):
        for y in range(5):
            for z in range(5):
                f.write("%d %d %d %r\n" % (2 * x, 2 * y, 2 * z, r))
PY
check singular_before_meshing 1 "the skin is singular" -- "$dir/lattice.xyzr" --json
[ ! -s "$dir/out" ] && ok || bad "singular_before_meshing: a report was printed (the mesher ran)"
# The report's claims, checked: an empty mesh is no mesh of a sphere (exit 1 with the reasons).
jrun certified_claims 'j["certified"] and j["failures"] == []' 'not j["self_intersections"]' \
  'j["euler"] == j["skin_euler"]' 'j["components"] == len(j["component_list"])' -- "$dir/cube.xyzr"
# The size estimate refuses a run above --max-triangles, with the estimate, before meshing.
check max_triangles 2 "more than --max-triangles 1000" -- "$dir/one.xyzr" --gamma 0.01 --max-triangles 1000
# gamma 1e-3 on one sphere ran for ever; the default limit (what fits this machine) refuses it.
check max_triangles_default 2 "more than --max-triangles 50000000" -- "$dir/one.xyzr" --gamma 1e-3
# An unwritable -o is bad usage (exit 2), found before the work: a missing directory, a directory.
check unwritable_missing_dir 2 "does not exist" -- "$dir/one.xyzr" -o "$dir/none/m.ply"
mkdir -p "$dir/adir.ply"
check unwritable_is_directory 2 "it is a directory" -- "$dir/one.xyzr" -o "$dir/adir.ply"
# --option=value, --version, -o - (standard output, the report on standard error).
jrun option_equals 'abs(j["gamma"] - 0.1) < 1e-15' 'abs(j["epsilon"] - 0.2) < 1e-15' -- "$dir/one.xyzr" --gamma=0.1 --epsilon=0.2
check option_equals_no_value 2 "--quiet takes no value" -- "$dir/one.xyzr" --quiet=yes
"$tool" --version | grep -Eq '^skin-mesh [0-9]+\.[0-9]+\.[0-9]+ \(commit [0-9a-f]{7,}|unknown\)' && ok || bad "--version: $("$tool" --version)"
if "$tool" "$dir/two.xyzr" -o - --output-format off --json >"$dir/stdout.off" 2>"$dir/stdout.err"; then
  head -c 3 "$dir/stdout.off" | grep -q OFF && grep -q '"certified": true' "$dir/stdout.err" && ok || bad "-o -: OFF on stdout, the report on stderr"
else
  bad "-o -: exit status"; cat "$dir/stdout.err"
fi
check stdout_needs_format 2 "needs --output-format" -- "$dir/two.xyzr" -o -
# The report's area and volume: a sphere of radius sqrt(1/2) * 1.5 within the mesh's error.
jrun area_volume 'abs(j["area"] - 4 * 3.141592653589793 * 1.125) < 0.02 * j["area"]' \
  'abs(j["volume"] - 4 / 3 * 3.141592653589793 * 1.125 ** 1.5) < 0.03 * j["volume"]' \
  'abs(sum(c["area"] for c in j["component_list"]) - j["area"]) < 1e-9 * j["area"]' -- "$dir/one.xyzr"
jrun cavity_volume 'j["volume"] < sum(c["volume"] for c in j["component_list"] if c["kind"] == "outer")' -- "$dir/cube.xyzr"
json_checks "$(dirname "$0")/contract_skin_mesh.py"

# The quality in the report is the quality of the file as written (issue 16): far from the
# origin float32 rounding breaks the angles or merges every vertex (1e9); at 1e3 it moves them. Doubles by
# default; a float32 file is certified on its rounded coordinates, refused (exit 1, no file)
# when the rounding breaks the guarantees.
printf '1000000000 0 0 1\n1000000001.5 0 0 1\n' >"$dir/far9.xyzr"
jrun far9_double_ply 'j["certified"]' -- "$dir/far9.xyzr" -o "$dir/far9.ply"
check far9_float32_ply 1 "not certified" -- "$dir/far9.xyzr" -o "$dir/far9f.ply" --float32
check far9_binary_stl 1 "not certified" -- "$dir/far9.xyzr" -o "$dir/far9.stl"
[ ! -e "$dir/far9f.ply" ] && [ ! -e "$dir/far9.stl" ] && ok || bad "far9: a refused rounded file was written"
jrun far9_ascii_stl 'j["certified"]' -- "$dir/far9.xyzr" -o "$dir/far9a.stl" --ascii
printf '1000 0 0 1\n1001.5 0 0 1\n' >"$dir/far3.xyzr"
"$tool" "$dir/far3.xyzr" -o "$dir/far3f.ply" --float32 --json >"$dir/far3.json" 2>"$dir/far3.err"; st=$?
if [ $st -eq 0 ]; then
  # The report's minimum angle is the file's, computed here from the float32 file itself.
  python3 - "$dir/far3f.ply" "$dir/far3.json" <<'PY' && ok || bad "far3_float32_ply: the report's angle is not the file's"
import json, math, struct, sys
data = open(sys.argv[1], "rb").read()
head, body = data.split(b"end_header\n", 1)
lines = head.decode().splitlines()
nv = int([l for l in lines if l.startswith("element vertex")][0].split()[2])
props = [l.split()[2] for l in lines if l.startswith("property float")]
assert all(l.split()[1] == "float" for l in lines if l.startswith("property") and "list" not in l), "not float32"
stride = 4 * len(props)
pts = [struct.unpack_from("<3f", body, i * stride) for i in range(nv)]
off = nv * stride
best = 180.0
while off < len(body):
    n = body[off]; off += 1
    ids = struct.unpack_from("<%di" % n, body, off); off += 4 * n
    P = [pts[k] for k in ids]
    for i in range(3):
        a, b, c = P[i], P[(i + 1) % 3], P[(i + 2) % 3]
        u = [b[k] - a[k] for k in range(3)]; v = [c[k] - a[k] for k in range(3)]
        cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        best = min(best, math.degrees(math.atan2(math.sqrt(sum(x * x for x in cr)), sum(u[k] * v[k] for k in range(3)))))
j = json.load(open(sys.argv[2]))
sys.exit(0 if abs(j["min_angle_deg"] - best) < 1e-6 else 1)
PY
elif [ $st -eq 1 ] && grep -q "not certified" "$dir/far3.err" && [ ! -e "$dir/far3f.ply" ]; then ok
else bad "far3_float32_ply: status $st"; cat "$dir/far3.err"; fi
check float32_needs_ply 2 "float32" -- "$dir/one.xyzr" -o "$dir/x.obj" --float32
# Messages are sentences with the numbers as given: a small epsilon's gamma range was printed
# "(0, 0.000000]".
check gamma_range_message 2 "(0, 0.0009990009990009992] for epsilon 0.001" -- "$dir/one.xyzr" --epsilon 0.001 --gamma 0.01
check termination 2 "--termination needs cover or epsilon" -- "$dir/one.xyzr" --termination all
# The thesis's stopping rule is the default; the old one stays selectable (issue 16).
jrun termination_cover 'j["termination"] == "cover"' -- "$dir/cube.xyzr"
jrun termination_epsilon 'j["termination"] == "epsilon"' 'j["hole_points"] == 0' -- "$dir/cube.xyzr" --termination epsilon
json_checks "$(dirname "$0")/contract_skin_mesh.py"

# Far from the origin and huge (issue 16). 60 spheres on a 2^-10 grid, and the same translated
# by 2^40 (about 1.1e12; every coordinate exact): 300 such spheres took over 2 minutes where the
# origin took seconds, and gave another mesh. In the exact local frame both are one problem, so
# --local-frame writes the same bytes; in the input's coordinates the fine mesh does not survive
# the rounding to ulps of 1.2e-4, and the certificate says so (exit 1, nothing written).
python3 - "$dir/near.xyzr" "$dir/far.xyzr" "$dir/cube38.xyzr" "$dir/cube300.xyzr" <<'PY'
import random, sys
random.seed(7)
q = lambda v: round(v * 1024) / 1024
pts = [(q(random.random() * 4), q(random.random() * 4), q(random.random() * 4), q(0.3 + 0.4 * random.random())) for _ in range(60)]
t = 2.0 ** 40
open(sys.argv[1], "w").write("".join("%r %r %r %r\n" % p for p in pts))
open(sys.argv[2], "w").write("".join("%r %r %r %r\n" % (x + t, y - t, z + t, r) for x, y, z, r in pts))
corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
for path, k in ((sys.argv[3], 1e38), (sys.argv[4], 1e300)):
    open(path, "w").write("".join("%r %r %r %r\n" % (x * k, y * k, z * k, 0.75 * k) for x, y, z in corners))
PY
jrun far_near 'j["certified"]' -- "$dir/near.xyzr" --local-frame -o "$dir/near.off"
jrun far_far 'j["certified"]' 'j["local_frame"]["offset"][0] > 1e12' -- "$dir/far.xyzr" --local-frame -o "$dir/far.off"
cmp -s "$dir/near.off" "$dir/far.off" && ok || bad "far_from_origin: the local-frame meshes differ"
"$tool" "$dir/near.xyzr" -o "$dir/near_abs.off" >/dev/null 2>&1 || bad "far_from_origin: the mesh at the origin"
"$tool" "$dir/far.xyzr" -o "$dir/far_abs.off" >/dev/null 2>"$dir/far.err"; st=$?
if [ $st -eq 0 ]; then
  python3 - "$dir/near_abs.off" "$dir/far_abs.off" <<'PY' && ok || bad "far_from_origin: the absolute mesh is not the translated one"
import sys
def read(p):
    w = open(p).read().split()
    nv, nf = int(w[1]), int(w[2])
    v = [tuple(map(float, w[4 + 3 * i: 7 + 3 * i])) for i in range(nv)]
    f = w[4 + 3 * nv:]
    return v, f
(a, fa), (b, fb) = read(sys.argv[1]), read(sys.argv[2])
t = 2.0 ** 40
ok = fa == fb and all(abs(p[0] + t - q[0]) <= 2e-4 and abs(p[1] - t - q[1]) <= 2e-4 and abs(p[2] + t - q[2]) <= 2e-4 for p, q in zip(a, b))
sys.exit(0 if ok else 1)
PY
elif [ $st -eq 1 ] && grep -q "not certified" "$dir/far.err" && [ ! -e "$dir/far_abs.off" ]; then ok
else bad "far_from_origin: status $st"; cat "$dir/far.err"; fi
# Huge coordinates whose squares stay finite give the right skin and a certified mesh; beyond
# the input range (1e300: squares overflow) the input is refused, exit 2.
jrun huge_1e38 'j["certified"]' 'j["components"] == 2' 'j["euler"] == 4' -- "$dir/cube38.xyzr"
check huge_1e300 2 "cube300.xyzr" -- "$dir/cube300.xyzr"
json_checks "$(dirname "$0")/contract_skin_mesh.py"

# More of the same kind: --cavities only where there is no cavity is an empty mesh, and correct
# (it failed the angle check of a mesh without angles); an estimate beyond every integer was
# printed as -9223372036854775808.
jrun cavities_only_none 'j["triangles"] == 0' 'j["components"] == 0' -- "$dir/one.xyzr" --cavities only
check estimate_overflow 2 "about inf triangles" -- "$dir/one.xyzr" --epsilon 1e-300 --gamma 1e-301
json_checks "$(dirname "$0")/contract_skin_mesh.py"

# Long runs say where they are (issue 16): a progress line every --progress seconds (3 by
# default) and the totals; --quiet silences both. A short interval shows them on a small run.
"$tool" "$dir/cube.xyzr" --progress 1e-4 >/dev/null 2>"$dir/progress.err"
grep -q "^skin-mesh: [0-9]* samples, [0-9]* candidate triangles, front [0-9]*$" "$dir/progress.err" &&
  grep -q "^skin-mesh: done: [0-9]* triangles, [0-9]* vertices in " "$dir/progress.err" && ok ||
  { bad "progress: no progress and totals lines"; cat "$dir/progress.err"; }
"$tool" "$dir/cube.xyzr" --progress 1e-4 --quiet >/dev/null 2>"$dir/quiet.err"
[ ! -s "$dir/quiet.err" ] && ok || { bad "progress: --quiet printed"; cat "$dir/quiet.err"; }
check progress_zero 2 "--progress needs a positive number of seconds" -- "$dir/one.xyzr" --progress 0

finish skin-mesh
