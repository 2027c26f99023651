#!/usr/bin/env bash
# Builds and runs the Pinocchio step benchmark (step.cpp) for one emitted crate's design:
#   dob-design/benches/pinocchio/run.sh [generated/arm_7dof]
# Needs g++ and a Python 3 with PyPI's `pin` 4.1 (Pinocchio's headers and libraries, as a
# cmeel prefix) plus Eigen's headers (`cmeel-eigen`):
#   python3 -m venv /tmp/pin && /tmp/pin/bin/pip install pin==4.1.0 cmeel-eigen
#   PYTHON=/tmp/pin/bin/python3 dob-design/benches/pinocchio/run.sh
# Nothing of Pinocchio is committed; the build goes to target/pinocchio.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
crate="${1:-generated/arm_7dof}"
python="${PYTHON:-python3}"
prefix="$("$python" -c 'import os, sysconfig; print(os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix"))')"
build="$root/target/pinocchio"
mkdir -p "$build"

# The gains, the rate and the robot of the crate's design record.
"$python" - "$root/$crate/DESIGN.json" "$build/gains.txt" <<'PY'
import json, sys
record = json.load(open(sys.argv[1]))
g = record["gains"]
n = len(g["K1"])
with open(sys.argv[2], "w") as out:
    out.write(f"{n}\n")
    for key in ("Lambda", "K1", "L", "K2"):
        for row in g[key]:
            out.write(" ".join(repr(float(x)) for x in row) + "\n")
    out.write(f"{g['gamma']!r} {g['alpha']!r} {1.0 / record['rate_hz']!r}\n")
PY
# The robot as a Pinocchio model (the wheel's URDF parser), saved as a text archive.
"$python" - "$root/$crate/DESIGN.json" "$root" "$build/model.txt" <<'PY'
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
