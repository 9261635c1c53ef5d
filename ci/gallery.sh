#!/usr/bin/env bash
# Renders the README's gallery: every preset at 640×480 in both methods, the thesis's as
# assets/gallery/P.png and the corrected one as assets/gallery/P-corrected.png (fig12a: its
# still, half a second after the drop). Run from anywhere; takes about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/waterlight
for p in $($bin list --json - | python3 -c 'import json, sys; print(" ".join(r["name"] for r in json.load(sys.stdin)))'); do
    $bin render "$p" --size 640x480 --method thesis -o "assets/gallery/$p.png"
    $bin render "$p" --size 640x480 --method corrected -o "assets/gallery/$p-corrected.png"
done
