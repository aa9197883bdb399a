#!/bin/bash
# Line, branch and function coverage of each fuzz target's own sources, from replaying its
# corpus (fuzz/corpus/<target>) through a clang build with -fprofile-instr-generate
# -fcoverage-mapping. `make fuzz-coverage` runs it; usage: fuzz/coverage.sh BUILD_DIR
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: fuzz/coverage.sh BUILD_DIR}
profiles=$(mktemp -d)
trap 'rm -rf "$profiles"' EXIT
declare -A files=(
  [scene]="core/io/sceneio.cpp core/io/jsonsupport.cpp core/model/validation.cpp"
  [mtl]="core/io/mtl.cpp"
  [material_preset]="core/io/presetio.cpp core/io/jsonsupport.cpp"
  [light_preset]="core/io/presetio.cpp core/io/jsonsupport.cpp"
  [model_precheck]="core/io/modelimport.cpp"
  [model_import]="core/io/modelimport.cpp core/io/assimp/assimpmodule.cpp"
)
for t in scene mtl material_preset light_preset model_precheck model_import; do
  LLVM_PROFILE_FILE="$profiles/$t-%m.profraw" "$build/bin/fuzz_replay_$t" "$src/fuzz/corpus/$t" >/dev/null 2>&1
  llvm-profdata-14 merge -o "$profiles/$t.profdata" "$profiles/$t"-*.profraw
  objects=("$build/bin/fuzz_replay_$t")
  # model_import reaches Assimp through the phong_assimp run-time module: count its lines too.
  [ "$t" = model_import ] && objects+=(-object "$build/lib/libphong_assimp.so")
  echo "$t ($(ls "$src/fuzz/corpus/$t" | wc -l) inputs)"
  report=$(llvm-cov-14 report "${objects[@]}" -instr-profile="$profiles/$t.profdata")
  for f in ${files[$t]}; do
    # Columns: file, regions, missed, %, functions, missed, %, lines, missed, %, branches, missed, %
    grep -m1 "^$f " <<<"$report" | awk '{printf "  %-32s lines %5.1f%% of %4d   branches %5.1f%% of %4d   functions %d of %d\n",
      $1, 100*($8-$9)/$8, $8, ($11>0 ? 100*($11-$12)/$11 : 0), $11, $5-$6, $5}'
  done
done
