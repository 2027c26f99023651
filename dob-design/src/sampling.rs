//! Deterministic point sources, below their users (the region's and the bounds' sampled
//! estimates, [`crate::bounds::sampled`], and the simulator's sensor noise): the Halton
//! sequence for the quasi-random samples of a box, and SplitMix64 for the seed-drawn choices.
//! Both are pure functions of their seed and index, so results are bit-identical run to run.

/// SplitMix64 (G. Steele, D. Lea, C. Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a 64-bit counter passed through a bijective mixer.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits as a fraction.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The Halton sequence in `d` dimensions: coordinate j of point k is the radical inverse of k in
/// the j-th prime base, shifted by a seed-drawn uⱼ modulo 1 (the Cranley–Patterson rotation,
/// which keeps the low discrepancy and makes the seed select the point set). Fine for the
/// dimensions of a manipulator (bases up to 29 for 10 coordinates, or 5 joints sampled in q and
/// q̇); correlations between large bases grow past a few dozen dimensions.
pub(crate) struct Halton {
    bases: Vec<u64>,
    shift: Vec<f64>,
}

impl Halton {
    pub(crate) fn new(dim: usize, seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed);
        Halton {
            bases: first_primes(dim),
            shift: (0..dim).map(|_| rng.unit()).collect(),
        }
    }

    /// Point `index` of the sequence, in [0, 1)^d.
    pub(crate) fn point(&self, index: u64) -> Vec<f64> {
        self.bases
            .iter()
            .zip(&self.shift)
            .map(|(&b, &u)| {
                let x = radical_inverse(index, b) + u;
                if x >= 1.0 {
                    x - 1.0
                } else {
                    x
                }
            })
            .collect()
    }
}

/// The digits of `index` in base `b` mirrored about the radix point: Σ dᵢ b^(−i−1).
fn radical_inverse(mut index: u64, b: u64) -> f64 {
    let inv = 1.0 / b as f64;
    let (mut scale, mut x) = (inv, 0.0);
    while index > 0 {
        x += (index % b) as f64 * scale;
        index /= b;
        scale *= inv;
    }
    x
}

/// The first `count` primes, by trial division (a handful are needed).
fn first_primes(count: usize) -> Vec<u64> {
    let mut primes: Vec<u64> = Vec::with_capacity(count);
    let mut candidate = 2;
    while primes.len() < count {
        if primes.iter().all(|&p| candidate % p != 0) {
            primes.push(candidate);
        }
        candidate += 1;
    }
    primes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_and_radical_inverses_by_hand() {
        assert_eq!(first_primes(6), [2, 3, 5, 7, 11, 13]);
        // 6 = 110₂ → 0.011₂ = 3/8; 5 = 12₃ → 0.21₃ = 2/3 + 1/9.
        assert_eq!(radical_inverse(6, 2), 0.375);
        // 1/3, its square and the sum are rounded: a few ulps.
        assert!((radical_inverse(5, 3) - 7.0 / 9.0).abs() <= 4.0 * f64::EPSILON);
    }

    /// The first bᵏ radical inverses in base b are exactly the grid {i/bᵏ} (each once): the
    /// stratification that makes the sequence low-discrepancy.
    #[test]
    fn the_first_b_to_the_k_points_stratify_each_axis() {
        for (b, k) in [(2u64, 8u32), (3, 5), (5, 3)] {
            let count = b.pow(k);
            let mut cells: Vec<u64> = (0..count)
                .map(|i| (radical_inverse(i, b) * count as f64).round() as u64)
                .collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..count).collect::<Vec<_>>(), "base {b}");
        }
    }

    /// A shifted point set stays in [0, 1) and still puts one point in each of the bᵏ cells of
    /// width b⁻ᵏ: the unshifted points are the grid {i/bᵏ}, and the same shift moves every one
    /// of them by the same fraction of a cell.
    #[test]
    fn shifted_points_stay_in_the_unit_box_and_spread() {
        let halton = Halton::new(3, 7);
        let points: Vec<Vec<f64>> = (0..125).map(|i| halton.point(i)).collect();
        assert!(points.iter().flatten().all(|&x| (0.0..1.0).contains(&x)));
        let mut cells = [0usize; 125];
        for p in &points {
            cells[(p[2] * 125.0) as usize] += 1;
        }
        assert!(cells.iter().all(|&c| c == 1), "{cells:?}");
    }
}
