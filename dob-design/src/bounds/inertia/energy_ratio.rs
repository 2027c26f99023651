//! Bounds of λmin(M(q)) and λmax(M(q)) that hold at every configuration of R, from the
//! URDF's constants and the prismatic strokes alone: the floor under the certified Mm and a
//! ceiling over the certified MM of controller.md §5.
//!
//! On the stacked body velocities v of [`super::velocity_stack`], q̇ᵀM q̇ = vᵀ𝓘v and
//! ‖q̇‖² = vᵀQv, and each invariant G vanishes, vᵀGv = 0, or (a prismatic stroke) is
//! nonnegative, vᵀGv ≥ 0, at every velocity the robot can have in R. So for any multipliers
//! μ, those of the nonnegative forms ≤ 0,
//!
//! ```text
//! 𝓘 − cQ + Σ_k μ_k G_k ⪰ 0   ⟹   q̇ᵀM(q) q̇ ≥ c‖q̇‖² at every q of R,   i.e. λmin(M(q)) ≥ c,
//! cQ − 𝓘 + Σ_k μ_k G_k ⪰ 0   ⟹   λmax(M(q)) ≤ c
//! ```
//!
//! (evaluate the form at the robot's v: the G terms vanish or are ≤ 0). This is the
//! Lagrangian (S-lemma) relaxation of the extreme ratio of the two energies over the
//! velocities the joints can make. The best c and μ are found by a semidefinite programme
//! (Clarabel, through [`crate::sdp`]), in coordinates where 𝓘 has a unit diagonal,
//! with the matrix kept above `MARGIN`·I so that rounding cannot break it, and with the
//! multipliers bounded by each of `CAPS` in turn. The matrix has the sparsity of the
//! kinematic tree (each form couples a body to its parent), so it is split into one block per
//! joint, a body and its parent, whose sum it is (Agler's theorem on chordal patterns: no
//! loss); the programme's size then grows linearly with the number of joints.
//!
//! The numbers of the solver are only a guess. What is proven, in outward-rounded interval
//! arithmetic with 𝓘, Q and G enclosed from the URDF's numbers, is the positive definiteness
//! of the matrix for the multipliers found (the interval Cholesky test), and c is moved away
//! from the guess in 2^-k steps until that test passes; the best bound proven over the caps
//! is kept. For the floor, c is first raised to the largest one the multipliers allow,
//! 1/λmax(L⁻¹QL⁻ᵀ) with LLᵀ = 𝓘 + Σμ_kG_k, and μ = 0, the plain generalised eigenvalue of 𝓘
//! and Q, is tried too.
//!
//! The multipliers are what make these bounds tight: without them the floor is the plain
//! generalised eigenvalue of 𝓘 and Q, which ignores that the joints constrain the body velocities,
//! and the ceiling no better than the bodies' lever arms of [`super::ceiling`]. They also make up
//! for a singular 𝓘: links modelled as rods have no inertia about their own axes, yet the joints
//! keep those directions out of every velocity the robot can have. The revolute joints' limits are
//! not used, so where they keep R away from the worst configuration the search over R does better.
//! The floor is zero when no multipliers make the matrix definite (as when M(q) itself is singular
//! somewhere); when there is no ceiling (no programme solved, or none proven), that of
//! [`super::ceiling`] is used.

use super::velocity_stack::{InvariantKind, VelocityStack};
use crate::bounds::enclosure::interval_matrix::{is_positive_definite, SymmetricIntervalMatrix};
use crate::bounds::Sense;
use crate::expr::Interval;
use crate::robot::Robot;
use crate::sdp::{Lmi, Sdp};
use nalgebra::DMatrix;
use rayon::prelude::*;

/// The smallest eigenvalue the programme leaves its matrix, in the coordinates where 𝓘 has a
/// unit diagonal: far above the widths of the enclosures, far below what it costs the bound.
const MARGIN: f64 = 1e-6;

/// The bounds on the multipliers the programme is solved with, in the same coordinates with
/// every invariant scaled to a largest entry of 1, and the best bound proven is kept: a cap
/// keeps the programme bounded and well conditioned, and no one cap suits every robot: a large
/// cap can leave the interior-point solver without progress on a badly scaled programme, a
/// small one can keep the multipliers from the best bound.
const CAPS: [f64; 3] = [1e3, 1e4, 1e5];

/// The relative steps 2^-k by which a bound is moved from its floating-point guess until it
/// is proven.
const BACK_OFF: [i32; 19] = [
    52, 50, 48, 46, 44, 40, 36, 32, 28, 24, 20, 16, 12, 8, 6, 4, 3, 2, 1,
];

/// The lower bound of λmin(M(q)) over R of the module documentation, `stroke(b)` the range
/// over R of each prismatic body b's coordinate; proven, zero when none is found.
pub fn inertia_floor(robot: &Robot, stroke: &dyn Fn(usize) -> Interval) -> f64 {
    let stack = VelocityStack::new(robot, stroke);
    let programme = Programme::new(&stack);
    // The programmes of the caps are independent, each solved sequentially: the same floors
    // on any number of threads.
    let floors: Vec<f64> = CAPS
        .par_iter()
        .filter_map(|&cap| programme.solve(Sense::Min, cap))
        .map(|(_, multipliers)| proven_floor(&stack, &multipliers))
        .collect();
    floors
        .into_iter()
        .chain(std::iter::once(proven_floor(
            &stack,
            &vec![0.0; stack.invariants.len()],
        )))
        .fold(0.0, f64::max)
}

/// The upper bound of λmax(M(q)) over R of the module documentation, with `stroke` as for
/// [`inertia_floor`]; proven, `None` when none is found.
pub fn energy_ceiling(robot: &Robot, stroke: &dyn Fn(usize) -> Interval) -> Option<f64> {
    let stack = VelocityStack::new(robot, stroke);
    let programme = Programme::new(&stack);
    let ceilings: Vec<f64> = CAPS
        .par_iter()
        .filter_map(|&cap| programme.solve(Sense::Max, cap))
        .filter_map(|(t, multipliers)| proven_ceiling(&stack, t * programme.scale, &multipliers))
        .collect();
    ceilings.into_iter().min_by(f64::total_cmp)
}

/// 𝓘 − cQ + Σ μ_k G_k ≻ 0 proven for the largest c that `multipliers` allow, lowered from
/// its floating-point value until proven; zero when none is.
fn proven_floor(stack: &VelocityStack, multipliers: &[f64]) -> f64 {
    let shifted = with_invariants(stack, stack.energy.clone(), multipliers);
    let Some(estimate) = largest_ratio(&shifted, &stack.rates) else {
        return 0.0;
    };
    BACK_OFF
        .iter()
        .map(|&k| estimate * (1.0 - 0.5_f64.powi(k)))
        .find(|&c| is_positive_definite(&(&shifted + &(&stack.rates * -c))))
        .unwrap_or(0.0)
}

/// cQ − 𝓘 + Σ μ_k G_k ≻ 0 proven for c raised from `estimate` until it is; `None` when it
/// is not.
fn proven_ceiling(stack: &VelocityStack, estimate: f64, multipliers: &[f64]) -> Option<f64> {
    let shifted = with_invariants(stack, -&stack.energy, multipliers);
    BACK_OFF
        .iter()
        .map(|&k| Interval::up(estimate * (1.0 + 0.5_f64.powi(k))))
        .find(|&c| is_positive_definite(&(&shifted + &(&stack.rates * c))))
}

/// A + Σ μ_k G_k, in interval arithmetic.
fn with_invariants(
    stack: &VelocityStack,
    a: SymmetricIntervalMatrix,
    multipliers: &[f64],
) -> SymmetricIntervalMatrix {
    stack
        .invariants
        .iter()
        .zip(multipliers)
        .filter(|(_, &m)| m != 0.0)
        .fold(a, |acc, (g, &m)| &acc + &(&g.form * m))
}

/// 1/λmax(L⁻¹QL⁻ᵀ) for the midpoints, A = LLᵀ: the largest c with A − cQ ⪰ 0, in floating
/// point; `None` when A is not numerically positive definite or Q vanishes.
fn largest_ratio(a: &SymmetricIntervalMatrix, q: &SymmetricIntervalMatrix) -> Option<f64> {
    let l = a.midpoint().cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let w = &l_inv * q.midpoint() * l_inv.transpose();
    let w = (&w + w.transpose()) * 0.5;
    let top = w.symmetric_eigenvalues().max();
    (top > 0.0 && top.is_finite()).then(|| 1.0 / top)
}

/// The semidefinite programme of the module documentation, in equilibrated coordinates: 𝓘
/// congruent to a unit diagonal, every invariant scaled to a largest entry of 1, and c in
/// units of `scale` = 1/λmax(Q).
struct Programme<'a> {
    stack: &'a VelocityStack,
    energy: DMatrix<f64>,
    rates: DMatrix<f64>,
    /// The scaled invariants that are not zero, with their index, scale factor and kind.
    invariants: Vec<(usize, f64, DMatrix<f64>, InvariantKind)>,
    scale: f64,
}

impl<'a> Programme<'a> {
    fn new(stack: &'a VelocityStack) -> Programme<'a> {
        let energy = stack.energy.midpoint();
        let d: Vec<f64> = (0..stack.dim)
            .map(|i| {
                let e = energy[(i, i)];
                if e > 0.0 {
                    1.0 / e.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        // (d_i d_j) a_ij is exactly symmetric for a symmetric a.
        let congruent = |a: &DMatrix<f64>| {
            DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| (d[i] * d[j]) * a[(i, j)])
        };
        let rates = congruent(&stack.rates.midpoint());
        let top = rates.clone().symmetric_eigenvalues().max();
        let scale = if top > 0.0 { 1.0 / top } else { 1.0 };
        let invariants = stack
            .invariants
            .iter()
            .enumerate()
            .filter_map(|(k, g)| {
                let form = congruent(&g.form.midpoint());
                let largest = form.amax();
                (largest > 0.0).then(|| (k, largest, form / largest, g.kind))
            })
            .collect();
        Programme {
            stack,
            energy: congruent(&energy),
            rates: rates * scale,
            invariants,
            scale,
        }
    }

    /// The optimal t (c = t·scale) and the multipliers of every invariant (zero for the unused
    /// ones), for the floor (`Min`: maximise t in 𝓘 − tQ + ΣμG ⪰ MARGIN·I) or the ceiling
    /// (`Max`: minimise t in tQ − 𝓘 + ΣμG ⪰ MARGIN·I), with |μ| ≤ `cap`; `None` when the
    /// solver finds none.
    fn solve(&self, sense: Sense, cap: f64) -> Option<(f64, Vec<f64>)> {
        let n = self.stack.dim;
        let sign = match sense {
            Sense::Min => 1.0,
            Sense::Max => -1.0,
        };
        let constant = &self.energy * sign - DMatrix::identity(n, n) * MARGIN;
        let mut terms: Vec<DMatrix<f64>> = vec![&self.rates * -sign];
        terms.extend(self.invariants.iter().map(|(_, _, g, _)| g.clone()));
        let blocks = Blocks::new(self.stack);
        let variables = terms.len() + blocks.splits;
        let mut sdp = Sdp::new(variables);
        let mut objective = vec![0.0; variables];
        objective[0] = sign;
        sdp.maximise(objective).ok()?;
        // |μ| ≤ cap, and μ ≤ 0 for a nonnegative form.
        for (k, (_, _, _, kind)) in self.invariants.iter().enumerate() {
            let above = match kind {
                InvariantKind::Nonnegative => 0.0,
                InvariantKind::Vanishing => cap,
            };
            for (sign, bound) in [(1.0, above), (-1.0, cap)] {
                let mut a = vec![0.0; variables];
                a[k + 1] = sign;
                sdp.add_le(a, bound).ok()?;
            }
        }
        for lmi in blocks.lmis(&constant, &terms)? {
            sdp.add_lmi(lmi).ok()?;
        }
        let x = sdp.solve().ok()?.x;
        let mut multipliers = vec![0.0; self.stack.invariants.len()];
        for (m, (k, largest, _, kind)) in x[1..terms.len()].iter().zip(&self.invariants) {
            // The solver may leave a sign-restricted multiplier a rounding error above zero.
            multipliers[*k] = match kind {
                InvariantKind::Nonnegative => (m / largest).min(0.0),
                InvariantKind::Vanishing => m / largest,
            };
        }
        Some((x[0], multipliers))
    }
}

/// The split of a matrix with the tree's sparsity into one block per joint (a body and its
/// parent), each body's diagonal block shared among the joints it is in: all but the last of
/// them take a free symmetric part (the split variables), the last the rest.
struct Blocks<'a> {
    stack: &'a VelocityStack,
    /// The joints (parent, body) and the lone bodies on the base with no children.
    cliques: Vec<Vec<usize>>,
    /// For each body, the cliques it is in.
    member_of: Vec<Vec<usize>>,
    /// For each body, the first of the split variables of each clique but its last (counted
    /// from 0).
    first_split: Vec<Vec<usize>>,
    /// The number of split variables.
    splits: usize,
}

impl<'a> Blocks<'a> {
    fn new(stack: &'a VelocityStack) -> Blocks<'a> {
        let bodies = stack.parent.len();
        let mut cliques: Vec<Vec<usize>> = Vec::new();
        for b in 0..bodies {
            match stack.parent[b] {
                Some(p) => cliques.push(vec![p, b]),
                None if !stack.parent.contains(&Some(b)) => cliques.push(vec![b]),
                None => {}
            }
        }
        let mut member_of = vec![Vec::new(); bodies];
        for (c, clique) in cliques.iter().enumerate() {
            for &b in clique {
                member_of[b].push(c);
            }
        }
        let mut first_split = vec![Vec::new(); bodies];
        let mut splits = 0;
        for (b, cliques) in member_of.iter().enumerate() {
            let s = stack.size[b];
            for _ in 1..cliques.len() {
                first_split[b].push(splits);
                splits += s * (s + 1) / 2;
            }
        }
        Blocks {
            stack,
            cliques,
            member_of,
            first_split,
            splits,
        }
    }

    /// The LMIs of the split of F0 + Σ_k x_k F_k ⪰ 0, the split variables numbered after the
    /// F_k's.
    fn lmis(&self, constant: &DMatrix<f64>, terms: &[DMatrix<f64>]) -> Option<Vec<Lmi>> {
        let stack = self.stack;
        let first_split = &self.first_split;
        let after = terms.len();
        self.cliques
            .iter()
            .enumerate()
            .map(|(c, clique)| {
                let index: Vec<usize> = clique
                    .iter()
                    .flat_map(|&b| stack.offset[b]..stack.offset[b] + stack.size[b])
                    .collect();
                let m = index.len();
                // Entries of the clique that a body's diagonal block shares with other cliques.
                let diagonal_of = |i: usize, j: usize| {
                    clique.iter().find(|&&b| {
                        let range = stack.offset[b]..stack.offset[b] + stack.size[b];
                        range.contains(&index[i]) && range.contains(&index[j])
                    })
                };
                // A body's diagonal block goes whole to its last clique; the rest get its splits.
                let restrict = |f: &DMatrix<f64>| {
                    DMatrix::from_fn(m, m, |i, j| match diagonal_of(i, j) {
                        Some(&b) if !self.is_last(b, c) => 0.0,
                        _ => f[(index[i], index[j])],
                    })
                };
                let mut lmi_terms: Vec<(usize, DMatrix<f64>)> = terms
                    .iter()
                    .enumerate()
                    .map(|(k, f)| (k, restrict(f)))
                    .filter(|(_, f)| f.amax() > 0.0)
                    .collect();
                for &b in clique {
                    let s = stack.size[b];
                    let place = clique
                        .iter()
                        .take_while(|&&x| x != b)
                        .map(|&x| stack.size[x])
                        .sum::<usize>();
                    let position = self.member_of[b].iter().position(|&x| x == c).unwrap_or(0);
                    let last = self.member_of[b].len() - 1;
                    let unit = |r: usize, col: usize| {
                        let mut e = DMatrix::zeros(m, m);
                        e[(place + r, place + col)] = 1.0;
                        e[(place + col, place + r)] = 1.0;
                        e
                    };
                    let pairs = (0..s).flat_map(|col| (0..=col).map(move |r| (r, col)));
                    if position < last {
                        for (v, (r, col)) in pairs.enumerate() {
                            lmi_terms.push((after + first_split[b][position] + v, unit(r, col)));
                        }
                    } else {
                        for &first in &first_split[b] {
                            for (v, (r, col)) in pairs.clone().enumerate() {
                                lmi_terms.push((after + first + v, -unit(r, col)));
                            }
                        }
                    }
                }
                Lmi::new(restrict(constant), lmi_terms).ok()
            })
            .collect()
    }

    /// Whether clique c is the last of body b's, the one that takes the rest of its diagonal
    /// block.
    fn is_last(&self, b: usize, c: usize) -> bool {
        self.member_of[b].last() == Some(&c)
    }
}
