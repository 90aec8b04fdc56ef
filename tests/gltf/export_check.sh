#!/usr/bin/env bash
# One shipped scene through guidesim export and a real glTF client (tests/gltf/CMakeLists.txt):
#   export_check.sh validate GUIDESIM SCENE OUTDIR   export .glb (whole shot) and .gltf (frames
#                                                    0..30), Khronos validator
#   export_check.sh blender  GUIDESIM SCENE OUTDIR   export .glb, simulate --csv, Blender reads
#                                                    the poses back (blender_check.py)
# Fails (exit 1) on any failure of guidesim, of the validator (an error or a warning) or of
# the Blender check; says what it runs and how long each step took.
set -euo pipefail
mode=$1 guidesim=$2 scene=$3 out=$4
here=$(cd "$(dirname "$0")" && pwd)
name=$(echo "$scene" | sed 's#^scenes/##; s#\.yaml$##; s#/#_#g')
mkdir -p "$out"
step() {  # step LABEL COMMAND...: runs it, prints its wall time
  local label=$1; shift
  local t0 t1 rc=0
  t0=$(date +%s.%N)
  "$@" || rc=$?
  t1=$(date +%s.%N)
  awk -v n="$name" -v l="$label" -v a="$t0" -v b="$t1" \
    'BEGIN { printf "%s: %s took %.2f s\n", n, l, b - a }'
  return $rc
}
case $mode in
  validate)
    step "export .glb" "$guidesim" export "$scene" -o "$out/$name.glb" -q
    # The .gltf form (the same content, its buffer a base64 data URI) on the first 31 frames:
    # the whole of Simply Implicit as .gltf is 100 MB of JSON, 2 minutes of validation.
    step "export .gltf" "$guidesim" export "$scene" -o "$out/$name.gltf" --frames :30 -q
    step "validator" node "$here/validate.mjs" "$out/$name.glb" "$out/$name.gltf"
    ;;
  blender)
    step "export .glb" "$guidesim" export "$scene" -o "$out/$name.glb" -q
    step "simulate --csv" "$guidesim" simulate "$scene" --csv "$out/$name.csv" -q
    # The scene's fps and frame count, as guidesim check prints them:
    #   "frames: 241 (0:240) at 30 fps, ..."
    line=$("$guidesim" check "$scene" 2>/dev/null | grep '^frames: ')
    count=$(echo "$line" | sed -E 's/^frames: ([0-9]+) .*/\1/')
    fps=$(echo "$line" | sed -E 's/.* at ([0-9.]+) fps.*/\1/')
    log="$out/$name.blender.log"
    status=0
    run_blender() {
      blender -b --factory-startup --python "$here/blender_check.py" -- \
        "$out/$name.glb" "$out/$name.csv" --fps "$fps" --frame-count "$count" >"$log" 2>&1
    }
    step "blender" run_blender || status=$?
    grep '^blender_check' "$log" || { echo "$name: Blender printed no result:"; tail -30 "$log"; }
    [ "$status" -eq 0 ] || { echo "$name: the Blender check failed (exit $status), log $log"; exit 1; }
    ;;
  *)
    echo "export_check.sh: unknown mode '$mode' (validate or blender)" >&2
    exit 2
    ;;
esac
