# The held-out comparisons' arguments, sourced by scripts/realtime-profile.sh and
# scripts/custom-features-real.sh: `source scripts/held-out-arguments.sh DEFAULT_WORK "$@"` sets
# ntu, work and held from [NTU_FOLDER] [WORK] [HELD_OUT...] (defaults ../shared/data/ntu,
# DEFAULT_WORK, P06 P07).
default_work=$1
shift
ntu=${1:-../shared/data/ntu}
work=${2:-$default_work}
shift $(( $# > 2 ? 2 : $# ))
held=("$@")
[ ${#held[@]} -gt 0 ] || held=(P06 P07)
