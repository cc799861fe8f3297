#!/usr/bin/env bash
# scripts/apt-lock.sh against a fake apt-get whose lock is held for its first two calls: the
# wait succeeds within its bound, gives up (with the lock's exit status) past it, and other
# failures are not retried.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
FAKE="$(mktemp -d)"
trap 'rm -rf "$FAKE"' EXIT
cat > "$FAKE/apt-get" <<'FAKE_EOF'
#!/bin/bash
dir="$(dirname "$0")"
n=$(cat "$dir/count" 2>/dev/null || echo 0); echo $((n + 1)) > "$dir/count"
if [ "$1 $2" != "-o DPkg::Lock::Timeout=$EXPECT_TIMEOUT" ]; then echo "no lock timeout passed: $*" >&2; exit 3; fi
if [ "${FAIL_OTHER:-0}" = 1 ]; then echo "E: Unable to locate package nope" >&2; exit 100; fi
if [ "$n" -lt 2 ]; then echo "E: Could not get lock /var/lib/apt/lists/lock. It is held by process 1 (unattended-upgr)" >&2; exit 100; fi
echo "ran"
FAKE_EOF
chmod +x "$FAKE/apt-get"
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { PATH="$FAKE:$PATH" ENVY_APT_LOCK_POLL=0 bash -c ". '$ROOT/scripts/apt-lock.sh'; apt_get update" 2>"$FAKE/err"; }

rm -f "$FAKE/count"
out=$(EXPECT_TIMEOUT=300 run) || fail "the wait did not succeed: $(cat "$FAKE/err")"
[ "$out" = ran ] || fail "unexpected output '$out'"
[ "$(cat "$FAKE/count")" = 3 ] || fail "expected 3 calls, got $(cat "$FAKE/count")"
grep -q "waiting for it (up to 300 s)" "$FAKE/err" || fail "no waiting message: $(cat "$FAKE/err")"

rm -f "$FAKE/count"
ENVY_APT_LOCK_TIMEOUT=0 EXPECT_TIMEOUT=0 run; rc=$?
[ "$rc" = 100 ] || fail "past the bound: expected apt-get's 100, got $rc"
grep -q "still holds the lock after 0 s; giving up" "$FAKE/err" || fail "no giving-up message: $(cat "$FAKE/err")"

rm -f "$FAKE/count"
FAIL_OTHER=1 EXPECT_TIMEOUT=300 run; rc=$?
[ "$rc" = 100 ] && [ "$(cat "$FAKE/count")" = 1 ] || fail "another failure was retried (rc $rc, $(cat "$FAKE/count") calls)"
echo "apt lock wait: ok"
