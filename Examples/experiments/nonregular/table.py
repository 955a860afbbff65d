#!/usr/bin/env python3
"""The coffee-bean experiment's table (coffee-beans.sh): per run, the variance outside the two
dominant modes, the interactions across the slot at the end, the geodesic tables, time and memory.
Usage: table.py OUT RUN [RUN ...]"""
import csv
import json
import os
import sys


def row(out, name):
    d = os.path.join(out, name)
    with open(os.path.join(d, "analysis", "pca_eigenvalues.csv")) as f:
        rows = list(csv.DictReader(f))
    cumulative = [float(r["cumulative_variance"]) for r in rows]
    outside = 1.0 - cumulative[1] if len(cumulative) > 1 else 0.0
    with open(os.path.join(d, "particles", "optimize_summary.json")) as f:
        s = json.load(f)
    g = s.get("geodesics", [])
    inter = sum(x["final_interactions"] for x in g)
    across = sum(x["final_interactions_across_gaps"] for x in g)
    pairs = sum(x["final_pairs_across_gaps"] for x in g)
    build = sum(x["build_seconds"] for x in g)
    mib = max((x["lookup_mib"] for x in g), default=0.0)
    verts = max((x["vertices"] for x in g), default=0)
    wall, user, rss = open(os.path.join(d, "time.txt")).read().split()[:3]
    fraction = s.get("final_geodesic_update_fraction", 0.0)
    geodesic = "<geodesics_enabled>1" in open(os.path.join(d, "optimize.xml")).read()
    return {
        "run": name,
        "outside": 100.0 * outside,
        "mode1": 100.0 * cumulative[0],
        "mode2": 100.0 * (cumulative[1] - cumulative[0]) if len(cumulative) > 1 else 0.0,
        "across": across,
        "pairs": pairs,
        "inter": inter,
        "fraction": fraction if geodesic else 0.0,
        "build": build,
        "mib": mib,
        "verts": verts,
        "wall": float(wall),
        "user": float(user),
        "rss": float(rss) / 1024.0,
    }


def main():
    check = "--check" in sys.argv
    out, runs = sys.argv[1], [a for a in sys.argv[2:] if a != "--check"]
    rows = [row(out, r) for r in runs]
    print("| run | outside modes 1–2 | mode 1 | mode 2 | interactions across the slot (of all) | "
          "pairs across | geodesic updates | table set-up (all shapes) | table MiB/shape | wall s | CPU s | max RSS MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['run']} | {r['outside']:.2f}% | {r['mode1']:.1f}% | {r['mode2']:.1f}% | "
              f"{r['across']} of {r['inter']} | {r['pairs']} | {100 * r['fraction']:.1f}% | {r['build']:.1f} s "
              f"({r['verts']} vertices) | {r['mib']:.1f} | {r['wall']:.0f} | {r['user']:.0f} | {r['rss']:.0f} |")
    if check:
        # the experiment's conclusions, for the slow test: less leakage with normals + geodesics, no
        # interaction across the slot with geodesics, some without
        by = {r["run"]: r for r in rows}
        failures = []
        for kind in ("image", "mesh"):
            p, g = by.get(kind + "_positions"), by.get(kind + "_geodesic_normals")
            if not p or not g:
                continue
            if not g["outside"] < p["outside"]:
                failures.append(f"{kind}: outside modes 1-2 {g['outside']:.2f}% (normals + geodesics) is not below "
                                f"{p['outside']:.2f}% (positions)")
            if g["across"] != 0:
                failures.append(f"{kind}: {g['across']} interactions across the slot with geodesics")
            if p["across"] == 0:
                failures.append(f"{kind}: no interaction across the slot without geodesics (the check is void)")
        for f in failures:
            print("FAILED: " + f)
        sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
