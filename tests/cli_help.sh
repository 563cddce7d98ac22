#!/bin/bash
# railquake --help and railquake COMMAND --help describe the commands and
# their options, on stdout, with exit status 0; no arguments is a usage error.
set -u
: "${RQ_CLI:?RQ_CLI must name the built railquake binary}"
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

expect_help() { # NAME ARGS... : exit 0, non-empty stdout, empty stderr
    local name=$1; shift
    "$RQ_CLI" "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    [ $rc -eq 0 ] || fail "railquake $* exited $rc"
    [ -s "$tmp/out" ] || fail "railquake $* printed nothing"
    [ ! -s "$tmp/err" ] || fail "railquake $* wrote to stderr: $(cat "$tmp/err")"
    cp "$tmp/out" "$tmp/$name"
}
mentions() { # FILE WORD...
    local f=$1; shift
    for w in "$@"; do grep -q -e "$w" "$tmp/$f" || fail "$f help does not mention '$w'"; done
}

expect_help main --help
mentions main run params spectrum --version Usage
expect_help main_h -h
cmp -s "$tmp/main" "$tmp/main_h" || fail "-h differs from --help"

expect_help run run --help
mentions run --set --json --history --plot --quiet INPUT.ini "Exit status"
expect_help run_h help run
cmp -s "$tmp/run" "$tmp/run_h" || fail "'railquake help run' differs from 'railquake run --help'"

expect_help params params --help
mentions params --ini

expect_help spectrum spectrum --help

expect_help paper paper --help
mentions paper --out --records --threads --quick --quiet "Exit status"
mentions main paper

"$RQ_CLI" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] || fail "railquake without a command exited $rc, expected 2"
grep -q Usage "$tmp/err" || fail "railquake without a command printed no usage on stderr"
echo "ok"
