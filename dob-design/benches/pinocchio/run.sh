#!/usr/bin/env bash
# Builds and runs the Pinocchio step benchmark (step.cpp) for one emitted crate's design, of the
# momentum or the weighted structure (the record's `structure`):
#   dob-design/benches/pinocchio/run.sh [CRATE_DIR]      (default generated/panda_arm)
# Needs g++ and a Python 3 with PyPI's `pin` 4.1 (Pinocchio's headers and libraries, as a
# cmeel prefix) plus Eigen's headers (`cmeel-eigen`):
#   python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==4.1.0 cmeel-eigen
#   PYTHON=/tmp/pin/bin/python3 dob-design/benches/pinocchio/run.sh
# Nothing of Pinocchio is committed; the build goes to target/pinocchio.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
crate="${1:-generated/panda_arm}"
[[ "$crate" = /* ]] || crate="$root/$crate"
python="${PYTHON:-python3}"
prefix="$("$python" -c 'import os, sysconfig; print(os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix"))')"
build="$root/target/pinocchio"
mkdir -p "$build"

# The structure, the gains, the rate and the robot of the crate's design record (step.cpp
# documents the file).
"$python" - "$crate/DESIGN.json" "$build/gains.txt" <<'PY'
import json, sys
record = json.load(open(sys.argv[1]))
structure, g = record["structure"], record["gains"]
row = lambda values: " ".join(repr(float(x)) for x in values) + "\n"
def diagonal(key):
    m = g[key]
    if any(x != 0.0 for i, r in enumerate(m) for j, x in enumerate(r) if i != j):
        sys.exit(f"{key} of the {structure} structure is not diagonal")
    return [m[i][i] for i in range(len(m))]
with open(sys.argv[2], "w") as out:
    if structure == "momentum":
        out.write(f"momentum {len(g['A'])}\n")
        out.write(row(diagonal("Lambda")))
        out.write(f"{float(g['k1'])!r}\n")
        out.write(row(diagonal("A")))
        out.write(row(diagonal("B")))
    elif structure == "weighted":
        out.write(f"weighted {len(g['K1'])}\n")
        for key in ("Lambda", "K1", "L", "K2"):
            for r in g[key]:
                out.write(row(r))
    else:
        sys.exit(f"step.cpp has no {structure} step")
    out.write(f"{g['gamma']!r} {g['alpha']!r} {1.0 / record['rate_hz']!r}\n")
PY
# The robot as a Pinocchio model (the wheel's URDF parser), saved as a text archive.
"$python" - "$crate/DESIGN.json" "$root" "$build/model.txt" <<'PY'
import json, os, sys
import pinocchio
record = json.load(open(sys.argv[1]))
model = pinocchio.buildModelFromUrdf(os.path.join(sys.argv[2], record["robot"]["path"]))
if list(model.names)[1:] != record["robot"]["joints"]:
    sys.exit(f"Pinocchio's joint order {list(model.names)[1:]} is not the design's")
model.saveToText(sys.argv[3])
PY

# The definitions Pinocchio's CMake package exports, except PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION:
# without it every algorithm is instantiated here from the headers, compiled with
# -O3 -march=native, and no precompiled Pinocchio code is linked.
defines=(-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12)
g++ -O3 -march=native -DNDEBUG -std=c++17 "${defines[@]}" "$here/step.cpp" -o "$build/step" \
    -I"$prefix/include" -I"$prefix/include/eigen3" \
    -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lboost_serialization
"$build/step" "$build/model.txt" "$build/gains.txt"
