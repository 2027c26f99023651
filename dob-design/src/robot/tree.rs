//! The link–joint graph of a URDF: checked to be one tree with a single root, with each link's
//! child joints in document order (the depth-first joint order of architecture.md).

use std::collections::HashMap;

use super::error::LoadErrorKind;

/// The tree, by index into the document-ordered link and joint lists.
pub(super) struct Tree {
    pub root: usize,
    /// Per link: the joints whose parent it is, in document order.
    pub children: Vec<Vec<usize>>,
    /// Per link: the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<usize>>,
    /// Per joint: parent and child link.
    pub parent: Vec<usize>,
    pub child: Vec<usize>,
    pub link_index: HashMap<String, usize>,
    pub link_names: Vec<String>,
}

/// A joint as the graph sees it.
pub(super) struct Edge<'a> {
    pub name: &'a str,
    pub parent: &'a str,
    pub child: &'a str,
}

pub(super) fn build(links: &[&str], joints: &[Edge]) -> Result<Tree, LoadErrorKind> {
    if links.is_empty() {
        return Err(LoadErrorKind::NoLinks);
    }
    let mut link_index = HashMap::new();
    for (i, name) in links.iter().enumerate() {
        if link_index.insert((*name).to_owned(), i).is_some() {
            return Err(LoadErrorKind::DuplicateLink((*name).to_owned()));
        }
    }
    let mut joint_names = HashMap::new();
    for joint in joints {
        if joint_names.insert(joint.name, ()).is_some() {
            return Err(LoadErrorKind::DuplicateJoint(joint.name.to_owned()));
        }
    }
    let find = |joint: &Edge, role: &'static str, link: &str| {
        link_index
            .get(link)
            .copied()
            .ok_or_else(|| LoadErrorKind::MissingLink {
                joint: joint.name.to_owned(),
                role,
                link: link.to_owned(),
            })
    };
    let mut parent = Vec::with_capacity(joints.len());
    let mut child = Vec::with_capacity(joints.len());
    for joint in joints {
        parent.push(find(joint, "parent", joint.parent)?);
        child.push(find(joint, "child", joint.child)?);
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children = vec![Vec::new(); links.len()];
    for (j, joint) in joints.iter().enumerate() {
        if let Some(first) = parent_joint[child[j]] {
            return Err(LoadErrorKind::TwoParents {
                link: joint.child.to_owned(),
                first: joints[first].name.to_owned(),
                second: joint.name.to_owned(),
            });
        }
        parent_joint[child[j]] = Some(j);
        children[parent[j]].push(j);
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    if roots.len() > 1 {
        let names = roots.iter().map(|&l| links[l].to_owned()).collect();
        return Err(LoadErrorKind::SeveralRoots(names));
    }
    let tree = Tree {
        root: roots.first().copied().unwrap_or(0),
        children,
        parent_joint,
        parent,
        child,
        link_index,
        link_names: links.iter().map(|&l| l.to_owned()).collect(),
    };
    // Every link has at most one parent, so a link the root does not reach lies on or below
    // a cycle of parent joints (and with no root at all, every link does).
    let mut reached = vec![false; links.len()];
    if !roots.is_empty() {
        for l in tree.subtree(tree.root) {
            reached[l] = true;
        }
    }
    match reached.iter().position(|r| !r) {
        Some(start) => {
            let cycle = tree.cycle_above(start);
            match cycle[..] {
                [j] => Err(LoadErrorKind::SelfLoop {
                    joint: joints[j].name.to_owned(),
                    link: joints[j].child.to_owned(),
                }),
                _ => Err(LoadErrorKind::Cycle(
                    cycle.iter().map(|&j| joints[j].name.to_owned()).collect(),
                )),
            }
        }
        None => Ok(tree),
    }
}

impl Tree {
    /// The links of the subtree rooted at `link`, in depth-first order.
    pub fn subtree(&self, link: usize) -> Vec<usize> {
        let mut order = Vec::new();
        let mut stack = vec![link];
        while let Some(l) = stack.pop() {
            order.push(l);
            stack.extend(self.children[l].iter().rev().map(|&j| self.child[j]));
        }
        order
    }

    /// Whether `link` is `ancestor` or below it.
    pub fn is_below(&self, link: usize, ancestor: usize) -> bool {
        let mut l = link;
        loop {
            if l == ancestor {
                return true;
            }
            match self.parent_joint[l] {
                Some(j) => l = self.parent[j],
                None => return false,
            }
        }
    }

    /// The joints of the cycle found by walking up the parent joints from `start` (which the
    /// root does not reach), in document order.
    fn cycle_above(&self, start: usize) -> Vec<usize> {
        let mut seen = vec![false; self.parent_joint.len()];
        let mut l = start;
        while !seen[l] {
            seen[l] = true;
            // Unreached links always have a parent joint; stop otherwise.
            let Some(j) = self.parent_joint[l] else { break };
            l = self.parent[j];
        }
        let mut cycle = Vec::new();
        let first = l;
        while let Some(j) = self.parent_joint[l] {
            cycle.push(j);
            l = self.parent[j];
            if l == first {
                break;
            }
        }
        cycle.sort_unstable();
        cycle
    }
}
