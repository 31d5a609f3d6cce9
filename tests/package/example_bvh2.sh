#!/usr/bin/env bash
# The installed package as another project meets it: `cmake --install` this build into a fresh
# prefix, configure and build examples/bvh2 against it with find_package(lsbench), then let the
# example's program (lsbench's command line with `bvh2` registered) verify bvh2 ray by ray
# against Embree and time it. Also runs the installed lsbench itself on the installed scenes.
# usage: example_bvh2.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
for f in bin/lsbench include/lsbench/core/accel.h include/lsbench/rays/hit_file.h \
         include/lsbench/harness/registry.h lib/cmake/lsbench/lsbenchConfig.cmake \
         share/lsbench/scenes/bunny.ply.gz share/lsbench/python/lsbench_files.py share/lsbench/plans/main.csv; do
  [ -e "$work/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done

cmake -S "$src/examples/bvh2" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
bvh=$work/build/lsbench-bvh2
"$bvh" --help | grep -q "bvh2" || { echo "bvh2 not in the example's --help"; exit 1; }

# The installed lsbench reads the installed scenes, not the source tree's: with one taken away
# it says where it looked.
env -u LSB_SCENE_DIR "$work/prefix/bin/lsbench" stats --scene bunny --accel grid >/dev/null
rm "$work/prefix/share/lsbench/scenes/dragon.ply.gz"
if env -u LSB_SCENE_DIR "$work/prefix/bin/lsbench" stats --scene dragon --accel grid 2>"$work/err"; then
  echo "the installed lsbench read a scene that is not installed"; exit 1
fi
grep -q "$work/prefix/share/lsbench/scenes/dragon.ply.gz not found" "$work/err" || { cat "$work/err"; exit 1; }

for scene in bunny sphereflake:2; do
  rays=$work/rays-${scene%%:*}
  "$bvh" record --scene "$scene" --out "$rays" --res 32 --bounces 2 --workload all >/dev/null
  "$bvh" verify --scene "$scene" --rays "$rays" --accel bvh2 --accel bvh2:leaf=1 --accel bvh2:leaf=16
done
"$bvh" bench --scene bunny --rays "$work/rays-bunny" --accel bvh2 --accel embree --repetitions 1 --min-time 0.01 \
  --csv "$work/bench.csv" >/dev/null
grep -q "^bunny,[0-9]*,bvh2," "$work/bench.csv" || { echo "no bvh2 row in the bench CSV"; exit 1; }
echo "example_bvh2: installed, built against the package, bvh2 verified and timed"
