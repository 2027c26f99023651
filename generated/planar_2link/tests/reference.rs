//! Generated with the crate: its functions against dob's numeric reference dynamics
//! (values baked in at generation), its controller's start, and a short closed loop.
#[rustfmt::skip]
mod reference {
    use dob_planar_2link::*;
    const K: usize = 8;
    const Q: [[f64; DOF]; K] = [
        [-0.3951387902504955, -2.603019077272893],
        [2.5922002743192163, 0.15795523763751085],
        [2.4285952240982924, 2.289168934055594],
        [-3.010208497377755, -0.9953565997147376],
        [-0.7454811637676477, 2.5718283663175354],
        [1.4552361475793107, -1.9456832441639371],
        [-0.24487832307584823, 2.6779110801752593],
        [2.760269186801607, -1.555388700534761],
    ];
    const QD: [[f64; DOF]; K] = [
        [1.101512202523056, 1.7605231490923836],
        [-0.6768102730822816, 0.2715569989884372],
        [-0.7845510447756425, 0.6635276916784998],
        [-0.25412673193283797, -1.420027107178562],
        [-0.6654666781620324, 0.24486049407764288],
        [-2.7788640183225493, -1.8807343659328488],
        [-1.0394418667116336, 1.4912991836272143],
        [0.35932964757804164, 0.28426418078139815],
    ];
    const QD_R: [[f64; DOF]; K] = [
        [2.630214165376554, 1.2111451014071701],
        [1.4763622513126966, 1.3836995031088026],
        [-2.8508331423075264, 2.963705157971779],
        [1.6562159717186817, -0.08085207117166693],
        [1.0657872887752884, 1.004607313453229],
        [-1.1968331396226162, -0.9878286197254467],
        [-0.6098512101231062, -1.6403355537619617],
        [-1.5591383069582376, -2.3546909422228985],
    ];
    const QDD_R: [[f64; DOF]; K] = [
        [-0.7525329128658278, 3.592493448069035],
        [-5.987425192019019, -5.247433308187479],
        [0.06090900377670616, 4.945903760524454],
        [-1.0898241363132266, -4.244614522468439],
        [5.637769042178334, -4.04271716949754],
        [2.2875672473670288, -1.992268613368049],
        [0.736245876265833, 5.476064349224661],
        [-5.913013355792939, -3.227886731525844],
    ];
    const TAU: [[f64; DOF]; K] = [
        [1.5215924457995342, 0.3123783399113176],
        [4.314443796991437, -0.22207139747143856],
        [0.7884928873844164, -0.15785604410267773],
        [-1.8640012548906548, 4.173534546898599],
        [4.7088244683388805, -2.67233952422282],
        [-1.9005287387625556, 2.6289268768059078],
        [3.054933834933099, -2.734265337754298],
        [-3.9615642951694596, -4.04852585217081],
    ];
    const MASS: [[[f64; DOF]; DOF]; K] = [
        [
            [0.8082254823798543, -0.09588725881007282],
            [-0.09588725881007282, 0.3333333333333333],
        ],
        [
            [2.6542176538636917, 0.8271088269318458],
            [0.8271088269318458, 0.3333333333333333],
        ],
        [
            [1.0085063504994567, 0.004253175249728347],
            [0.004253175249728347, 0.3333333333333333],
        ],
        [
            [2.210870420341332, 0.6054352101706658],
            [0.6054352101706658, 0.3333333333333333],
        ],
        [
            [0.8246385167516068, -0.08768074162419659],
            [-0.08768074162419659, 0.3333333333333333],
        ],
        [
            [1.3004993641722966, 0.15024968208614836],
            [0.15024968208614836, 0.3333333333333333],
        ],
        [
            [0.7722546655302274, -0.11387266723488632],
            [-0.11387266723488632, 0.3333333333333333],
        ],
        [
            [1.6820736833186016, 0.3410368416593008],
            [0.3410368416593008, 0.3333333333333333],
        ],
    ];
    const CORIOLIS: [[[f64; DOF]; DOF]; K] = [
        [[0.451496736201827, 0.7339861567936765], [-0.28248942059184945, 0.0]],
        [[-0.021357853389743494, 0.03187301393833125], [-0.05323086732807474, 0.0]],
        [[-0.24977763800820746, 0.045557898576875755], [-0.2953355365850832, 0.0]],
        [[-0.5956680593370975, -0.7022682618761028], [0.10660020253900525, 0.0]],
        [[-0.06604298731369534, 0.11344455129106694], [-0.17948753860476227, 0.0]],
        [[-0.8750577746775925, -2.167992390033999], [1.2929346153564063, 0.0]],
        [[-0.33348728660734483, -0.10104523103495533], [-0.23244205557238956, 0.0]],
        [[0.14211522000441776, 0.32175871845466286], [-0.1796434984502451, 0.0]],
    ];
    const GRAVITY: [[f64; DOF]; K] = [
        [8.726478575582052, -4.8546298450108765],
        [-17.08356368328373, -4.533994238087465],
        [-11.104129251294172, 0.026365119998283948],
        [-17.773593052276148, -3.1854141325163456],
        [9.572138759112322, -1.2398782118161575],
        [6.023495996747235, 4.32681015226961],
        [10.551639416384909, -3.7243655061728442],
        [-11.9030327164715, 1.7550318232491477],
    ];
    const REFERENCE_TORQUE: [[f64; DOF]; K] = [
        [9.850284799526527, -4.327981386418498],
        [-37.303120992031495, -11.313978944190795],
        [-10.174571791081235, 2.517211099305049],
        [-23.682667194355204, -5.083550586990141],
        [14.61930814894755, -3.273069909511323],
        [11.888041095701785, 2.4589998711240746],
        [10.865760386215394, -1.8410939358947098],
        [-23.92920479095288, -1.057396760111918],
    ];
    const ACCELERATION: [[f64; DOF]; K] = [
        [-9.503139834250204, 13.700831099978165],
        [17.885315864039306, -31.55162094254334],
        [11.573913271359396, -1.395458548069235],
        [1.2109925031328712, 19.95858341958063],
        [-6.665950927117992, -6.409139428240978],
        [-12.400712204575322, 11.274627814719546],
        [-10.141027061882793, -1.2188869072969912],
        [10.254300913455507, -27.708302512143284],
    ];
    /// κ(M) at each state, the amplification of relative errors by the solve of the
    /// forward dynamics.
    const CONDITION: [f64; K] = [
        2.6274136311542833,
        42.46357456586075,
        3.0258426245121,
        15.410501016019111,
        2.639654256556731,
        4.261438819601245,
        2.6183627184788247,
        6.997509729407855,
    ];
    /// p = M(q) q̇ and Cᵀ(q, q̇) q̇ (controller.md §6c, eq. (7)).
    const MOMENTUM: [[f64; DOF]; K] = [
        [0.7214584923933468, 0.4812200640516796],
        [-1.5717945842528391, -0.4692767513616958],
        [-0.7884026113914627, 0.21783906414037832],
        [-1.4215756847310177, -0.6271996404172628],
        [-0.5702390041423522, 0.1399687765599852],
        [-3.896490629519653, -1.0444348906245493],
        [-0.9725320468003471, 0.615463745673801],
        [0.701363502237728, 0.21729937505169766],
    ];
    const CORIOLIS_TRANSPOSE: [[f64; DOF]; K] = [
        [0.0, 0.8084947081912357],
        [-0.000000000000000001734723475976807, -0.02157198326755734],
        [0.000000000000000027755575615628914, -0.03574249692627063],
        [0.0, 0.17846513833072844],
        [0.0, -0.07549356870324862],
        [0.0, 6.024556044662585],
        [0.0, 0.10503064356928227],
        [0.0, 0.11561744690747633],
    ];
    /// The largest |entry| of `want` (at least 1e-12), and the largest |got − want|.
    fn deviation(got: &[f64], want: &[f64]) -> (f64, f64) {
        let scale = want.iter().fold(1e-12_f64, |m, x| m.max(x.abs()));
        let worst = got.iter().zip(want).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        (scale, worst)
    }
    fn flat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Vec<f64> {
        m.iter().flatten().copied().collect()
    }
    fn to32(x: &[f64; DOF]) -> [f32; DOF] {
        x.map(|v| v as f32)
    }
    fn widen<const R: usize>(x: &[f32; R]) -> [f64; R] {
        x.map(f64::from)
    }
    #[test]
    fn f64_matches_the_numeric_reference() {
        for k in 0..K {
            let checks = [
                ("M", flat(&mass_matrix(&Q[k])), flat(&MASS[k])),
                ("C", flat(&coriolis_matrix(&Q[k], &QD[k])), flat(&CORIOLIS[k])),
                ("G", gravity(&Q[k]).to_vec(), GRAVITY[k].to_vec()),
                (
                    "tau_ref",
                    reference_torque(&Q[k], &QD[k], &QD_R[k], &QDD_R[k]).to_vec(),
                    REFERENCE_TORQUE[k].to_vec(),
                ),
                (
                    "accel",
                    forward_dynamics(&Q[k], &QD[k], &TAU[k]).to_vec(),
                    ACCELERATION[k].to_vec(),
                ),
                ("p", momentum(&Q[k], &QD[k]).to_vec(), MOMENTUM[k].to_vec()),
                (
                    "CTqd",
                    coriolis_transpose(&Q[k], &QD[k]).to_vec(),
                    CORIOLIS_TRANSPOSE[k].to_vec(),
                ),
            ];
            for (name, got, want) in checks {
                let (scale, worst) = deviation(&got, &want);
                assert!(
                    worst <= 1e-10 * scale, "{name} at state {k}: {worst:e} of {scale:e}"
                );
            }
        }
    }
    #[test]
    fn f32_stays_within_its_bound() {
        for k in 0..K {
            let (q, qd) = (to32(&Q[k]), to32(&QD[k]));
            let m32 = mass_matrix(&q).map(|r| widen(&r));
            let c32 = coriolis_matrix(&q, &qd).map(|r| widen(&r));
            let checks = [
                ("M", flat(&m32), flat(&MASS[k]), 1e-4),
                ("C", flat(&c32), flat(&CORIOLIS[k]), 1e-4),
                ("G", widen(&gravity(&q)).to_vec(), GRAVITY[k].to_vec(), 1e-4),
                (
                    "tau_ref",
                    widen(&reference_torque(&q, &qd, &to32(&QD_R[k]), &to32(&QDD_R[k])))
                        .to_vec(),
                    REFERENCE_TORQUE[k].to_vec(),
                    1e-4,
                ),
                (
                    "accel",
                    widen(&forward_dynamics(&q, &qd, &to32(&TAU[k]))).to_vec(),
                    ACCELERATION[k].to_vec(),
                    1e-4 * CONDITION[k],
                ),
                ("p", widen(&momentum(&q, &qd)).to_vec(), MOMENTUM[k].to_vec(), 1e-4),
                (
                    "CTqd",
                    widen(&coriolis_transpose(&q, &qd)).to_vec(),
                    CORIOLIS_TRANSPOSE[k].to_vec(),
                    1e-4,
                ),
            ];
            for (name, got, want, bound) in checks {
                let (scale, worst) = deviation(&got, &want);
                assert!(
                    worst <= bound * scale,
                    "{name} at state {k}: {worst:e} of {scale:e} (bound {bound:e})"
                );
            }
        }
    }
    #[test]
    fn the_first_step_after_a_reset_has_no_estimate() {
        let gains = GAINS;
        let mut controller = Controller::new(gains, 1.0 / 1000.0);
        let (q, qd) = (Q[0], QD[0]);
        let reference = Reference {
            q: Q[1],
            qd: QD[1],
            qdd: QDD_R[1],
        };
        controller.reset(&q, &qd);
        let tau = controller.step(&q, &qd, &reference);
        let z1: Vec<f64> = (0..DOF).map(|i| q[i] - reference.q[i]).collect();
        let lambda = |v: &[f64], i: usize| gains.lambda[i] * v[i];
        let ed: Vec<f64> = (0..DOF).map(|i| qd[i] - reference.qd[i]).collect();
        let z2: Vec<f64> = (0..DOF).map(|i| ed[i] + lambda(&z1, i)).collect();
        let qd_r: [f64; DOF] = core::array::from_fn(|i| {
            reference.qd[i] - lambda(&z1, i)
        });
        let qdd_r: [f64; DOF] = core::array::from_fn(|i| {
            reference.qdd[i] - lambda(&ed, i)
        });
        let m = MASS[0];
        let c = CORIOLIS[0];
        let want: Vec<f64> = (0..DOF)
            .map(|i| {
                let t: f64 = (0..DOF)
                    .map(|j| m[i][j] * (qdd_r[j] - gains.k1 * z2[j]) + c[i][j] * qd_r[j])
                    .sum::<f64>() + GRAVITY[0][i];
                t.clamp(-gains.effort[i], gains.effort[i])
            })
            .collect();
        let (scale, worst) = deviation(&tau, &want);
        assert!(worst <= 1e-9 * scale, "{worst:e} of {scale:e}");
        assert_eq!(controller.disturbance_estimate(), [0.0; DOF]);
    }
    #[test]
    fn it_tracks_and_estimates_a_constant_disturbance_on_its_own_model() {
        let h = 1.0 / 1000.0;
        let gains = GAINS;
        let mut controller = Controller::new(gains, h);
        let hold = Q[0];
        let disturbance: [f64; DOF] = core::array::from_fn(|i| {
            0.01 * gains.effort[i].min(10.0) * if i % 2 == 0 { 1.0 } else { -1.0 }
        });
        let mut q: [f64; DOF] = core::array::from_fn(|i| hold[i] + 0.01);
        let mut qd = [0.0; DOF];
        let reference = Reference {
            q: hold,
            qd: [0.0; DOF],
            qdd: [0.0; DOF],
        };
        let plant = |q: &[f64; DOF], qd: &[f64; DOF], tau: &[f64; DOF]| {
            let net: [f64; DOF] = core::array::from_fn(|i| tau[i] - disturbance[i]);
            forward_dynamics(q, qd, &net)
        };
        let error = |q: &[f64; DOF]| {
            (0..DOF).map(|i| (q[i] - hold[i]).powi(2)).sum::<f64>().sqrt()
        };
        let start = error(&q);
        let steps = (0.2502075632077141 / h) as usize;
        for _ in 0..steps {
            let tau = controller.step(&q, &qd, &reference);
            let sub = 4;
            let dt = h / sub as f64;
            for _ in 0..sub {
                let add = |a: &[f64; DOF], b: &[f64; DOF], s: f64| -> [f64; DOF] {
                    core::array::from_fn(|i| a[i] + s * b[i])
                };
                let k1q = qd;
                let k1v = plant(&q, &qd, &tau);
                let k2q = add(&qd, &k1v, dt / 2.0);
                let k2v = plant(&add(&q, &k1q, dt / 2.0), &k2q, &tau);
                let k3q = add(&qd, &k2v, dt / 2.0);
                let k3v = plant(&add(&q, &k2q, dt / 2.0), &k3q, &tau);
                let k4q = add(&qd, &k3v, dt);
                let k4v = plant(&add(&q, &k3q, dt), &k4q, &tau);
                q = core::array::from_fn(|i| {
                    q[i] + dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i])
                });
                qd = core::array::from_fn(|i| {
                    qd[i] + dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])
                });
            }
        }
        let estimate = controller.disturbance_estimate();
        let miss = (0..DOF)
            .map(|i| (estimate[i] - disturbance[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let size = disturbance.iter().map(|d| d * d).sum::<f64>().sqrt();
        assert!(
            error(& q) <= start / 10.0, "tracking error {:e} from {start:e}", error(& q)
        );
        assert!(miss <= size / 10.0, "estimate off by {miss:e} of {size:e}");
        assert_eq!(controller.fault_count(), 0);
    }
}
