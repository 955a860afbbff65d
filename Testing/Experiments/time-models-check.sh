#!/usr/bin/env bash
# Runs Examples/experiments/time-models at 128 particles and 19 re-optimized permutations and checks:
#   Ch. 4 random effects: V_epsilon of the real individuals below every permuted one (equal and unequal visits)
#   Ch. 4 groups: slope p <= 0.05, intercept p > 0.05
#   Ch. 3: the regression-optimized F of the p = 0.01 cohort above the parametric 1% critical value
set -euo pipefail
BIN="$1"; OUT="$2"
here="$(cd "$(dirname "$0")" && pwd)"
ex="$here/../../Examples/experiments/time-models"
rm -rf "$OUT"; mkdir -p "$OUT"
export PSSM_BIN="$BIN" PSSM_PARTICLES=128 PSSM_SPLIT_ITERATIONS=60 PSSM_OPT_ITERATIONS=120
bash "$ex/ch4-mixed-effects.sh" "$OUT/ch4" 19 199
bash "$ex/ch3-regression.sh" "$OUT/ch3" 19 199
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
def load(p): return json.load(open(p))
bad = []
for c in ("lme", "unequal"):
    r = load(f"{out}/ch4/{c}/permute/permutation_test.json")
    print(c, "V_epsilon", r["statistic"], "null", r["null_min"], "..", r["null_max"])
    if not r["statistic"] < r["null_min"]: bad.append(c + ": V_epsilon not below every permuted one")
g = load(f"{out}/ch4/groups/permute/permutation_test.json")
print("groups slope p", g["slope"]["p_value"], "intercept p", g["intercept"]["p_value"])
if not g["slope"]["p_value"] <= 0.05: bad.append("groups: slope not significant")
if not g["intercept"]["p_value"] > 0.05: bad.append("groups: intercept significant")
r = load(f"{out}/ch3/tori_p0.01/permute/permutation_test.json")
e = load(f"{out}/ch3/tori_p0.01/analysis_explicit/regression.json")
print("ch3 p=0.01: F", r["statistic"], "p", r["p_value"], "explicit parametric p", e["p_parametric"])
if not r["statistic"] > 7.35: bad.append("ch3: F below the 1% critical value 7.35")
if bad:
    print("FAILED:", "; ".join(bad)); sys.exit(1)
PY
