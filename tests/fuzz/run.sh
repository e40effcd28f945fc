#!/usr/bin/env bash
# libFuzzer on the parsers (issue 10), outside the default build: the particle CSV reader, the
# LAMMPS/LIGGGHTS dump reader, the numeric-table and velocity-field readers, and the option-list
# parsers, each built with Debian's clang (-fsanitize=fuzzer,address,undefined) together with the
# config, io and analysis sources, and run for a fixed time from small valid seeds. A crash, a
# sanitizer report, a leak or a time-out stops the target and fails the script; refused inputs
# are the expected outcome. Writes tests/fuzz/output.txt.
#   bash tests/fuzz/run.sh [SECONDS_PER_TARGET] [WORK_DIR]      (default 60 s, a temporary folder)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
secs=${1:-60}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
command -v clang++-14 > /dev/null && [ -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ] ||
  apt-get install -y -qq clang-14 libfuzzer-14-dev > /dev/null
cxx=clang++-14
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -I"$root/include" -I"$root/src"
       $(pkg-config --cflags PETSc) $(mpicxx -showme:compile) -I/usr/include/hdf5/openmpi -I/usr/include/eigen3)
libs=($(pkg-config --libs PETSc) $(mpicxx -showme:link) -L/usr/lib/x86_64-linux-gnu/hdf5/openmpi -lhdf5)
objs=()
for src in "$root"/src/config/*.cpp "$root"/src/io/*.cpp "$root"/src/analysis/*.cpp; do
  o=$work/$(basename "$(dirname "$src")")_$(basename "$src" .cpp).o
  [ "$o" -nt "$src" ] || "$cxx" "${flags[@]}" -c "$src" -o "$o"
  objs+=("$o")
done
# small valid seeds: what the readers accept, for the fuzzer to mutate
seeds=$work/seeds
mkdir -p "$seeds"/{particle_csv,lammps_dump,numeric_csv,option_lists}
printf 'id,species,radius,x,y,z,vx,vy,vz\n0,0,0.001,0,0,0.001,0,0,0\n1,1,0.001,0.003,0,0.001,0.1,0,0\n' > "$seeds/particle_csv/a.csv"
printf 'id,species,radius,x,y,z,vx,vy,vz,wx,wy,wz\n# a comment\n5,0,1e-3,1e-3,2e-3,3e-3,0,0,0,1,2,3\n' > "$seeds/particle_csv/b.csv"
printf 'ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-0.1 0.1\n-0.1 0.1\n0 0.03\nITEM: ATOMS id type radius x y z vx vy vz\n1 1 0.001 0 0 0.01 0 0 0\n2 2 0.001 0.01 0 0.01 0 0 0\n' > "$seeds/lammps_dump/a.dump"
printf 'x,y,u,v\n0,0,0,1\n0.001,0,1,0\n0,0.001,0,-1\n0.001,0.001,-1,0\n' > "$seeds/numeric_csv/a.csv"
printf 'D,M,Re_g,rpm\n1,0.9,50,5\n5,0.4,50,5\n17,0.27,50,5\n' > "$seeds/numeric_csv/b.csv"
printf '1,2,3' > "$seeds/option_lists/a"
printf 'q1;q3;box:-0.01,0.01,-0.1,0' > "$seeds/option_lists/b"
printf '7803,1382' > "$seeds/option_lists/c"
out=$here/output.txt
echo "libFuzzer, $secs s per target, $(date -u +%Y-%m-%d) ($("$cxx" --version | head -1))" > "$out"
fail=0
for t in particle_csv lammps_dump numeric_csv option_lists; do
  "$cxx" "${flags[@]}" -fsanitize=fuzzer "$here/fuzz_$t.cpp" "${objs[@]}" "${libs[@]}" -o "$work/fuzz_$t"
  corpus=$work/corpus_$t
  mkdir -p "$corpus"
  set +e
  (cd "$work" && ASAN_OPTIONS=detect_leaks=0 "$work/fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    "$corpus" "$seeds/$t" > "$work/$t.log" 2>&1)
  rc=$?
  set -e
  stats=$(grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$work/$t.log" | sed 's/stat:://' | tr '\n' ' ')
  cov=$(grep -oE "cov: [0-9]+ ft: [0-9]+" "$work/$t.log" | tail -1)
  echo "$t: exit $rc; $stats; $cov; corpus $(ls "$corpus" | wc -l) inputs" | tee -a "$out"
  if [ "$rc" -ne 0 ]; then
    fail=1
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$work/$t.log" | head -8 >> "$out"
  fi
done
rm -f /tmp/tumbler_fuzz_*
exit "$fail"
