#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What the tools' shell tests share. Each tests/tools/test_*.sh runs one tool as a user runs it
# and starts with
#     source "$(dirname "$0")/harness.sh"
# which takes the tool from the script's first argument ($tool), makes a scratch directory
# removed at exit ($dir) and the counters $pass and $fail; the script ends with `finish NAME`,
# whose status is the script's. Run by hand: bash tests/tools/test_skin_mesh.sh PATH/TO/skin-mesh
set -u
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

# pdbline RECORD SERIAL NAME RESIDUE SEQ X Y Z ELEMENT: one fixed-column PDB ATOM/HETATM line
# (x in columns 31-38, y 39-46, z 47-54, element 77-78).
pdbline() { printf '%-6s%5d %-4s %-3s A%4d    %8.3f%8.3f%8.3f  1.00  0.00          %2s\n' "$@"; }

# finish NAME: the summary line; its status (the script's last) is 0 only without failures.
finish() {
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
