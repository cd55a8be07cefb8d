#!/usr/bin/env bash
# shs-mpi's failures (tests/CMakeLists.txt runs it under CTest): bad input, an error on one rank
# and a killed rank each end the run non-zero, with one "shs: error:" line and no output file
# (nor its temporary). Usage: failure.sh SHS SHS_MPI WORKDIR
set -uo pipefail
shs=$(realpath "$1") mpi=$(realpath "$2") dir=$3
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
"$shs" bake --domain sphere --degree 2 --candidates 200000 --out set.shseq 2>/dev/null || exit 1
printf '1 0.3 0.5 -0.2 0.1 0 0.2 0 0.1\n' > c.txt
echo '1 2' > short.txt

# expect NAME RC PATTERN -- command...: the exit code, exactly one stderr line matching
# PATTERN, and nothing named out* left in the directory.
fails=0
expect() {
  local name=$1 rc=$2 pattern=$3
  shift 4
  "$@" 2> err.txt
  local got=$?
  local lines
  lines=$(wc -l < err.txt)
  if [ "$got" -ne "$rc" ] || [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" err.txt ||
     compgen -G "out*" > /dev/null; then
    echo "FAIL: $name: rc $got (want $rc), stderr:"; cat err.txt; ls; fails=1
  else
    echo "ok: $name: $(cat err.txt)"
  fi
  rm -f out*
}
sample=(sample --sequences set.shseq --coeffs c.txt --count 3000000 --format f32 --out out.f32)
run=("${SHS_MPIRUN:-mpirun}" -q --oversubscribe)
expect "missing coefficients" 1 "shs: error: sample: cannot read 'nope.txt'" -- \
  "${run[@]}" -n 2 "$mpi" sample --sequences set.shseq --coeffs nope.txt --count 9 --out out.csv
expect "usage" 2 "shs: error: sample: --count" -- \
  "${run[@]}" -n 3 "$mpi" sample --sequences set.shseq --coeffs c.txt --count 0 --out out.csv
expect "unknown command" 2 "shs: error: unknown command 'info'" -- \
  "${run[@]}" -n 2 "$mpi" info set.shseq
expect "wrong coefficient count" 1 "shs: error: sample: .*coefficients" -- \
  "${run[@]}" -n 2 "$mpi" sample --sequences set.shseq --coeffs short.txt --count 9 --out out.csv
expect "error on rank 1 of 3" 1 "injected failure (SHS_MPI_TEST_FAIL) (rank 1)" -- \
  env SHS_MPI_TEST_FAIL=1:error "${run[@]}" -n 3 "$mpi" "${sample[@]}"
expect "rank 2 of 3 killed" 137 "shs: error: stopped by a signal" -- \
  env SHS_MPI_TEST_FAIL=2:kill "${run[@]}" -n 3 "$mpi" "${sample[@]}"
expect "bake: error on rank 0 of 2" 1 "injected failure (SHS_MPI_TEST_FAIL) (rank 0)" -- \
  env SHS_MPI_TEST_FAIL=0:error "${run[@]}" -n 2 "$mpi" bake --domain sphere --degree 3 \
  --candidates 50000 --out out.shseq
expect "bake: rank 1 of 2 killed" 137 "shs: error: stopped by a signal" -- \
  env SHS_MPI_TEST_FAIL=1:kill "${run[@]}" -n 2 "$mpi" bake --domain sphere --degree 3 \
  --candidates 50000 --out out.shseq
exit $fails
