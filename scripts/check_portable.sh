#!/usr/bin/env bash
# The portable build on a CPU without AVX (issue 15): runs the hogcore, cascade and detector
# tests and `lookout detect` on vtest.avi frames under Debian's qemu-user emulating an Intel
# Nehalem (SSE4.2, no AVX), and compares the boxes with a native run of the same binary
# (which dispatches to AVX2 or AVX-512 where the host has them). Slow (emulation: minutes),
# so outside CI; docs/BENCHMARKS.md ("Portable build") says when it was last run.
#
#   bash scripts/check_portable.sh            # build/ (LOOKOUT_BUILD_DIR overrides)
#   QEMU_CPU=Westmere bash scripts/check_portable.sh
#
# Needs a build without LOOKOUT_NATIVE (the default) and the test programs; installs
# qemu-user with apt when no qemu-x86_64 is found.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${LOOKOUT_BUILD_DIR:-build}"
cpu="${QEMU_CPU:-Nehalem}"
video=/usr/share/doc/opencv-doc/examples/data/vtest.avi

if grep -q '^LOOKOUT_NATIVE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "check_portable: $build was configured with -DLOOKOUT_NATIVE=ON (-march=native); use a default build" >&2
  exit 2
fi
for f in tools/lookout tests/hogcore_tests tests/cascade_tests tests/vision_tests; do
  [ -x "$build/$f" ] || { echo "check_portable: $build/$f missing (cmake --build $build)" >&2; exit 2; }
done
qemu="$(command -v qemu-x86_64 || command -v qemu-x86_64-static || true)"
if [ -z "$qemu" ]; then
  source scripts/lib/ensure_packages.sh
  ensure_packages check_portable qemu-user
  qemu="$(command -v qemu-x86_64)"
fi
emu=("$qemu" -cpu "$cpu")
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

echo "== lookout version under $qemu -cpu $cpu"
"${emu[@]}" "$build/tools/lookout" version | tee "$out/version.txt"
grep -q '^SIMD target baseline' "$out/version.txt" ||
  { echo "check_portable: the emulated CPU should dispatch to the baseline" >&2; exit 1; }

# SimdTargetTest.TheEnvironmentVariable... starts the program natively (popen), not under
# qemu, so its expectation (the emulated CPU's best target) cannot hold there: left out.
for t in hogcore cascade vision; do
  echo "== ${t}_tests under qemu -cpu $cpu"
  (cd . && "${emu[@]}" "$build/tests/${t}_tests" --gtest_brief=1 \
      --gtest_filter='-SimdTargetTest.TheEnvironmentVariableForcesTheProgramsTarget')
done

if [ ! -f "$video" ]; then
  echo "check_portable: $video missing (package opencv-doc): no box comparison" >&2
  exit 1
fi
# --min-size 72: vtest's people are below the window at 572x434; upsampled, the default
# model finds them (docs/DETECTION.md), so there are boxes to compare.
args=(detect --input "$video" --max-frames 4 --size 572x434 --min-size 72 --threads 1)
echo "== lookout detect, native ($(LOOKOUT_SIMD= "$build/tools/lookout" version | grep '^SIMD'))"
"$build/tools/lookout" "${args[@]}" --jsonl "$out/native.jsonl" >/dev/null
echo "== lookout detect under qemu -cpu $cpu"
"${emu[@]}" "$build/tools/lookout" "${args[@]}" --jsonl "$out/emulated.jsonl" >/dev/null
python3 - "$out/native.jsonl" "$out/emulated.jsonl" <<'PY'
import json, sys
def load(p):
    return [json.loads(l) for l in open(p) if l.strip()]
a, b = load(sys.argv[1]), load(sys.argv[2])
assert len(a) == len(b), f"{len(a)} frames native, {len(b)} emulated"
boxes = 0
for fa, fb in zip(a, b):
    da, db = fa["detections"], fb["detections"]
    assert len(da) == len(db), f"frame {fa.get('frame')}: {len(da)} boxes native, {len(db)} emulated"
    for x, y in zip(da, db):
        bx, by = [x[k] for k in "xywh"], [y[k] for k in "xywh"]
        assert bx == by, f"frame {fa.get('frame')}: box {bx} native, {by} emulated"
        assert abs(x["score"] - y["score"]) < 1e-4, f"score {x['score']} native, {y['score']} emulated"
        boxes += 1
assert boxes > 0, "no box on these frames: nothing was compared"
print(f"check_portable: {len(a)} frames, {boxes} boxes: identical boxes native and emulated")
PY
