//! Sylvester's test in Taylor models: a symmetric matrix A(q) is positive definite at every q
//! of a box when every pivot of its LDLᵀ factorisation, in a fixed elimination order
//! ([`super::order`]), has a positive range over the box.
//!
//! At each q, PA(q)Pᵀ = L D Lᵀ (P the permutation of the order, L unit lower triangular)
//! exists as long as the pivots met so far are non-zero, and A(q) ≻ 0 if and only if every
//! pivot is positive. The recursion is that of the lowered pivot form of
//! [`crate::bounds::enclosure::forms`] on PAPᵀ, written with u_ij = l_ij·d_j so that each pivot's
//! reciprocal is formed once:
//!
//! ```text
//! u_ij = a_ij − Σ_{m<j} l_im u_jm ,   l_ij = u_ij · (1/d_j)   (j < i)
//! d_i  = a_ii − Σ_{j<i} l_ij u_ij
//! ```
//!
//! In Taylor models each d_i encloses the exact pivot at every q of the box; the test stops at
//! the first pivot whose range is not positive (1/d_j needs d_j ≠ 0 on the box). Evaluating the
//! factorisation of the models of A, rather than the lowered pivot form of M − sI over the box,
//! lets one evaluation of M (or of ∂M/∂q) serve every shift s of a bisection and every
//! velocity vertex.

use super::model::TaylorModel;

/// A pivot whose range over the box is not positive: nothing is proven.
#[derive(Clone, Debug)]
pub struct NotProven<'b> {
    /// The joint (matrix index) eliminated at that pivot.
    pub joint: usize,
    /// Its Taylor model.
    pub pivot: TaylorModel<'b>,
}

/// Whether the symmetric matrix with entries `entry(r, c)` (matrix indices, called once for
/// each unordered pair, in either order) is positive definite at every point of the box,
/// eliminating the joints in `order` (module documentation).
pub fn positive_definite<'b>(
    order: &[usize],
    mut entry: impl FnMut(usize, usize) -> TaylorModel<'b>,
) -> Result<(), NotProven<'b>> {
    let n = order.len();
    let mut u: Vec<Vec<TaylorModel<'b>>> = Vec::with_capacity(n);
    let mut inverse: Vec<TaylorModel<'b>> = Vec::with_capacity(n);
    for (i, &joint) in order.iter().enumerate() {
        let mut li: Vec<TaylorModel<'b>> = Vec::with_capacity(i);
        let mut ui: Vec<TaylorModel<'b>> = Vec::with_capacity(i);
        for (j, &other) in order[..i].iter().enumerate() {
            let uij = (0..j).fold(entry(joint, other), |acc, m| {
                acc - li[m].clone() * u[j][m].clone()
            });
            li.push(uij.clone() * inverse[j].clone());
            ui.push(uij);
        }
        let d = (0..i).fold(entry(joint, joint), |acc, j| {
            acc - li[j].clone() * ui[j].clone()
        });
        if d.range().lo <= 0.0 {
            return Err(NotProven { joint, pivot: d });
        }
        if i + 1 < n {
            inverse.push(d.reciprocal());
            u.push(ui);
        }
    }
    Ok(())
}
