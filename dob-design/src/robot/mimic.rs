//! `<mimic>` resolution: `q_dep = multiplier · q_master + offset`, followed through
//! mimics of mimics to the independent root master.

use std::collections::HashMap;

use super::error::LoadErrorKind;

/// A `<mimic>` element as written.
pub(super) struct MimicSpec<'a> {
    pub master: &'a str,
    pub multiplier: f64,
    pub offset: f64,
}

/// A dependent joint's relation to its independent root master (a joint index).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Dependence {
    pub master: usize,
    pub multiplier: f64,
    pub offset: f64,
}

/// What mimic resolution needs of a joint.
pub(super) struct MimicJoint<'a> {
    pub name: &'a str,
    pub fixed: bool,
    pub mimic: Option<MimicSpec<'a>>,
}

/// Per joint: its root master, for movable joints with a `<mimic>` (a `<mimic>` on a fixed joint
/// has nothing to drive and is ignored).
pub(super) fn resolve(joints: &[MimicJoint]) -> Result<Vec<Option<Dependence>>, LoadErrorKind> {
    let index: HashMap<&str, usize> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name, i))
        .collect();
    let direct = |j: usize| joints[j].mimic.as_ref().filter(|_| !joints[j].fixed);
    let mut resolved = Vec::with_capacity(joints.len());
    for j in 0..joints.len() {
        let mut dependence = None;
        let mut path = vec![j];
        let mut current = j;
        while let Some(spec) = direct(current) {
            let master = *index
                .get(spec.master)
                .ok_or_else(|| LoadErrorKind::MimicMissing {
                    joint: joints[current].name.to_owned(),
                    master: spec.master.to_owned(),
                })?;
            if joints[master].fixed {
                return Err(LoadErrorKind::MimicFixed {
                    joint: joints[current].name.to_owned(),
                    master: spec.master.to_owned(),
                });
            }
            if let Some(start) = path.iter().position(|&p| p == master) {
                let mut cycle: Vec<usize> = path[start..].to_vec();
                cycle.sort_unstable();
                let names = cycle.iter().map(|&c| joints[c].name.to_owned()).collect();
                return Err(LoadErrorKind::MimicCycle(names));
            }
            // q_j = a · q_current + b and q_current = m · q_master + o.
            let (a, b) = dependence.map_or((1.0, 0.0), |d: Dependence| (d.multiplier, d.offset));
            dependence = Some(Dependence {
                master,
                multiplier: a * spec.multiplier,
                offset: a * spec.offset + b,
            });
            path.push(master);
            current = master;
        }
        resolved.push(dependence);
    }
    Ok(resolved)
}
