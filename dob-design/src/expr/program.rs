//! The compiled f64 fast path of an [`Ir`], built only when asked for: every value lives in
//! one buffer laid out as [constants | inputs | temporaries], and each instruction names its
//! operands by slot, so evaluation is one tight loop with a single dispatch per operation. It
//! computes bit for bit what `Ir::eval::<f64>` computes (the same operations, libm's sin and
//! cos).

use super::ir::Ir;
use super::ops::{Op, Operand};
use std::collections::HashMap;

#[derive(Clone, Copy, Debug)]
enum Kind {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Sqrt,
    Sin,
    Cos,
}

/// One operation reading slots `a` and `b` (unary operations ignore `b`).
#[derive(Clone, Copy, Debug)]
struct Instr {
    kind: Kind,
    a: u32,
    b: u32,
}

/// An [`Ir`] compiled for fast repeated f64 evaluation.
#[derive(Clone, Debug)]
pub struct Program {
    constants: Vec<f64>,
    inputs: usize,
    instrs: Vec<Instr>,
    results: Vec<u32>,
}

impl Program {
    /// Compiles `ir`.
    pub fn new(ir: &Ir) -> Program {
        let (inputs, ops, results) = (ir.inputs().len(), ir.ops(), ir.results());
        let mut constants = Vec::new();
        let mut constant_slot: HashMap<u64, u32> = HashMap::new();
        let mut operand_slots: Vec<Vec<Operand>> = Vec::new();
        for op in ops {
            operand_slots.push(op.operands().collect());
        }
        operand_slots.push(results.to_vec());
        for operand in operand_slots.iter().flatten() {
            if let Operand::Const(c) = *operand {
                constant_slot.entry(c.to_bits()).or_insert_with(|| {
                    constants.push(c);
                    (constants.len() - 1) as u32
                });
            }
        }
        let temps = (constants.len() + inputs) as u32;
        let slot = |o: Operand| match o {
            Operand::Const(c) => constant_slot[&c.to_bits()],
            Operand::Input(i) => (constants.len() + i) as u32,
            Operand::Temp(k) => temps + k as u32,
        };
        let instrs = ops
            .iter()
            .map(|op| {
                let (kind, a, b) = match *op {
                    Op::Add(a, b) => (Kind::Add, a, b),
                    Op::Sub(a, b) => (Kind::Sub, a, b),
                    Op::Mul(a, b) => (Kind::Mul, a, b),
                    Op::Div(a, b) => (Kind::Div, a, b),
                    Op::Neg(a) => (Kind::Neg, a, a),
                    Op::Sqrt(a) => (Kind::Sqrt, a, a),
                    Op::Sin(a) => (Kind::Sin, a, a),
                    Op::Cos(a) => (Kind::Cos, a, a),
                };
                Instr {
                    kind,
                    a: slot(a),
                    b: slot(b),
                }
            })
            .collect();
        Program {
            results: results.iter().map(|&r| slot(r)).collect(),
            constants,
            inputs,
            instrs,
        }
    }

    /// Evaluates: `input[i]` is the value of `Ir::inputs()[i]`, `out` gets one value per
    /// result. `buffer` is resized to the number of slots; no allocation once it has that size.
    ///
    /// # Panics
    /// If `input` or `out` has the wrong length (a bug of the caller).
    pub fn run(&self, input: &[f64], buffer: &mut Vec<f64>, out: &mut [f64]) {
        assert_eq!(input.len(), self.inputs, "one value per input");
        assert_eq!(out.len(), self.results.len(), "one slot per output");
        let nc = self.constants.len();
        let base = nc + self.inputs;
        buffer.resize(base + self.instrs.len(), 0.0);
        buffer[..nc].copy_from_slice(&self.constants);
        buffer[nc..base].copy_from_slice(input);
        for (k, ins) in self.instrs.iter().enumerate() {
            let x = buffer[ins.a as usize];
            let y = buffer[ins.b as usize];
            buffer[base + k] = match ins.kind {
                Kind::Add => x + y,
                Kind::Sub => x - y,
                Kind::Mul => x * y,
                Kind::Div => x / y,
                Kind::Neg => -x,
                Kind::Sqrt => x.sqrt(),
                Kind::Sin => libm::sin(x),
                Kind::Cos => libm::cos(x),
            };
        }
        for (o, &r) in out.iter_mut().zip(&self.results) {
            *o = buffer[r as usize];
        }
    }
}
