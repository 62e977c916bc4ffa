# SPDX-License-Identifier: MIT
# skin-mesh's JSON contract, for json_check.py (which defines the helpers is_int and counts):
# the keys of docs/design.md §5, the angle histogram counting every triangle in the thesis's
# four bins, and the mesh's Euler characteristic as V - E + F of a closed surface (E = 3F/2).


def contract(j):
    if not isinstance(j, dict):
        return ["not a JSON object"]
    problems = ["missing key " + key
                for key in ("vertices", "triangles", "components", "euler", "min_angle_deg",
                            "angle_histogram", "seconds")
                if key not in j]
    if problems:
        return problems
    if not counts(j["angle_histogram"], 4) or sum(j["angle_histogram"]) != j["triangles"]:
        problems.append("histogram does not count the triangles")
    if j["vertices"] - j["triangles"] * 3 // 2 + j["triangles"] != j["euler"]:
        problems.append("V - E + F with E = 3F/2 (closed) differs from euler")
    return problems
