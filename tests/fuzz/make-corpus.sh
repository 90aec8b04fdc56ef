#!/usr/bin/env bash
# Prepares the seed corpora of the fuzz targets from the shipped scenes and assets:
#   tests/fuzz/make-corpus.sh OUT     writes OUT/fuzz_scene/, OUT/fuzz_mesh/ and OUT/fuzz_cache/
# fuzz_scene: every scene under scenes/ and tests/*/data/, plus tests/fuzz/seeds/*.yaml.
# fuzz_mesh: every mesh under assets/ and tests/fuzz/seeds/, each prefixed with the byte
# that picks its format in mesh_fuzzer.cpp (the index in kFormats).
# fuzz_cache: the simulation caches tests/fuzz/seeds/*.gsc (made by `guidesim simulate
# --cache`; remake them when the cache format version changes).
set -euo pipefail
OUT=${1:?usage: make-corpus.sh OUT}
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$OUT/fuzz_scene" "$OUT/fuzz_mesh" "$OUT/fuzz_cache"
n=0
while IFS= read -r f; do
  name=${f#"$ROOT"/}; name=${name//\//_}
  cp "$f" "$OUT/fuzz_scene/seed_$name"; n=$((n + 1))
done < <(find "$ROOT/scenes" "$ROOT"/tests/*/data "$ROOT/tests/fuzz/seeds" -name '*.yaml' 2>/dev/null | sort)
m=0
formats=(obj stl ply gltf glb off)   # kFormats in mesh_fuzzer.cpp
while IFS= read -r f; do
  ext=${f##*.}; ext=${ext,,}
  for i in "${!formats[@]}"; do
    if [ "${formats[$i]}" = "$ext" ]; then
      name=${f#"$ROOT"/}; name=${name//\//_}
      { printf "\\x$(printf %02x "$i")"; cat "$f"; } >"$OUT/fuzz_mesh/seed_$name"; m=$((m + 1))
    fi
  done
done < <(find "$ROOT/assets" "$ROOT/tests/fuzz/seeds" -type f 2>/dev/null | sort)
c=0
for f in "$ROOT"/tests/fuzz/seeds/*.gsc; do
  [ -f "$f" ] || continue
  cp "$f" "$OUT/fuzz_cache/seed_$(basename "$f")"; c=$((c + 1))
done
echo "make-corpus: $n scene seeds, $m mesh seeds, $c cache seeds in $OUT" >&2
