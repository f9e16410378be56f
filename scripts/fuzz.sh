#!/usr/bin/env bash
# Runs every parser fuzz target (meshes, kriging tables and models, landmark files) for a bounded time on the stable toolchain.
# Usage: scripts/fuzz.sh [seconds-per-target=30]
# Seeds come from the shared test data when present (../shared/data, ../shared/reference), the
# repository's test data and fuzz/seeds/<target>.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds=${1:-30}
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
shared=../../shared/data
# target:file extension of its seeds
for spec in ply:ply obj:obj stl:stl off:off table:csv kriging_model:json landmarks:json; do
  target=${spec%%:*}
  ext=${spec##*:}
  corpus=corpus/$target
  mkdir -p "$corpus"
  for seeds in "$shared" ../../shared/reference ../crates/core/tests/data "seeds/$target"; do
    if [ -d "$seeds" ]; then
      find "$seeds" -name "*.$ext" -size -200k -exec cp -n {} "$corpus/" \; 2>/dev/null || true
    fi
  done
  echo "== fuzzing $target for ${seconds}s"
  cargo fuzz run --sanitizer none "$target" "$corpus" -- -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=65536 -timeout=10 -malloc_limit_mb=1024
done
echo "all fuzz targets ran ${seconds}s each without a crash"
