#!/bin/sh
# The runtime as a third party links it (issue 16): install the build into a fresh prefix, build
# the out-of-tree example runtime/examples/governed_loop against that prefix (its configure step
# refuses a runtime link interface with CGAL, OMPL, OctoMap or yaml-cpp), compile the paper's site
# with the installed command and run both governed loops; import the installed Python module.
#   consumer.sh SOURCE_DIR BUILD_DIR WORK_DIR PYTHON
set -eu
source_dir=$1 build_dir=$2 work=$3 python=$4
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/runtime/examples/governed_loop" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
grep "boomgov::runtime links:" "$work/configure.log"
cmake --build "$work/build" -j 2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
"$work/prefix/bin/boomgov" compile "$source_dir/sites/mason_wall.yaml" -o "$work/paper.artifact.json" -q
"$work/build/governed_loop" "$work/paper.artifact.json" 105 90 59 -48
"$work/build/governed_loop_c" "$work/paper.artifact.json" 105 90 59 -48
# A bad artifact: a clear one-line error and exit 2, from the installed library.
echo '{}' >"$work/bad.json"
if "$work/build/governed_loop" "$work/bad.json" 105 90 59 -48 2>"$work/bad.txt"; then exit 1; else test $? -eq 2; fi
grep -q "bad.json: format: not a boomgov artifact" "$work/bad.txt"
if [ -n "$python" ] && [ -n "$(find "$work/prefix" -name 'boomgov*.so' -path '*dist-packages*')" ]; then
  PYTHONPATH="$work/prefix/lib/python3/dist-packages" "$python" -c \
    "import boomgov; a = boomgov.load_artifact('$work/paper.artifact.json'); print('python module from the prefix:', a.site_name)"
fi
