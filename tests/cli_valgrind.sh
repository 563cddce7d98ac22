#!/bin/bash
# Memcheck on the command-line tool (issue 4): a short run, bad inputs
# (exit 2) and a failed analysis (exit 1) leak nothing and touch no
# uninitialised or freed memory. valgrind's exit status 9 marks an error or
# a definite/possible leak. Skipped without valgrind, and in a sanitizer
# build (valgrind cannot run AddressSanitizer binaries).
set -u
: "${RQ_CLI:?RQ_CLI must name the built railquake binary}"
if ! command -v valgrind >/dev/null 2>&1; then
    echo "SKIP: valgrind not installed (Debian package valgrind)"
    exit 77
fi
if [ "${RQ_SANITIZE:-OFF}" = ON ] || ldd "$RQ_CLI" 2>/dev/null | grep -q 'libasan'; then
    echo "SKIP: sanitizer build; valgrind cannot run AddressSanitizer binaries"
    exit 77
fi
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

# NAME EXPECTED_STATUS ARGS...: run under memcheck.
check() {
    local name=$1 want=$2
    shift 2
    valgrind -q --leak-check=full --show-leak-kinds=definite,possible \
        --errors-for-leak-kinds=definite,possible --error-exitcode=9 \
        --log-file="$tmp/$name.vg" "$RQ_CLI" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
    local rc=$?
    if [ $rc -eq 9 ] || [ -s "$tmp/$name.vg" ]; then
        cat "$tmp/$name.vg" >&2
        fail "$name: valgrind reported errors or leaks (exit $rc)"
    fi
    [ $rc -eq "$want" ] || fail "$name: exit $rc, expected $want (stderr: $(cat "$tmp/$name.err"))"
    echo "ok: $name (exit $rc, no leaks, no errors)"
}

check run_json 0 run --set motion.duration=3s --json
grep -q '"railquake"' "$tmp/run_json.out" || fail "run_json: no JSON result on stdout"

# Bad input, found at each stage: a value on the command line, a key in an
# input file, a record file's content, a missing record file.
check bad_set 2 run --set contact.gap=1m --set motion.duration=3s
printf '[rail]\nspacng = 3 m\n' >"$tmp/bad.ini"
check bad_ini 2 run "$tmp/bad.ini"
printf 'PEER\nSTATION\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    5, DT= .0100 SEC\n0.1 0.2 0.3\n' >"$tmp/short.AT2"
printf '[motion]\nx = short.AT2\nduration = 3 s\n' >"$tmp/trunc.ini"
check bad_record 2 run "$tmp/trunc.ini"
check missing_record 2 run --set motion.x="$tmp/nosuch.AT2"

# A failed analysis (the event guard trips) frees what it built.
check failed_run 1 run --set motion.duration=1s --set analysis.max_events=1 --quiet

# The database readers: a chart database (made without valgrind) read
# back in every format, and cut short (refused, exit 2).
printf '[A]\nx = synthetic\ny = synthetic\n' >"$tmp/one.suite"
"$RQ_CLI" chart --suite "$tmp/one.suite" --set motion.duration=0.5s --spacing 8,10 --periods 1 --envelope 1 \
    --db "$tmp/c.db" -q >/dev/null 2>&1
check results_chart 0 results "$tmp/c.db" --format json
check results_points 0 results "$tmp/c.db" --points
head -c 3000 "$tmp/c.db" >"$tmp/cut.db"
check results_cut 2 results "$tmp/cut.db"
echo "ok"
