# SPDX-License-Identifier: MIT
# skin-info's JSON contract, for json_check.py (which defines the helpers is_int, is_num,
# counts, point, norm and kinds): the keys and their types, the critical points summing to
# the skin's Euler characteristic, one skin component per component and per void of the dual
# complex, unit normals, and the dual complex inside the mixed complex. What the tool computes
# from its own numbers (chi(K) from the simplex counts, b1 = b0 + b2 - chi(K), the skin's
# Euler characteristic 2 chi(K), the critical points' sum) is checked against independent
# sources instead: orun in test_skin_info.sh (the GF(2) ranks of z2-betti, skin-mesh's mesh).


def contract(j):
    keys = ("spheres", "redundant", "dimension", "shrink", "mixed_cells", "components",
            "component_list", "dual_complex_simplices", "dual_complex_betti", "dual_complex_euler",
            "euler", "critical_points", "morse_smale", "consistent", "bounding_box", "bytes",
            "locate_brute_force", "seconds_build", "seconds_critical", "seconds")
    if not isinstance(j, dict):
        return ["not a JSON object"]
    problems = ["missing key " + k for k in keys if k not in j]
    if problems:
        return problems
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
    ms = j["morse_smale"]
    if ms is not None:
        if not isinstance(ms, dict):
            problems.append("morse_smale is neither null nor an object")
        else:
            mkeys = ("vertices", "arcs", "joined_arcs", "refused_joins", "shortened_steps",
                     "failed_arcs", "tilts", "perturbations", "steps", "regions_expected",
                     "regions_walked", "quadrangles", "problems", "crossings", "failed",
                     "bad_regions", "consistent", "seconds")
            problems += ["missing key morse_smale." + k for k in mkeys if k not in ms]
            if not problems:
                for k in mkeys[:-2]:
                    if not (is_int(ms[k]) and (ms[k] >= 0 or k == "regions_expected")):
                        problems.append("morse_smale.%s is not a count" % k)
                if not isinstance(ms["consistent"], bool):
                    problems.append("morse_smale.consistent is not a boolean")
                elif ms["consistent"] != (ms["problems"] == 0 and ms["failed_arcs"] == 0):
                    problems.append("morse_smale.consistent disagrees with its problems")
                if is_int(ms["problems"]) and ms["crossings"] + ms["failed"] + ms["bad_regions"] > ms["problems"]:
                    problems.append("morse_smale's problems by kind exceed their number")
                if ms["arcs"] % 4: problems.append("morse_smale.arcs is not 4 per saddle")
                if not (is_num(ms["seconds"]) and ms["seconds"] >= 0):
                    problems.append("morse_smale.seconds is not a non-negative number")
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
    if problems:
        return problems
    b0, _, b2 = j["dual_complex_betti"]
    cp = j["critical_points"]
    # Morse theory (thesis §3.2) against the dual complex's simplex counts.
    if cp["min"] - cp["saddle"] + cp["max"] != j["euler"]:
        problems.append("min - saddle + max != euler")
    if j["consistent"] is not True: problems.append("consistent is not true")
    if j["components"] != b0 + b2: problems.append("components != b0 + b2")
    if kinds("outer") != b0: problems.append("number of outer components != b0")
    if kinds("cavity") != b2: problems.append("number of cavity components != b2")
    if any(k > d for k, d in zip(j["dual_complex_simplices"], j["mixed_cells"])):
        problems.append("more dual complex simplices than mixed cells")
    return problems
