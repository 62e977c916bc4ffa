#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# skin-delaunay as a user runs it: exit codes, error messages naming file, line and field,
# the JSON keys of docs/design.md §5, --write-cells written atomically and complete.
# Usage: test_skin_delaunay.sh PATH/TO/skin-delaunay
source "$(dirname "$0")/harness.sh"
printf '0 0 0 1\n1 0 0 1\n0 1 0 1\n# comment\n\n0 0 1 1 # trailing\n0.3 0.3 0.3 0.2\n' >"$dir/ok.xyzr"
printf '0 0 0 1\n1 0 x 1\n' >"$dir/nan1.xyzr"
printf '0 0 0 1\n0 0 0 -2\n' >"$dir/neg.xyzr"
printf '0 0 nan 1\n' >"$dir/nan.xyzr"
printf '0 0 inf 1\n' >"$dir/inf.xyzr"
printf '0 0 1e999 1\n' >"$dir/big.xyzr"
printf '0 0 0 1\n0 0 1\n' >"$dir/short.xyzr"
printf '0 0 0 1 5\n' >"$dir/long.xyzr"
printf '0 0 0 1e200\n' >"$dir/huge_radius.xyzr"
: >"$dir/empty.xyzr"
printf '# only a comment\n' >"$dir/comment.xyzr"
printf '0 0 0 1\n1 0 0 1\n2 0 0 1\n' >"$dir/line.xyzr"

{ pdbline ATOM 1 " N" ALA 1 0 0 0 N; pdbline ATOM 2 " CA" ALA 1 1.5 0 0 C; pdbline ATOM 3 " C" ALA 1 1.5 1.5 0 C
  pdbline ATOM 4 " O" ALA 1 0 1.5 1.5 O; pdbline ATOM 5 " H" ALA 1 0.5 0.5 0.5 H; } >"$dir/mol.pdb"
{ pdbline ATOM 1 " N" ALA 1 0 0 0 N; printf 'ATOM      2  CA  ALA A   1       1.500   x.000   0.000  1.00  0.00           C\n'; } >"$dir/bad.pdb"
printf 'ATOM 1 N ALA 1 0 0 0 -0.3 1.85\nATOM 2 CA ALA 1 1.5 0 0 0.1 2.0\nATOM 3 C ALA 1 1.5 1.5 0 0.5 2.0\nATOM 4 O ALA 1 0 1.5 1.5 -0.5 1.6\n' >"$dir/mol.pqr"
printf 'ATOM 1 N ALA 1 0 0 0 -0.3 0\n' >"$dir/zero.pqr"
check_out pdb 0 "spheres        4" -- "$dir/mol.pdb" --check
# Regression (issue 16): a probe so large that the weights overflow was triangulated as
# infinite weights and reported valid; it is refused as bad input, naming the line.
check probe_overflow 2 "mol.pdb:1: the molecular radius" -- "$dir/mol.pdb" --probe 1e200
check_out pdb_hydrogens 0 "spheres        5" -- "$dir/mol.pdb" --hydrogens --check
check pdb_bad 2 "bad.pdb:2: field y is not a number: 'x.000'" -- "$dir/bad.pdb"
check_out pqr 0 "spheres        4" -- "$dir/mol.pqr" --check
check pqr_zero 2 "zero.pqr:1: zero radius" -- "$dir/zero.pqr"
check bad_extension 2 "unknown format" -- "$dir/mol.txt"
check bad_probe 2 "--probe needs a non-negative number" -- "$dir/mol.pdb" --probe -1
check_out help 0 "usage: skin-delaunay" -- --help
check_out ok 0 "valid          yes" -- "$dir/ok.xyzr" --check
check not_a_number 2 "nan1.xyzr:2: field z is not a number: 'x'" -- "$dir/nan1.xyzr"
check negative_radius 2 "neg.xyzr:2: negative radius" -- "$dir/neg.xyzr"
check nan 2 "nan.xyzr:1: field z is not finite" -- "$dir/nan.xyzr"
check inf 2 "inf.xyzr:1: field z is not finite" -- "$dir/inf.xyzr"
check out_of_range 2 "big.xyzr:1: field z is out of range" -- "$dir/big.xyzr"
check short_line 2 "short.xyzr:2: expected 4 fields (x y z r), found 3" -- "$dir/short.xyzr"
check long_line 2 "long.xyzr:1: expected 4 fields (x y z r), found more: '5'" -- "$dir/long.xyzr"
check huge_radius 2 "huge_radius.xyzr:1: radius too large" -- "$dir/huge_radius.xyzr"
check empty 2 "empty.xyzr: no spheres" -- "$dir/empty.xyzr"
check only_comments 2 "comment.xyzr: no spheres" -- "$dir/comment.xyzr"
check missing 2 "cannot open file" -- "$dir/nope.xyzr"
check bad_order 2 "--order must be" -- "$dir/ok.xyzr" --order sideways
check bad_insert 2 "--insert must be" -- "$dir/ok.xyzr" --insert sideways
check bad_count 2 "--random needs a non-negative integer" -- --random -5
check two_inputs 2 "more than one input file" -- "$dir/ok.xyzr" "$dir/ok.xyzr"
check no_input 2 "give either an INPUT file or --random N" --
check_out collinear 0 "dimension      1" -- "$dir/line.xyzr" --check
check no_spheres 2 "--random needs at least one sphere" -- --random 0
check_out low_dimension_cells 0 "finite cells   0" -- "$dir/line.xyzr" --write-cells "$dir/line.cells"
if [ -f "$dir/line.cells" ] && [ ! -s "$dir/line.cells" ]; then ok; else bad "cells file of a line"; fi

# JSON: every key of the contract, and valid true from the exact check.
"$tool" --random 2000 --seed 3 --check --json >"$dir/json" 2>"$dir/err"
for key in vertices redundant finite_cells finite_facets finite_edges flips locate seconds valid; do
  if grep -q "\"$key\": " "$dir/json"; then ok; else bad "json key $key"; cat "$dir/json"; fi
done
if grep -q '"valid": true' "$dir/json"; then ok; else bad "json valid"; fi

# --write-cells: one line per finite cell, four distinct indices in range; same cells from
# every locator and order (as sets of sorted quadruples).
for mode in "--locate walk --order brio" "--locate dag --order random" "--locate walk --order input" "--insert flips --order hilbert"; do
  # shellcheck disable=SC2086
  "$tool" --random 3000 --seed 5 $mode --json --write-cells "$dir/cells" >"$dir/json" 2>"$dir/err"
  n=$(sed -n 's/.*"finite_cells": \([0-9]*\).*/\1/p' "$dir/json")
  lines=$(wc -l <"$dir/cells")
  wrong=$(awk '{ if (NF != 4) print; for (i = 1; i <= 4; ++i) { if ($i < 0 || $i >= 3000) print; for (j = i + 1; j <= 4; ++j) if ($i == $j) print } }' "$dir/cells" | wc -l)
  if [ "$n" = "$lines" ] && [ "$wrong" -eq 0 ]; then ok; else bad "cells file ($mode): $n cells, $lines lines, $wrong bad"; fi
  awk '{ for (i = 1; i <= 4; ++i) a[i] = $i + 0
         for (i = 1; i <= 4; ++i) for (j = i + 1; j <= 4; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
         print a[1], a[2], a[3], a[4] }' "$dir/cells" | sort >"$dir/cells.$pass"
  if [ ! -s "$dir/cells.$pass" ]; then bad "empty cells file ($mode)"; fi
  last="$dir/cells.$pass"
  if [ -n "${first:-}" ]; then
    if cmp -s "$first" "$last"; then ok; else bad "cells differ between modes ($mode)"; fi
  else
    first=$last
  fi
done
ls "$dir" | grep -q '\.tmp-' && { bad "a temporary file was left behind"; }

finish skin-delaunay
