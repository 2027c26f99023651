//! Tape evaluation: the allocation-free `eval_into` against the convenience `eval`, on a
//! synthetic graph shaped like a traced recursive algorithm (issue 3 §5).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::expr::{Graph, Id, Tape, Var};

/// A chain of `n` planar rotations carrying a velocity-like recursion: each joint reuses the
/// previous joint's results, as a Newton–Euler pass does, giving a large DAG of shared nodes.
fn synthetic(n: usize) -> (Graph, Vec<(String, Id)>) {
    let mut g = Graph::new();
    let mut x = g.one();
    let mut y = g.zero();
    let mut w = g.zero();
    let mut outs = Vec::new();
    for i in 0..n {
        let q = g.var(Var::Q(i));
        let qd = g.var(Var::Qd(i));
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
        outs.push((format!("e[{i}]"), e));
    }
    let targets: Vec<Id> = outs.iter().map(|&(_, id)| id).collect();
    for (i, d) in g.time_derivatives(&targets, n).into_iter().enumerate() {
        outs.push((format!("edot[{i}]"), d));
    }
    (g, outs)
}

fn bench_tape(c: &mut Criterion) {
    let (g, outs) = synthetic(40);
    let tape = Tape::new(&g, &outs);
    let input: Vec<f64> = (0..tape.inputs().len())
        .map(|i| 0.1 * i as f64 - 1.0)
        .collect();
    let values = |v: Var| match v {
        Var::Q(i) | Var::Qd(i) => 0.05 * i as f64 - 0.7,
        _ => 0.0,
    };
    let mut scratch = Vec::new();
    let mut out = vec![0.0; tape.outputs().len()];
    let name = format!("tape of {} ops", tape.op_count().total);
    let mut group = c.benchmark_group(name);
    group.bench_function("eval_into", |b| {
        b.iter(|| tape.eval_into(black_box(&input), &mut scratch, &mut out))
    });
    group.bench_function("eval", |b| b.iter(|| tape.eval(black_box(&values))));
    group.finish();
}

criterion_group!(benches, bench_tape);
criterion_main!(benches);
