# SPDX-License-Identifier: MIT
# skin-tet's JSON contract, for json_check.py (which defines is_int, is_num and counts): the
# keys of docs/tools.md, the thesis's histograms (radius-edge and minimum dihedral, five bins
# each, Tables 5.1 and 5.2) counting every tetrahedron of their stage, the regions adding up to
# the mesh, and what exit 0 promises: a certified mesh, within the ratio unless the report
# names skinny tetrahedra left for their protected circumcentres.

QUALITY = ("tets", "radius_edge_max", "radius_edge_histogram", "min_dihedral_deg",
           "max_dihedral_deg", "dihedral_histogram", "skinny", "slivers", "volume")
KEYS = ("version", "input", "format", "atoms_read", "atoms_skipped", "probe", "radius_scale",
        "spheres", "vertices", "tets", "faces", "radius_edge_max", "radius_edge_histogram",
        "min_dihedral_deg", "max_dihedral_deg", "dihedral_histogram", "skinny", "slivers",
        "volume", "t0", "refined", "final", "regions", "ratio", "sliver_angle_deg", "box",
        "exude", "cleanup", "theorem_bound", "steiner_points", "box_points", "protected_skips",
        "outside_skips", "veto_skips", "skinny_left", "sculpture_mismatches",
        "sculpture_flat_surface_mismatches", "sculpture_filled", "sculpture_notes", "slivers_refined",
        "slivers_surface", "pumped_vertices", "pump_flips", "slivers_after_pumping",
        "cleanup_points", "cleanup_weighted_points", "slivers_left", "slivers_left_surface",
        "box_vertices", "box_triangles", "certified", "failures", "surface", "estimated_triangles",
        "local_frame", "gamma", "epsilon", "shrink", "termination", "cavities", "output",
        "seconds_surface", "seconds_sculpture", "seconds_refinement", "seconds_exudation",
        "seconds_cleanup", "seconds_tets", "seconds_certificate", "seconds_write",
        "tets_per_second", "seconds")
SURFACE = ("vertices", "triangles", "components", "euler", "skin_euler", "min_angle_deg",
           "angle_bound_deg", "angle_histogram", "area", "volume", "certified", "samples")
COUNTS = ("vertices", "tets", "faces", "skinny", "slivers", "steiner_points", "box_points",
          "sculpture_filled", "protected_skips",
          "outside_skips", "veto_skips", "skinny_left", "sculpture_mismatches",
          "sculpture_flat_surface_mismatches", "slivers_refined", "slivers_surface",
          "pumped_vertices", "pump_flips", "slivers_after_pumping", "cleanup_points",
          "cleanup_weighted_points", "slivers_left", "slivers_left_surface", "box_vertices", "box_triangles")


def quality(q, name):
    if not isinstance(q, dict):
        return ["%s is not an object" % name]
    missing = ["%s lacks %s" % (name, k) for k in QUALITY if k not in q]
    if missing:
        return missing
    out = []
    for h in ("radius_edge_histogram", "dihedral_histogram"):
        if not counts(q[h], 5) or sum(q[h]) != q["tets"]:
            out.append("%s's %s does not count its %r tetrahedra" % (name, h, q["tets"]))
    if not (is_int(q["skinny"]) and is_int(q["slivers"]) and
            q["skinny"] + q["slivers"] <= q["tets"]):
        out.append("%s's skinny and sliver counts" % name)
    if q["tets"] > 0 and not (0 < q["min_dihedral_deg"] <= q["max_dihedral_deg"] < 180):
        out.append("%s's dihedral range" % name)
    return out


def contract(j):
    if not isinstance(j, dict):
        return ["not a JSON object"]
    problems = ["missing key " + k for k in KEYS if k not in j]
    if problems:
        return problems
    problems += ["%s is not a count" % k for k in COUNTS if not (is_int(j[k]) and j[k] >= 0)]
    problems += ["%s is not a number of seconds" % k for k in KEYS
                 if k.startswith("seconds") and not (is_num(j[k]) and j[k] >= 0)]
    for stage in ("t0", "refined", "final"):
        problems += quality(j[stage], stage)
    problems += quality({k: j[k] for k in QUALITY}, "the top level")
    if problems:
        return problems
    if any(j[k] != j["final"][k] for k in QUALITY):
        problems.append("the top level's quality is not the final stage's")
    # Exit 0 is a certified mesh: the certificate held and the report states no failure.
    if j["certified"] is not True or j["failures"] != []:
        problems.append("exit 0 without a certificate: %r" % (j["failures"],))
    if j["skinny_left"] == 0 and not j["radius_edge_max"] <= j["ratio"]:
        problems.append("radius-edge %r above the ratio %r with no skinny tetrahedron left"
                        % (j["radius_edge_max"], j["ratio"]))
    if j["skinny"] > j["skinny_left"]:
        problems.append("more skinny tetrahedra than the refinement left")
    if j["slivers"] != j["slivers_left"]:
        problems.append("slivers %r but slivers_left %r" % (j["slivers"], j["slivers_left"]))
    if not (is_num(j["theorem_bound"]) and j["theorem_bound"] > 0):
        problems.append("no Theorem 5.3.1 bound")
    s = j["surface"]
    if not isinstance(s, dict) or any(k not in s for k in SURFACE):
        return problems + ["the surface summary lacks keys"]
    if s["certified"] is not True or not counts(s["angle_histogram"], 4) or \
            sum(s["angle_histogram"]) != s["triangles"]:
        problems.append("the surface summary")
    if s["triangles"] > 0 and not s["min_angle_deg"] >= s["angle_bound_deg"]:
        problems.append("a surface angle below the bound")
    if j["vertices"] < s["vertices"]:
        problems.append("fewer vertices than the surface")
    # The regions: each once, adding up to the mesh; the body's volume is the surface's.
    regions = j["regions"]
    if not isinstance(regions, list) or any(
            not isinstance(r, dict) or any(k not in r for k in ("region", "name", "tets", "volume"))
            for r in regions):
        return problems + ["regions is not a list of {region, name, tets, volume}"]
    ids = [r["region"] for r in regions]
    if len(set(ids)) != len(ids) or not all(is_int(i) and i >= 1 for i in ids):
        problems.append("region ids %r" % ids)
    if sum(r["tets"] for r in regions) != j["tets"]:
        problems.append("the regions' tetrahedra do not add up to tets")
    if abs(sum(r["volume"] for r in regions) - j["volume"]) > 1e-9 * abs(j["volume"]):
        problems.append("the regions' volumes do not add up to the volume")
    names = {1: "body", 2: "solvent"}
    if any(r["name"] != names.get(r["region"], "cavity %d" % (r["region"] - 3)) for r in regions):
        problems.append("region names %r" % [(r["region"], r["name"]) for r in regions])
    body = [r for r in regions if r["region"] == 1]
    if j["tets"] > 0 and (len(body) != 1 or
                          abs(body[0]["volume"] - s["volume"]) > 1e-8 * abs(s["volume"])):
        problems.append("the body's volume is not the surface's")
    if (j["box"] is None) != (j["box_vertices"] == 0) or \
            (j["box"] is None and any(r["region"] != 1 for r in regions)):
        problems.append("box %r with %r box vertices and regions %r"
                        % (j["box"], j["box_vertices"], ids))
    if not isinstance(j["version"], str) or not j["version"]:
        problems.append("no version")
    return problems
