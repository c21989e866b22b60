#!/usr/bin/env bash
# Runs a command that must fail on bad input, in an empty temporary folder, and checks that:
# its exit status is EXPECTED (never a signal), stderr is exactly one line matching REGEX
# (grep -E, case-insensitive), and it wrote no file.
# Usage: expect_failure.sh EXPECTED REGEX COMMAND [ARGS...]
set -u
expected=$1 regex=$2
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
timeout 60 "$@" > stdout.txt 2> stderr.txt
rc=$?
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat stderr.txt; exit 1; }
[ "$rc" -eq "$expected" ] || fail "exit status $rc, expected $expected"
[ "$(wc -l < stderr.txt)" -eq 1 ] || fail "stderr has $(wc -l < stderr.txt) lines, expected 1"
grep -qiE -e "$regex" stderr.txt || fail "stderr does not match /$regex/"
left=$(ls -A | grep -v -e '^stdout.txt$' -e '^stderr.txt$')
[ -z "$left" ] || fail "files left behind: $left"
echo "ok: $(cat stderr.txt)"
