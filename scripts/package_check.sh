#!/usr/bin/env bash
# The Debian package, checked where it is meant to go (issue 18):
#   1. builds lookout portable (-DLOOKOUT_NATIVE=OFF) and its .deb with CPack
#      (cmake/Packaging.cmake) in build-deb/;
#   2. makes a clean Debian 12 root with debootstrap (minbase + systemd);
#   3. installs the .deb there with apt (in a chroot), which pulls the declared Depends;
#   4. runs `lookout run --scenario static` from the installed package (its shipped model,
#      found beside the program in /usr/share/lookout/models) and checks the summary;
#   5. runs `systemd-analyze verify` on the installed lookout.service, and checks that
#      /etc/lookout/robot.yml reads back as the defaults (`run --print-config`).
# Root and the network to deb.debian.org are needed (debootstrap, apt, chroot); installs
# what it needs with apt.
#   bash scripts/package_check.sh [ROOT_DIR]   (default /var/tmp/lookout-debian12-root)
# Env: LOOKOUT_DEB_BUILD_DIR (build-deb), LOOKOUT_JOBS (2), LOOKOUT_DEBIAN_MIRROR,
#      LOOKOUT_DEB (an already built .deb to check instead of building one; e.g. the
#      arm64 one of scripts/cross_arm64.sh, on an arm64 machine).
set -euo pipefail
cd "$(dirname "$0")/.."
src="$(pwd)"
build="${LOOKOUT_DEB_BUILD_DIR:-build-deb}"
root="${1:-/var/tmp/lookout-debian12-root}"
mirror="${LOOKOUT_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
jobs="${LOOKOUT_JOBS:-2}"
say() { echo "package_check: $*"; }

source scripts/lib/ensure_packages.sh
ensure_packages package_check debootstrap dpkg-dev file

# 1. The package.
if [ -n "${LOOKOUT_DEB:-}" ]; then
  deb="$(realpath "$LOOKOUT_DEB")"
else
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLOOKOUT_NATIVE=OFF \
        -DLOOKOUT_BUILD_TESTS=OFF "${launcher[@]}" >/dev/null
  cmake --build "$build" -j "$jobs" --target lookout
  rm -f "$build"/lookout_*.deb
  (cd "$build" && cpack -G DEB >/dev/null)
  deb="$(realpath "$(ls "$build"/lookout_*.deb | head -1)")"
fi
say "package $deb"
dpkg-deb --info "$deb" | grep -E "^ (Package|Version|Architecture|Depends|Installed-Size):"
dpkg-deb --contents "$deb" | awk '{print "  " $6}'

# 2. A clean Debian 12 root.
cleanup() {
  for m in dev/pts dev proc; do mountpoint -q "$root/$m" && umount -l "$root/$m"; done
  return 0
}
trap cleanup EXIT
cleanup
rm -rf "$root"
say "debootstrap bookworm (minbase + systemd) into $root"
debootstrap --variant=minbase --include=systemd bookworm "$root" "$mirror" >"$root.debootstrap.log" 2>&1 ||
  { tail -20 "$root.debootstrap.log"; exit 1; }
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"  # the PTU emulator's pseudo-terminal

# 3. apt install ./lookout_*.deb
cp "$deb" "$root/tmp/"
in_root() { chroot "$root" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 "$@"; }
in_root apt-get update -qq
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "/tmp/$(basename "$deb")" \
  >"$root.apt.log" 2>&1 || { tail -30 "$root.apt.log"; exit 1; }
say "installed: $(in_root dpkg-query -W -f='${Package} ${Version} ${Architecture}' lookout)"
in_root lookout version

# 4. The simulated robot from the installed package.
in_root lookout run --scenario static --quiet --summary /tmp/static.json >/dev/null
python3 - "$root/tmp/static.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["cycles"] > 0 and s["camera_frames"] > 0, s
assert any("detector: inria_scene15_weighted_h992" in n for n in s["notes"]), s["notes"]
print("package_check: run --scenario static: %d cycles, %d camera frames, target_correct_fraction %s"
      % (s["cycles"], s["camera_frames"], s["target_correct_fraction"]))
PY

# 5. The service and its configuration.
unit=/lib/systemd/system/lookout.service
[ -f "$root$unit" ] || unit=/usr/lib/systemd/system/lookout.service
in_root systemd-analyze verify "$unit"
say "systemd-analyze verify $unit: OK"
in_root lookout run --config /etc/lookout/robot.yml --print-config | diff - "$root/etc/lookout/robot.yml"
in_root dpkg-query --control-show lookout conffiles 2>/dev/null | grep -q /etc/lookout/robot.yml ||
  grep -q /etc/lookout/robot.yml "$root/var/lib/dpkg/info/lookout.conffiles"
say "/etc/lookout/robot.yml: a conffile, reads as the defaults"
[ -L "$root/etc/systemd/system/multi-user.target.wants/lookout.service" ] && say "lookout.service enabled at boot"
say "OK"
