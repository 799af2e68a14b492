#!/bin/sh
# cpack -G DEB from the build tree: the package holds what `cmake --install` installs under /usr,
# and declares its Debian dependencies.   deb_contents.sh BUILD_DIR WORK_DIR
set -eu
build_dir=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
cpack -G DEB --config "$build_dir/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/boomgov_*.deb)
dpkg-deb -c "$deb" | awk '{print $6}' >"$work/contents.txt"
for path in ./usr/bin/boomgov ./usr/include/boomgov/boomgov.h ./usr/include/boomgov/runtime/explicit_reference_governor.hpp \
    ./usr/include/boomgov/simulation/simulator.hpp ./usr/include/boomgov/compiler/compile_site.hpp \
    ./usr/lib/libboomgov_runtime.a ./usr/lib/libboomgov_c.a ./usr/lib/libboomgov_compiler.a \
    ./usr/lib/cmake/boomgov/boomgov-config.cmake ./usr/lib/cmake/boomgov/boomgov-config-version.cmake \
    ./usr/lib/cmake/boomgov/boomgov-runtime-targets.cmake; do
  grep -qx "$path" "$work/contents.txt" || { echo "missing from $deb: $path"; exit 1; }
done
depends=$(dpkg-deb -f "$deb" Depends)
echo "$(basename "$deb"): $(wc -l <"$work/contents.txt") entries; Depends: $depends"
for dependency in libeigen3-dev nlohmann-json3-dev libsodium-dev libompl libyaml-cpp; do
  echo "$depends" | grep -q "$dependency" || { echo "Depends lacks $dependency"; exit 1; }
done
