#!/usr/bin/env bash
# Installs the Debian packages waterlight needs at run time: EGL (glvnd + Mesa's EGL vendor),
# the Mesa DRI drivers (llvmpipe, the software rasteriser) and OSMesa (the legacy backend),
# and GNU parallel, which ci/test.sh uses to render an animation in shards; and says in one
# line when the Rust toolchain is missing or too old to build it.
# Idempotent: does nothing when all are present. Output: a line per package set up.
set -euo pipefail
pkgs=(libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6 parallel)
rust_min="1.85"

# The toolchain: Debian 12's own rustc is 1.63, older than the crates need.
if ! command -v cargo >/dev/null 2>&1; then
  echo "install-deps: cargo not found; waterlight needs Rust >= $rust_min: curl --proto '=https' -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal" >&2
elif ver=$(cargo --version | awk '{print $2}') && [ "$(printf '%s\n%s\n' "$rust_min" "$ver" | sort -V | head -1)" != "$rust_min" ]; then
  echo "install-deps: cargo $ver is older than the $rust_min waterlight needs: rustup update stable (or install rustup, https://rustup.rs)" >&2
fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all present (${pkgs[*]})"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! $SUDO apt-get update -qq >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
# Mesa's packages depend on each other at one exact version (libosmesa6 and libgl1-mesa-dri on
# libglapi-mesa (= version)), and Debian's archive holds only the newest point release: when
# the machine's Mesa is older, installing a missing one upgrades the installed ones with it.
# That cannot be avoided without an archive of the old release; say which ones it upgrades.
upgraded=$(apt-get -s install --no-install-recommends "${missing[@]}" 2>/dev/null | awk '/^Inst .*\[/ {print $2}' | tr '\n' ' ')
if [ -n "$upgraded" ]; then
  echo "install-deps: also upgrading ${upgraded% } to the archive's Mesa point release (its packages must match exactly)"
fi
if ! $SUDO apt-get install -y -qq --no-install-recommends -o Dpkg::Use-Pty=0 "${missing[@]}" >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
grep -E '^Setting up ' "$log" | sed -E 's/^Setting up ([^ ]+) \(([^)]+)\).*/install-deps: set up \1 \2/'
