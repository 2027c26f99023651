#!/bin/sh
# Rebuild every reference fixture of tests/data/reference/ deterministically (8 states, seed 1),
# after regenerating the example robots and checking them against their closed forms, and the
# committed random robots of tests/data/random/ from their seeds (random_urdf.py).
# Run from anywhere; needs python3 with `pip install pin` (see tests/reference/README.md).
set -eu
cd "$(dirname "$0")/../.."
here=tests/reference
out=tests/data/reference
mkdir -p "$out"

python3 "$here/make_examples.py"
PYTHONPATH="$here" python3 "$here/check_examples.py"

for urdf in examples/urdf/*.urdf; do
    name=$(basename "$urdf" .urdf)
    python3 "$here/pinocchio_reference.py" "$urdf" --states 8 --seed 1 -o "$out/example_$name.json"
done
for urdf in tests/data/real/*.urdf; do
    name=$(basename "$urdf" .urdf)
    python3 "$here/pinocchio_reference.py" "$urdf" --states 8 --seed 1 -o "$out/$name.json"
done
# Seeds of the committed random robots (README.md, "Random robots", says how they were chosen).
mkdir -p tests/data/random
for seed in 1 4 6 7 14 19 23 36; do
    urdf=tests/data/random/random_$seed.urdf
    python3 "$here/random_urdf.py" "$seed" -o "$urdf"
    python3 "$here/pinocchio_reference.py" "$urdf" --states 8 --seed 1 -o "$out/random_$seed.json"
done
