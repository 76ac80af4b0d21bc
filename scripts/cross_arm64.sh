#!/usr/bin/env bash
# arm64 (issue 18): cross-builds lookout with Debian's cross toolchain against an arm64
# sysroot, packages it as lookout_*_arm64.deb (CPack, the same rules as the amd64 one),
# and checks the cross-built program under qemu-user against the native portable build on
# the same inputs:
#   - `lookout run` on the simulated static and moving scenarios (with the shared person
#     crops when they are there): per-cycle JSON lines and the summary (less timings);
#   - `lookout detect` on frames of Debian's vtest.avi (decoded once, to PNG): boxes, scores.
# Root and the network to deb.debian.org are needed (apt, mmdebstrap); installs what it
# needs with apt.
#   bash scripts/cross_arm64.sh
# Env: LOOKOUT_SYSROOT (/var/tmp/lookout-sysroot-arm64), LOOKOUT_JOBS (2),
#      LOOKOUT_DEB_BUILD_DIR (build-deb: the native portable build, also
#      scripts/package_check.sh's), LOOKOUT_ARM64_BUILD_DIR (build-arm64),
#      LOOKOUT_COMPARE_DURATION_S (10: laser time of each compared run).
set -euo pipefail
cd "$(dirname "$0")/.."
src="$(pwd)"
sysroot="${LOOKOUT_SYSROOT:-/var/tmp/lookout-sysroot-arm64}"
native="${LOOKOUT_DEB_BUILD_DIR:-build-deb}"
cross="${LOOKOUT_ARM64_BUILD_DIR:-build-arm64}"
jobs="${LOOKOUT_JOBS:-2}"
duration="${LOOKOUT_COMPARE_DURATION_S:-10}"
say() { echo "cross_arm64: $*"; }

source scripts/lib/ensure_packages.sh
ensure_packages cross_arm64 g++-aarch64-linux-gnu qemu-user-static mmdebstrap dpkg-dev file python3
bash scripts/arm64_sysroot.sh "$sysroot"

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The native portable build: the reference outputs, and the Depends of its package (the
# Debian package names are the same on arm64; dpkg-shlibdeps cannot read the sysroot).
cmake -S . -B "$native" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLOOKOUT_NATIVE=OFF -DLOOKOUT_BUILD_TESTS=OFF \
      "${launcher[@]}" >/dev/null
cmake --build "$native" -j "$jobs" --target lookout
rm -f "$native"/lookout_*.deb
(cd "$native" && cpack -G DEB >/dev/null)
native_deb="$(ls "$native"/lookout_*_amd64.deb | head -1)"
depends="$(dpkg-deb -f "$native_deb" Depends)"
say "native package $native_deb; Depends: $depends"

cmake -S . -B "$cross" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLOOKOUT_NATIVE=OFF -DLOOKOUT_BUILD_TESTS=ON \
      -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/aarch64-linux-gnu.cmake" -DLOOKOUT_SYSROOT="$sysroot" \
      -DLOOKOUT_DEB_DEPENDS="$depends" "${launcher[@]}" >/dev/null
cmake --build "$cross" -j "$jobs" --target lookout hogcore_tests cascade_tests vision_tests
# The NEON path against the scalar reference, on the emulated CPU: every hogcore test
# (grids, resize, the dispatch), the cascade's batch evaluation and the detector's
# per-target detections. (Only the three suites: the others spawn the program or wait on
# pseudo-terminals, and take long under emulation; the compare below covers the program.)
arm64_tests() {  # SUITE [GTEST ARGS...]
  say "arm64 tests under qemu: $1_tests $2"
  local rc=0
  qemu-aarch64-static -L "$sysroot" "$cross/tests/$1_tests" "${@:2}" --gtest_brief=1 >"$cross/$1_tests.log" 2>&1 || rc=$?
  tail -3 "$cross/$1_tests.log"
  [ "$rc" -eq 0 ] || { say "FAIL: arm64 $1_tests (log $cross/$1_tests.log)"; exit 1; }
}
arm64_tests hogcore
arm64_tests cascade '--gtest_filter=*Simd*:*Evaluator*'
arm64_tests vision '--gtest_filter=*Simd*'
rm -f "$cross"/lookout_*.deb
(cd "$cross" && cpack -G DEB >/dev/null)
deb="$(ls "$cross"/lookout_*_arm64.deb | head -1)"
say "arm64 package $deb"
dpkg-deb --info "$deb" | grep -E "^ (Package|Version|Architecture|Depends):"
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ]
file "$cross/tools/lookout" | grep -q "ARM aarch64"
# The package's program, as installed, is the one compared below.
x="$(mktemp -d)"; trap 'rm -rf "$x"' EXIT
dpkg-deb -x "$deb" "$x"
file "$x/usr/bin/lookout" | cut -d, -f1-2

out="$cross/compare"
rm -rf "$out"; mkdir -p "$out"
crops=()
[ -f ../shared/datasets/inria-person/pos_val.lst ] && crops=(--people-crops ../shared/datasets/inria-person/pos_val.lst)
vtest=/usr/share/doc/opencv-doc/examples/data/vtest.avi
[ -f "$vtest" ] || { apt-get install -y -qq --no-install-recommends opencv-doc >/dev/null; }
run_both() {  # NAME ARGS...: the same command with each program (@SIDE@: native | arm64)
  local name="$1"; shift
  local a=() b=()
  for arg in "$@"; do a+=("${arg//@SIDE@/native}"); b+=("${arg//@SIDE@/arm64}"); done
  "$native/tools/lookout" "${a[@]}" --jsonl "$out/native.$name.jsonl" >"$out/native.$name.out" 2>&1
  LOOKOUT_MODELS="$x/usr/share/lookout/models" qemu-aarch64-static -L "$sysroot" "$x/usr/bin/lookout" "${b[@]}" \
    --jsonl "$out/arm64.$name.jsonl" >"$out/arm64.$name.out" 2>&1
}
"$native/tools/lookout" version | head -1
qemu-aarch64-static -L "$sysroot" "$x/usr/bin/lookout" version | head -1
for s in static moving; do
  say "run --scenario $s --duration $duration (native, then arm64 under qemu)"
  run_both "run-$s" run --scenario "$s" --duration "$duration" --quiet "${crops[@]}" \
    --summary "$out/@SIDE@.run-$s.json"
done
# detect on frames of vtest.avi decoded once, here, to PNG at their own 768x576: the
# two machines' FFmpeg decoders give different pixels for this video, and OpenCV's
# INTER_AREA resize (detect --size) differs between its SSE and NEON code; on the same
# pixels the detectors agree bit for bit.
mkdir -p "$out/frames"
cat >"$out/frames.cc" <<'CC'
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
int main(int, char** argv) {
  cv::VideoCapture video(argv[1]);
  cv::Mat frame;
  for (int i = 0; i < 5 && video.read(frame); ++i) cv::imwrite(std::string(argv[2]) + "/vtest_" + std::to_string(i) + ".png", frame);
  return 0;
}
CC
g++ -w -I/usr/include/opencv4 "$out/frames.cc" -o "$out/extract_frames" -lopencv_videoio -lopencv_imgcodecs -lopencv_core
"$out/extract_frames" "$vtest" "$out/frames"
say "detect on 5 frames of vtest.avi (PNG, 768x576)"
run_both detect detect --input "$out/frames" --threads 1

python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
ok = True
def summary(path):
    s = json.load(open(path))
    for k in ("wall_seconds", "laser_seconds", "camera_seconds", "detect_seconds", "realtime_factor", "notes"):
        s.pop(k, None)  # timings, and the notes' emulator pseudo-terminal
    return s
def compare(x, y, worst):
    """Discrete values (ids, flags, counts, boxes' integers) must be equal; floats may
    differ in the last bits (the two libm and Eigen builds), returns the worst relative
    difference; None when a discrete value differs."""
    if isinstance(x, dict):
        if set(x) != set(y): return None
        for k in x:
            worst = compare(x[k], y[k], worst)
            if worst is None: return None
        return worst
    if isinstance(x, list):
        if not isinstance(y, list) or len(x) != len(y): return None
        for a, b in zip(x, y):
            worst = compare(a, b, worst)
            if worst is None: return None
        return worst
    if isinstance(x, float) or isinstance(y, float):
        if not isinstance(y, (int, float)) or not isinstance(x, (int, float)): return None
        return max(worst, abs(x - y) / max(1.0, abs(x)))
    return worst if x == y else None
def lines(path): return [json.loads(l) for l in open(path)]
tol = 1e-9
for s in ("static", "moving"):
    a, b = summary(f"{out}/native.run-{s}.json"), summary(f"{out}/arm64.run-{s}.json")
    la, lb = lines(f"{out}/native.run-{s}.jsonl"), lines(f"{out}/arm64.run-{s}.jsonl")
    w = compare(la, lb, 0.0)
    boxes = sum(1 for c in la if c.get("boxes"))
    same_boxes = [c.get("boxes") for c in la] == [c.get("boxes") for c in lb]
    print(f"run {s}: summary {'identical' if a == b else 'DIFFERENT'}; {len(la)} cycles, {boxes} frames with "
          f"boxes: boxes {'identical' if same_boxes else 'DIFFERENT'}, every decision "
          f"{'identical' if w is not None else 'DIFFERENT'}, positions and speeds within "
          f"{w if w is not None else float('nan'):.1e} relative (target_correct {a['target_correct_fraction']}, "
          f"identified {a['identified_fraction']})")
    if a != b:
        for k in a:
            if a[k] != b.get(k): print(f"  {k}: native {a[k]} arm64 {b.get(k)}")
    ok &= a == b and same_boxes and w is not None and w <= tol
na, nb = lines(f"{out}/native.detect.jsonl"), lines(f"{out}/arm64.detect.jsonl")
w = compare(na, nb, 0.0)
nboxes = sum(len(f["detections"]) for f in na)
print(f"detect: {len(na)} frames, {nboxes} boxes: " + ("bit-identical" if na == nb else
      f"same boxes within {w:.1e} relative" if w is not None else "DIFFERENT"))
if w is None:
    for fa, fb in zip(na, nb):
        if fa != fb: print("  native", fa, "\n  arm64 ", fb)
ok &= w is not None and w <= tol
print("cross_arm64: " + ("OK: the arm64 build gives the native outputs" if ok else "FAILED: outputs differ"))
sys.exit(0 if ok else 1)
PY
