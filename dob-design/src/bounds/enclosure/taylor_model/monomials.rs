//! The monomial basis of Taylor models of order K in d variables, and its truncated product
//! table: what every box of one search shares.
//!
//! The monomials Δ^α = Π_l Δ_l^{α_l} with |α| ≤ K are numbered by degree (all of degree 0,
//! then 1, …, then K; within a degree by decreasing exponent vector), so that
//! * the monomials of degree ≤ p are the first `upto(p)` ones, and
//! * the degree-1 monomial Δ_l has index 1 + l.
//!
//! The product table lists, for each monomial α of degree p, the index of α + β for every β
//! of degree ≤ K − p, i.e. for the first `upto(K − p)` monomials: exactly the products the
//! truncated multiplication keeps. Its size is the number of pairs (α, β) with
//! |α| + |β| ≤ K, the number of monomials of degree ≤ K in 2d variables, C(2d + K, K) — 1 820
//! for d = 6, K = 4, against (C(d + K, K))² = 44 100 for the full square.

use std::collections::BTreeMap;

/// Variables a basis may have (the dimensions of a box of joint positions).
pub const MAX_DIMS: usize = 16;

/// Orders a basis may have.
pub const MAX_ORDER: usize = 12;

/// Entries the product table may have (4 bytes each).
pub const MAX_TABLE: u128 = 1 << 24;

/// Why a basis cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BasisError {
    #[error("Taylor models in {dims} variables are not supported (at most {MAX_DIMS})")]
    TooManyDimensions { dims: usize },
    #[error("Taylor models of order {order} are not supported (at most {MAX_ORDER})")]
    OrderTooHigh { order: usize },
    #[error(
        "Taylor models of order {order} in {dims} variables need a product table of \
         {entries} entries (at most {MAX_TABLE})"
    )]
    TableTooLarge {
        dims: usize,
        order: usize,
        entries: u128,
    },
}

/// The monomials of degree ≤ K in d variables and their truncated product table (module
/// documentation).
#[derive(Clone, Debug)]
pub struct Monomials {
    dims: usize,
    order: usize,
    /// Exponent vectors, monomial after monomial (`dims` entries each).
    exponents: Vec<u8>,
    /// `start[p]`: the first monomial of degree p; `start[K + 1]` is the count.
    start: Vec<usize>,
    /// `row[i]..row[i + 1]`: the products of monomial i, in [`Monomials::product_row`].
    row: Vec<usize>,
    product: Vec<u32>,
    /// Whether every exponent is even (Δ^α ≥ 0 on every box).
    even: Vec<bool>,
    /// Index of Δ_l² (order ≥ 2).
    squares: Vec<usize>,
    /// Whether monomial k is some Δ_l².
    is_square: Vec<bool>,
    /// The most products summed into one coefficient by a multiplication: max over α of
    /// Π_l (α_l + 1), the number of ways to split α into two exponent vectors.
    max_splits: usize,
}

/// C(n, k) in u128 (exact for the sizes checked here).
fn binomial(n: u128, k: u128) -> u128 {
    (0..k).fold(1u128, |acc, i| acc * (n - i) / (i + 1))
}

/// The exponent vectors of degree p in d variables, in decreasing lexicographic order.
fn compositions(d: usize, p: usize) -> Vec<Vec<u8>> {
    if d == 0 {
        return if p == 0 { vec![Vec::new()] } else { Vec::new() };
    }
    (0..=p)
        .rev()
        .flat_map(|first| {
            compositions(d - 1, p - first).into_iter().map(move |rest| {
                let mut e = Vec::with_capacity(d);
                e.push(first as u8);
                e.extend(rest);
                e
            })
        })
        .collect()
}

impl Monomials {
    /// The basis of order `order` in `dims` variables.
    pub fn new(dims: usize, order: usize) -> Result<Monomials, BasisError> {
        if dims > MAX_DIMS {
            return Err(BasisError::TooManyDimensions { dims });
        }
        if order > MAX_ORDER {
            return Err(BasisError::OrderTooHigh { order });
        }
        let entries = binomial((2 * dims + order) as u128, order as u128);
        if entries > MAX_TABLE {
            return Err(BasisError::TableTooLarge {
                dims,
                order,
                entries,
            });
        }
        let mut exponents = Vec::new();
        let mut start = Vec::with_capacity(order + 2);
        let mut index: BTreeMap<Vec<u8>, u32> = BTreeMap::new();
        let mut count = 0u32;
        for p in 0..=order {
            start.push(count as usize);
            for e in compositions(dims, p) {
                exponents.extend_from_slice(&e);
                index.insert(e, count);
                count += 1;
            }
        }
        start.push(count as usize);
        let len = count as usize;
        let exponent = |k: usize| &exponents[k * dims..(k + 1) * dims];
        let degree_of = |k: usize| start.iter().rposition(|&s| s <= k).expect("start[0] = 0");
        let mut row = Vec::with_capacity(len + 1);
        let mut product = Vec::with_capacity(entries as usize);
        let mut sum = vec![0u8; dims];
        for i in 0..len {
            row.push(product.len());
            let partners = start[order - degree_of(i) + 1];
            for j in 0..partners {
                for (s, (a, b)) in sum.iter_mut().zip(exponent(i).iter().zip(exponent(j))) {
                    *s = a + b;
                }
                product.push(index[&sum]);
            }
        }
        row.push(product.len());
        let even = (0..len)
            .map(|k| exponent(k).iter().all(|e| e % 2 == 0))
            .collect();
        let squares = if order >= 2 {
            (0..dims)
                .map(|l| product[row[1 + l] + 1 + l] as usize)
                .collect()
        } else {
            Vec::new()
        };
        let mut is_square = vec![false; len];
        for &k in &squares {
            is_square[k] = true;
        }
        let max_splits = (0..len)
            .map(|k| exponent(k).iter().map(|&e| e as usize + 1).product())
            .max()
            .unwrap_or(1);
        Ok(Monomials {
            dims,
            order,
            exponents,
            start,
            row,
            product,
            even,
            squares,
            is_square,
            max_splits,
        })
    }

    /// Number of variables d.
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// The order K.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of monomials, C(d + K, K) (at least 1: the constant).
    pub fn count(&self) -> usize {
        self.start[self.order + 1]
    }

    /// The exponent vector of monomial `k`.
    pub fn exponent(&self, k: usize) -> &[u8] {
        &self.exponents[k * self.dims..(k + 1) * self.dims]
    }

    /// The monomials of degree `p`: an index range.
    pub fn of_degree(&self, p: usize) -> std::ops::Range<usize> {
        self.start[p]..self.start[p + 1]
    }

    /// Number of monomials of degree ≤ `p`.
    pub fn upto(&self, p: usize) -> usize {
        self.start[p.min(self.order) + 1]
    }

    /// Whether every exponent of monomial `k` is even.
    pub fn is_even(&self, k: usize) -> bool {
        self.even[k]
    }

    /// The index of Δ_l² (`None` below order 2).
    pub fn square(&self, l: usize) -> Option<usize> {
        self.squares.get(l).copied()
    }

    /// Whether monomial `k` is the square Δ_l² of one variable.
    pub fn is_square(&self, k: usize) -> bool {
        self.is_square[k]
    }

    /// For monomial `i` of degree p, the index of its product with each of the first
    /// `upto(K − p)` monomials.
    pub fn product_row(&self, i: usize) -> &[u32] {
        &self.product[self.row[i]..self.row[i + 1]]
    }

    /// Entries of the product table.
    pub fn table_len(&self) -> usize {
        self.product.len()
    }

    /// The most products summed into one coefficient by a multiplication.
    pub fn max_splits(&self) -> usize {
        self.max_splits
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_products_match_the_combinatorics() {
        let m = Monomials::new(3, 4).unwrap();
        assert_eq!(m.count(), binomial(7, 4) as usize);
        assert_eq!(m.table_len(), binomial(10, 4) as usize);
        for l in 0..3 {
            let mut e = [0u8; 3];
            e[l] = 1;
            assert_eq!(m.exponent(1 + l), e);
            e[l] = 2;
            assert_eq!(m.exponent(m.square(l).unwrap()), e);
        }
        for i in 0..m.count() {
            let row = m.product_row(i);
            let di: usize = m.exponent(i).iter().map(|&e| e as usize).sum();
            assert_eq!(row.len(), m.upto(4 - di));
            for (j, &k) in row.iter().enumerate() {
                let want: Vec<u8> = m
                    .exponent(i)
                    .iter()
                    .zip(m.exponent(j))
                    .map(|(a, b)| a + b)
                    .collect();
                assert_eq!(m.exponent(k as usize), want.as_slice());
            }
        }
        // x0⁴ splits 5 ways, x0²x1² 9 ways, x0x1x2² 12 ways: the most.
        assert_eq!(m.max_splits(), 12);
    }

    #[test]
    fn oversized_bases_are_errors() {
        assert_eq!(
            Monomials::new(17, 2).unwrap_err(),
            BasisError::TooManyDimensions { dims: 17 }
        );
        assert!(matches!(
            Monomials::new(16, 10),
            Err(BasisError::TableTooLarge { .. })
        ));
        assert!(Monomials::new(0, 3).is_ok_and(|m| m.count() == 1));
    }
}
