"""Replays the adaptation's rule (optimize/adaptation.hpp) on a report's `adaptation` object made with
uniform sizing: run 1; second, where run 1 dropped more than 5 % of the budget's vertices (checked when
the budget is given), one run with a softer fit on its sizing (lambda_cap, boundary.adapt_soft_lambda),
kept by the rule below, and when it is kept every later run has its lambda_cap; then, where the kept run's
boundary is not the domain's manifold (keeps_topology) and run 1 did not mend, one run mended on its
sizing (boundary.adapt_mend), kept by the same rule, and when it is kept every later run mends; then one run graded;
then refinements of the kept run while each is kept; where they end, one run with the local feature
size, refined in turn when kept; the first of these runs not kept but closer than the kept one and as
sound, passed over for its topology alone, made again mended on its sizing (when the runs do not mend
yet), kept by the same rule, and when it is kept every later run mends; the kept run is the last one that was closer, its least dihedral angle
at least 10 degrees or the kept one's (where the kept one's is under 10, less by no larger a fraction than
the distance), no more of its elements uncertified, its vertex count within
10 % of the budget or no farther from it (checked when the budget is given), and with the domain's
topology (keeps_topology) where the kept one has it; last, at most one run
with feature fitting on the kept run's sizing (boundary.adapt_features), kept by the same rule. The run
written (kept_run) is the closest by the report's measure (reported_pct) among the runs as sound as the
kept one (followed_run) that keep the domain's topology where it does; the kept one when none is closer."""


def budget_error(run, budget):
    return abs(run["vertices"] / budget - 1) if budget else 0.0


def angle_as_sound(run, kept, floor_deg=10.0):
    """At least floor_deg or the kept run's least angle; where the kept one is under floor_deg, less by
    no larger a fraction than the distance is."""
    angle, kept_angle = run["min_dihedral_deg"], kept["min_dihedral_deg"]
    return angle >= min(floor_deg, kept_angle) or (
        kept_angle < floor_deg and angle * kept["two_sided_pct"] >= kept_angle * run["two_sided_pct"])


def as_sound(run, kept, budget, tolerance=0.1):
    return (angle_as_sound(run, kept)
            and run["not_certified_elements"] <= kept["not_certified_elements"]
            and budget_error(run, budget) <= max(tolerance, budget_error(kept, budget)))


def may_be_written(run, kept, budget):
    return as_sound(run, kept, budget) and (run["keeps_topology"] or not kept["keeps_topology"])


def replaces(run, kept, budget):
    return run["two_sided_pct"] < kept["two_sided_pct"] and may_be_written(run, kept, budget)


def lost_to_topology(run, kept, budget):
    return (run["two_sided_pct"] < kept["two_sided_pct"] and as_sound(run, kept, budget)
            and not run["keeps_topology"] and kept["keeps_topology"])


def same_sizing(run, other):
    return all(run[k] == other[k] for k in ("graded", "feature_size", "refined_faces")) and run.get("lambda_cap", 0) == other.get("lambda_cap", 0)


def written_run(runs, kept, budget):
    """The run written when the rule kept run `kept` (0-based)."""
    best = kept
    for k, run in enumerate(runs):
        if may_be_written(run, runs[kept], budget) and run["reported_pct"] < runs[best]["reported_pct"]:
            best = k
    return best


def follows_rule(adaptation, budget=None):
    runs = adaptation["runs"]
    first = runs[0]
    if first["graded"] or first["feature_size"] or first["refined_faces"] != 0 or first.get("lambda_cap", 0) > 0:
        return False
    kept, feature_size_tried, feature_size_next = 0, False, False
    fitting = runs[-1].get("feature_fitting", False) and len(runs) > 1 and not runs[0].get("feature_fitting", False)
    if fitting:
        last = runs[-1]
        if last["graded"] or last["feature_size"] or last["refined_faces"] != 0:
            return False
        runs = runs[:-1]
    # the softer run, second, on the first one's sizing; when kept, every later run fits as softly
    soft = len(runs) > 1 and runs[1].get("lambda_cap", 0) > 0 and not runs[1]["graded"] and not runs[1]["feature_size"] and runs[1]["refined_faces"] == 0
    if budget is not None and soft != (first.get("dropped_vertices", 0) > 0.05 * budget):
        return False
    cap, offset = 0, 1 if soft else 0  # run i below is run i + offset of the report
    if soft:
        if replaces(runs[1], first, budget):
            kept, cap = 1, runs[1]["lambda_cap"]
        runs = [first] + runs[2:]
    # the mended run, next, on the kept run's sizing and fit; when kept, every later run mends
    mends = first.get("mended", False)
    mend_due = not mends and not adaptation["runs"][kept].get("keeps_topology", True)
    mend = len(runs) > 1 and runs[1].get("mended", False) and not mends
    if mend != mend_due:
        return False
    if mend:
        run = runs[1]
        if run["graded"] or run["feature_size"] or run["refined_faces"] != 0 or run.get("lambda_cap", 0) != cap:
            return False
        if replaces(run, adaptation["runs"][kept], budget):
            kept, mends = offset + 1, True
        offset += 1
        runs = [first] + runs[2:]
    runs, remended, i = list(runs), False, 0  # a copy: a retried run is taken out of it
    while i + 1 < len(runs):
        i += 1
        run = runs[i]
        if (run.get("feature_fitting", False) != runs[0].get("feature_fitting", False) or run.get("lambda_cap", 0) != cap
                or run.get("mended", False) != mends):
            return False
        graded = i == 1
        # a refinement with no place to refine is the feature-size run too
        feature_size = not graded and (feature_size_next or (run["refined_faces"] == 0 and not feature_size_tried))
        if run["graded"] != graded or run["feature_size"] != feature_size:
            return False
        if not graded and not feature_size and run["refined_faces"] == 0:
            return False
        feature_size_tried = feature_size_tried or feature_size
        feature_size_next = False
        kept_run = adaptation["runs"][kept]
        retry = not mends and not remended and lost_to_topology(run, kept_run, budget)  # never a run that replaces the kept one
        if retry:  # the next run is this one mended, on its sizing
            remended = True
            if i + 1 >= len(runs) or not runs[i + 1].get("mended", False) or not same_sizing(runs[i + 1], run):
                return False
            del runs[i]
            offset += 1
            run = runs[i]
        if replaces(run, kept_run, budget):
            kept = i + offset
            mends = mends or retry
        elif not graded:
            feature_size_next = not feature_size_tried
            if not feature_size_next and i != len(runs) - 1:
                return False  # the adaptation ends at a run not kept after the feature-size one
    if fitting:
        if last.get("lambda_cap", 0) != cap or last.get("mended", False) != mends:
            return False
        if replaces(last, adaptation["runs"][kept], budget):
            kept = len(adaptation["runs"]) - 1
    return adaptation["followed_run"] == kept + 1 and adaptation["kept_run"] == written_run(adaptation["runs"], kept, budget) + 1
