# Sourced by the bad-config scripts (tests/convergence/check_bad_configs.sh,
# tests/experiment/check_bad_trajectory_configs.sh). Needs $dircon, $base
# (the good config) and $tmp (a scratch directory, emptied here).
#   expect <name> <sed expression> <text> [tier]
#     writes $tmp/<name>.yaml (the sed expression applied to $base) and
#     runs it: it must stop with exit 1, a message containing <text> and no
#     results directory.
#   expect_listed_invalid
#     `dircon list $tmp` must call every config written INVALID (it
#     validates every tier as `dircon run` does).
# Then `exit $(bad_config_verdict)`.
rm -rf "$tmp" && mkdir -p "$tmp"
failures=0
expect() {
  local name=$1 edit=$2 want=$3 tier=${4:-quick}
  sed -e "$edit" "$base" > "$tmp/$name.yaml"
  if cmp -s "$base" "$tmp/$name.yaml"; then
    echo "FAIL $name: the edit '$edit' changed nothing"; failures=$((failures + 1)); return
  fi
  out=$("$dircon" run "$tmp/$name.yaml" --tier "$tier" --out "$tmp/out" 2>&1)
  code=$?
  if [ $code -ne 1 ] || ! grep -qF -- "$want" <<<"$out" || [ -e "$tmp/out/$name" ]; then
    echo "FAIL $name: exit $code, wanted message containing '$want', got:"; echo "$out" | tail -3
    failures=$((failures + 1))
  else
    echo "ok   $name: $(grep -F -- "$want" <<<"$out" | head -1)"
  fi
}
expect_listed_invalid() {
  local listing name
  listing=$("$dircon" list "$tmp" --results "$tmp/out" 2>&1)
  for f in "$tmp"/*.yaml; do
    name=$(basename "$f")
    if grep -qF -- "  $name: INVALID: " <<<"$listing"; then
      echo "ok   dircon list: $name INVALID"
    else
      echo "FAIL dircon list: $name not INVALID:"; grep -F -- "  $name" <<<"$listing"
      failures=$((failures + 1))
    fi
  done
}
bad_config_verdict() {
  echo "$failures bad-config case(s) failed" >&2
  echo $((failures > 0))
}
