# Shared by the command-line test scripts (sourced): each check prints "ok: NAME" or a FAIL line
# with what differed, and sets fail=1 on a failure; the script exits with $fail at its end.
fail=0
check() { # name expected_code actual_code
  if [[ $2 != "$3" ]]; then echo "FAIL: $1: expected exit $2, got $3"; fail=1; else echo "ok: $1"; fi
}
has() { # name pattern text
  if grep -qF -- "$2" <<<"$3"; then echo "ok: $1"; else echo "FAIL: $1: no '$2' in:"; echo "$3"; fail=1; fi
}
