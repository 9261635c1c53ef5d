#!/usr/bin/env bash
# The project's checks: formatting, clippy and the docs with warnings denied, and the whole
# test suite (GL tests run on Mesa's llvmpipe through EGL and OSMesa; none are skipped).
# The tests against the CPU references then run again on OpenGL ES 3.0 (WATERLIGHT_TEST_PROFILE=es30).
set -euo pipefail
cd "$(dirname "$0")/.."
export MESA_SHADER_CACHE_DISABLE="${MESA_SHADER_CACHE_DISABLE:-false}"
# Every GL test runs with a KHR_debug context: a GL error or high-severity message fails the pass.
export WATERLIGHT_GL_DEBUG=1
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy (warnings denied)"
cargo clippy --all-targets --release -- -D warnings
echo "== cargo doc (warnings denied: every public item documented, no broken links)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
echo "== cargo package --list (no warnings: licence files, metadata)"
pkg=$(cargo package --list --allow-dirty 2>&1)
if grep -qi "warning" <<<"$pkg"; then grep -i -A3 "warning" <<<"$pkg" >&2; exit 1; fi
grep -qx "LICENSE-MIT" <<<"$pkg" && grep -qx "LICENSE-APACHE" <<<"$pkg"
echo "== examples"
cargo run --release --example library -- target/examples/library.exr
cargo run --release --example embed -- target/examples/embed.png
echo "== an animation in shards through GNU parallel, byte-identical to one run"
bash ci/shards.sh
echo "== cargo test"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set +e
cargo test --release -- --test-threads="${TEST_THREADS:-2}" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
echo "== the tests against the CPU references again, on OpenGL ES 3.0 (--profile es30)"
set +e
WATERLIGHT_TEST_PROFILE=es30 cargo test --release --test above_water_reference --test sea_colour_presets \
    --test underwater_presets --test surface_caustics_reference -- --test-threads="${TEST_THREADS:-2}" 2>&1 | tee -a "$log"
es_status=${PIPESTATUS[0]}
set -e
[ "$status" -ne 0 ] || status=$es_status
awk '/^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
     END { printf "tests: %d passed, %d failed\n", p, f }' "$log"
exit "$status"
