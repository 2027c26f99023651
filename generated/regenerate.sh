#!/usr/bin/env bash
# Regenerates the example crates of generated/ from their robots: the design, then the crate.
# tests/generated_crates.rs checks that regenerating from each DESIGN.json gives the same
# bytes; run this after a change to the design or to the generator, and commit the result.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet
dob=target/debug/dob
# Every crate is of the default, momentum structure (controller.md §6c, §7).
crate() {
    local dir=$1 name=$2
    shift 2
    "$dob" generate "examples/urdf/$dir.urdf" -o "generated/$dir" --name "$name" --member --force "$@"
}
crate planar_2link dob-planar-2link
crate scara dob-scara --qd-max 2
# The 7-joint arm (the Panda) at its URDF limits: the momentum certificate holds there
# (README.md, "Where it holds").
crate panda_arm dob-panda-arm
