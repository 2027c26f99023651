//! The instruction set of the lowered form ([`super::Ir`]): one assignment `t_k = op(a, b)`
//! per operation, with operands that are constants, inputs or earlier temporaries.

/// An operand of an [`Op`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// A constant.
    Const(f64),
    /// Input number `i`, i.e. `Ir::inputs()[i]`.
    Input(usize),
    /// The result of operation number `k`, i.e. `Ir::ops()[k]`.
    Temp(usize),
}

/// One assignment; operation number `k` defines temporary `t_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    /// a + b.
    Add(Operand, Operand),
    /// a − b.
    Sub(Operand, Operand),
    /// a · b.
    Mul(Operand, Operand),
    /// a / b.
    Div(Operand, Operand),
    /// −a.
    Neg(Operand),
    /// √a.
    Sqrt(Operand),
    /// sin a.
    Sin(Operand),
    /// cos a.
    Cos(Operand),
}

impl Op {
    /// The operands, in order.
    pub fn operands(&self) -> impl Iterator<Item = Operand> {
        let (a, b) = match *self {
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => (a, Some(b)),
            Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => (a, None),
        };
        std::iter::once(a).chain(b)
    }
}
