#!/bin/sh
# What a user's translation unit pays to include and call the library: CPU seconds (user +
# system) and peak memory of the compiler for each case, -O2, header-only and precompiled.
#
#   sh bench/compile_cost.sh              # g++ (CXX=clang++ for another compiler)
#
# The cases: Eigen/Core alone (the floor), the umbrella header with nothing called, the file
# reader's header, the README's example (one solve()) header-only and precompiled (only
# declarations: the solve is in the library), and a file calling the whole pipeline
# (tests/tidy/instantiate.cpp) header-only.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cxx=${CXX:-g++}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags="-std=c++17 -O2 -I$root/include -I/usr/include/eigen3"
printf '#include <Eigen/Core>\n' > "$work/eigen_core.cpp"
printf '#include <resection/resection.hpp>\n' > "$work/include_only.cpp"
printf '#include <resection/io.hpp>\n' > "$work/include_io.cpp"
measure() {  # measure NAME FILE [FLAGS...]
  name=$1
  file=$2
  shift 2
  /usr/bin/time -f "%U %S %M" -o "$work/time" $cxx $flags "$@" -c "$file" -o "$work/out.o"
  awk -v n="$name" '{ printf "%-44s %6.2f s CPU %6.0f MB\n", n, $1 + $2, $3 / 1024 }' "$work/time"
}
echo "compile cost with $($cxx --version | head -n 1), -O2 (one run each)"
measure "Eigen/Core alone" "$work/eigen_core.cpp"
measure "resection.hpp, nothing called" "$work/include_only.cpp"
measure "io.hpp, nothing called" "$work/include_io.cpp"
measure "example_readme.cpp (one solve), header-only" "$root/tests/example_readme.cpp"
measure "example_readme.cpp, precompiled" "$root/tests/example_readme.cpp" -DRESECTION_PRECOMPILED
measure "the whole pipeline, header-only" "$root/tests/tidy/instantiate.cpp" \
  -DRESECTION_DATA_DIR='"data"'
