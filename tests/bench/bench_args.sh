# Sourced by the tests/bench/compare_*.sh scripts: their command line, [BUILD_DIR] then --NAME VALUE pairs.
#
#   bench_args SCRIPT "NAME..." "$@"
#
# Sets `build` to BUILD_DIR when one is given (the caller sets its default first) and, for each
# --NAME VALUE, the shell variable NAME (the caller sets the defaults). Any other option, or one
# without a value, is one error line naming SCRIPT and exit status 2.
bench_args() {
  local script="$1" names=" $2 "
  shift 2
  if [[ $# -gt 0 && "$1" != --* ]]; then build="$1"; shift; fi
  while [[ $# -gt 0 ]]; do
    local name="${1#--}"
    if [[ "$1" != --* || "$names" != *" $name "* ]]; then echo "$script: unknown option '$1'" >&2; exit 2; fi
    if [[ $# -lt 2 ]]; then echo "$script: option '$1' needs a value" >&2; exit 2; fi
    printf -v "$name" '%s' "$2"
    shift 2
  done
}
