//! The evaluators of the lowered form side by side on a synthetic graph shaped like a traced
//! recursive algorithm: the compiled f64 `Program`, the generic `Ir::eval` in f64, and the
//! generic `Ir::eval` in outward-rounded intervals.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::dynamics::symbols::{Q, QD};
use dob_design::expr::{
    Graph, Id, Interval, Ir, Label, Output, Program, Shape, Symbol, SymbolInfo,
};

/// The synthetic quantity and its time derivative.
const E: Symbol = Symbol::new(&SymbolInfo {
    text: "e",
    latex: "e",
    latex_subscript: "",
    angle: false,
});
const E_DOT: Symbol = Symbol::new(&SymbolInfo {
    text: "edot",
    latex: "\\dot e",
    latex_subscript: "",
    angle: false,
});

/// A chain of `n` planar rotations carrying a velocity-like recursion: each joint reuses the
/// previous joint's results, as a Newton–Euler pass does, giving a large DAG of shared nodes.
fn synthetic(n: usize) -> Ir {
    let mut g = Graph::new();
    let mut x = g.one();
    let mut y = g.zero();
    let mut w = g.zero();
    let mut outs = Vec::new();
    for i in 0..n {
        let q = g.var(Q.at(i));
        let qd = g.var(QD.at(i));
        let (c, s) = (g.cos(q), g.sin(q));
        let l = g.constant(0.3 + 0.1 * i as f64);
        let cx = g.mul(c, x);
        let sy = g.mul(s, y);
        let sx = g.mul(s, x);
        let cy = g.mul(c, y);
        let nx = g.sub(cx, sy);
        let ny = g.add(sx, cy);
        w = g.add(w, qd);
        let lw = g.mul(l, w);
        x = g.mul(lw, nx);
        y = g.mul(lw, ny);
        let e = g.dot(&[x, y], &[nx, ny]);
        outs.push(e);
    }
    let rates: Vec<Id> = g.time_derivatives(&outs, Q, QD);
    let block = |symbol, nodes: Vec<Id>| Output {
        label: Label::of(symbol),
        shape: Shape::Vector(nodes.len()),
        nodes,
    };
    Ir::lower(&g, &[block(E, outs), block(E_DOT, rates)])
}

fn bench_evaluators(c: &mut Criterion) {
    let ir = synthetic(40);
    let input: Vec<f64> = (0..ir.inputs().len())
        .map(|i| 0.1 * i as f64 - 1.0)
        .collect();
    let boxes: Vec<Interval> = input.iter().map(|&x| Interval::new(x, x + 0.01)).collect();
    let program = Program::new(&ir);
    let mut buffer = Vec::new();
    let mut out = vec![0.0; ir.results().len()];
    let mut temps = Vec::new();
    let mut interval_temps = Vec::new();
    let mut interval_out = vec![Interval::point(0.0); ir.results().len()];
    let name = format!("eval of {} ops", ir.op_count().total);
    let mut group = c.benchmark_group(name);
    group.bench_function("program_f64", |b| {
        b.iter(|| program.run(black_box(&input), &mut buffer, &mut out))
    });
    group.bench_function("generic_f64", |b| {
        b.iter(|| ir.eval(black_box(&input), &mut temps, &mut out))
    });
    group.bench_function("generic_interval", |b| {
        b.iter(|| ir.eval(black_box(&boxes), &mut interval_temps, &mut interval_out))
    });
    group.finish();
}

criterion_group!(benches, bench_evaluators);
criterion_main!(benches);
