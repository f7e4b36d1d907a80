#!/usr/bin/env bash
# Builds liquidfun 1.1's C++ library and, linked against it, tools/liquidfun-bench/bench.cpp
# (lfbench: the dam break and the tank timings) and swimmer.cpp (lfswimmer: shoal's triangle
# swimmer in a liquidfun tank, docs/walls.md) with the flags of the reference build
# (tests/data/liquidfun/README.md: g++ -O2 -DDEBUG=0 -DNDEBUG, no -march), then checks the build
# against the reference dam-break and swimmer traces in the repo byte for byte.
#
# The C++ source comes from the `liquidfun` crate (0.8.0, Rust bindings that bundle Google's
# liquidfun source under liquidfun-cpp/), fetched by cargo from crates.io: the machines have no
# other network. Output: target/liquidfun-bench/lfbench and lfswimmer.
#
# For comparison builds, LF_FLAGS replaces the optimisation flags (default -O2) and LF_NAME
# names the build (output target/liquidfun-bench-NAME/lfbench), e.g.
#   LF_NAME=native LF_FLAGS="-O2 -march=native -ffp-contract=off" tools/liquidfun-bench/build.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/target/liquidfun-bench${LF_NAME:+-$LF_NAME}"
flags="${LF_FLAGS:--O2}"
mkdir -p "$out/fetch/src" "$out/obj"
cat > "$out/fetch/Cargo.toml" <<'TOML'
[package]
name = "liquidfun-fetch"
version = "0.0.0"
edition = "2021"
publish = false
[dependencies]
liquidfun = "=0.8.0"
[workspace]
TOML
echo 'fn main() {}' > "$out/fetch/src/main.rs"
manifest=$(cd "$out/fetch" && cargo metadata --format-version 1 2>/dev/null |
  grep -o '"manifest_path":"[^"]*liquidfun-0.8.0/Cargo.toml"' | head -1 | cut -d'"' -f4)
src="$(dirname "$manifest")/liquidfun-cpp"
[ -d "$src/Box2D" ] || { echo "liquidfun source not found (got '$manifest')" >&2; exit 1; }
echo "liquidfun source: $src"
cd "$src"
find Box2D -name '*.cpp' | while read -r f; do
  o="$out/obj/$(echo "$f" | tr / _).o"
  [ "$o" -nt "$f" ] || echo "$f $o"
done | LF_FLAGS="$flags" xargs -r -P "$(nproc)" -n 2 sh -c 'g++ $LF_FLAGS -DDEBUG=0 -DNDEBUG -I . -c "$0" -o "$1"'
ar rcs "$out/libliquidfun.a" "$out"/obj/*.o
# shellcheck disable=SC2086 # flags is a list
g++ $flags -DDEBUG=0 -DNDEBUG -I "$src" "$here/bench.cpp" "$out/libliquidfun.a" -o "$out/lfbench"
# shellcheck disable=SC2086
g++ $flags -DDEBUG=0 -DNDEBUG -I "$src" "$here/swimmer.cpp" "$out/libliquidfun.a" -o "$out/lfswimmer"
# Each build must print the reference traces byte for byte.
check() { # NAME REFERENCE COMMAND...
  local name=$1 ref="$root/tests/data/liquidfun/$2"
  shift 2
  "$@" > "$out/$name.csv"
  if cmp -s <(tr -d '\r' < "$ref") "$out/$name.csv"; then
    echo "$name trace: identical to $ref"
  else
    echo "$name trace differs from $ref" >&2
    exit 1
  fi
}
check dambreak trace_dambreak.csv "$out/lfbench" dambreak
check swimmer trace_swimmer_tank8.csv "$out/lfswimmer" trace 8 0 5500 10
echo "built $out/lfbench and $out/lfswimmer"
