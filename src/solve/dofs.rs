//! The DOF map: which directions of which node are unknowns. Only active DOFs get
//! equations: a node touched only by cables or springs carries ux uy uz; a node touched by a
//! beam (or the master of a rigid link) carries all six. Fixed directions get no equation,
//! and a rigid-link slave none of its own: its motion follows its master's.

use crate::model::{Model, DOF_NAMES};
use crate::{Error, Result};

/// Marker for "no equation" (fixed direction or absent DOF).
pub const NONE: usize = usize::MAX;

/// How one node's DOFs are numbered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeDofs {
    /// The node's own equations (NONE where fixed or absent).
    Own([usize; 6]),
    /// A rigid-link slave: it follows `master`, from which it is offset by `offset` as built.
    Slave {
        /// Master node.
        master: usize,
        /// Slave position minus master position, as built.
        offset: [f64; 3],
    },
}

/// Equation numbers of every node.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Per node.
    pub nodes: Vec<NodeDofs>,
    /// Does the node carry rotations?
    pub rotational: Vec<bool>,
    /// Number of equations.
    pub neq: usize,
    /// Node and direction of each equation.
    pub eq_dof: Vec<(usize, usize)>,
}

impl DofMap {
    /// Number the DOFs of `model`.
    pub fn new(model: &Model) -> Result<Self> {
        let n = model.nodes.len();
        let mut rotational = vec![false; n];
        for e in &model.elements {
            if e.element().node_dofs() == 6 {
                for &i in &e.nodes() {
                    rotational[i] = true;
                }
            }
        }
        let mut slave_of = vec![None; n];
        for &(m, s) in &model.rigid {
            slave_of[s] = Some(m);
            rotational[m] = true;
        }
        for (i, s) in slave_of.iter().enumerate() {
            if let Some(m) = s {
                if model.fixed[i].iter().any(|&f| f) {
                    return Err(Error::input(format!(
                        "rigid: node {i} is tied to node {m} and cannot also be fixed; fix node {m} instead"
                    )));
                }
            }
        }
        let mut nodes = Vec::with_capacity(n);
        let mut eq_dof = Vec::new();
        for i in 0..n {
            if let Some(m) = slave_of[i] {
                let (xs, xm) = (model.nodes[i], model.nodes[m]);
                nodes.push(NodeDofs::Slave {
                    master: m,
                    offset: [xs[0] - xm[0], xs[1] - xm[1], xs[2] - xm[2]],
                });
                continue;
            }
            let mut eq = [NONE; 6];
            let ndof = if rotational[i] { 6 } else { 3 };
            for (d, e) in eq.iter_mut().enumerate().take(ndof) {
                if !model.fixed[i][d] {
                    *e = eq_dof.len();
                    eq_dof.push((i, d));
                }
            }
            nodes.push(NodeDofs::Own(eq));
        }
        Ok(DofMap {
            neq: eq_dof.len(),
            nodes,
            rotational,
            eq_dof,
        })
    }

    /// Number of DOFs node `i` carries (3 or 6).
    pub fn ndof(&self, i: usize) -> usize {
        if self.rotational[i] {
            6
        } else {
            3
        }
    }

    /// The equation of direction `dof` (0–5) of node `node`, if the node owns it (not
    /// fixed, not a rigid-link slave, a rotation only on a node that has rotations).
    pub fn equation(&self, node: usize, dof: usize) -> Option<usize> {
        match self.nodes.get(node)? {
            NodeDofs::Own(eq) if dof < 6 && eq[dof] != NONE => Some(eq[dof]),
            _ => None,
        }
    }

    /// "node N direction D" for equation `eq`.
    pub fn describe(&self, eq: usize) -> (usize, &'static str) {
        let (n, d) = self.eq_dof[eq];
        (n, DOF_NAMES[d])
    }
}
