#!/usr/bin/env bash
# Checks the rtr command line contract: --help lists subcommands, --version names the git revision,
# usage errors exit 2, failures exit 1 with the message on stderr.
set -u
rtr=$1
. "$(dirname "${BASH_SOURCE[0]}")/cli_checks.sh"
out=$("$rtr" --help); check "--help" 0 $?
grep -q "run" <<<"$out" || { echo "FAIL: --help does not list 'run'"; fail=1; }
out=$("$rtr" --version); check "--version" 0 $?
grep -Eq "^rtr [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]+" <<<"$out" || { echo "FAIL: --version printed '$out'"; fail=1; }
"$rtr" >/dev/null 2>&1; check "no subcommand" 2 $?
"$rtr" --bogus-flag >/dev/null 2>&1; check "unknown flag" 2 $?
err=$("$rtr" run /nonexistent/scenario.yaml 2>&1 >/dev/null); check "missing scenario" 1 $?
grep -q "/nonexistent/scenario.yaml: scenario file not found" <<<"$err" || { echo "FAIL: message was '$err'"; fail=1; }
exit $fail
