#!/usr/bin/env bash
# Every speed figure of docs/BENCHMARKS.md, each against its peer in the same run.
# Long (several minutes); not part of the tests. Run on an otherwise idle machine.
#   bash scripts/bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
b="${1:-build}/tools/lookout"
echo "# $(date -u +%F) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2) x $(nproc) cores"
"$b" bench hog --runs 15
"$b" bench detect --frames 60
"$b" bench detect --frames 60 --nms opencv --min-size 72
"$b" bench grid
