use dob_design::robot::*;
fn main() {
    for arg in std::env::args().skip(1) {
        let p = std::path::Path::new(&arg);
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        match load_file(p, &Selection::default()) {
            Ok(r) => {
                let mimics = r
                    .bodies
                    .iter()
                    .filter(|b| matches!(b.coord, Coord::Mimic { .. }))
                    .count();
                let cont = r
                    .joints
                    .iter()
                    .filter(|j| j.kind == JointKind::Revolute { continuous: true })
                    .count();
                let pris = r
                    .joints
                    .iter()
                    .filter(|j| j.kind == JointKind::Prismatic)
                    .count();
                let branches = r
                    .bodies
                    .iter()
                    .enumerate()
                    .filter(|(i, b)| b.parent != if *i == 0 { None } else { Some(i - 1) })
                    .count();
                println!("OK  {name}: base {} dof {} bodies {} mimic {} cont {} prism {} branch-points {} mass {:.3} warnings {}", r.base, r.dof(), r.bodies.len(), mimics, cont, pris, branches, r.moving_mass(), r.warnings.len());
                for w in &r.warnings {
                    println!("    W {w}");
                }
            }
            Err(e) => println!("ERR {e}"),
        }
    }
}
