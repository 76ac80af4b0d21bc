#!/usr/bin/env bash
# cmake --install into a scratch prefix, then build and run a consumer project that uses
# find_package(lookout) and lookout::hogcore. Arguments after the two folders go to the
# consumer's cmake (a sanitizer build's libraries need its compiler and link flags).
set -euo pipefail
build="$1"; src="$2"; shift 2
prefix="$(mktemp -d)"; work="$(mktemp -d)"
trap 'rm -rf "$prefix" "$work"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -x "$prefix/bin/lookout"
test -f "$prefix/include/lookout/hogcore/hog_extractor.h"
cmake -S "$src/tests/install/consumer" -B "$work" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" "$@" >/dev/null
cmake --build "$work" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer"
echo "install test: find_package(lookout) + lookout::hogcore OK"
