#!/usr/bin/env bash
# Dissertation Ch. 4: longitudinal tori and the mixed-effects permutation tests.
#   lme      11 individuals x 3 time points: V_epsilon of the real individuals vs permuted
#            assignments of shapes to individuals (pssm-permute --test random-effects)
#   unequal  the same model with 2 to 5 visits per individual (subjects from <covariates_file>)
#   groups   two groups of 11 x 3 (group b: r slope 3): Hotelling T^2 of slopes and intercepts
#            (pssm-permute --test group-trend)
#   groups_unequal  the same with 2 to 5 visits per individual at times ~ U(0, 1)
# Usage: ch4-mixed-effects.sh OUT [PERMUTATIONS (default 500)] [GROUP_PERMUTATIONS (default 1000)]
# Env: PSSM_BIN, PSSM_THREADS, PSSM_PARTICLES (256), PSSM_SPLIT_ITERATIONS, PSSM_OPT_ITERATIONS.
source "$(dirname "$0")/common.sh"
OUT="$1"; P="${2:-500}"; PG="${3:-1000}"
D="$root/Testing/Generate/data/dissertation"
mkdir -p "$OUT"
sed -e 's|<time_points>3</time_points>|<time_points_range>2 5</time_points_range>|' "$D/longitudinal_tori.xml" > "$OUT/unequal.xml"
sed -e 's|<time_points>3</time_points>|<time_points_range>2 5</time_points_range>|' \
    -e 's|<time_values>0 0.5 1</time_values>|<time_min>0</time_min><time_max>1</time_max>|' \
    "$D/longitudinal_tori_two_groups.xml" > "$OUT/groups_unequal.xml"
declare -A GEN=([lme]="$D/longitudinal_tori.xml" [unequal]="$OUT/unequal.xml" [groups]="$D/longitudinal_tori_two_groups.xml"
                [groups_unequal]="$OUT/groups_unequal.xml")
declare -A TEST=([lme]=random-effects [unequal]=random-effects [groups]=group-trend [groups_unequal]=group-trend)
for c in lme unequal groups groups_unequal; do
  d="$OUT/$c"
  mkdir -p "$d"
  [ -d "$d/cohort" ] || "$BIN/pssm-generate" "${GEN[$c]}" --output-dir "$d/cohort" --quiet
  [ -d "$d/groomed" ] || groom "$d"
  # the covariates file: shape name, individual, group and time of every shape, in input order
  awk -F, 'NR==1{for(i=1;i<=NF;i++) c[$i]=i; print "shape,subject,group,t"; next}
           {printf "%s_DT,s%s,g%s,%s\n", $c["name"], $c["subject"], $c["group"], $c["time"]}' \
      "$d/cohort/cohort.csv" | { read -r h; echo "$h"; sort; } > "$d/covariates.csv"
  optimize_xml "$d" "" "<covariates_file>covariates.csv</covariates_file>
<explanatory_column>t</explanatory_column>"
  n=$P; [ "${TEST[$c]}" = group-trend ] && n=$PG
  [ -f "$d/permute/permutation_test.json" ] || "$BIN/pssm-permute" "$d/optimize.xml" --test "${TEST[$c]}" --permutations "$n" --modes 2 \
      --output-dir "$d/permute" --threads "$THREADS"
done
