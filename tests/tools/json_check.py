# SPDX-License-Identifier: MIT
# The JSON checker of the tools' shell tests, run by json_checks (tests/tools/harness.sh) once
# for all the objects a test recorded with jrun (one Python start-up, as it can take a second
# on a loaded machine).
#     python3 json_check.py CONTRACT DIR NAME...
# CONTRACT is a Python file (tests/tools/contract_*.py) defining contract(j), the list of the
# ways the object j breaks the tool's JSON contract (empty if none). For each NAME this reads
# DIR/NAME.json, the tool's whole stdout, which must be exactly one JSON value, and the
# NUL-separated Python expressions in DIR/NAME.exprs; checks the contract, then evaluates each
# expression over the parsed object j. It prints one line "FAIL NAME: ..." per failed check
# (and the object, once) and a last line "PASSED n", n counting the contract and each true
# expression of every object, which tally counts. The contract and the expressions see the
# helpers below and the modules json and math.
import json
import math
import sys


def is_int(x):
    return isinstance(x, int) and not isinstance(x, bool)


def is_num(x):  # a finite number
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def counts(x, n):  # a list of n non-negative integers
    return isinstance(x, list) and len(x) == n and all(is_int(v) and v >= 0 for v in x)


def point(x):  # a list of 3 finite numbers
    return isinstance(x, list) and len(x) == 3 and all(is_num(v) for v in x)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def dist(a, b):
    return norm([x - y for x, y in zip(a, b)])


def near(a, b, tol=1e-9):  # numbers, or lists of numbers, equal up to tol
    if isinstance(a, list):
        return len(a) == len(b) and all(abs(x - y) <= tol for x, y in zip(a, b))
    return abs(a - b) <= tol


def kinds(k):  # the number of components of kind k in j's component_list
    return sum(1 for c in j["component_list"] if c["kind"] == k)


def comp(k):  # the only component of kind k in j's component_list
    cs = [c for c in j["component_list"] if c["kind"] == k]
    assert len(cs) == 1, "%d components of kind %s" % (len(cs), k)
    return cs[0]


j = None  # the object being checked, for the expressions and kinds and comp


def check_one(contract, name, path, exprs):
    """Checks DIR/NAME.json; returns the number of checks passed."""
    global j
    shown = [False]

    def failed(what):
        print("FAIL %s: %s" % (name, what))
        if not shown[0]:
            print(open(path).read()[:3000])
            shown[0] = True

    try:
        j = json.loads(open(path).read())  # the whole of stdout: exactly one JSON value
    except ValueError as e:
        failed("stdout is not one JSON value: %s" % e)
        return 0
    try:
        problems = contract(j)
    except Exception as e:
        problems = ["the contract check raised %s: %s" % (type(e).__name__, e)]
    if problems:
        failed("JSON contract: " + "; ".join(problems))
        return 0
    passed = 1
    for expr in exprs:
        try:
            ok = eval("(" + expr + ")", globals())
        except Exception as e:
            ok = False
            expr += "  (%s: %s)" % (type(e).__name__, e)
        if ok:
            passed += 1
        else:
            failed(expr)
    return passed


def main(argv):
    contract_path, d, names = argv[1], argv[2], argv[3:]
    scope = dict(globals())  # the contract file sees the helpers
    exec(compile(open(contract_path).read(), contract_path, "exec"), scope)
    contract = scope["contract"]
    passed = 0
    for name in names:
        raw = open("%s/%s.exprs" % (d, name)).read()
        exprs = [e for e in raw.split("\0") if e]
        passed += check_one(contract, name, "%s/%s.json" % (d, name), exprs)
    print("PASSED %d" % passed)


if __name__ == "__main__":
    main(sys.argv)
