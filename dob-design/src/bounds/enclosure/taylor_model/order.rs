//! The order in which Sylvester's test eliminates the joints: those whose diagonal entry of M
//! depends on the fewest box variables first (tip first on a serial chain).
//!
//! In a serial chain the trailing block M[k.., k..] depends only on the joints distal of k, so
//! eliminating from the tip makes pivot k a function of q_{k+1}, …, q_n alone (the pivots of
//! the articulated-body factorisation): the light wrist pivots, on which λmin(M) hinges, are
//! then Taylor models in one or two variables and stay tight on wide boxes, and only the heavy
//! proximal pivots, far from zero, carry every variable. Eliminating from the root instead puts
//! every variable into every pivot from the first one on: on the 7-DOF example arm, tip first
//! proves λmin(M) close to the centre's value on boxes about twice as wide as root first.
//!
//! The dependence is structural: the lowered form of M evaluated in [`Support`], the set of box
//! variables a value depends on.

use crate::bounds::enclosure::forms::{BoundForms, Form};
use crate::expr::Domain;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// The box variables a value depends on, as a bit set (at most 64 variables: the bases of
/// [`super::monomials`] have at most 16).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Support(u64);

impl Support {
    /// Box variable `l`.
    pub fn lane(l: usize) -> Support {
        Support(1 << l)
    }

    /// Number of variables.
    pub fn count(self) -> u32 {
        self.0.count_ones()
    }

    /// The variables of either.
    fn union(self, o: Support) -> Support {
        Support(self.0 | o.0)
    }
}

macro_rules! union {
    ($trait:ident, $f:ident) => {
        impl $trait for Support {
            type Output = Support;
            fn $f(self, o: Support) -> Support {
                self.union(o)
            }
        }
    };
}
union!(Add, add);
union!(Sub, sub);
union!(Mul, mul);
union!(Div, div);

impl Neg for Support {
    type Output = Support;
    fn neg(self) -> Support {
        self
    }
}

impl Domain for Support {
    fn constant(_: f64) -> Support {
        Support(0)
    }
    fn sqrt(self) -> Support {
        self
    }
    fn sin(self) -> Support {
        self
    }
    fn cos(self) -> Support {
        self
    }
}

/// The joints 0..n in elimination order (module documentation): by the number of box
/// variables M_ii depends on, ties broken towards the tip (the larger index first).
pub fn elimination_order(forms: &BoundForms) -> Vec<usize> {
    let n = forms.dof();
    let mass = forms.eval_in(Form::Mass, Support::lane).swap_remove(0);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (mass[i * (i + 1) / 2 + i].count(), std::cmp::Reverse(i)));
    order
}
