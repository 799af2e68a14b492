#!/bin/sh
# Each library has its own test link set (issue 16): the runtime's and the simulator's tests link
# no compiler, design, planner or tool library and none of CGAL (GMP, MPFR), yaml-cpp, OctoMap or
# OMPL, so they build without waiting for the offline code. Read from the link lines the build
# generator wrote (Unix Makefiles: link.txt; Ninja: build.ninja), not from the CMake declarations.
#   test_links.sh GENERATOR PROJECT_BINARY_DIR TESTS_BINARY_DIR TARGET...
set -u
generator=$1 top=$2 dir=$3
shift 3
[ $# -gt 0 ] || { echo "no runtime test to check: every test links an outer layer"; exit 1; }
status=0
for target in "$@"; do
  case "$generator" in
    *Makefiles*) line=$(cat "$dir/CMakeFiles/$target.dir/link.txt" 2>/dev/null) ;;
    Ninja*) line=$(awk -v t="$target" '$1 == "build" && $0 ~ (": CXX_EXECUTABLE_LINKER__" t "_[A-Za-z]*( |$)") { on = 1; next }
                                       on && /^build / { exit } on && /LINK_LIBRARIES/ { print }' "$top/build.ninja") ;;
    *) echo "generator $generator: its link lines are not read by this check"; exit 1 ;;
  esac
  case "$line" in
    *libboomgov_runtime.a*) ;;
    *) echo "$target: no link line with libboomgov_runtime.a found"; status=1; continue ;;
  esac
  found=$(printf '%s\n' "$line" | tr ' ' '\n' | grep -E 'boomgov_(compiler|design|planner|verify|report|campaign)|CGAL|gmp|mpfr|yaml-cpp|octo|ompl' | sort -u | tr '\n' ' ')
  if [ -n "$found" ]; then echo "$target links $found"; status=1; fi
done
[ $status -eq 0 ] && echo "runtime tests ($*) link the runtime and the simulator only"
exit $status
