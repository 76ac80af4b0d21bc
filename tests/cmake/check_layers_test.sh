#!/usr/bin/env bash
# The layer check (cmake/check_layers.cmake) fails on a forbidden include, naming the file
# and line, and passes on allowed ones and on the repository itself.
# Usage: check_layers_test.sh <source dir>
set -u
src=$1
checker=$src/cmake/check_layers.cmake
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. The repository as it is: no forbidden include.
cmake -DROOT="$src" -P "$checker" > "$tmp/repo.log" 2>&1 || { cat "$tmp/repo.log"; fail "the repository has forbidden includes"; }

# 2. A tree whose allowed includes pass: datasets -> common, pointing -> grid and the
#    devices' pan_unit.h, tools/run -> datasets, a tools/ command file -> anything.
mkdir -p "$tmp/ok/datasets" "$tmp/ok/detect/pointing" "$tmp/ok/tools/run" "$tmp/ok/common"
printf '#pragma once\n#include "common/pose2d.h"\n#include <vector>\n' > "$tmp/ok/datasets/a.h"
printf '#include "detect/grid/object_tracker.h"\n#include "detect/devices/pan_unit.h"\n' > "$tmp/ok/detect/pointing/b.cc"
printf '#include "datasets/simulator.h"\n#include "detect/pointing/robot_runtime.h"\n' > "$tmp/ok/tools/run/c.cc"
printf '#include "tools/run/c.h"\n#include "train/x.h"\n' > "$tmp/ok/tools/d_command.cc"
cmake -DROOT="$tmp/ok" -P "$checker" > "$tmp/ok.log" 2>&1 || { cat "$tmp/ok.log"; fail "allowed includes were refused"; }

# 3. Forbidden includes, one per arrow the issue names: each must be reported with its
#    file and line, and the check must exit non-zero.
mkdir -p "$tmp/bad/datasets" "$tmp/bad/detect/pointing" "$tmp/bad/detect/grid" "$tmp/bad/cascade"
printf '#pragma once\n// a comment; with [brackets]\n#include "detect/grid/occupancy_grid.h"\n' > "$tmp/bad/datasets/bad.h"
printf '#include "datasets/simulator.h"\n' > "$tmp/bad/detect/pointing/bad.cc"
printf '#include <cmath>\n#include "detect/devices/serial_line.h"\n' > "$tmp/bad/detect/pointing/worse.cc"
printf '#include "tools/run/robot_session.h"\n' > "$tmp/bad/detect/grid/bad.cc"
printf '\n\n\n\n#include "train/stage_booster.h"\n' > "$tmp/bad/cascade/bad.cc"
if cmake -DROOT="$tmp/bad" -P "$checker" > "$tmp/bad.log" 2>&1; then
  cat "$tmp/bad.log"; fail "forbidden includes passed the check"
fi
cat "$tmp/bad.log"
for expect in "datasets/bad.h:3: datasets may not include detect/grid/occupancy_grid.h" \
              "detect/pointing/bad.cc:1: pointing may not include datasets/simulator.h" \
              "detect/pointing/worse.cc:2: pointing may not include detect/devices/serial_line.h" \
              "detect/grid/bad.cc:1: grid may not include tools/run/robot_session.h" \
              "cascade/bad.cc:5: cascade may not include train/stage_booster.h"; do
  grep -qF "$expect" "$tmp/bad.log" || fail "missing: $expect"
done
echo "PASS"
