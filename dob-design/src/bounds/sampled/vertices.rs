//! The vertices of the velocity box |q̇ᵢ| ≤ vᵢ tried at each position (controller.md §6: for a
//! quantity linear in q̇ the vertices suffice).

use std::collections::BTreeSet;

use super::VelocityCoverage;
use crate::region::box_vertices;
use crate::sampling::SplitMix64;

/// At most this many vertices are tried at each position by default: all of them when the box
/// has that few (n ≤ 8, or n ≤ 9 for an even objective), else a pseudo-random subset of this
/// size.
pub const MAX_VERTICES: usize = 256;

/// Distinguishes the vertex stream of a seed from its Halton shift (an arbitrary odd constant).
const VERTEX_STREAM: u64 = 0x7E27_1CE5_5EED_0001;

/// The vertices of the box with half-widths `speeds`: all of them, one of each ±pair when
/// `even` (the last coordinate positive), if there are at most `max` of them, else `max`
/// distinct ones drawn from `seed` (canonical in the same way when `even`), in a fixed order.
pub(super) fn vertex_set(
    speeds: &[f64],
    even: bool,
    seed: u64,
    max: usize,
) -> (Vec<Vec<f64>>, VelocityCoverage) {
    let n = speeds.len();
    let free = n - usize::from(even && n > 0);
    let vertex = |signs: &[bool]| -> Vec<f64> {
        speeds
            .iter()
            .zip(signs.iter().chain(std::iter::repeat(&false)))
            .map(|(&v, &negative)| if negative { -v } else { v })
            .collect()
    };
    if free < usize::BITS as usize && 1usize << free <= max {
        let count = 1usize << free;
        let set = box_vertices(&speeds[..free])
            .map(|mut v| {
                v.extend_from_slice(&speeds[free..]);
                v
            })
            .collect();
        return (set, VelocityCoverage::AllVertices { count });
    }
    // 2^free > max distinct sign patterns exist, so the loop ends. The stream is
    // offset from the one that shifts the Halton points of the same seed.
    let mut rng = SplitMix64::new(seed ^ VERTEX_STREAM);
    let mut drawn = BTreeSet::new();
    while drawn.len() < max {
        drawn.insert(
            (0..free)
                .map(|_| rng.next_u64() >> 63 == 1)
                .collect::<Vec<bool>>(),
        );
    }
    let set = drawn.iter().map(|signs| vertex(signs)).collect();
    (set, VelocityCoverage::SomeVertices { count: max })
}
