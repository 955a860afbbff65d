# Shared steps of the time-model experiments (sourced): groom a pssm-generate cohort into
# distance transforms and write an optimize parameter file for it.
# shellcheck source=../common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-0}"
PARTICLES="${PSSM_PARTICLES:-256}"
SPLIT_ITERATIONS="${PSSM_SPLIT_ITERATIONS:-100}"
OPT_ITERATIONS="${PSSM_OPT_ITERATIONS:-300}"

# groom DIR: DIR/cohort/*.nrrd -> DIR/groomed/*_DT.nrrd, blurred (one frame for all: the tori share
# the origin)
groom() { groom_distance_transforms "$1" '<blur><sigma>1</sigma></blur>'; }

# optimize_xml DIR T_VALUES [EXTRA_XML]: DIR/optimize.xml over DIR/groomed/*_DT.nrrd (sorted, the
# cohort's order) with <explanatory_variable> T_VALUES (empty: the mean model)
optimize_xml() {
  local dir="$1" t="$2" extra="${3:-}"
  {
    echo '<?xml version="1.0" ?>'
    reference_schedule "$PARTICLES" "$SPLIT_ITERATIONS" "$OPT_ITERATIONS"
    [ -n "$t" ] && echo "<explanatory_variable>$t</explanatory_variable>"
    echo "$extra"
    echo '<inputs>'
    (cd "$dir" && ls groomed/*_DT.nrrd)
    echo '</inputs>'
  } > "$dir/optimize.xml"
}

# csv_column FILE NAME: the values of column NAME, space separated
csv_column() {
  awk -F, -v name="$2" 'NR==1{for(i=1;i<=NF;i++) if($i==name) c=i; next} {printf "%s ", $c}' "$1"
}
