#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# skin-info as a user runs it: the JSON contract (the critical points sum to the skin's Euler
# characteristic, one skin component per component and per void of the dual complex, unit
# normals), every object checked against independent sources for the same input -- the GF(2)
# Betti numbers of the dual complex (z2-betti) and, for the plain runs, the V - E + F,
# components and genera of skin-mesh's mesh counted from its file (mesh_topology.py) -- skins
# whose components, Euler characteristic and critical points follow from elementary
# geometry, the bounding box and seed of a single sphere's skin (a sphere of radius sqrt(s) r),
# --shrink, --direction, the text mode, and exit codes with error messages.
# Usage: test_skin_info.sh PATH/TO/skin-info PATH/TO/z2-betti PATH/TO/skin-mesh
source "$(dirname "$0")/harness.sh"
z2=${2-} mesher=${3-}
if [ ! -x "$z2" ] || [ ! -x "$mesher" ]; then
  echo "usage: $0 PATH/TO/skin-info PATH/TO/z2-betti PATH/TO/skin-mesh (the oracles are required)"
  exit 2
fi

# jrun (harness.sh) records the JSON objects; json_checks at the end checks them against
# skin-info's contract (contract_skin_info.py) and the expressions (helpers: dist, dot,
# norm, near, kinds, comp, from json_check.py).

# orun NAME [--mesh] [EXPR...] -- ARGS...: jrun NAME with the EXPRs and the checks against the
# independent sources for the input of ARGS, each labelled with what it checks and holding the
# source's numbers. z2-betti's Betti numbers of the dual complex (ranks over GF(2); the
# library's come from union-find, the voids and b1 = b0 + b2 - chi): the dual complex's Betti
# numbers and Euler characteristic, the skin's Euler characteristic 2 (b0 - b1 + b2) (Lemma
# 3.2.1) and the critical points summing to it, b0 outer and b2 cavity skins. With --mesh,
# skin-mesh's mesh of the input as OFF, counted by mesh_topology.py: closed, its V - E + F the
# skin's Euler characteristic, one mesh component per skin component, and the genera summing
# to b1 (the boundary of a body in R^3 has first Betti number twice the body's, by
# Mayer-Vietoris and Alexander duality).
orun() {
  local name=$1 mesh=0 exprs=() b0=None b1=None b2=None b3=None kchi=None
  shift
  if [ "$1" = --mesh ]; then mesh=1; shift; fi
  while [ "$1" != "--" ]; do exprs+=("$1"); shift; done; shift
  if "$z2" "$@" --line >"$dir/$name.z2" 2>"$dir/$name.z2.err"; then
    read -r b0 b1 b2 b3 kchi _ <"$dir/$name.z2"
  else
    bad "$name: z2-betti failed"; cat "$dir/$name.z2.err"
  fi
  local chi="2 * ($b0 - $b1 + $b2)"
  exprs+=("'BettiNumbersAgreeWithGf2Ranks' and j['dual_complex_betti'] == [$b0, $b1, $b2]"
          "'Gf2RanksHaveNoB3InR3' and $b3 == 0"
          "'DualComplexEulerAgreesWithGf2Ranks' and j['dual_complex_euler'] == $kchi"
          "'SkinEulerIsTwiceTheGf2Euler' and j['euler'] == $chi"
          "'CriticalPointsSumToTheGf2Euler' and j['critical_points']['euler'] == $chi and
             j['critical_points']['min'] - j['critical_points']['saddle'] +
             j['critical_points']['max'] == $chi"
          "'ComponentsAgreeWithGf2Ranks' and j['components'] == $b0 + $b2 and
             kinds('outer') == $b0 and kinds('cavity') == $b2")
  if [ $mesh -eq 1 ]; then
    local closed=None meuler=None mparts=None genus=None
    if "$mesher" "$@" -o "$dir/$name.off" >/dev/null 2>"$dir/$name.mesh.err" &&
       python3 "$harness_dir/mesh_topology.py" --line "$dir/$name.off" >"$dir/$name.mesh"; then
      read -r closed meuler mparts genus <"$dir/$name.mesh"
    else
      bad "$name: skin-mesh or mesh_topology.py failed"; cat "$dir/$name.mesh.err"
    fi
    exprs+=("'TheMeshIsClosed' and $closed is True"
            "'EulerAgreesWithTheMesh' and j['euler'] == $meuler"
            "'ComponentsAgreeWithTheMesh' and j['components'] == $mparts"
            "'MeshGeneraSumToGf2B1' and $genus == $b1")
  fi
  jrun "$name" "${exprs[@]}" -- "$@"
}

crit() {  # crit MIN SADDLE MAX: the expression for these critical point counts
  echo "[j['critical_points'][k] for k in ('min', 'saddle', 'max')] == [$1, $2, $3]"
}

# Inputs, from geometry.
printf '# one sphere\n1 2 3 2.0\n' >"$dir/one.xyzr"
printf '0 0 0 1\n5 0 0 1\n' >"$dir/disjoint.xyzr"
printf '0 0 0 1\n1.5 0 0 1\n' >"$dir/overlap.xyzr"
python3 - "$dir" <<'EOF'
import itertools, math, sys
d = sys.argv[1]
# 12 unit balls on the circle of radius 3 in z = 0: neighbours 6 sin(15 deg) = 1.55 < 2
# apart, the centre 3 > 1 away from every ball: a solid torus, its skin a torus.
with open(d + "/ring.xyzr", "w") as f:
    for k in range(12):
        a = 2 * math.pi * k / 12
        f.write("%.17g %.17g 0 1\n" % (3 * math.cos(a), 3 * math.sin(a)))
# 200 balls of radius 1.2 at Fibonacci points of the sphere of radius 5 about the origin:
# a hollow shell; with a unit ball at the origin as well, a ball inside the cavity.
n, R = 200, 5.0
golden = math.pi * (3 - math.sqrt(5))
lines = []
for k in range(n):
    z = 1 - 2 * (k + 0.5) / n
    s = math.sqrt(1 - z * z)
    lines.append("%.17g %.17g %.17g 1.2\n" % (R * s * math.cos(golden * k),
                                               R * s * math.sin(golden * k), R * z))
with open(d + "/shell.xyzr", "w") as f:
    f.writelines(lines)
with open(d + "/shell_ball.xyzr", "w") as f:
    f.writelines(lines + ["0 0 0 1\n"])
# The corners of the unit cube, radius 0.75: the face centres (0.707 away) covered, the
# centre (0.866) not: a hollow cube.
with open(d + "/cube.xyzr", "w") as f:
    for c in itertools.product((0, 1), repeat=3):
        f.write("%d %d %d 0.75\n" % c)
EOF

# One sphere of radius 2 about (1, 2, 3): its skin is the sphere of radius 2 sqrt(s).
h5="2 * math.sqrt(0.5)" h3="2 * math.sqrt(0.3)"
orun one --mesh "j['spheres'] == 1" "j['mixed_cells'] == [1, 0, 0, 0]" "j['components'] == 1" \
  "j['euler'] == 2" "$(crit 1 0 1)" "j['shrink'] == 0.5" \
  "near(j['bounding_box']['min'], [1 - $h5, 2 - $h5, 3 - $h5])" \
  "near(j['bounding_box']['max'], [1 + $h5, 2 + $h5, 3 + $h5])" \
  "near(dist(comp('outer')['seed'], [1, 2, 3]), $h5)" \
  "near(comp('outer')['normal'],
        [(a - b) / dist(comp('outer')['seed'], [1, 2, 3]) for a, b in zip(comp('outer')['seed'], [1, 2, 3])])" \
  -- "$dir/one.xyzr"
orun one_shrink "j['shrink'] == 0.3" "j['components'] == 1" "j['euler'] == 2" "$(crit 1 0 1)" \
  "near(j['bounding_box']['min'], [1 - $h3, 2 - $h3, 3 - $h3])" \
  "near(j['bounding_box']['max'], [1 + $h3, 2 + $h3, 3 + $h3])" \
  "near(dist(comp('outer')['seed'], [1, 2, 3]), $h3)" \
  -- "$dir/one.xyzr" --shrink 0.3

# Two spheres: apart, two sphere skins; overlapping, one peanut.
orun disjoint --mesh \
  "j['components'] == 2" "j['euler'] == 4" "j['dual_complex_betti'] == [2, 0, 0]" \
  -- "$dir/disjoint.xyzr"
orun overlap --mesh \
  "j['components'] == 1" "j['euler'] == 2" "j['dual_complex_betti'] == [1, 0, 0]" \
  -- "$dir/overlap.xyzr"
# Height across the axis: two tops, two bottoms, a saddle on the neck above and below.
orun peanut_across "j['components'] == 1" "j['euler'] == 2" "$(crit 2 2 2)" \
  "j['critical_points']['direction'] == [0, 1, 0]" -- "$dir/overlap.xyzr" --direction 0,1,0
# Height along the axis: one bottom, one top.
orun peanut_along "j['euler'] == 2" "$(crit 1 0 1)" -- "$dir/overlap.xyzr" --direction 1,0,0

# A ring of balls: a torus.
orun ring --mesh "j['euler'] == 0" "j['components'] == 1" "j['dual_complex_betti'] == [1, 1, 0]" \
  "j['spheres'] == 12" -- "$dir/ring.xyzr"

# A hollow shell: the outer skin and the skin of the cavity, two spheres.
orun shell --mesh \
  "j['spheres'] == 200" "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" \
  "kinds('outer') == 1 and kinds('cavity') == 1" "j['euler'] == 4" \
  "norm(comp('cavity')['seed']) < 5" "norm(comp('outer')['seed']) > 5" \
  "dot(comp('outer')['normal'], comp('outer')['seed']) > 0" \
  "dot(comp('cavity')['normal'], comp('cavity')['seed']) < 0" \
  -- "$dir/shell.xyzr"
orun shell_ball --mesh \
  "j['spheres'] == 201" "j['components'] == 3" "j['dual_complex_betti'] == [2, 0, 1]" \
  "kinds('outer') == 2 and kinds('cavity') == 1" "j['euler'] == 6" -- "$dir/shell_ball.xyzr"

# The hollow cube: in the default direction (an axis) the corners are level, degenerate
# critical points, counted after a tilt; in a generic direction no degeneracy.
orun cube --mesh "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" "j['euler'] == 4" \
  "j['critical_points']['degenerate'] > 0" "j['critical_points']['perturbed'] is True" \
  -- "$dir/cube.xyzr"
orun cube_generic "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" "j['euler'] == 4" \
  "j['critical_points']['degenerate'] == 0" "j['critical_points']['perturbed'] is False" \
  "j['consistent'] is True" -- "$dir/cube.xyzr" --direction 0.3,0.8,0.52

# Random spheres.
orun random "j['spheres'] == 500" "j['consistent'] is True" -- --random 500 --seed 3
# Fewer, meshed: 143 components and 2 handles (b1 = 2 over GF(2)).
orun random_meshed --mesh "j['spheres'] == 200" "j['consistent'] is True" -- --random 200 --seed 3

# A real molecule, if installed.
pept=/usr/share/pymol/data/demo/pept.pdb
if [ -r "$pept" ]; then
  orun pept --mesh "j['spheres'] > 0" "j['consistent'] is True" "j['components'] >= 1" -- "$pept"
else
  echo "skip pept: $pept not present"
fi

# The Morse-Smale complex (--morse-smale): 4 arcs per saddle, every vertex a critical point,
# the regions walked as many as V - E + F = chi requires, each a quadrangle. The peanut across
# its axis has 2 saddles and 4 regions; the ring (a torus) and the hollow cube in a generic
# direction; pept. Without the option the key is null.
ms="j['morse_smale']"
msc() {  # the complex's identities against the critical points
  echo "$ms['consistent'] is True and $ms['arcs'] == 4 * j['critical_points']['saddle'] and $ms['vertices'] == j['critical_points']['min'] + j['critical_points']['saddle'] + j['critical_points']['max'] and $ms['regions_walked'] == $ms['regions_expected'] == $ms['quadrangles'] and $ms['problems'] == 0 and $ms['simplified']['consistent'] is True and $ms['simplified']['min'] - $ms['simplified']['saddle'] + $ms['simplified']['max'] == j['euler'] and $ms['simplified']['saddle'] == j['critical_points']['saddle'] - $ms['simplified']['contracted_min'] - $ms['simplified']['contracted_max']"
}
jrun msc_peanut "$(msc)" "$ms['regions_walked'] == 4" -- "$dir/overlap.xyzr" --morse-smale
jrun msc_ring "$(msc)" -- "$dir/ring.xyzr" --morse-smale --direction 0.2,0.5,0.9
jrun msc_cube "$(msc)" -- "$dir/cube.xyzr" --morse-smale --direction 0.3,0.8,0.52
jrun msc_absent "$ms is None" -- "$dir/overlap.xyzr"
if [ -r "$pept" ]; then jrun msc_pept "$(msc)" -- "$pept" --morse-smale; fi
check_out msc_text 0 "morse-smale      8 arcs" -- "$dir/overlap.xyzr" --morse-smale
# Just before a birth (the lowered sphere's top and the other's bottom about to merge into the
# neck's saddles at a drop of sqrt(2) - 1): both noisy pairs are contracted (thesis §3.3), and
# the simplified complex is the one past the birth, 1 min and 1 max.
printf '0 0 0 1\n1.0 -0.4141 0 1\n' >"$dir/birth.xyzr"
jrun msc_birth "$(msc)" "$ms['simplified']['contracted_min'] == 1 and $ms['simplified']['contracted_max'] == 1 and ($ms['simplified']['min'], $ms['simplified']['saddle'], $ms['simplified']['max']) == (1, 0, 1) and $ms['simplified']['meeting_after'] == 0" -- "$dir/birth.xyzr" --morse-smale
jrun msc_far "$(msc)" "$ms['simplified']['contracted_min'] + $ms['simplified']['contracted_max'] == 0" -- "$dir/overlap.xyzr" --morse-smale --direction 0.1,1,0.05
check_out msc_simplified_text 0 "simplified       1 min, 0 saddle, 1 max after 2 contractions" -- "$dir/birth.xyzr" --morse-smale
# Random sets of overlapping spheres as tools/morse-table --random-sets 100 draws them: the 98th,
# whose traced arcs still cross: exit 1, the report printed, the first problem named; the 1st
# and 2nd, inconsistent with the thesis's steps of 0.2 rho and consistent with 0.04 rho; the 34th
# and 47th, whose bundles crossed before the tails were moved along the mitres.
python3 - "$dir" <<'EOF2'
import random, sys
rng = random.Random(1)
names = {1: "set1", 2: "set2", 34: "set34", 47: "set47", 98: "crossing"}
for k in range(1, 99):
    n = rng.randint(20, 100)
    side = 1.1 * n ** (1 / 3)
    rows = ["%r %r %r %r\n" % (rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side),
                                rng.uniform(0.4, 1.0)) for _ in range(n)]
    if k in names:
        open("%s/%s.xyzr" % (sys.argv[1], names[k]), "w").writelines(rows)
EOF2
for k in 1 2 34 47; do jrun "msc_set$k" "$(msc)" -- "$dir/set$k.xyzr" --morse-smale; done
check msc_inconsistent 1 "the Morse-Smale complex is not consistent" -- "$dir/crossing.xyzr" --morse-smale
if grep -q "problems" "$dir/out" && grep -q "cross near" "$dir/err"; then ok; else
  bad "msc_inconsistent: the report or the named crossing is missing"; cat "$dir/out" "$dir/err"; fi

# tools/morse-table: one row per file and per random set, its verdicts those of skin-info, and
# the totals; usage errors exit 2 naming the option or the file.
table="$(dirname "$0")/../../tools/morse-table"
if "$table" --skin-info "$tool" --random-sets 2 "$dir/overlap.xyzr" "$dir/crossing.xyzr" >"$dir/table" 2>"$dir/err"; then
  rows=$(grep -c '^| [a-z0-9-]*\.xyzr |' "$dir/table")
  grep -q '^| overlap.xyzr |.*| yes | 2/2/2 | 0 |$' "$dir/table" && grep -q '^| crossing.xyzr |.*| no | - | - |$' "$dir/table" &&
    grep -q '^random sets: [0-2] of 2 consistent' "$dir/table" && grep -q '^files: 1 of 2 consistent' "$dir/table" &&
    [ "$rows" = 4 ] && ok || { bad "morse-table rows $rows or verdicts"; cat "$dir/table"; }
else
  bad "morse-table exit status"; cat "$dir/err"
fi
"$table" --skin-info "$tool" --random-sets x >/dev/null 2>"$dir/err"
[ $? -eq 2 ] && grep -q -- '--random-sets' "$dir/err" && ok || bad "morse-table --random-sets x: exit 2 naming the option"
"$table" --skin-info "$tool" "$dir/nope.xyzr" >/dev/null 2>"$dir/err"
[ $? -eq 2 ] && grep -q 'nope.xyzr' "$dir/err" && ok || bad "morse-table on a missing file: exit 2 naming it"

# Text mode.
"$tool" "$dir/shell.xyzr" >"$dir/out" 2>"$dir/err"; got=$?
missing=""
for head in "spheres" "mixed cells" "skin" "critical points"; do
  grep -q "^$head" "$dir/out" || missing="$missing '$head'"
done
if [ "$got" -eq 0 ] && [ -z "$missing" ]; then ok; else
  bad "text mode: status $got, missing lines:$missing"; cat "$dir/out" "$dir/err"; fi

# Errors: exit 2 and a message.
printf '0 0 0 1\n1 0 x 1\n' >"$dir/bad.xyzr"
check shrink_zero 2 "--shrink" -- "$dir/one.xyzr" --shrink 0
check shrink_one 2 "--shrink" -- "$dir/one.xyzr" --shrink 1
check shrink_abc 2 "--shrink needs a finite number, got 'abc'" -- "$dir/one.xyzr" --shrink abc
check shrink_negative 2 "--shrink" -- "$dir/one.xyzr" --shrink -0.5
check shrink_range 2 "strictly between 0 and 1" -- "$dir/one.xyzr" --shrink 1
check direction_zero 2 "--direction must not be zero" -- "$dir/one.xyzr" --direction 0,0,0
check direction_two 2 "--direction needs three numbers" -- "$dir/one.xyzr" --direction 1,2
check direction_letters 2 "--direction" -- "$dir/one.xyzr" --direction a,b,c
check missing_file 2 "nope.xyzr: cannot open file" -- "$dir/nope.xyzr"
check bad_line 2 "bad.xyzr:2:" -- "$dir/bad.xyzr"
check bad_line_field 2 "not a number" -- "$dir/bad.xyzr"
check unknown_option 2 "unknown option --frobnicate" -- "$dir/one.xyzr" --frobnicate
# An error writes nothing on stdout, even with --json.
"$tool" "$dir/bad.xyzr" --json >"$dir/out" 2>"$dir/err"
if [ ! -s "$dir/out" ]; then ok; else
  bad "an error wrote on stdout"; cat "$dir/out"; fi
"$tool" --help >"$dir/out" 2>"$dir/err"; got=$?
if [ "$got" -eq 0 ] && grep -qF -- "--shrink" "$dir/out" && grep -qF -- "--direction" "$dir/out"; then
  ok; else
  bad "help: status $got"; cat "$dir/out" "$dir/err"; fi

# Huge and far (issue 16): the cube corners scaled by 1e38 (0 components and 8,648 "singular
# points" were reported) have the unscaled skin: 2 components, Euler 4, no singular point;
# scaled by 1e300 (squares overflow) they are refused with exit 2. 200 random spheres moved by
# 2^40 (every coordinate exact) have the unmoved skin's counts (the local frame).
python3 - "$dir/cube38.xyzr" "$dir/cube300.xyzr" "$dir/near.xyzr" "$dir/far.xyzr" <<'PY'
import random, sys
corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
for path, k in ((sys.argv[1], 1e38), (sys.argv[2], 1e300)):
    open(path, "w").write("".join("%r %r %r %r\n" % (x * k, y * k, z * k, 0.75 * k) for x, y, z in corners))
random.seed(11)
q = lambda v: round(v * 4096) / 4096
pts = [(q(random.random()), q(random.random()), q(random.random()), q(0.1 * random.random())) for _ in range(200)]
open(sys.argv[3], "w").write("".join("%r %r %r %r\n" % p for p in pts))
t = 2.0 ** 40
open(sys.argv[4], "w").write("".join("%r %r %r %r\n" % (x + t, y + t, z - t, r) for x, y, z, r in pts))
PY
jrun huge_1e38 'j["components"] == 2' 'j["euler"] == 4' 'j["singular_points"] == 0' -- "$dir/cube38.xyzr"
check huge_1e300 2 "cube300.xyzr" -- "$dir/cube300.xyzr"
"$tool" "$dir/near.xyzr" --json >"$dir/near.json" 2>/dev/null
"$tool" "$dir/far.xyzr" --json >"$dir/far.json" 2>/dev/null
python3 - "$dir/near.json" "$dir/far.json" <<'PY' && ok || bad "far_from_origin: the moved skin's counts differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("components", "euler", "singular_points", "mixed_cells", "dual_complex_betti", "critical_points")
sys.exit(0 if all(a[k] == b[k] for k in keys if k != "critical_points") and
         all(a["critical_points"][k] == b["critical_points"][k] for k in ("min", "saddle", "max")) else 1)
PY

# Now check the JSON objects.
json_checks "$(dirname "$0")/contract_skin_info.py"

finish skin-info
