# Shared helpers for tools/vcan-vm and tools/vm/prepare-kernel (sourced, not run).
# The caller sets PROG (its name, for messages) before sourcing.

vm_log() { echo "$PROG: $*" >&2; }
# VM_DIE_STATUS: the exit status for fatal errors (vcan-vm uses 125).
vm_die() { echo "$PROG: error: $*" >&2; exit "${VM_DIE_STATUS:-1}"; }

vm_is_root() { [ "$(id -u)" -eq 0 ]; }

# apt-get with the dpkg lock waited for (parallel CTest jobs may install at
# the same time) and its output kept out of the way unless it fails.
vm_apt_get() {
  local out
  if ! out=$(apt-get -o DPkg::Lock::Timeout=600 "$@" 2>&1); then
    printf '%s\n' "$out" >&2
    return 1
  fi
}

VM_APT_UPDATED=
# Run "apt-get update" at most once per invocation (for missing/stale lists).
vm_apt_update_once() {
  [ -z "$VM_APT_UPDATED" ] || return 1
  VM_APT_UPDATED=1
  vm_is_root || return 1
  vm_log "apt-get update (package lists missing or stale)"
  vm_apt_get update
}

# vm_need_packages PKG...: make sure the Debian packages are installed;
# install them as root, otherwise fail with the command to run.
vm_need_packages() {
  local missing=() p
  for p in "$@"; do
    if ! dpkg-query -W -f='${db:Status-Status}\n' "$p" 2>/dev/null | grep -qx installed; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if ! vm_is_root; then
    vm_die "missing Debian packages: ${missing[*]} (run as root: apt-get install -y ${missing[*]})"
  fi
  vm_log "installing missing packages: ${missing[*]}"
  if ! vm_apt_get install -y --no-install-recommends "${missing[@]}"; then
    vm_apt_update_once || true
    vm_apt_get install -y --no-install-recommends "${missing[@]}" \
      || vm_die "apt-get install ${missing[*]} failed"
  fi
}

# Default cache directory (downloaded kernel package, initramfs).
vm_default_cache() {
  echo "${ILC_VM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ilc-servo/vm}"
}
