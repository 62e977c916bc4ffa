#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# skin-info as a user runs it: the JSON contract (the skin's Euler characteristic is twice
# the dual complex's, the critical points sum to it, one skin component per component and
# per void of the dual complex, unit normals), skins whose components, Euler characteristic
# and critical points follow from elementary geometry, the bounding box and seed of a single
# sphere's skin (a sphere of radius sqrt(s) r), --shrink, --direction, the text mode, and
# exit codes with error messages.
# Usage: test_skin_info.sh PATH/TO/skin-info
source "$(dirname "$0")/harness.sh"

# The JSON checker, run once for all objects (one Python start-up, as it can take a second on a
# loaded machine): argv = DIR NAME...; for each NAME reads DIR/NAME.json and the NUL-separated
# Python expressions in DIR/NAME.exprs, checks the contract of every skin-info object, then
# each expression over the parsed object j (helpers: dist, dot, norm, near, kinds, comp);
# prints one "FAIL ..." line per failed check and a last line "PASSED n".
cat >"$dir/check.py" <<'EOF'
import json, math, sys
def is_int(x):
    return isinstance(x, int) and not isinstance(x, bool)
def is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
def counts(x, n):
    return isinstance(x, list) and len(x) == n and all(is_int(v) and v >= 0 for v in x)
def point(x):
    return isinstance(x, list) and len(x) == 3 and all(is_num(v) for v in x)
def dot(a, b):
    return sum(x * y for x, y in zip(a, b))
def norm(a):
    return math.sqrt(dot(a, a))
def dist(a, b):
    return norm([x - y for x, y in zip(a, b)])
def near(a, b, tol=1e-9):
    if isinstance(a, list):
        return len(a) == len(b) and all(abs(x - y) <= tol for x, y in zip(a, b))
    return abs(a - b) <= tol
def kinds(k):
    return sum(1 for c in j["component_list"] if c["kind"] == k)
def comp(k):  # the only component of kind k
    cs = [c for c in j["component_list"] if c["kind"] == k]
    assert len(cs) == 1, "%d components of kind %s" % (len(cs), k)
    return cs[0]
def check_one(name, path, exprs, ok_count):
    global j, shown
    shown = False
    def failed(what):
        global shown
        print("FAIL %s: %s" % (name, what))
        if not shown:
            print(open(path).read()[:3000])
            shown = True
    try:
        j = json.loads(open(path).read())  # the whole of stdout: exactly one JSON value
    except ValueError as e:
        failed("stdout is not one JSON value: %s" % e)
        return
    keys = ("spheres", "redundant", "dimension", "shrink", "mixed_cells", "components",
            "component_list", "dual_complex_simplices", "dual_complex_betti", "dual_complex_euler",
            "euler", "critical_points", "consistent", "bounding_box", "bytes",
            "locate_brute_force", "seconds_build", "seconds_critical", "seconds")
    problems = []
    if not isinstance(j, dict):
        problems.append("not a JSON object")
    else:
        problems += ["missing key " + k for k in keys if k not in j]
    if not problems:
        for k in ("spheres", "redundant", "dimension", "components", "dual_complex_euler", "euler",
                  "bytes", "locate_brute_force"):
            if not is_int(j[k]): problems.append(k + " is not an integer")
        for k in ("spheres", "redundant", "bytes", "locate_brute_force", "components"):
            if is_int(j[k]) and j[k] < 0: problems.append(k + " is negative")
        if is_int(j["dimension"]) and not -1 <= j["dimension"] <= 3:
            problems.append("dimension out of range")
        if not (is_num(j["shrink"]) and 0 < j["shrink"] < 1): problems.append("shrink not in (0, 1)")
        if not counts(j["mixed_cells"], 4): problems.append("mixed_cells is not 4 counts")
        if not counts(j["dual_complex_simplices"], 4):
            problems.append("dual_complex_simplices is not 4 counts")
        if not counts(j["dual_complex_betti"], 3): problems.append("dual_complex_betti is not 3 counts")
        if not isinstance(j["consistent"], bool): problems.append("consistent is not a boolean")
        for k in ("seconds_build", "seconds_critical", "seconds"):
            if not (is_num(j[k]) and j[k] >= 0): problems.append(k + " is not a non-negative number")
        cp = j["critical_points"]
        if not isinstance(cp, dict):
            problems.append("critical_points is not an object")
        else:
            for k in ("min", "saddle", "max", "degenerate", "euler", "direction", "perturbed"):
                if k not in cp: problems.append("missing key critical_points." + k)
            if not problems:
                for k in ("min", "saddle", "max", "degenerate"):
                    if not (is_int(cp[k]) and cp[k] >= 0):
                        problems.append("critical_points.%s is not a count" % k)
                if not is_int(cp["euler"]): problems.append("critical_points.euler is not an integer")
                if not point(cp["direction"]) or norm(cp["direction"]) == 0:
                    problems.append("critical_points.direction is not a non-zero 3-vector")
                if not isinstance(cp["perturbed"], bool):
                    problems.append("critical_points.perturbed is not a boolean")
        bb = j["bounding_box"]
        if bb is not None:
            if not (isinstance(bb, dict) and point(bb.get("min")) and point(bb.get("max"))):
                problems.append("bounding_box is neither null nor {min: [3], max: [3]}")
            elif any(a > b for a, b in zip(bb["min"], bb["max"])):
                problems.append("bounding_box min > max")
        cl = j["component_list"]
        if not isinstance(cl, list):
            problems.append("component_list is not an array")
        else:
            for i, c in enumerate(cl):
                bad = []
                if not isinstance(c, dict): bad.append("not an object")
                else:
                    for k in ("kind", "body", "void", "seed", "normal", "cell"):
                        if k not in c: bad.append("missing " + k)
                    if not bad:
                        if c["kind"] not in ("outer", "cavity"): bad.append("kind")
                        if not is_int(c["body"]): bad.append("body")
                        if not (c["void"] is None or is_int(c["void"])): bad.append("void")
                        if not point(c["seed"]): bad.append("seed")
                        if not point(c["normal"]): bad.append("normal")
                        elif abs(norm(c["normal"]) - 1) > 1e-9: bad.append("normal not unit")
                        if not (isinstance(c["cell"], list) and len(c["cell"]) == 2 and
                                all(is_int(v) for v in c["cell"]) and 0 <= c["cell"][0] <= 3 and
                                c["cell"][1] >= 0):
                            bad.append("cell")
                if bad: problems.append("component_list[%d]: %s" % (i, ", ".join(bad)))
    if not problems:
        v, e, t, T = j["dual_complex_simplices"]
        b0, b1, b2 = j["dual_complex_betti"]
        cp = j["critical_points"]
        if j["dual_complex_euler"] != v - e + t - T:
            problems.append("dual_complex_euler != v - e + t - T")
        if b0 - b1 + b2 != j["dual_complex_euler"]:
            problems.append("b0 - b1 + b2 != dual_complex_euler")
        if j["euler"] != 2 * j["dual_complex_euler"]: problems.append("euler != 2 dual_complex_euler")
        if cp["min"] - cp["saddle"] + cp["max"] != j["euler"]:
            problems.append("min - saddle + max != euler")
        if cp["euler"] != cp["min"] - cp["saddle"] + cp["max"]:
            problems.append("critical_points.euler != min - saddle + max")
        if j["consistent"] is not True: problems.append("consistent is not true")
        if j["components"] != len(j["component_list"]):
            problems.append("components != len(component_list)")
        if j["components"] != b0 + b2: problems.append("components != b0 + b2")
        if kinds("outer") != b0: problems.append("number of outer components != b0")
        if kinds("cavity") != b2: problems.append("number of cavity components != b2")
        if any(k > d for k, d in zip(j["dual_complex_simplices"], j["mixed_cells"])):
            problems.append("more dual complex simplices than mixed cells")
    if problems:
        failed("JSON contract: " + "; ".join(problems))
        return
    ok_count[0] += 1
    for expr in exprs:
        try:
            ok = eval("(" + expr + ")")
        except Exception as e:
            ok = False
            expr += "  (%s: %s)" % (type(e).__name__, e)
        if ok:
            ok_count[0] += 1
        else:
            failed(expr)

d = sys.argv[1]
count = [0]
for name in sys.argv[2:]:
    raw = open("%s/%s.exprs" % (d, name)).read()
    exprs = [e for e in raw.split("\0") if e]
    check_one(name, "%s/%s.json" % (d, name), exprs, count)
print("PASSED %d" % count[0])
EOF

# jrun NAME [EXPR...] -- ARGS...: runs the tool with ARGS --json and wants status 0; the JSON
# checker later wants stdout one JSON object keeping the contract, and every EXPR (Python over
# the object j) true.
jobs=()
jrun() {
  local name=$1; shift
  local exprs=() got
  while [ "$1" != "--" ]; do exprs+=("$1"); shift; done; shift
  "$tool" "$@" --json >"$dir/$name.json" 2>"$dir/$name.err"; got=$?
  if [ "$got" -ne 0 ]; then
    echo "FAIL $name: status $got (want 0), output:"; cat "$dir/$name.json" "$dir/$name.err"
    fail=$((fail + 1 + ${#exprs[@]})); return 1
  fi
  printf '%s\0' "${exprs[@]}" >"$dir/$name.exprs"
  jobs+=("$name")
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
jrun one "j['spheres'] == 1" "j['mixed_cells'] == [1, 0, 0, 0]" "j['components'] == 1" \
  "j['euler'] == 2" "$(crit 1 0 1)" "j['shrink'] == 0.5" \
  "near(j['bounding_box']['min'], [1 - $h5, 2 - $h5, 3 - $h5])" \
  "near(j['bounding_box']['max'], [1 + $h5, 2 + $h5, 3 + $h5])" \
  "near(dist(comp('outer')['seed'], [1, 2, 3]), $h5)" \
  "near(comp('outer')['normal'],
        [(a - b) / dist(comp('outer')['seed'], [1, 2, 3]) for a, b in zip(comp('outer')['seed'], [1, 2, 3])])" \
  -- "$dir/one.xyzr"
jrun one_shrink "j['shrink'] == 0.3" "j['components'] == 1" "j['euler'] == 2" "$(crit 1 0 1)" \
  "near(j['bounding_box']['min'], [1 - $h3, 2 - $h3, 3 - $h3])" \
  "near(j['bounding_box']['max'], [1 + $h3, 2 + $h3, 3 + $h3])" \
  "near(dist(comp('outer')['seed'], [1, 2, 3]), $h3)" \
  -- "$dir/one.xyzr" --shrink 0.3

# Two spheres: apart, two sphere skins; overlapping, one peanut.
jrun disjoint "j['components'] == 2" "j['euler'] == 4" "j['dual_complex_betti'] == [2, 0, 0]" \
  -- "$dir/disjoint.xyzr"
jrun overlap "j['components'] == 1" "j['euler'] == 2" "j['dual_complex_betti'] == [1, 0, 0]" \
  -- "$dir/overlap.xyzr"
# Height across the axis: two tops, two bottoms, a saddle on the neck above and below.
jrun peanut_across "j['components'] == 1" "j['euler'] == 2" "$(crit 2 2 2)" \
  "j['critical_points']['direction'] == [0, 1, 0]" -- "$dir/overlap.xyzr" --direction 0,1,0
# Height along the axis: one bottom, one top.
jrun peanut_along "j['euler'] == 2" "$(crit 1 0 1)" -- "$dir/overlap.xyzr" --direction 1,0,0

# A ring of balls: a torus.
jrun ring "j['euler'] == 0" "j['components'] == 1" "j['dual_complex_betti'] == [1, 1, 0]" \
  "j['spheres'] == 12" -- "$dir/ring.xyzr"

# A hollow shell: the outer skin and the skin of the cavity, two spheres.
jrun shell "j['spheres'] == 200" "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" \
  "kinds('outer') == 1 and kinds('cavity') == 1" "j['euler'] == 4" \
  "norm(comp('cavity')['seed']) < 5" "norm(comp('outer')['seed']) > 5" \
  "dot(comp('outer')['normal'], comp('outer')['seed']) > 0" \
  "dot(comp('cavity')['normal'], comp('cavity')['seed']) < 0" \
  -- "$dir/shell.xyzr"
jrun shell_ball "j['spheres'] == 201" "j['components'] == 3" "j['dual_complex_betti'] == [2, 0, 1]" \
  "kinds('outer') == 2 and kinds('cavity') == 1" "j['euler'] == 6" -- "$dir/shell_ball.xyzr"

# The hollow cube: in the default direction (an axis) the corners are level, degenerate
# critical points, counted after a tilt; in a generic direction no degeneracy.
jrun cube "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" "j['euler'] == 4" \
  "j['critical_points']['degenerate'] > 0" "j['critical_points']['perturbed'] is True" \
  -- "$dir/cube.xyzr"
jrun cube_generic "j['dual_complex_betti'] == [1, 0, 1]" "j['components'] == 2" "j['euler'] == 4" \
  "j['critical_points']['degenerate'] == 0" "j['critical_points']['perturbed'] is False" \
  "j['consistent'] is True" -- "$dir/cube.xyzr" --direction 0.3,0.8,0.52

# Random spheres.
jrun random "j['spheres'] == 500" "j['consistent'] is True" -- --random 500 --seed 3

# A real molecule, if installed.
pept=/usr/share/pymol/data/demo/pept.pdb
if [ -r "$pept" ]; then
  jrun pept "j['spheres'] > 0" "j['consistent'] is True" "j['components'] >= 1" -- "$pept"
else
  echo "skip pept: $pept not present"
fi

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

# Now check the JSON objects.
tally < <(python3 "$dir/check.py" "$dir" "${jobs[@]}" 2>&1 || echo "FAIL the JSON checker crashed")

finish skin-info
