#!/usr/bin/env bash
# Installs what `DHG_PLATFORMS=linux64,win64,linux-aarch64 cargo build --release`, the
# Wine test and the qemu test need, skipping what is there (docs/platforms.md):
#   apt: gcc-mingw-w64-x86-64 (with its binutils), wine + wine64; for aarch64
#        gcc-aarch64-linux-gnu (with its binutils: strip, objdump), libc6-arm64-cross
#        (the glibc the C host runs on under qemu) and qemu-user (qemu-aarch64)
#   rustup: the x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu targets
#   crates.io: cargo-zigbuild (pinned) into ~/.cargo/bin
#   PyPI: ziglang (scripts/requirements-zig.txt) into <target dir>/pyenv-zig
# Needs root (or sudo) for apt. The target dir is CARGO_TARGET_DIR or ./target.
set -euo pipefail
cd "$(dirname "$0")/.."
CARGO_ZIGBUILD_VERSION=0.25.0   # also in modelDescription/build/platforms.rs
target="${CARGO_TARGET_DIR:-target}"

need=()
command -v x86_64-w64-mingw32-gcc >/dev/null || need+=(gcc-mingw-w64-x86-64)
command -v x86_64-w64-mingw32-strip >/dev/null || need+=(binutils-mingw-w64-x86-64)
command -v wine >/dev/null || need+=(wine wine64)
command -v strip >/dev/null || need+=(binutils)
command -v cc >/dev/null || need+=(gcc)
command -v aarch64-linux-gnu-gcc >/dev/null || need+=(gcc-aarch64-linux-gnu)
[[ -e /usr/aarch64-linux-gnu/lib/libc.so.6 ]] || need+=(libc6-arm64-cross)
command -v qemu-aarch64 >/dev/null || need+=(qemu-user)
if ((${#need[@]})); then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  $SUDO apt-get update -y
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y "${need[@]}"
fi

for triple in x86_64-pc-windows-gnu aarch64-unknown-linux-gnu; do
  rustup target list --installed | grep -qx "$triple" || rustup target add "$triple"
done

if [[ "$(cargo-zigbuild --version 2>/dev/null)" != "cargo-zigbuild $CARGO_ZIGBUILD_VERSION" ]]; then
  cargo install cargo-zigbuild --locked --version "$CARGO_ZIGBUILD_VERSION"
fi

zigenv="$target/pyenv-zig"
stamp="$zigenv/requirements.stamp"
if ! cmp -s scripts/requirements-zig.txt "$stamp" || ! "$zigenv/bin/python" -m ziglang version >/dev/null 2>&1; then
  python3 -m venv --clear "$zigenv"
  "$zigenv/bin/pip" install --disable-pip-version-check --quiet -r scripts/requirements-zig.txt
  cp scripts/requirements-zig.txt "$stamp"
fi
echo "platform tools: mingw-w64 $(x86_64-w64-mingw32-gcc -dumpversion), $(wine --version 2>/dev/null)," \
  "aarch64-linux-gnu-gcc $(aarch64-linux-gnu-gcc -dumpversion), $(qemu-aarch64 --version | head -n1)," \
  "$(cargo-zigbuild --version), zig $("$zigenv/bin/python" -m ziglang version)"
