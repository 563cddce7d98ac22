#!/bin/bash
# railquake sweep and railquake results (issue 3): outputs, the study
# database, resume after kill -9 (several times) and SIGTERM with results
# equal to an uninterrupted run's, foreign files refused unchanged, bad
# specs, failed cases, the progress line only on a terminal. Short motions
# (2-3 s of the synthetic pair: a few ms per analysis).
set -u
. "$(dirname "$0")/testlib.sh"

# Cases finished in a study database (0 if it cannot be read yet).
done_cases() {
    local n
    n=$("$R" results "$1" --format csv 2>/dev/null | grep -c '^[0-9]')
    echo "${n:-0}"
}

# `railquake results --format csv` without the timing columns.
untimed() {
    "$R" results "$1" --format csv | "$PY" -c '
import csv, sys
rows = [l for l in sys.stdin if not l.startswith("#")]
r = list(csv.reader(rows))
drop = [i for i, h in enumerate(r[0]) if h.startswith("cpu_seconds") or h == "finished_at"]
for row in r:
    print(",".join(v for i, v in enumerate(row) if i not in drop))
'
}

# ---- a small sweep: table, CSV, chart, JSON, database -------------------------------
"$R" sweep --set motion.duration=2s --vary travel.velocity=0:2:1m/s --vary contact.gap=0,2mm \
    --csv grid.csv --plot grid.svg >out 2>err
rc=$?
[ $rc -eq 0 ] || fail "sweep exited $rc: $(cat err)"
[ ! -s err ] || fail "sweep wrote on stderr with stderr not a terminal: $(cat err)"
[ -f railquake-sweep.db ] || fail "no default database railquake-sweep.db"
grep -q '6 cases (1 analysis each): 6 run' out || fail "summary line missing: $(tail -1 out)"
grep -q '^ *5  2 m/s  *0.002 m  *done' out || fail "table lacks case 5: $(cat out)"
[ -s grid.csv ] || fail "no CSV"
ls -A | grep -q '^\.grid' && fail "temporary files left behind: $(ls -A)"
header=$(grep -v '^#' grid.csv | head -1)
case "$header" in "case_index,travel.velocity [m/s],contact.gap [m],status,stress_T [Pa],"*) ;;
    *) fail "CSV header: $header" ;; esac
[ "$(grep -vc '^#' grid.csv)" -eq 7 ] || fail "CSV should have a header and 6 rows"
grep -q '^# *contact.damping = 0.02$' grid.csv || fail "CSV does not echo the base inputs"
"$R" results railquake-sweep.db --format csv >results.csv || fail "results --format csv failed"
cmp -s grid.csv results.csv || fail "sweep --csv and results --format csv differ: $(diff grid.csv results.csv | head)"
if command -v gnuplot >/dev/null; then
    grep -q '<svg' grid.svg || fail "no SVG chart"
fi
"$R" results railquake-sweep.db --format json >r.json || fail "results --format json failed"
"$PY" - <<'EOF' || fail "results JSON"
import json
d = json.load(open("r.json"))
assert d["study"]["cases"] == 6 and d["study"]["finished"] == 6, d["study"]
assert d["study"]["varied_keys"] == ["travel.velocity", "contact.gap"]
c = d["cases"][5]
assert c["varied"] == {"travel.velocity": 2, "contact.gap": 0.002}, c["varied"]
assert c["status"] == "done" and c["error"] is None
assert c["peaks"]["stress_max"]["value"] > 1e6
assert len(c["input_hash"]) == 64
EOF
"$R" results railquake-sweep.db >table || fail "results (table) failed"
grep -q '6 of 6 cases finished' table || fail "results table: $(head -2 table)"

# The inputs a case stored are an input file for `railquake run` giving its peaks.
"$PY" - <<'EOF' || fail "cannot read case 3's inputs"
import sqlite3
c = sqlite3.connect("file:railquake-sweep.db?mode=ro", uri=True)
inputs, stress = c.execute("select inputs, stress_max from cases where case_index = 3").fetchone()
open("case3.ini", "w").write(inputs)
open("case3.stress", "w").write(repr(stress))
EOF
"$R" run case3.ini --json >case3.json || fail "run case3.ini failed"
"$PY" -c '
import json
want = float(open("case3.stress").read())
got = json.load(open("case3.json"))["peaks"]["stress_max"]
assert got == want, (got, want)' || fail "case 3 rerun from its inputs gives another stress_max"

# Run again: everything resumed, nothing run.
"$R" sweep --set motion.duration=2s --vary travel.velocity=0:2:1m/s --vary contact.gap=0,2mm >out2 2>&1 ||
    fail "second run failed: $(cat out2)"
grep -q '0 run in .* 6 resumed' out2 || fail "second run did not resume everything: $(tail -1 out2)"

# ---- the default database name and the envelope ---------------------------------------
printf '[motion]\nduration = 2 s\n[contact]\ngap = 1 mm\n' >case.ini
"$R" sweep case.ini --vary travel.velocity=0,1 --envelope travel.start=4 -q || fail "sweep case.ini failed"
[ -f case.sweep.db ] || fail "default database for case.ini is not case.sweep.db: $(ls)"
"$R" results case.sweep.db --format csv | grep -v '^#' | head -1 | grep -q 'stress_max_start' ||
    fail "an envelope's CSV has no _start columns"

# ---- bad input -------------------------------------------------------------------------
"$R" sweep --vary travel.velocity=0:10:0 --db bad.db -q 2>err
rc=$?
[ $rc -eq 2 ] || fail "STEP 0: exit $rc, expected 2"
grep -q 'travel.velocity.*STEP is 0' err || fail "STEP 0 message: $(cat err)"
[ ! -e bad.db ] || fail "a bad spec created the database"
"$R" sweep --vary travel.velocity=0:10 -q 2>err
[ $? -eq 2 ] && grep -q 'travel.velocity.*FROM:TO:STEP' err || fail "two-part range: $(cat err)"
"$R" sweep --vary rail.section=12lb,13lb -q 2>err
[ $? -eq 2 ] && grep -q "rail.section.*13lb" err || fail "bad section: $(cat err)"
"$R" sweep --vary travel.velocity=0,1 --envelope travel.level=4 -q 2>err
[ $? -eq 2 ] && grep -q 'envelope' err || fail "envelope over another key: $(cat err)"
"$R" sweep --vary travel.velocity=0,1 --response stress -q 2>err
[ $? -eq 2 ] && grep -q 'stress_max' err || fail "bad --response: $(cat err)"

"$R" sweep --set motion.duration=2s --vary motion.x=synthetic,missing.AT2 --db missing.db -q 2>err
rc=$?
[ $rc -eq 2 ] && grep -q 'case 1 (motion.x = missing.AT2): missing.AT2: cannot open' err ||
    fail "a missing record: exit $rc: $(cat err)"
[ ! -e missing.db ] || fail "a study stopped by bad input before its first case left its database"

# ---- a failed case is kept, the study goes on, exit 1 ------------------------------------
"$R" sweep --set motion.duration=2s --vary analysis.max_steps=100,10000000 --db failed.db -q 2>err
rc=$?
[ $rc -eq 1 ] || fail "a failed case: exit $rc, expected 1"
grep -q '1 of 2 cases failed' err || fail "failed-case message: $(cat err)"
"$R" results failed.db --format json | "$PY" -c '
import json, sys
c = json.load(sys.stdin)["cases"]
assert [x["status"] for x in c] == ["failed", "done"], c
assert "max_steps" in c[0]["error"] and c[0]["peaks"]["stress_max"]["value"] is None
' || fail "failed case in the database"

# ---- foreign files are refused, unchanged -------------------------------------------------
echo "not a database" >notes.txt
cp notes.txt notes.orig
"$R" sweep --set motion.duration=2s --vary travel.velocity=0,1 --db notes.txt -q 2>err
rc=$?
[ $rc -eq 2 ] || fail "a text file as --db: exit $rc, expected 2"
grep -q 'notes.txt: not a railquake study' err || fail "text file message: $(cat err)"
cmp -s notes.txt notes.orig || fail "the text file was changed"
"$PY" -c '
import sqlite3
c = sqlite3.connect("other.sqlite"); c.execute("create table cases (x)"); c.execute("insert into cases values (1)"); c.commit()'
cp other.sqlite other.orig
"$R" sweep --set motion.duration=2s --vary travel.velocity=0,1 --db other.sqlite -q 2>err
rc=$?
[ $rc -eq 2 ] || fail "another program's SQLite file: exit $rc, expected 2"
grep -q 'not a railquake study' err || fail "other SQLite message: $(cat err)"
cmp -s other.sqlite other.orig || fail "the other SQLite file was changed"
ls other.sqlite-* 2>/dev/null && fail "files were made beside the other SQLite file"
"$R" results notes.txt 2>err
[ $? -eq 2 ] || fail "results of a text file should exit 2"
# Another plan on an existing study.
"$R" sweep --set motion.duration=2s --vary travel.velocity=0:3:1m/s -q 2>err
rc=$?
[ $rc -eq 2 ] && grep -q 'holds another study' err || fail "another plan: exit $rc: $(cat err)"

# ---- kill -9, several times, then resume: the results of an uninterrupted run ----------------
# 120 cases of two analyses (60 of 1 s motion in a sanitizer build, ten
# times slower), kills at about 8 %, 33 % and 67 %.
plan=(--set motion.duration=3s --vary travel.velocity=0:9.75:0.25 --vary contact.gap=0:2mm:1mm
      --envelope travel.start=2 -q)
cases=120
if [ "${RQ_SANITIZE:-OFF}" = ON ]; then
    plan=(--set motion.duration=1s --vary travel.velocity=0:9.5:0.5 --vary contact.gap=0:2mm:1mm
          --envelope travel.start=2 -q)
    cases=60
fi
"$R" sweep "${plan[@]}" --threads 2 --db ref.db || fail "reference sweep failed"
total=$(done_cases ref.db)
[ "$total" -eq $cases ] || fail "reference study has $total cases, expected $cases"
kills=0
for at in $((cases / 12)) $((cases / 3)) $((2 * cases / 3)); do
    "$R" sweep "${plan[@]}" --threads 1 --db killed.db &
    pid=$!
    for _ in $(seq 1 1000); do
        [ "$(done_cases killed.db)" -ge "$at" ] && break
        kill -0 $pid 2>/dev/null || break
        sleep 0.01
    done
    kill -9 $pid 2>/dev/null && kills=$((kills + 1))
    wait $pid 2>/dev/null
    n=$(done_cases killed.db)
    echo "killed at $n of $total cases"
    [ "$n" -lt "$total" ] || echo "note: the sweep finished before kill -9 at $at"
done
[ $kills -ge 1 ] || fail "no sweep was killed"
"$R" sweep "${plan[@]}" --threads 2 --db killed.db >/dev/null 2>err || fail "resume after kill -9 failed: $(cat err)"
untimed ref.db >ref.txt
untimed killed.db >killed.txt
[ "$(wc -l <ref.txt)" -eq $((cases + 1)) ] || fail "reference results: $(wc -l <ref.txt) lines"
cmp -s ref.txt killed.txt || fail "results after kill -9 and resume differ: $(diff ref.txt killed.txt | head -5)"
CASES=$cases "$PY" - <<'EOF' || fail "runs table after kill -9"
import sqlite3
c = sqlite3.connect("file:killed.db?mode=ro", uri=True)
n, distinct = c.execute("select count(*), count(distinct case_index * 10 + run_index) from runs").fetchone()
import os
want = 2 * int(os.environ["CASES"])
assert n == want and distinct == want, (n, distinct)
EOF

# SIGTERM (as Ctrl-C, SIGINT): a clean stop, exit 143, then resume.
"$R" sweep "${plan[@]}" --threads 1 --db term.db 2>term.err &
pid=$!
for _ in $(seq 1 1000); do
    [ "$(done_cases term.db)" -ge $((cases / 6)) ] && break
    sleep 0.01
done
kill -TERM $pid
wait $pid
rc=$?
n=$(done_cases term.db)
if [ "$n" -lt "$total" ]; then
    [ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143: $(cat term.err)"
    grep -q "interrupted: $n of $cases cases finished" term.err || fail "SIGTERM message: $(cat term.err)"
fi
"$R" sweep "${plan[@]}" --db term.db 2>err || fail "resume after SIGTERM failed: $(cat err)"
untimed term.db >term.txt
cmp -s ref.txt term.txt || fail "results after SIGTERM and resume differ"

# ---- the progress line: on a terminal only, not with --quiet ----------------------------
if command -v script >/dev/null; then
    script -qfec "$R sweep --set motion.duration=2s --vary travel.velocity=0:1:0.5 --db tty.db" /dev/null >tty.out 2>&1
    grep -q 'cases/s' tty.out || fail "no progress line on a terminal: $(cat tty.out)"
    script -qfec "$R sweep --set motion.duration=2s --vary travel.velocity=0:1:0.25 --db tty2.db -q" /dev/null >tty2.out 2>&1
    grep -q 'cases/s' tty2.out && fail "a progress line with --quiet"
fi
echo "ok: sweep, results, resume after $kills kill -9 and a SIGTERM, foreign files refused"
