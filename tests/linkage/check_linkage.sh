#!/usr/bin/env bash
# ModuleLinkage: a program built against itmnav::planning alone runs, and neither its dynamic
# dependencies (ldd) nor its symbols (nm) hold GDAL or Embree.
set -euo pipefail
probe="$1"
out=$("$probe")
echo "probe: $out"
[[ "$out" == ok* ]] || { echo "FAIL: the planning-only probe did not plan (got '$out')"; exit 1; }
libs=$(ldd "$probe")
if grep -Eiq 'gdal|embree' <<<"$libs"; then
  echo "FAIL: ldd $probe lists GDAL or Embree:"; grep -Ei 'gdal|embree' <<<"$libs"; exit 1
fi
syms=$(nm -C "$probe" | grep -Eic 'GDAL|rtc[A-Z]|embree' || true)
if [[ "$syms" != 0 ]]; then echo "FAIL: $syms GDAL/Embree symbols in $probe"; exit 1; fi
echo "ldd: $(wc -l <<<"$libs") libraries, none of them GDAL or Embree; no GDAL/Embree symbols"
