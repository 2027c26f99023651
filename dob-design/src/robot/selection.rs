//! Chain selection and locking: `--base LINK --tip LINK --lock JOINT=VALUE`.
//!
//! The base link becomes the fixed base. With a tip, only the joints on the chain from base to
//! tip move; every other joint below the base (beyond the tip, or on a side branch) is held at
//! its `--lock` value or 0, so what it carries is lumped into the chain link it hangs from.

use std::collections::HashMap;

use super::error::LoadErrorKind;
use super::mimic::Dependence;
use super::tree::Tree;

/// Which chain to keep and which joints to freeze.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// The link that becomes the fixed base (default: the root link).
    pub base: Option<String>,
    /// The last link of the chain (default: keep the whole subtree below the base).
    pub tip: Option<String>,
    /// Joints frozen at a position, `(name, value)`: movable, not mimic-dependent (locking a
    /// master holds its dependents), within the position limits. A lock on a joint above the
    /// base is accepted and has no effect.
    pub locks: Vec<(String, f64)>,
}

/// What a joint below the base becomes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Role {
    /// An independent coordinate.
    Independent,
    /// Driven by an independent coordinate (a joint index).
    Mimic(Dependence),
    /// Rigid at this position (fixed joints, locked joints, joints off the chain).
    Held(f64),
}

/// What the selection needs of a joint.
pub(super) struct SelectableJoint<'a> {
    pub name: &'a str,
    pub fixed: bool,
    pub position_limits: Option<(f64, f64)>,
}

/// The base link and the role of every joint (joints outside the base's subtree get `Held(0)`
/// and are never visited).
pub(super) fn resolve(
    selection: &Selection,
    tree: &Tree,
    joints: &[SelectableJoint],
    dependences: &[Option<Dependence>],
) -> Result<(usize, Vec<Role>), LoadErrorKind> {
    let link =
        |option: &'static str, name: &Option<String>| match name {
            None => Ok(None),
            Some(name) => tree.link_index.get(name).copied().map(Some).ok_or_else(|| {
                LoadErrorKind::UnknownLink {
                    option,
                    link: name.clone(),
                }
            }),
        };
    let base = link("--base", &selection.base)?.unwrap_or(tree.root);
    let tip = link("--tip", &selection.tip)?;
    let locks = locks(selection, joints, dependences)?;

    let below_base = |j: usize| tree.child[j] != base && tree.is_below(tree.child[j], base);
    let on_chain: Box<dyn Fn(usize) -> bool> = match tip {
        None => Box::new(below_base),
        Some(tip) => {
            if !tree.is_below(tip, base) {
                return Err(LoadErrorKind::TipNotBelowBase {
                    tip: selection.tip.clone().unwrap_or_default(),
                    base: tree.link_names[base].clone(),
                });
            }
            Box::new(move |j| below_base(j) && tree.is_below(tip, tree.child[j]))
        }
    };
    let held = |j: usize| locks.get(&j).copied().unwrap_or(0.0);
    let mut roles: Vec<Role> = (0..joints.len())
        .map(|j| {
            if joints[j].fixed || locks.contains_key(&j) || !on_chain(j) {
                Role::Held(held(j))
            } else {
                Role::Independent
            }
        })
        .collect();
    for (j, dependence) in dependences.iter().enumerate() {
        if let Some(d) = dependence {
            roles[j] = if roles[d.master] == Role::Independent && on_chain(j) {
                Role::Mimic(*d)
            } else {
                Role::Held(d.multiplier * held(d.master) + d.offset)
            };
        }
    }
    Ok((base, roles))
}

/// The validated `--lock` values by joint index.
fn locks(
    selection: &Selection,
    joints: &[SelectableJoint],
    dependences: &[Option<Dependence>],
) -> Result<HashMap<usize, f64>, LoadErrorKind> {
    let index: HashMap<&str, usize> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name, i))
        .collect();
    let mut locks = HashMap::new();
    for (name, value) in &selection.locks {
        let (joint, value) = (name.clone(), *value);
        let j = *index.get(name.as_str()).ok_or(LoadErrorKind::LockUnknown {
            joint: joint.clone(),
            value,
        })?;
        if joints[j].fixed {
            return Err(LoadErrorKind::LockFixed { joint, value });
        }
        if let Some(d) = dependences[j] {
            let master = joints[d.master].name.to_owned();
            return Err(LoadErrorKind::LockMimic {
                joint,
                value,
                master,
            });
        }
        if !value.is_finite() {
            return Err(LoadErrorKind::LockNotFinite { joint, value });
        }
        if let Some((lower, upper)) = joints[j].position_limits {
            if !(lower..=upper).contains(&value) {
                return Err(LoadErrorKind::LockOutOfLimits {
                    joint,
                    value,
                    lower,
                    upper,
                });
            }
        }
        if locks.insert(j, value).is_some() {
            return Err(LoadErrorKind::LockTwice(joint));
        }
    }
    Ok(locks)
}
