#!/usr/bin/env python3
"""Tables of the time-model experiments (docs/experiments/time-models.md) from the output
directories of ch3-regression.sh and ch4-mixed-effects.sh. Usage: tables.py CH3_OUT CH4_OUT"""
import csv, json, math, os, sys


def load(path):
    with open(path) as f:
        return json.load(f)


def torus_radii(points):
    """R, r of the torus best fitting 3D points: axis = least-variance direction through the
    centroid; R minimises the spread of the tube distances (golden section), r their mean."""
    n = len(points)
    c = [sum(p[k] for p in points) / n for k in range(3)]
    q = [[p[k] - c[k] for k in range(3)] for p in points]
    cov = [[sum(a[i] * a[j] for a in q) / n for j in range(3)] for i in range(3)]
    # smallest eigenvector by inverse power iteration on cov + eps I
    import itertools
    v = [0.0, 0.0, 1.0]
    def solve(A, b):
        M = [row[:] + [b[i]] for i, row in enumerate(A)]
        for i in range(3):
            piv = max(range(i, 3), key=lambda r: abs(M[r][i]))
            M[i], M[piv] = M[piv], M[i]
            for r in range(3):
                if r != i:
                    f = M[r][i] / M[i][i]
                    M[r] = [M[r][k] - f * M[i][k] for k in range(4)]
        return [M[i][3] / M[i][i] for i in range(3)]
    A = [[cov[i][j] + (1e-9 if i == j else 0) for j in range(3)] for i in range(3)]
    for _ in range(50):
        v = solve(A, v)
        s = math.sqrt(sum(x * x for x in v))
        v = [x / s for x in v]
    z = [sum(a[k] * v[k] for k in range(3)) for a in q]
    rho = [math.sqrt(max(sum(a[k] * a[k] for k in range(3)) - zz * zz, 0.0)) for a, zz in zip(q, z)]
    def spread(R):
        d = [math.hypot(r_ - R, zz) for r_, zz in zip(rho, z)]
        m = sum(d) / n
        return sum((x - m) ** 2 for x in d) / n, m
    lo, hi = 0.0, max(rho)
    g = (math.sqrt(5) - 1) / 2
    for _ in range(100):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if spread(a)[0] < spread(b)[0]:
            hi = b
        else:
            lo = a
    R = (lo + hi) / 2
    return R, spread(R)[1]


def predicted(intercept, slope, t):
    return [[a[k] + b[k] * t for k in range(3)] for a, b in zip(intercept, slope)]


def read_points(path):
    with open(path) as f:
        return [list(map(float, line.split())) for line in f if line.strip()]


def ch3(out, permute_dir="permute"):
    print("## Ch. 3 Table 1 (%s)\n" % permute_dir)
    print("| cohort | parametric p (explicit points) | explicit, permutation p | min-entropy, permutation p | "
          "regression-optimized, permutation p (re-optimized) | P (given / re-optimized) | F unpermuted (re-opt.) | "
          "F null range | parametric p of the regression-optimized F |")
    print("|---|---|---|---|---|---|---|---|---|")
    notes = []
    for p in ("0.01", "0.1"):
        d = os.path.join(out, "tori_p" + p)
        row = [p]
        ex = os.path.join(d, "analysis_explicit", "regression.json")
        me = os.path.join(d, "analysis_mean", "regression.json")
        pm = os.path.join(d, permute_dir, "permutation_test.json")
        e = load(ex) if os.path.exists(ex) else None
        m = load(me) if os.path.exists(me) else None
        r = load(pm) if os.path.exists(pm) else None
        row.append("%.4f" % e["p_parametric"] if e else "-")
        row.append("%.4f" % e["p_permutation"] if e else "-")
        row.append("%.4f" % m["p_permutation"] if m else "-")
        row.append("%.4f" % r["p_value"] if r else "-")
        row.append("%s / %s" % (e["permutations"] if e else "-", r["permutations"] if r else "-"))
        row.append("%.3f" % r["statistic"] if r else "-")
        row.append("%.3f .. %.3f" % (r["null_min"], r["null_max"]) if r else "-")
        row.append("%.4f" % r["unpermuted"]["p_parametric"] if r else "-")
        print("| " + " | ".join(row) + " |")
        t = os.path.join(d, permute_dir, "permute_timing.json")
        if os.path.exists(t):
            tt = load(t)
            notes.append("p = %s: shared phases %.1f s, %.1f s per re-optimized permutation (%d computed in the "
                         "last call)" % (p, tt["shared_seconds"], tt["seconds_per_permutation"], tt["computed"]))
    print()
    for n in notes:
        print("- " + n)
    print()


def ols(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    b = sum((a - mx) * (c - my) for a, c in zip(x, y)) / sum((a - mx) ** 2 for a in x)
    return lambda t: my + b * (t - mx)


def recovery(label, me_json, cohort_csv, fixed_R, fixed_r):
    """The fitted population trend (fixed effects) at the smallest and largest t against the
    generating model (population fixed effects) and against the least-squares line through the
    generated shapes' own radii (what a perfect correspondence model could recover from them)."""
    j = load(me_json)
    fe = j["fixed_effects"]
    ts = j["explanatory_variable"]
    with open(cohort_csv) as f:
        rows = list(csv.DictReader(f))
    tcol = "time" if "time" in rows[0] else "t"
    T = [float(r[tcol]) for r in rows]
    lineR = ols(T, [float(r["R"]) for r in rows])
    liner = ols(T, [float(r["r"]) for r in rows])
    lo, hi = min(ts), max(ts)
    for t in (lo, hi):
        R, r = torus_radii(predicted(fe["intercept"], fe["slope"], t))
        print("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |" % (label, t, R, fixed_R(t), lineR(t), r, fixed_r(t), liner(t)))


def ch3_recovery(out):
    """The regression line of the p = 0.01 cohort's re-optimized run (permute*/unpermuted) at the
    smallest and largest t, as torus radii, against the generating R = 30 + 3t, r = 10 + t and the
    least-squares line through the generated shapes' radii."""
    d = os.path.join(out, "tori_p0.01")
    for sub in ("permute_more", "permute"):
        f = os.path.join(d, sub, "unpermuted", "regression.json")
        if os.path.exists(f):
            break
    else:
        return
    j = load(f)
    with open(os.path.join(d, "cohort", "cohort.csv")) as fh:
        rows = list(csv.DictReader(fh))
    T = [float(r["t"]) for r in rows]
    lineR, liner = ols(T, [float(r["R"]) for r in rows]), ols(T, [float(r["r"]) for r in rows])
    print("| t | fitted R | generating R | R line of the generated shapes | fitted r | generating r | "
          "r line of the generated shapes |\n|---|---|---|---|---|---|---|")
    ts = j["explanatory_variable"]
    for t in (min(ts), max(ts)):
        R, r = torus_radii(predicted(j["intercept"], j["slope"], t))
        print("| %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |" % (t, R, 30 + 3 * t, lineR(t), r, 10 + t, liner(t)))
    print()


def ch4(out):
    print("## Ch. 4\n")
    print("| cohort | shapes (individuals) | V_epsilon unpermuted | permuted range | p | P |")
    print("|---|---|---|---|---|---|")
    for c in ("lme", "unequal"):
        pm = os.path.join(out, c, "permute", "permutation_test.json")
        if not os.path.exists(pm):
            continue
        r = load(pm)
        me = load(os.path.join(out, c, "permute", "unpermuted", "mixed_effects.json"))
        print("| %s | %d (%d) | %.1f | %.1f .. %.1f | %.4f | %d |" % (
            c, len(me["shapes"]), len(me["subjects"]), r["statistic"], r["null_min"], r["null_max"], r["p_value"],
            r["permutations"]))
    print("\n| cohort | groups test | T^2 unpermuted | permuted range | p | P |\n|---|---|---|---|---|---|")
    for c in ("groups", "groups_unequal"):
        pm = os.path.join(out, c, "permute", "permutation_test.json")
        if not os.path.exists(pm):
            continue
        r = load(pm)
        for k in ("slope", "intercept"):
            b = r[k]
            print("| %s | %s | %.3f | %.3f .. %.3f | %.4f | %d |" % (c, k, b["statistic"], b["null_min"], b["null_max"],
                                                                    b["p_value"], b["permutations"]))
    print("\n| cohort | t | fitted R | generating R (population) | R line of the generated shapes | fitted r | "
          "generating r (population) | r line of the generated shapes |\n|---|---|---|---|---|---|---|---|")
    for c in ("lme", "unequal"):
        f = os.path.join(out, c, "permute", "unpermuted", "mixed_effects.json")
        if os.path.exists(f):
            recovery(c, f, os.path.join(out, c, "cohort", "cohort.csv"), lambda t: 30 + 2 * t, lambda t: 15 - t)
    print()


if __name__ == "__main__":
    if len(sys.argv) > 1 and os.path.isdir(sys.argv[1]):
        ch3(sys.argv[1])
        if os.path.isdir(os.path.join(sys.argv[1], "tori_p0.01", "permute_more")):
            ch3(sys.argv[1], "permute_more")
        ch3_recovery(sys.argv[1])
    if len(sys.argv) > 2 and os.path.isdir(sys.argv[2]):
        ch4(sys.argv[2])
