#!/usr/bin/env bash
# Every program of tools/ treats its command line the same way:
#   --help      prints a text that starts with "usage: NAME" on stdout, exit 0;
#   --bogus     (an option it does not know) prints exactly
#               "NAME: unknown option '--bogus' (see --help)" on stderr, nothing on
#               stdout before it that a script would take for results, exit 2.
# Usage: check_program_conventions.sh [EMULATOR ARGS... --] NAME=PATH ...
set -u
emu=()
for a in "$@"; do  # an emulator command line before "--" (a cross build)
  if [ "$a" = "--" ]; then
    while [ "$1" != "--" ]; do emu+=("$1"); shift; done
    shift
    break
  fi
done
fails=0
for pair in "$@"; do
  name=${pair%%=*}
  prog=${pair#*=}
  out=$("${emu[@]}" "$prog" --help 2>/dev/null); rc=$?
  if [ $rc -ne 0 ]; then echo "FAIL $name --help: exit $rc, want 0"; fails=$((fails + 1)); fi
  case $out in
    "usage: $name"*) ;;
    *) echo "FAIL $name --help: stdout starts with '$(head -1 <<<"$out" | cut -c1-60)', want 'usage: $name'"; fails=$((fails + 1)) ;;
  esac
  err=$("${emu[@]}" "$prog" --bogus 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL $name --bogus: exit $rc, want 2"; fails=$((fails + 1)); fi
  want="$name: unknown option '--bogus' (see --help)"
  if [ "$err" != "$want" ]; then echo "FAIL $name --bogus: stderr '$err', want '$want'"; fails=$((fails + 1)); fi
  [ $fails -eq 0 ] && echo "ok $name"
done
[ $# -gt 0 ] || { echo "FAIL: no programs given"; exit 1; }
exit $((fails > 0))
