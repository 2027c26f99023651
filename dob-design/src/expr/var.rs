//! The inputs and output names of expressions: open families of indexed symbols.
//!
//! A [`Symbol`] names a family (q, q̇, the reference velocity q̇r, …, or an output quantity
//! such as M); a [`Var`] is one member, `q_3` say. Symbols are defined by the code that owns the
//! quantity (the robot-state inputs live in `crate::dynamics`), so a new closed form adds its
//! own inputs (e.g. z2 for the product M(q)·z2 of controller.md (4w)) without touching the
//! graph. A symbol carries how it prints, in plain text and in LaTeX, so the printers need no
//! table of names.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

/// How a family of inputs or an output quantity is written.
#[derive(Debug)]
pub struct SymbolInfo {
    /// Plain-text stem: an input prints as `{text}{i}` (`qd3`), an output as `{text}[i][j]`.
    pub text: &'static str,
    /// LaTeX stem, e.g. `\dot q`.
    pub latex: &'static str,
    /// LaTeX subscript written before the index, with its separator, e.g. `r,` for q̇r, which
    /// then prints as `\dot q_{r,3}`; empty for none.
    pub latex_subscript: &'static str,
    /// Whether the members are angles: the printers then name sin and cos of member i
    /// `s{i}` and `c{i}` (`s_{i}`, `c_{i}` in LaTeX), like a paper's appendix.
    pub angle: bool,
}

/// A family of inputs or an output quantity. Two symbols are equal when they print the same:
/// equality, order and hashing go by the text stem.
#[derive(Clone, Copy, Debug)]
pub struct Symbol(&'static SymbolInfo);

impl Symbol {
    /// The symbol described by `info` (a `static` or a promoted constant).
    pub const fn new(info: &'static SymbolInfo) -> Symbol {
        Symbol(info)
    }

    /// Member `index` (0-based) of the family.
    pub fn at(self, index: usize) -> Var {
        Var {
            symbol: self,
            index: u32::try_from(index).expect("input index fits in 32 bits"),
        }
    }

    /// Plain-text stem.
    pub fn text(self) -> &'static str {
        self.0.text
    }

    /// LaTeX stem.
    pub fn latex(self) -> &'static str {
        self.0.latex
    }

    /// LaTeX subscript prefix (see [`SymbolInfo::latex_subscript`]).
    pub fn latex_subscript(self) -> &'static str {
        self.0.latex_subscript
    }

    /// Whether the members are angles (see [`SymbolInfo::angle`]).
    pub fn is_angle(self) -> bool {
        self.0.angle
    }
}

impl PartialEq for Symbol {
    fn eq(&self, other: &Symbol) -> bool {
        self.0.text == other.0.text
    }
}

impl Eq for Symbol {}

impl Hash for Symbol {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.text.hash(state);
    }
}

impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Symbol) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Symbol {
    fn cmp(&self, other: &Symbol) -> Ordering {
        self.0.text.cmp(other.0.text)
    }
}

/// One input of a closed form: member `index` (0-based, e.g. a joint) of a [`Symbol`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var {
    symbol: Symbol,
    index: u32,
}

impl Var {
    /// The family.
    pub fn symbol(self) -> Symbol {
        self.symbol
    }

    /// The 0-based index within the family.
    pub fn index(self) -> usize {
        self.index as usize
    }

    /// The index if this is a member of `symbol`.
    pub fn of(self, symbol: Symbol) -> Option<usize> {
        (self.symbol == symbol).then_some(self.index())
    }
}

impl fmt::Display for Var {
    /// Plain text with a 1-based index, as the printers write it: `qd3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.symbol.text(), self.index + 1)
    }
}
