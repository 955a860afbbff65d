#!/usr/bin/env bash
# Dissertation Ch. 3 Table 1: 40 tori whose radii grow with t, noise for a parametric p of 0.01 and
# 0.1; permutation p-values of the regression on the two leading PCA modes for
#   explicit       the generator's ground-truth correspondence points (pssm-analyze, permuting t)
#   min-entropy    correspondences optimized with the mean model (pssm-analyze, permuting t: they
#                  do not depend on t, so no re-optimization is needed)
#   regression     correspondences optimized with the regression model, re-optimized for every
#                  permutation (pssm-permute --test regression)
# Usage: ch3-regression.sh OUT [PERMUTATIONS_REOPT (default 1000)] [PERMUTATIONS_GIVEN (default 1000)]
# Env: PSSM_BIN, PSSM_THREADS, PSSM_PARTICLES (256), PSSM_SPLIT_ITERATIONS, PSSM_OPT_ITERATIONS.
source "$(dirname "$0")/common.sh"
OUT="$1"; P_REOPT="${2:-1000}"; P_GIVEN="${3:-1000}"
mkdir -p "$OUT"
for p in 0.01 0.1; do
  d="$OUT/tori_p$p"
  mkdir -p "$d"
  [ -d "$d/cohort" ] || "$BIN/pssm-generate" "$root/Testing/Generate/data/dissertation/tori_p$p.xml" --output-dir "$d/cohort" --quiet
  [ -d "$d/groomed" ] || groom "$d"
  t="$(csv_column "$d/cohort/cohort.csv" t)"
  # regression-optimized correspondences, re-optimized per permutation
  optimize_xml "$d" "$t"
  [ -f "$d/permute/permutation_test.json" ] || "$BIN/pssm-permute" "$d/optimize.xml" --test regression --permutations "$P_REOPT" --modes 2 \
      --output-dir "$d/permute" --threads "$THREADS"
  # min-entropy (mean model) correspondences: one optimization
  mkdir -p "$d/mean"
  optimize_xml "$d" ""
  sed -e 's|<output_dir>particles</output_dir>|<output_dir>mean/particles</output_dir>|' "$d/optimize.xml" > "$d/mean.xml"
  optimize_xml "$d" "$t"  # optimize.xml stays the regression run's file
  [ -f "$d/mean/particles/torus_039_DT_world.particles" ] || "$BIN/pssm-optimize" "$d/mean.xml" --threads "$THREADS" --quiet
  # pssm-analyze on given particles: explicit (ground truth) and min-entropy
  for which in explicit mean; do
    {
      echo '<?xml version="1.0" ?>'
      echo '<point_files>'
      for f in "$d"/groomed/*_DT.nrrd; do
        b=$(basename "$f" _DT.nrrd)
        if [ "$which" = explicit ]; then echo "cohort/$b.particles"; else echo "mean/particles/${b}_DT_world.particles"; fi
      done
      echo '</point_files>'
      echo "<explanatory_variable>$t</explanatory_variable>"
      echo '<regression_modes>2</regression_modes>'
      echo "<permutations>$P_GIVEN</permutations>"
      echo "<output_dir>analysis_$which</output_dir>"
    } > "$d/analyze_$which.xml"
    "$BIN/pssm-analyze" "$d/analyze_$which.xml" --threads "$THREADS" --quiet
  done
done
