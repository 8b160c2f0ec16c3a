#!/usr/bin/env bash
# Builds and runs the README's quick start in a new crate whose only dependency is hexapose (by
# path), as a user who ran `cargo add hexapose` would: the example must need nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/src"
cat > "$dir/Cargo.toml" <<TOML
[package]
name = "quickstart"
version = "0.0.0"
edition = "2021"
publish = false

[dependencies]
hexapose = { path = "$root" }

[workspace]
TOML
# The first Rust block after the "## Quick start" heading.
awk '/^## Quick start/{q=1} q&&/^```rust/{b=1;next} b&&/^```/{exit} b{print}' README.md > "$dir/src/main.rs"
test -s "$dir/src/main.rs"
# Reuse the repository's lock file so the same dependency versions build, offline if cached.
cp Cargo.lock "$dir/Cargo.lock"
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}/quickstart" cargo run --quiet --manifest-path "$dir/Cargo.toml"
echo "README quick start: builds and runs with hexapose as its only dependency"
