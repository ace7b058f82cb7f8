#!/bin/sh
# Every symbol a vector-kernel object defines lies in its own instruction set's namespace
# (bulk/CMakeLists.txt): otherwise an inline function compiled with AVX-512 could stand in, at
# link time, for the one every other file calls, and crash a CPU without it.
#   check_lanes_symbols.sh SET OBJECT [SET OBJECT ...]
set -eu
status=0
while [ $# -ge 2 ]; do
  set_name=$1 object=$2
  shift 2
  # besides its own: what the compiler adds to any C++ object (the reference to the runtime's
  # exception personality) and, under AddressSanitizer, the ODR indicator of each of its own
  # globals (__odr_asan.<mangled name in the set's namespace>)
  mangled="11mesocontact4bulk${#set_name}${set_name}"
  outside=$(nm -g --defined-only "$object" | awk '{print $NF}' |
    grep -v -e "^DW\.ref\.__gxx_personality_v0\$" -e "^__odr_asan\._ZN$mangled" |
    c++filt | grep -v "mesocontact::bulk::$set_name::" || true)
  if [ -n "$outside" ]; then
    echo "$object ($set_name) defines symbols outside mesocontact::bulk::$set_name:" >&2
    echo "$outside" >&2
    status=1
  else
    echo "$set_name: $(nm -g -C --defined-only "$object" | wc -l) symbols, all in mesocontact::bulk::$set_name"
  fi
done
exit $status
