#!/usr/bin/env bash
# tools/vcan-vm from a checkout reached through a symlink that lives in a
# directory the VM replaces with its own tmpfs (/tmp): the command runs in the
# caller's spelling of the current directory, and absolute paths through the
# symlink work inside the VM as they do outside.
#
# Usage: symlinked_checkout.sh SOURCE_DIR [vcan-vm options...]
set -euo pipefail
src=$(cd "$1" && pwd -P)
shift
tmp=$(mktemp -d /tmp/ilc-symlinked.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
ln -s "$src" "$tmp/checkout"
cd "$tmp/checkout"
fails=0
tools/vcan-vm "$@" -- true || { echo "FAIL: tools/vcan-vm -- true from $PWD: exit $?"; fails=$((fails + 1)); }
out=$(tools/vcan-vm "$@" -- sh -c 'echo "cwd=$PWD"; test -f "$1/README.md" && echo found' sh "$tmp/checkout") \
  || { echo "FAIL: the command through the symlinked path: exit $?"; fails=$((fails + 1)); }
grep -qx "cwd=$tmp/checkout" <<<"$out" || { echo "FAIL: the command ran in another directory: $out"; fails=$((fails + 1)); }
grep -qx found <<<"$out" || { echo "FAIL: $tmp/checkout/README.md is not reachable inside the VM: $out"; fails=$((fails + 1)); }
[ "$fails" -eq 0 ] && echo "vcan-vm from a symlinked checkout: OK"
exit $((fails > 0))
