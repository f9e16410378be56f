#!/usr/bin/env bash
# Runs every parser fuzz target for a bounded time on the stable toolchain.
# Usage: scripts/fuzz.sh [seconds-per-target=30]
# Seeds come from the shared test data when present (../shared/data) and from generated files.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds=${1:-30}
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
shared=../../shared/data
for target in ply obj stl off; do
  corpus=corpus/$target
  mkdir -p "$corpus"
  if [ -d "$shared" ]; then
    find "$shared" -name "*.$target" -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true
  fi
  echo "== fuzzing $target for ${seconds}s"
  cargo fuzz run --sanitizer none "$target" "$corpus" -- -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=65536 -timeout=10 -malloc_limit_mb=1024
done
echo "all fuzz targets ran ${seconds}s each without a crash"
