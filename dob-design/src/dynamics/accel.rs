//! The model acceleration â = M⁻¹ (τ − C q̇ − G − τ̂d) of controller.md eq. (3), by a
//! symbolic LᵀDL factorisation of the closed-form M.
//!
//! Eliminating from the last coordinate to the first (Featherstone's LTDL order) factors a
//! tree's M without fill-in: an entry that is zero because two joints lie on different
//! branches stays zero in L. One division per joint (1/D_k), the rest multiplications.

use crate::expr::{Graph, Id};

/// Solves `M x = rhs` symbolically; `m` is symmetric (only the lower triangle is read).
pub fn solve(g: &mut Graph, m: &[Vec<Id>], rhs: &[Id]) -> Vec<Id> {
    let n = rhs.len();
    // a holds the working copy of the lower triangle: a[i][j] for j ≤ i.
    let mut a: Vec<Vec<Id>> = (0..n).map(|i| m[i][..=i].to_vec()).collect();
    let mut inv_d = vec![g.zero(); n];
    for k in (0..n).rev() {
        let one = g.one();
        inv_d[k] = g.div(one, a[k][k]);
        // L_kj = a_kj / D_k for j < k; update the leading block a_ij -= L_ki a_kj.
        let l: Vec<Id> = (0..k).map(|j| g.mul(a[k][j], inv_d[k])).collect();
        let pivot_row = a[k].clone();
        for (row, &li) in a.iter_mut().zip(&l) {
            for (entry, &akj) in row.iter_mut().zip(&pivot_row) {
                let prod = g.mul(li, akj);
                *entry = g.sub(*entry, prod);
            }
        }
        for (j, &lj) in l.iter().enumerate() {
            a[k][j] = lj;
        }
    }
    // M = Lᵀ D L with unit lower-triangular L (stored in a below the diagonal).
    // Lᵀ y = rhs: from the last row up.
    let mut y = rhs.to_vec();
    for k in (0..n).rev() {
        for j in 0..k {
            let prod = g.mul(a[k][j], y[k]);
            y[j] = g.sub(y[j], prod);
        }
    }
    // D z = y, then L x = z: from the first row down.
    let mut x: Vec<Id> = (0..n).map(|k| g.mul(y[k], inv_d[k])).collect();
    for k in 0..n {
        for j in 0..k {
            let prod = g.mul(a[k][j], x[j]);
            x[k] = g.sub(x[k], prod);
        }
    }
    x
}
