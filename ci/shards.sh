#!/usr/bin/env bash
# Renders six frames of fig12a's animation once, then again as three shards run at once by
# GNU parallel (as the README's "Sharing an animation over machines" shows), and fails unless
# every file is byte-identical between the two.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=$PWD/target/release/waterlight
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/one" "$dir/shards"
frames=(--size 64x48 --frames 0..6)
"$bin" render fig12a "${frames[@]}" -o "$dir/one/f_{:04}.png" --exr "$dir/one/f_{:04}.exr"
parallel --will-cite --halt now,fail=1 -j 3 "$bin" render fig12a "${frames[@]}" --shard {}/3 \
    -o "'$dir/shards/f_{:04}.png'" --exr "'$dir/shards/f_{:04}.exr'" ::: 0 1 2
n=$(find "$dir/one" -type f | wc -l)
[ "$n" -eq 12 ] || { echo "shards: the single run wrote $n files, not 12" >&2; exit 1; }
diff -r "$dir/one" "$dir/shards"
echo "shards: 6 frames (PNG and EXR) from 3 shards under GNU parallel, byte-identical to one run"
