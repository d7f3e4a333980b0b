#!/usr/bin/env bash
# Portability audit (issue 16, docs/portability.md): every instruction above the x86-64
# baseline (VEX/EVEX encodings, ymm/zmm/mask registers, BMI/LZCNT/MOVBE) in the given
# executables lies in a run-time-dispatched kernel: a function of the kernel_v3 or
# kernel_v4 level. Anything else would die with SIGILL on an older x86-64.
# Usage: isa_audit.sh EXE...   (exit 0: clean; 1: names the functions and counts)
set -euo pipefail
command -v objdump >/dev/null || { echo "isa_audit: objdump (binutils) not found"; exit 1; }
status=0
for exe in "$@"; do
  # `tzcnt` is left out: GCC's generic code emits `rep bsf`, which disassembles as tzcnt and
  # runs as bsf where BMI1 is missing (same result for the non-zero inputs it is used on).
  objdump -d --no-show-raw-insn -C -w "$exe" | awk -v exe="$exe" '
    /^[0-9a-f]+ <.*>:$/ { fn = substr($0, index($0, "<") + 1); sub(/>:$/, "", fn); next }
    /\t/ {
      ins = substr($0, index($0, "\t") + 1)
      if (ins ~ /%[yz]mm[0-9]|%k[0-7]([^0-9]|$)|^v[a-z0-9]+[ \t]|^v[a-z0-9]+$|^(andn|bextr|blsi|blsmsk|blsr|bzhi|mulx|pdep|pext|rorx|sarx|shlx|shrx|lzcnt|movbe)[ \t]/) {
        if (fn ~ /kernel_v3|kernel_v4/) { ok++; okfn[fn] = 1 } else { bad++; badfn[fn]++ }
      }
    }
    END {
      n = 0; for (f in okfn) n++
      printf "%s: %d instructions above x86-64 in %d dispatched kernel functions, %d elsewhere\n", exe, ok, n, bad
      for (f in badfn) printf "  %d in %s\n", badfn[f], f
      exit bad > 0 || ok == 0
    }' || status=1
done
exit $status
