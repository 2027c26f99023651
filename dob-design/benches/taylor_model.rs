//! Taylor-model enclosures on the 7-DOF example arm (`examples/urdf/panda_arm.urdf`): the cost of
//! one box of the branch and bound, beside the centred-form objective it improves on.
//!
//! The box: 1/16 of each side of the position box of the URDF limits (0.36 rad on the
//! 5.8 rad joints), centred at 0.37 of every side. Per box:
//! * `mass/K`: the Taylor models of order K of M's lower triangle;
//! * `eigen_min/taylor` and `eigen_min/centred`: one box of λmin(M) by [`TaylorEigen`] (order 4)
//!   and by the centred-form `MassEigen`;
//! * `observer`: one box of the weighted observer condition by [`ObserverCondition`] (order 4),
//!   with the diagonal L the weighted synthesis designs for this arm at |q̇| ≤ 2 rad/s, scaled
//!   by 2.75 so that the condition holds with a sampled margin of 0.5 and every velocity vertex
//!   is examined.
//!
//! Run: `cargo bench -p dob-design --bench taylor_model -- --warm-up-time 1 --measurement-time 3`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dob_design::bounds::certified::root_box;
use dob_design::bounds::enclosure::forms::{BoundForms, Form, QBox};
use dob_design::bounds::enclosure::objectives::{Extreme, MassEigen};
use dob_design::bounds::enclosure::search::BoxObjective;
use dob_design::bounds::enclosure::taylor_model::{ModelBox, Monomials, TaylorModel};
use dob_design::bounds::inertia::mass_eigenvalues::TaylorEigen;
use dob_design::bounds::observer::ObserverCondition;
use dob_design::dynamics::ClosedForm;
use dob_design::region::{Region, RegionSettings};
use dob_design::robot::{load_file, Selection};
use nalgebra::{DMatrix, DVector, Vector3};

/// The diagonal of L designed for the arm at |q̇| ≤ 2 rad/s (α = 1).
const DESIGNED_L: [f64; 7] = [7.085, 44.263, 2.280, 14.912, 0.957, 4.037, 0.031];

fn benches(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/urdf/panda_arm.urdf"
    );
    let robot = load_file(std::path::Path::new(path), &Selection::default()).expect("the example");
    let region = Region::new(&robot, &RegionSettings::default()).expect("the example's region");
    let mut closed = ClosedForm::derive(&robot, &Vector3::new(0.0, 0.0, -9.81));
    let forms = BoundForms::new(&mut closed);
    let root = root_box(&forms, &region);
    let side = |i: usize, t: f64| root.lo[i] + t * (root.hi[i] - root.lo[i]);
    let d = root.dims();
    let b = QBox::new(
        (0..d).map(|i| side(i, 0.37 - 1.0 / 32.0)).collect(),
        (0..d).map(|i| side(i, 0.37 + 1.0 / 32.0)).collect(),
    );
    let mut group = c.benchmark_group("taylor_model");
    for order in [4, 6] {
        let monomials = Monomials::new(d, order).expect("a small basis");
        group.bench_function(format!("mass/{order}"), |bench| {
            bench.iter(|| {
                let frame = ModelBox::new(&monomials, black_box(&b));
                let lanes: Vec<TaylorModel> =
                    (0..d).map(|l| TaylorModel::variable(&frame, l)).collect();
                let mass = forms.eval_in(Form::Mass, |l| lanes[l].clone());
                black_box(mass[0][0].range())
            })
        });
    }
    let taylor = TaylorEigen::new(&forms, Extreme::Smallest, 0.0, 4, 2.5e-3).expect("basis");
    group.bench_function("eigen_min/taylor", |bench| {
        bench.iter(|| black_box(taylor.bound(black_box(&b))))
    });
    let centred = MassEigen {
        forms: &forms,
        extreme: Extreme::Smallest,
        everywhere: 0.0,
    };
    group.bench_function("eigen_min/centred", |bench| {
        bench.iter(|| black_box(centred.bound(black_box(&b))))
    });
    let al = DMatrix::from_diagonal(&DVector::from_iterator(
        7,
        DESIGNED_L.iter().map(|l| 2.75 * l),
    ));
    let t = DMatrix::from_diagonal(&al.diagonal().map(|x| 1.0 / x.sqrt()));
    let observer =
        ObserverCondition::new(&forms, &al, &t, &[2.0; 7], 0.0, 4).expect("the arm's condition");
    group.bench_function("observer", |bench| {
        bench.iter(|| black_box(observer.bound(black_box(&b))))
    });
    group.finish();
}

criterion_group!(taylor_model, benches);
criterion_main!(taylor_model);
