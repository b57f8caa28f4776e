# Sourced by setup.sh and fuzz.sh: the one reading of a packages.txt and the one test of what
# dpkg has installed.

# The packages a list names: one or more a line, '#' starts a comment. A line that starts with
# `test:` names packages only the tests and benchmarks need; with `build` as the second argument
# they are left out.
packages_in() {
  local line p
  while read -r line; do
    line="${line%%#*}"
    case "$line" in
      test:*) [ "${2:-}" = build ] && continue; line="${line#test:}" ;;
    esac
    for p in $line; do echo "$p"; done
  done < "$1"
}

# Those of the given packages that are not installed, one a line.
missing_packages() {
  local p
  for p in "$@"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" = "install ok installed" ] || echo "$p"
  done
}
