#!/bin/bash
# Inputs are defaults, then the INI file, then each --set in order (later
# wins); --check prints the resolved inputs. A bad --set is exit 2.
set -u
: "${RQ_CLI:?RQ_CLI must name the built railquake binary}"
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

printf '[contact]\ngap = 1 mm\nfriction = 0.1\n[rail]\nspacing = 10 ft\n' >"$tmp/case.ini"

"$RQ_CLI" run "$tmp/case.ini" --check >"$tmp/out" 2>"$tmp/err" || fail "--check failed: $(cat "$tmp/err")"
grep -qx 'gap = 0.001 m' "$tmp/out" || fail "INI gap not applied: $(grep gap "$tmp/out")"
grep -qx 'spacing = 3.048 m' "$tmp/out" || fail "INI spacing 10 ft not applied"

"$RQ_CLI" run "$tmp/case.ini" --set contact.gap=2mm --set 'contact.friction = 0.2' -s rail.spacing=3 \
    --set=travel.velocity=500fpm --check >"$tmp/out" 2>"$tmp/err" || fail "--set run failed: $(cat "$tmp/err")"
grep -qx 'gap = 0.002 m' "$tmp/out" || fail "--set contact.gap did not override the INI"
grep -qx 'friction = 0.2' "$tmp/out" || fail "--set contact.friction did not override the INI"
grep -qx 'spacing = 3 m' "$tmp/out" || fail "-s rail.spacing did not override the INI"
grep -qx 'velocity = 2.54 m/s' "$tmp/out" || fail "--set=travel.velocity=500fpm not applied"

# Later --set wins; the alias sets both periods.
"$RQ_CLI" run --set contact.gap=1mm --set contact.gap=3mm --set building.period=1s --check >"$tmp/out" ||
    fail "--set twice failed"
grep -qx 'gap = 0.003 m' "$tmp/out" || fail "the later --set did not win"
grep -qx 'period_x = 1 s' "$tmp/out" && grep -qx 'period_y = 1 s' "$tmp/out" || fail "building.period did not set both"

# The input file may come from the standard input.
printf '[rail]\nspacing = 2 m\n' | "$RQ_CLI" run - --check >"$tmp/out" 2>"$tmp/err" || fail "run - failed: $(cat "$tmp/err")"
grep -qx 'spacing = 2 m' "$tmp/out" || fail "run - did not read the standard input"

expect_bad() { # PATTERN ARGS...
    local pattern=$1; shift
    "$RQ_CLI" run "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    [ $rc -eq 2 ] || fail "run $*: exit $rc, expected 2"
    grep -q -e "$pattern" "$tmp/err" || fail "run $*: stderr lacks /$pattern/: $(cat "$tmp/err")"
    [ ! -s "$tmp/out" ] || fail "run $*: printed on stdout"
}
expect_bad "^railquake: --set: rail.spacng: .*'rail.spacing'" --set rail.spacng=3 --check
expect_bad "expected section.key=value" --set rail.spacing --check
expect_bad "contact.gap: .*length" --set contact.gap=2kg --check
expect_bad "contact.gap: .*out of range" --set contact.gap=-1mm --check
expect_bad "needs a value" --set
expect_bad "^railquake: --set: contact.friction_law: 'bogus' is not a choice" --set contact.friction_law=bogus --check
"$RQ_CLI" run --set contact.friction_law=stick_slip --check >"$tmp/out" || fail "--set contact.friction_law=stick_slip failed"
grep -qx 'friction_law = stick_slip' "$tmp/out" || fail "--set contact.friction_law=stick_slip not applied"
echo "ok"
