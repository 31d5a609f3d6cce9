#!/usr/bin/env bash
# A tracer that is not lsbench's, checked by lsbench: `cmake --install` this build into a fresh
# prefix, build examples/cgal_tracer (CGAL's AABB tree) against it, record every batch kind of
# the bunny, sponza and the conference room (1 and 53,627 zero-area triangles, which CGAL's tree
# leaves out, so ids must be mapped back) with the installed lsbench, trace them with CGAL, and
# `lsbench check` must find 0 mismatches, also on batches whose intervals are clipped
# (tests/package/clip_batches.py); then four planted faults (tests/package/plant_hit_fault.py)
# must each make `check` exit 1 with exactly one mismatch.
# usage: example_cgal_tracer.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples/cgal_tracer" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
tracer=$work/build/lsbench-cgal-tracer lsbench=$work/prefix/bin/lsbench
export PYTHONPATH=$work/prefix/share/lsbench/python

# Every batch of a scene traced by CGAL; check prints one line per batch, each with 0 mismatches.
for scene in bunny sponza conference; do
  rays=$work/rays-$scene hits=$work/hits-$scene
  "$lsbench" record --scene "$scene" --out "$rays" --res 32 --bounces 2 --workload all >/dev/null
  "$tracer" "$scene" "$rays" "$hits" | tee "$work/trace-$scene.txt"
  "$lsbench" check --scene "$scene" --rays "$rays" --hits "$hits" | tee "$work/check-$scene.txt"
  batches=$(ls "$rays" | grep -c '\.rays$')
  [ "$(grep -c ' 0 mismatches' "$work/check-$scene.txt")" -eq "$batches" ] || { echo "not $batches clean batches"; exit 1; }
done
grep -q '^cgal_tracer sponza: 66454 triangles, 1 degenerate left out' "$work/trace-sponza.txt" \
  && grep -q '^cgal_tracer conference: 331179 triangles, 53627 degenerate left out' "$work/trace-conference.txt" \
  || { echo "not the zero-area triangles lsbench flags left out"; exit 1; }

# tnear and tfar honoured: recorded batches start at 0 and closest hits run to inf, so the
# primary and shadow batches again with intervals that start past or end before the first answers.
for scene in bunny conference; do
  python3 "$src/tests/package/clip_batches.py" "$work/rays-$scene" "$work/hits-$scene" "$work/clipped-$scene"
  "$tracer" "$scene" "$work/clipped-$scene" "$work/clipped-hits-$scene" >/dev/null
  "$lsbench" check --scene "$scene" --rays "$work/clipped-$scene" --hits "$work/clipped-hits-$scene" | tee "$work/check-clipped-$scene.txt"
  [ "$(grep -c ' 0 mismatches' "$work/check-clipped-$scene.txt")" -eq 2 ] || { echo "clipped: not 2 clean batches"; exit 1; }
done

# Each planted fault: check exits 1, and the batch's line counts exactly the one wrong ray.
for fault in other-prim t-scaled dropped-occluder invented-occluder; do
  bad=$work/hits-bunny-$fault
  python3 "$src/tests/package/plant_hit_fault.py" "$fault" "$work/rays-bunny" "$work/hits-bunny" "$bad"
  status=0
  "$lsbench" check --scene bunny --rays "$work/rays-bunny" --hits "$bad" >"$work/check-$fault.txt" 2>&1 || status=$?
  [ "$status" -eq 1 ] || { cat "$work/check-$fault.txt"; echo "$fault: check exited $status, not 1"; exit 1; }
  grep -q ': [0-9]* rays, 1 mismatches' "$work/check-$fault.txt" || { cat "$work/check-$fault.txt"; exit 1; }
done

# Spheres are not triangles: the tracer refuses the sphereflake (exit 2).
status=0
"$tracer" sphereflake:1 "$work/rays-bunny" "$work/unused" 2>/dev/null || status=$?
[ "$status" -eq 2 ] || { echo "the sphereflake was not refused ($status)"; exit 1; }
echo "example_cgal_tracer: CGAL's answers to every batch of bunny, sponza and conference pass check; 4 faults caught"
