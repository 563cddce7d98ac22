# Sourced by command tests (tests/cli_*.sh): the tool, python3 (skip, 77,
# without it), fail(), and a temporary working directory removed at exit
# with any background job still running killed.
: "${RQ_CLI:?RQ_CLI must name the built railquake binary}"
R=$RQ_CLI
# The system python3 when there is one: a version manager's shim costs
# 0.3 s a call.
PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
command -v "$PY" >/dev/null || { echo "SKIP: python3 not found"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
tmp=$(mktemp -d) || exit 1
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
