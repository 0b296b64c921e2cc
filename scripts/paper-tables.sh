#!/usr/bin/env bash
# Reproduces the layout of the paper's Tables 1, 2 and 5 with lcl on a fusion case, our numbers
# beside the paper's (NCLT 2012-03-31 with SGLoc and PIN-SLAM; that run is not public, so the
# cases differ: the point is the relative behaviour). One command per table:
#   scripts/paper-tables.sh 1 [CASE_DIR]     dense fusion          (paper Table 1)
#   scripts/paper-tables.sh 2 [CASE_DIR]     every N frames        (paper Table 2)
#   scripts/paper-tables.sh 5 [CASE_DIR]     turning key frames    (paper Tables 4-5)
# CASE_DIR holds gt.tum, slam.tum and scr.tum (default ../shared/data/cases/kitti00_sgloc).
# Extra lcl fuse options can be given in LCL_FUSE_ARGS (e.g. "--anchor gt-first --no-gate").
set -euo pipefail

table=${1:?usage: scripts/paper-tables.sh 1|2|5 [CASE_DIR]}
case_dir=${2:-../shared/data/cases/kitti00_sgloc}
lcl=${LCL:-build/bin/lcl}
out=${OUT:-out/paper-tables}
extra=${LCL_FUSE_ARGS:-}
mkdir -p "$out"

for f in gt.tum slam.tum scr.tum; do
  [ -f "$case_dir/$f" ] || { echo "paper-tables: $case_dir/$f is missing" >&2; exit 1; }
done
[ -x "$lcl" ] || { echo "paper-tables: $lcl not built (run make build)" >&2; exit 1; }

# fuse NAME [lcl fuse options...]: runs one configuration into $out/NAME.
fuse() {
  local name=$1
  shift
  # shellcheck disable=SC2086
  "$lcl" fuse --slam "$case_dir/slam.tum" --scr "$case_dir/scr.tum" --gt "$case_dir/gt.tum" \
    --out "$out/$name" "$@" $extra > "$out/$name.log" 2>&1 ||
    { cat "$out/$name.log" >&2; exit 1; }
}

# value NAME OBJECT KEY: a number from $out/NAME/metrics.json (OBJECT "" for top-level keys).
value() {
  local file="$out/$1/metrics.json"
  if [ -z "$2" ]; then
    sed -n "s/^  \"$3\": \([-0-9.e+]*\),*$/\1/p" "$file"
  else
    sed -n "/^  \"$2\": {/,/^  }/s/^    \"$3\": \([-0-9.e+]*\),*$/\1/p" "$file"
  fi
}

fmt() { printf "%.${2:-3}f" "$1"; }

case $table in
  1)
    fuse dense --strategy dense
    echo "Table 1 (dense). Case: $case_dir. Paper: NCLT, SGLoc + PIN-SLAM."
    echo
    echo "| method | ATE | ARE | ATE/100m | ARE/100m | end point | paper ATE | paper ARE | paper ATE/100m | paper ARE/100m | paper end point |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    row() {
      echo "| $1 | $(fmt "$(value dense "$2" ate_m)") m | $(fmt "$(value dense "$2" are_deg)")° |" \
        "$(fmt "$(value dense "$2" rte_pct_100m)") % | $(fmt "$(value dense "$2" rre_deg_100m)")° |" \
        "$(fmt "$(value dense "$2" end_point_m)") m | $3 |"
    }
    row "SCR (SGLoc)" scr "1.706 m | 4.018° | – | – | –"
    row "SLAM (PIN-SLAM)" slam "– | – | 1.831 | 1.183° | 16.129 m"
    row "Loosely coupled (lcl)" fused "1.976 m | 3.346° | 2.233 | 1.407° | 2.900 m"
    echo
    echo "SCR priors inserted: $(value dense "" scr_priors_inserted) of $(value dense "" frames) frames;" \
      "time $(fmt "$(value dense timing total_s)") s."
    ;;
  2)
    echo "Table 2 (every N frames + window-mean refinement). Case: $case_dir. Paper: NCLT."
    echo
    echo "| N | SCR queries | priors used M | ATE | ARE | paper M | paper ATE | paper ARE |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
    paper=("262 | 2.496 m | 3.011°" "52 | 4.321 m | 3.224°" "26 | 8.327 m | 2.893°")
    i=0
    for n in 100 500 1000; do
      fuse "interval$n" --strategy interval --interval "$n"
      echo "| $n | $(value "interval$n" "" scr_queries) | $(value "interval$n" "" scr_priors_final) |" \
        "$(fmt "$(value "interval$n" fused ate_m)") m | $(fmt "$(value "interval$n" fused are_deg)")° | ${paper[$i]} |"
      i=$((i + 1))
    done
    echo
    echo "SLAM-only ATE on this case: $(fmt "$(value interval100 slam ate_m)") m."
    ;;
  5)
    echo "Tables 4-5 (turning key frames, Table 3 configurations). Case: $case_dir. Paper: NCLT."
    echo
    echo "| keyframe_win_len / angle_thresh_rad / post_turn_skip_frames | SCR queries | priors after refinement | ATE | ARE | paper after refinement | paper ATE | paper ARE |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
    i=0
    paper=("64 | 5.578 m | 3.391°" "93 | 3.588 m | 3.343°")
    for cfg in "30 1.0 100" "25 0.75 100"; do
      read -r win thresh skip <<< "$cfg"
      yaml="$out/turning_${win}.yaml"
      printf 'strategy: turning\nturning:\n  keyframe_win_len: %s\n  angle_thresh_rad: %s\n  post_turn_skip_frames: %s\n' \
        "$win" "$thresh" "$skip" > "$yaml"
      fuse "turning$win" --config "$yaml"
      echo "| $win / $thresh / $skip | $(value "turning$win" "" scr_queries) | $(value "turning$win" "" scr_priors_final) |" \
        "$(fmt "$(value "turning$win" fused ate_m)") m | $(fmt "$(value "turning$win" fused are_deg)")° | ${paper[$i]} |"
      i=$((i + 1))
    done
    echo
    echo "SLAM-only ATE on this case: $(fmt "$(value turning30 slam ate_m)") m; frames: $(value turning30 "" frames)."
    ;;
  *)
    echo "paper-tables: table must be 1, 2 or 5" >&2
    exit 2
    ;;
esac
