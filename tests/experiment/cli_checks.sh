# Sourced by the CLI check scripts (check_inspect.sh, check_kinematics.sh):
# `run <want status> <args>...` runs `$dircon $verb <args>`, prints it and
# sets $text; `expect <text> <needle>...` checks each needle is in it; both
# set fail=1 on a miss.
fail=0
expect() {  # expect <text> <needle>...
  local text=$1; shift
  for n in "$@"; do
    if ! grep -qF -- "$n" <<<"$text"; then echo "FAIL: output lacks '$n'"; fail=1; fi
  done
}
run() {  # run <want status> <args>...: sets $text
  local want=$1; shift
  text=$("$dircon" "$verb" "$@" 2>&1); local rc=$?
  echo "--- dircon $verb $* (exit $rc)"; echo "$text"
  if [ "$rc" != "$want" ]; then echo "FAIL: exit status $rc, expected $want"; fail=1; fi
}
