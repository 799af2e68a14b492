#!/bin/sh
# The layers (docs/api.md, "Layers"): the runtime (runtime/include, runtime/src, runtime/c)
# includes nothing from the simulator, the compiler or the tools; the simulator nothing from the
# compiler or the tools; the compiler nothing from the tools.   layering.sh SOURCE_DIR
set -u
cd "$1" || exit 2
status=0
check() {  # check LAYER_DIRS... -- FORBIDDEN_REGEX
  dirs=""
  while [ "$1" != "--" ]; do dirs="$dirs $1"; shift; done
  found=$(grep -rnE "#include [<\"]boomgov/($2)/" $dirs --include='*.hpp' --include='*.cpp' --include='*.h' --include='*.c')
  if [ -n "$found" ]; then
    echo "layering broken:"; echo "$found"; status=1
  fi
}
check runtime/include runtime/src runtime/c -- "simulation|compiler|planner|report|verify|campaign"
check runtime/simulation -- "compiler|planner|report|verify|campaign"
check compiler -- "planner|report|verify|campaign"
# And no CGAL, OMPL, OctoMap or yaml-cpp header in the runtime or the simulator.
found=$(grep -rnE "#include [<\"](CGAL|ompl|octomap|yaml-cpp)/" runtime --include='*.hpp' --include='*.cpp' --include='*.h' --include='*.c')
[ -z "$found" ] || { echo "heavy dependency in the runtime:"; echo "$found"; status=1; }
[ $status -eq 0 ] && echo "layers: runtime < simulation < compiler < tools"
exit $status
