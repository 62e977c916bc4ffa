#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What the tools' shell tests share. Each tests/tools/test_*.sh runs one tool as a user runs it
# and starts with
#     source "$(dirname "$0")/harness.sh"
# which takes the tool from the script's first argument ($tool), makes a scratch directory
# removed at exit ($dir) and the counters $pass and $fail; the script ends with `finish NAME`,
# whose status is the script's. Run by hand: bash tests/tools/test_skin_mesh.sh PATH/TO/skin-mesh
set -u
harness_dir=$(dirname "${BASH_SOURCE[0]}")
if [ $# -lt 1 ]; then
  echo "usage: $0 PATH/TO/TOOL" >&2
  exit 2
fi
tool=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
pass=0 fail=0

ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }

# check NAME EXPECTED_STATUS EXPECTED_STDERR_SUBSTRING -- ARGS...: runs the tool on ARGS (stdout
# in $dir/out, stderr in $dir/err) and wants that exit status and that text on stderr.
check() { check_in err "$@"; }
# check_out NAME EXPECTED_STATUS EXPECTED_SUBSTRING -- ARGS...: the same, the text on stdout or
# stderr (a report line of a successful run).
check_out() { check_in both "$@"; }
check_in() {
  local where=$1 name=$2 want=$3 msg=$4
  shift 5
  local files=("$dir/err")
  [ "$where" = both ] && files=("$dir/out" "$dir/err")
  "$tool" "$@" >"$dir/out" 2>"$dir/err"
  local got=$?
  if [ "$got" -ne "$want" ] || ! grep -qF -- "$msg" "${files[@]}"; then
    bad "$name: status $got (want $want), the output should contain '$msg':"
    cat "$dir/out" "$dir/err"
  else
    ok
  fi
}

# tally < <(CHECKER): counts a JSON checker's report: "PASSED n" adds n passes, each "FAIL ..."
# line one failure; other lines are shown.
tally() {
  local line
  while IFS= read -r line; do
    case $line in
      "PASSED "*) pass=$((pass + ${line#PASSED })) ;;
      "FAIL "*) echo "$line"; fail=$((fail + 1)) ;;
      *) echo "$line" ;;
    esac
  done
}

# jrun NAME [EXPR...] -- ARGS...: runs the tool with ARGS --json and wants status 0; keeps
# stdout in $dir/NAME.json and records NAME and the EXPRs (Python over the object j) for
# json_checks, which wants stdout one JSON object keeping the tool's contract and every EXPR
# true. A failed run counts one failure for the contract and one per EXPR.
json_names=()
jrun() {
  local name=$1; shift
  local exprs=() got n
  while [ "$1" != "--" ]; do exprs+=("$1"); shift; done; shift
  for n in "${json_names[@]}"; do
    [ "$n" = "$name" ] && { bad "jrun $name: the name is already taken"; return 1; }
  done
  "$tool" "$@" --json >"$dir/$name.json" 2>"$dir/$name.err"; got=$?
  if [ "$got" -ne 0 ]; then
    echo "FAIL $name: status $got (want 0), output:"; cat "$dir/$name.json" "$dir/$name.err"
    fail=$((fail + 1 + ${#exprs[@]})); return 1
  fi
  printf '%s\0' "${exprs[@]}" >"$dir/$name.exprs"
  json_names+=("$name")
}
# json_checks CONTRACT: checks every object jrun recorded since the last json_checks, in one
# python3 run of json_check.py, CONTRACT (a contract_*.py file) defining the tool's contract.
json_checks() {
  [ ${#json_names[@]} -eq 0 ] && return
  tally < <(python3 "$harness_dir/json_check.py" "$1" "$dir" "${json_names[@]}" 2>&1 ||
              echo "FAIL the JSON checker crashed")
  json_names=()
}

# pdbline RECORD SERIAL NAME RESIDUE SEQ X Y Z ELEMENT: one fixed-column PDB ATOM/HETATM line
# (x in columns 31-38, y 39-46, z 47-54, element 77-78).
pdbline() { printf '%-6s%5d %-4s %-3s A%4d    %8.3f%8.3f%8.3f  1.00  0.00          %2s\n' "$@"; }

# finish NAME: the summary line (objects jrun recorded but json_checks never checked count a
# failure); its status (the script's last) is 0 only without failures.
finish() {
  [ ${#json_names[@]} -eq 0 ] || bad "objects from jrun never checked (json_checks): ${json_names[*]}"
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
