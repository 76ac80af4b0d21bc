#!/usr/bin/env bash
# An arm64 Debian 12 sysroot for the cross build (scripts/cross_arm64.sh): the -dev packages
# of scripts/setup.sh's list for arm64, with their dependencies, unpacked (mmdebstrap's
# extract variant: no maintainer script runs, so no emulation is needed), then fixed up as
# a compiler's --sysroot and qemu's -L need it: absolute symlinks made relative to the
# root, dev/ removed (the host's devices serve under qemu), and the BLAS/LAPACK alternatives that dpkg would have set pointed at the reference
# libraries. Needs root (apt, mmdebstrap) and the network to deb.debian.org.
#   bash scripts/arm64_sysroot.sh [DIR]     (default: /var/tmp/lookout-sysroot-arm64)
set -euo pipefail
root="${1:-/var/tmp/lookout-sysroot-arm64}"
mirror="${LOOKOUT_DEBIAN_MIRROR:-http://deb.debian.org/debian}"

source "$(dirname "$0")/lib/ensure_packages.sh"
ensure_packages arm64_sysroot mmdebstrap

pkgs=libc6-dev,libstdc++-12-dev,libgcc-12-dev,libopencv-dev,libeigen3-dev,libtbb-dev
pkgs+=,libboost-program-options-dev,libboost-iostreams-dev,libboost-dev,nlohmann-json3-dev
pkgs+=,libyaml-cpp-dev,zlib1g-dev,libbz2-dev,liblz4-dev
# GoogleTest: cross_arm64.sh runs the SIMD tests (the NEON path against the scalar
# reference) under qemu.
pkgs+=,libgtest-dev,libgmock-dev
# The marker holds the package list: a sysroot made from another list is made again.
if [ "$(cat "$root/.lookout-sysroot-done" 2>/dev/null)" != "$pkgs" ]; then
  rm -rf "$root"
  mmdebstrap --variant=extract --arch=arm64 --mode=root --include="$pkgs" bookworm "$root" "$mirror"
fi

# Absolute links (libz.so -> /lib/aarch64-linux-gnu/libz.so.1.2.13) would point into the
# build machine's own root: make each relative to where it lies in the sysroot.
python3 - "$root" <<'PY'
import os, sys
root = os.path.abspath(sys.argv[1])
for d, dirs, files in os.walk(root):
    for n in dirs + files:
        p = os.path.join(d, n)
        if os.path.islink(p) and os.readlink(p).startswith("/"):
            t = root + os.readlink(p)
            os.remove(p)
            os.symlink(os.path.relpath(t, d), p)
PY
# No device nodes: qemu-user looks paths up in the sysroot first, and the root's own
# dev/ptmx (no devpts behind it) would fail the PTU emulator's posix_openpt.
rm -rf "$root/dev"
# update-alternatives never ran: OpenCV's libopencv_core needs libblas.so.3 and liblapack.so.3.
lib="$root/usr/lib/aarch64-linux-gnu"
for a in blas lapack; do
  [ -e "$lib/lib$a.so.3" ] || ln -s "$a/lib$a.so.3" "$lib/lib$a.so.3"
done
echo "$pkgs" >"$root/.lookout-sysroot-done"
echo "arm64 sysroot: $root"
