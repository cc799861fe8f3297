# Sourced by setup.sh and fetch-samples.sh: apt-get that waits, within a bound, for another
# package manager (a fresh machine often runs unattended-upgrades at boot) instead of failing
# at once on its lock. ENVY_APT_LOCK_TIMEOUT sets the bound in seconds (default 300).
APT_LOCK_TIMEOUT="${ENVY_APT_LOCK_TIMEOUT:-300}"

# apt_get ARGS... : apt-get ARGS with dpkg's own lock wait (DPkg::Lock::Timeout, for install),
# retried while another process holds a lock that option does not cover (the package lists'
# during `apt-get update`), until APT_LOCK_TIMEOUT seconds have passed. Prefix the command
# (sudo, env …) with APT_GET_PREFIX.
apt_get() {
  local start now err rc said=0
  start=$(date +%s)
  err="$(mktemp)"
  while :; do
    rc=0
    ${APT_GET_PREFIX:-} apt-get -o DPkg::Lock::Timeout="$APT_LOCK_TIMEOUT" "$@" 2>"$err" || rc=$?
    cat "$err" >&2
    if [ "$rc" -eq 0 ]; then rm -f "$err"; return 0; fi
    if ! grep -qiE "could not get lock|unable to lock|is another process using it" "$err"; then
      rm -f "$err"; return "$rc"
    fi
    now=$(date +%s)
    if [ $((now - start)) -ge "$APT_LOCK_TIMEOUT" ]; then
      echo "apt: another package manager still holds the lock after ${APT_LOCK_TIMEOUT} s; giving up (set ENVY_APT_LOCK_TIMEOUT to wait longer)" >&2
      rm -f "$err"; return "$rc"
    fi
    if [ "$said" -eq 0 ]; then
      echo "apt: another package manager holds the lock; waiting for it (up to ${APT_LOCK_TIMEOUT} s)" >&2
      said=1
    fi
    sleep "${ENVY_APT_LOCK_POLL:-5}"
  done
}
