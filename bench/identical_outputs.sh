#!/usr/bin/env bash
# bench/identical_outputs.sh SHS OUTDIR: bakes, samples, pdfs and describes a fixed set of cases
# with the shs binary SHS into OUTDIR and lists their SHA-256 in OUTDIR.sha256. Run it with two
# builds and diff the lists: a refactor that changes no behaviour changes no line.
set -euo pipefail
shs=$(realpath "$1"); out=$(realpath -m "$2"); mkdir -p "$out"; cd "$out"
python3 - <<'PY'
import math, random
random.seed(7)
def w(name, L, f):
    with open(name, "w") as fh:
        for l in range(L + 1):
            for m in range(-l, l + 1):
                fh.write(repr(f(l, m)) + "\n")
w("c4.txt", 4, lambda l, m: 1.0 if l == 0 else 0.3 * math.sin(3 * l + m))
w("c8.txt", 8, lambda l, m: 1.0 if l == 0 else random.uniform(-0.25, 0.25) / (1 + l))
w("c2.txt", 2, lambda l, m: [0.9, 0.1, 0.5, -0.2, 0.05, 0.1, 0.3, -0.1, 0.2][l * l + l + m])
w("c16.txt", 16, lambda l, m: 1.0 if l == 0 else 0.5 * math.exp(-0.1 * l * l) * math.cos(l + 2 * m))
with open("dirs.csv", "w") as fh:
    for i in range(200):
        z = random.uniform(-1, 1); p = random.uniform(0, 2 * math.pi); r = math.sqrt(1 - z * z)
        fh.write(f"{r*math.cos(p)!r},{r*math.sin(p)!r},{z!r}\n")
PY
"$shs" bake --domain sphere --degree 8 --candidates 4096 --seed 3 --out s8.shseq --threads 2
"$shs" bake --domain hemisphere --degree 4 --candidates 2048 --generator xorshift-jump --out h4.shseq
"$shs" bake --domain sphere --degree 2 --candidates 1000 --generator xorshift-step --out s2.shseq
"$shs" bake --domain sphere --degree 16 --candidates 512 --kernel-candidates 20000 --out s16k.shseq
"$shs" bake --domain sphere --degree 8 --candidates 300 --kernel-candidates 5000 --out s8k.shseq
for mode in exact mixture paper; do
  for ex in wrap extend; do
    "$shs" sample --sequences s8.shseq --coeffs c8.txt --count 50000 --mode $mode --exhaustion $ex --out s8_${mode}_${ex}.csv --threads 2
    "$shs" sample --sequences s8.shseq --coeffs c8.txt --count 30000 --mode $mode --exhaustion $ex --stream 5 --partition 1/3 --format f32 --out s8p_${mode}_${ex}.f32 --threads 1
  done
  "$shs" sample --sequences h4.shseq --coeffs c4.txt --count 20000 --mode $mode --out h4_${mode}.csv
  "$shs" sample --sequences s2.shseq --coeffs c2.txt --count 20000 --mode $mode --prune 0.05 --out s2_${mode}.csv
  [ $mode = paper ] || "$shs" pdf --sequences s8.shseq --coeffs c8.txt --dirs dirs.csv --mode $mode --out pdf8_${mode}.csv
done
for p in kernels lobes auto; do
  for mode in exact mixture; do
    "$shs" sample --sequences s16k.shseq --coeffs c16.txt --count 20000 --mode $mode --proposal $p --exhaustion extend --out s16k_${mode}_${p}.csv
    "$shs" sample --sequences s8k.shseq --coeffs c8.txt --count 20000 --mode $mode --proposal $p --out s8k_${mode}_${p}.csv
  done
done
"$shs" sample --sequences s8.shseq --coeffs c8.txt --count 1000 --profile fast --out prof_fast.csv
"$shs" info s8.shseq > info_s8.txt 2>&1 || "$shs" info --sequences s8.shseq > info_s8.txt
rm -f c*.txt dirs.csv
sha256sum * > ../$(basename "$out").sha256
