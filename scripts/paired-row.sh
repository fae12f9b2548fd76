# Sourced by the docs scripts: one markdown row of a paired comparison of two eval runs.
#   paired_row LABEL BUILDINGS EPISODES A_NAME B_NAME "A's eval args" "B's eval args"
# Runs both (15 steps, seed 0) into $work/pa and $work/pb and prints
#   | LABEL | `A_NAME` | `B_NAME` | episodes in both | SR A | SR B | **B − A** | 95 % interval |
# from `toponav diff`'s last line (episodes resampled with their instructions, 2,000 draws).
# Needs $B (the toponav binary) and $work (a scratch folder). The args strings are word-split.
paired_header='| episodes | A | B | episodes in both | SR A | SR B | B − A | 95 % interval |
|---|---|---|---|---|---|---|---|'
paired_row() {
  local label=$1 b=$2 e=$3 na=$4 nb=$5 aa=$6 ab=$7
  local -
  set -f  # split the args strings on spaces only: specs like P*,M are not file patterns
  # shellcheck disable=SC2086  # the args strings are meant to split
  $B eval --buildings "$b" --episodes "$e" --max-steps 15 --seed 0 --quiet --out "$work/pa" $aa >/dev/null
  # shellcheck disable=SC2086
  $B eval --buildings "$b" --episodes "$e" --max-steps 15 --seed 0 --quiet --out "$work/pb" $ab >/dev/null
  $B diff "$work/pa" "$work/pb" | tail -1 | awk -v l="$label" -v a="$na" -v b="$nb" '{
    gsub(",", "", $5); gsub(",", "", $7); gsub(":", "", $16);
    printf "| %s | `%s` | `%s` | %s | %s | %s | **%s** | %s .. %s |\n", l, a, b, $21, $5, $7, $11, $14, $16 }'
}
