#!/usr/bin/env bash
# shs-mpi against shs (tests/CMakeLists.txt runs it under CTest): on P = 1, 2, 3 and 4 ranks
# (oversubscribed on a small machine) and 1 or 2 threads per rank, bake and sample files must be
# byte-identical to the single-process command's. Usage: identity.sh SHS SHS_MPI WORKDIR PART
# (PART: bake or sample).
set -euo pipefail
shs=$(realpath "$1") mpi=$(realpath "$2") dir=$3 part=$4
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
run() { "${SHS_MPIRUN:-mpirun}" -q --oversubscribe -n "$@"; }
same() {
  cmp "$1" "$2" || { echo "FAIL: $2 differs from $1"; exit 1; }
}

if [ "$part" = bake ]; then
  # A sphere set with the kernel's lobe, and a hemisphere set with one lobe per job so small
  # that some ranks get one or two.
  "$shs" bake --domain sphere --degree 4 --candidates 60000 --kernel-candidates 50000 --seed 5 \
    --out one.shseq 2>/dev/null
  "$shs" bake --domain hemisphere --degree 1 --candidates 70000 --generator xorshift-jump \
    --out half.shseq 2>/dev/null
  for p in 1 2 3 4; do
    for t in 1 2; do
      run "$p" "$mpi" bake --domain sphere --degree 4 --candidates 60000 \
        --kernel-candidates 50000 --seed 5 --threads "$t" --out "m$p.$t.shseq" 2>/dev/null
      same one.shseq "m$p.$t.shseq"
      run "$p" "$mpi" bake --domain hemisphere --degree 1 --candidates 70000 \
        --generator xorshift-jump --threads "$t" --out "h$p.$t.shseq" 2>/dev/null
      same half.shseq "h$p.$t.shseq"
    done
  done
  # One lobe for up to four ranks: the ranks without a job send empty parts.
  "$shs" bake --domain sphere --degree 0 --candidates 5000 --out lone.shseq 2>/dev/null
  for p in 2 4; do
    run "$p" "$mpi" bake --domain sphere --degree 0 --candidates 5000 --out "l$p.shseq" 2>/dev/null
    same lone.shseq "l$p.shseq"
  done
  echo "bake: identical for P = 1..4, threads 1 and 2"
  exit 0
fi

"$shs" bake --domain sphere --degree 4 --candidates 400000 --seed 3 --out set.shseq 2>/dev/null
printf '1 0.3 0.5 -0.2 0.1 0 0.2 0 0.1 0.05 0 0 0 0 0 0.1 0 0 0 0 0 0 0 0 0.02\n' > c.txt
# Cases: the options after --coeffs, both modes, both formats, a stream and a partition.
cases=(
  "--count 200003 --mode exact --format csv"
  "--count 200003 --mode exact --format f32 --stream 9"
  "--count 150001 --mode mixture --format csv --partition 1/3"
  "--count 150001 --mode mixture --proposal lobes --format f32"
  "--count 70001 --mode exact --proposal lobes --format csv --partition 2/3 --exhaustion extend"
)
for k in "${!cases[@]}"; do
  # shellcheck disable=SC2086
  "$shs" sample --sequences set.shseq --coeffs c.txt ${cases[$k]} --out "one.$k" 2>/dev/null
  for p in 1 2 3 4; do
    for t in 1 2; do
      # shellcheck disable=SC2086
      run "$p" "$mpi" sample --sequences set.shseq --coeffs c.txt ${cases[$k]} --threads "$t" \
        --out "m.$k.$p.$t" 2>/dev/null
      same "one.$k" "m.$k.$p.$t"
    done
  done
done
# Pools that wrap: shs-mpi warns exactly as shs does (mixture mode, where no draw is looked
# ahead at), and still writes the same file.
wrap=(--sequences set.shseq --coeffs c.txt --count 1500000 --mode mixture --format f32)
"$shs" sample "${wrap[@]}" --out wrap.one 2> wrap.one.err
grep -q "warning: .* reused stored samples" wrap.one.err || { echo "FAIL: shs did not warn"; exit 1; }
for p in 1 3; do
  run "$p" "$mpi" sample "${wrap[@]}" --threads 1 --out "wrap.$p" 2> "wrap.$p.err"
  same wrap.one "wrap.$p"
  diff <(grep warning wrap.one.err) <(grep warning "wrap.$p.err") ||
    { echo "FAIL: the warning on $p ranks differs"; exit 1; }
done
# The pools hold more than the draws: no direction twice in what the ranks wrote together.
repeats=$(tail -n +2 m.0.3.2 | sort | uniq -d | wc -l)
[ "$repeats" -eq 0 ] || { echo "FAIL: $repeats repeated samples on 3 ranks"; exit 1; }
echo "sample: identical for ${#cases[@]} cases, P = 1..4, threads 1 and 2; no repeats"
