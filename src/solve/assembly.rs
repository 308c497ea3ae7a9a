//! Sparse assembly: the sparsity pattern and every element's scatter slots are computed
//! once; numeric assembly of the tangent, the mass matrix and the resisting forces then
//! only adds numbers into preallocated storage.
//!
//! Matrices are stored as the upper triangle in compressed sparse columns (what the
//! symmetric factorisation reads). Elements contribute the symmetric part of their tangent.
//! A rigid-link slave's DOFs are eliminated: `δu_s = δu_m + δθ_m × r`, `δθ_s = δθ_m`, with
//! `r` the current (rotated) offset from the master, so an element at a slave node is
//! transformed onto the master's equations (`Tᵀ K T`).

use super::dofs::{DofMap, NodeDofs, NONE};
use super::state::State;
use crate::model::element::vec3::{mat_vec, M3};
use crate::model::{ElementDef, Model};
use crate::Result;
use nalgebra::SMatrix;

/// Force vector of one node: fx fy fz mx my mz.
pub type NodeVec = [f64; 6];

/// Where an element's local DOF goes.
#[derive(Debug, Clone, Copy)]
enum Local {
    /// Straight to position `e` of the element's equation set (NONE: fixed or absent).
    Direct(usize),
    /// Direction `d` of the rigid-link slave `node`.
    Slave { node: usize, d: usize },
}

/// Scatter information of one element.
#[derive(Debug, Clone)]
struct ElemMap {
    /// Local DOFs (12 for beams, 6 for cables and springs).
    local: Vec<Local>,
    /// Range in `eqs` of its equation set (sorted).
    eq_start: usize,
    eq_len: usize,
    /// Start in `slots` of its |E|×|E| slot table.
    slot_start: usize,
    has_slave: bool,
}

/// The assembler of one model: pattern and scatter maps, built once per analysis.
#[derive(Debug, Clone)]
pub struct Assembler {
    /// The DOF map.
    pub dofs: DofMap,
    /// Column pointers of the upper-triangular CSC pattern.
    pub col_ptr: Vec<usize>,
    /// Row indices of the pattern (sorted in each column).
    pub row_idx: Vec<usize>,
    elems: Vec<ElemMap>,
    /// Per node: slot table of its own DOF block (for nodal masses), as an element map.
    node_maps: Vec<ElemMap>,
    eqs: Vec<usize>,
    slots: Vec<usize>,
    /// Node ranges for assembling resisting forces on several threads (empty: one).
    parts: Vec<Part>,
}

/// One thread's share of a parallel force assembly: the nodes it writes and every element
/// at one of them. An element whose nodes fall in two parts is evaluated by both, each
/// adding only to its own nodes, so no two threads write the same node and every node
/// receives its elements' forces in the serial order (the sums are bit for bit the same).
#[derive(Debug, Clone)]
struct Part {
    nodes: std::ops::Range<usize>,
    elements: Vec<usize>,
}

/// Below this many elements a force assembly is not worth splitting over threads.
const PARALLEL_MIN_ELEMENTS: usize = 4000;

/// Split the nodes into `threads` ranges of about equal element work (an element counted
/// at its first node; a beam's corotational response costs several springs'), and list
/// each range's elements.
fn partition(model: &Model, threads: usize) -> Vec<Part> {
    if threads < 2 || model.elements.len() < PARALLEL_MIN_ELEMENTS {
        return Vec::new();
    }
    let cost = |e: &ElementDef| match e {
        ElementDef::Beam(_) => 8.0,
        ElementDef::Cable(_) => 3.0,
        ElementDef::Spring(_) => 1.0,
    };
    let nn = model.nodes.len();
    let mut work = vec![0.0; nn];
    for e in &model.elements {
        let [a, b] = e.nodes();
        work[a.min(b)] += cost(e);
    }
    let total: f64 = work.iter().sum();
    let mut bounds = vec![0];
    let mut acc = 0.0;
    for (n, w) in work.iter().enumerate() {
        acc += w;
        if acc >= total * bounds.len() as f64 / threads as f64 && bounds.len() < threads {
            bounds.push(n + 1);
        }
    }
    bounds.push(nn);
    bounds.dedup();
    let mut parts: Vec<Part> = bounds
        .windows(2)
        .map(|w| Part {
            nodes: w[0]..w[1],
            elements: Vec::new(),
        })
        .collect();
    let part_of = |n: usize| bounds.partition_point(|&b| b <= n) - 1;
    for (id, e) in model.elements.iter().enumerate() {
        let [a, b] = e.nodes();
        let (pa, pb) = (part_of(a), part_of(b));
        parts[pa].elements.push(id);
        if pb != pa {
            parts[pb].elements.push(id);
        }
    }
    parts
}

impl Assembler {
    /// Build the DOF map, the pattern and the scatter maps of `model`.
    pub fn new(model: &Model) -> Result<Self> {
        let dofs = DofMap::new(model)?;
        let mut eqs = Vec::new();
        let mut raw: Vec<(Vec<Local>, Vec<usize>, bool)> = Vec::new();
        let node_local =
            |n: usize, nd: usize, out: &mut Vec<Local>, set: &mut Vec<usize>| -> bool {
                match dofs.nodes[n] {
                    NodeDofs::Own(eq) => {
                        for &q in eq.iter().take(nd) {
                            if q != NONE {
                                set.push(q);
                            }
                            out.push(Local::Direct(q));
                        }
                        false
                    }
                    NodeDofs::Slave { master, .. } => {
                        if let NodeDofs::Own(eq) = dofs.nodes[master] {
                            set.extend(eq.iter().copied().filter(|&q| q != NONE));
                        }
                        for d in 0..nd {
                            out.push(Local::Slave { node: n, d });
                        }
                        true
                    }
                }
            };
        for e in &model.elements {
            let nd = e.element().node_dofs();
            let mut local = Vec::with_capacity(12);
            let mut set = Vec::with_capacity(24);
            let mut slave = false;
            for n in e.nodes() {
                slave |= node_local(n, nd, &mut local, &mut set);
            }
            raw.push((local, set, slave));
        }
        let mut node_raw = Vec::with_capacity(model.nodes.len());
        for n in 0..model.nodes.len() {
            let mut local = Vec::with_capacity(6);
            let mut set = Vec::with_capacity(6);
            let slave = node_local(n, dofs.ndof(n), &mut local, &mut set);
            node_raw.push((local, set, slave));
        }
        // Pattern: every pair of equations that share an element (upper triangle).
        let neq = dofs.neq;
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); neq];
        for (i, c) in cols.iter_mut().enumerate() {
            c.push(i);
        }
        for (_, set, _) in raw.iter_mut().chain(node_raw.iter_mut()) {
            set.sort_unstable();
            set.dedup();
            for (a, &qa) in set.iter().enumerate() {
                for &qb in &set[a..] {
                    cols[qb].push(qa);
                }
            }
        }
        let mut col_ptr = Vec::with_capacity(neq + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        drop(cols);
        let mut slots = Vec::new();
        let mut make = |(local, set, has_slave): (Vec<Local>, Vec<usize>, bool)| -> ElemMap {
            let eq_start = eqs.len();
            let slot_start = slots.len();
            for &qa in &set {
                for &qb in &set {
                    if qa <= qb {
                        let col = &row_idx[col_ptr[qb]..col_ptr[qb + 1]];
                        let k = col.binary_search(&qa).expect("pattern holds the pair");
                        slots.push(col_ptr[qb] + k);
                    } else {
                        slots.push(NONE);
                    }
                }
            }
            let local = local
                .into_iter()
                .map(|l| match l {
                    Local::Direct(q) if q != NONE => {
                        Local::Direct(set.binary_search(&q).expect("in set"))
                    }
                    other => other,
                })
                .collect();
            let eq_len = set.len();
            eqs.extend_from_slice(&set);
            ElemMap {
                local,
                eq_start,
                eq_len,
                slot_start,
                has_slave,
            }
        };
        let elems = raw.into_iter().map(&mut make).collect();
        let node_maps = node_raw.into_iter().map(&mut make).collect();
        Ok(Assembler {
            dofs,
            col_ptr,
            row_idx,
            elems,
            node_maps,
            eqs,
            slots,
            parts: partition(model, rayon::current_num_threads()),
        })
    }

    /// Number of equations.
    pub fn neq(&self) -> usize {
        self.dofs.neq
    }

    /// Number of stored (upper-triangle) entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Slot of the diagonal entry of equation `q`.
    pub fn diag_slot(&self, q: usize) -> usize {
        // The diagonal is the last stored row of an upper-triangular column.
        self.col_ptr[q + 1] - 1
    }

    /// Fill `t` (local DOF × equation-set position) for an element touching a slave node.
    fn transformation(&self, map: &ElemMap, state: &State, t: &mut [[f64; 24]; 12]) {
        let set = &self.eqs[map.eq_start..map.eq_start + map.eq_len];
        for (i, l) in map.local.iter().enumerate() {
            t[i][..map.eq_len].fill(0.0);
            match *l {
                Local::Direct(p) => {
                    if p != NONE {
                        t[i][p] = 1.0;
                    }
                }
                Local::Slave { node, d } => {
                    let NodeDofs::Slave { master, offset } = self.dofs.nodes[node] else {
                        continue;
                    };
                    let NodeDofs::Own(meq) = self.dofs.nodes[master] else {
                        continue;
                    };
                    let mut put = |dir: usize, c: f64| {
                        let q = meq[dir];
                        if q != NONE {
                            if let Ok(p) = set.binary_search(&q) {
                                t[i][p] += c;
                            }
                        }
                    };
                    put(d, 1.0);
                    if d < 3 {
                        // δu_s = δu_m + δw_m × r:  (δw × r)_d = δw_{d+1} r_{d+2} − δw_{d+2} r_{d+1}.
                        let r = rotated_offset(&state.rot[master], &offset);
                        let (e1, e2) = ((d + 1) % 3, (d + 2) % 3);
                        put(3 + e1, r[e2]);
                        put(3 + e2, -r[e1]);
                    }
                }
            }
        }
    }

    /// Add the `n×n` local matrix `k` of the element (or node) described by `map` into the
    /// upper-triangular `values`.
    fn scatter(&self, map: &ElemMap, state: &State, k: &SMatrix<f64, 12, 12>, values: &mut [f64]) {
        let n = map.local.len();
        let len = map.eq_len;
        let slots = &self.slots[map.slot_start..map.slot_start + len * len];
        if !map.has_slave {
            for i in 0..n {
                let Local::Direct(a) = map.local[i] else {
                    continue;
                };
                if a == NONE {
                    continue;
                }
                for j in 0..n {
                    let Local::Direct(b) = map.local[j] else {
                        continue;
                    };
                    if b == NONE {
                        continue;
                    }
                    let s = slots[a * len + b];
                    if s != NONE {
                        values[s] += k[(i, j)];
                    }
                }
            }
            return;
        }
        let mut t = [[0.0; 24]; 12];
        self.transformation(map, state, &mut t);
        // kt = Tᵀ K T, accumulated column by column of T.
        let mut kt_col = [0.0; 12];
        for b in 0..len {
            for (i, kc) in kt_col.iter_mut().enumerate().take(n) {
                *kc = (0..n).map(|j| k[(i, j)] * t[j][b]).sum();
            }
            for a in 0..=b {
                let s = slots[a * len + b];
                if s == NONE {
                    continue;
                }
                let v: f64 = (0..n).map(|i| t[i][a] * kt_col[i]).sum();
                values[s] += v;
            }
        }
    }

    /// Add the local force `f` of the element with nodes `nodes` into node space.
    /// Assemble the resisting forces in node space (`fnode`, every node, six components)
    /// and, if `values` is given, the tangent stiffness (upper triangle, zeroed first).
    pub fn resisting(
        &self,
        model: &Model,
        state: &State,
        fnode: &mut [NodeVec],
        values: Option<&mut [f64]>,
    ) {
        self.resisting_impl(model, state, fnode, values, None);
    }

    /// As [`Assembler::resisting`], from the elements with `keep[id]` alone (the region
    /// of a damping matrix).
    pub fn resisting_of(
        &self,
        model: &Model,
        state: &State,
        fnode: &mut [NodeVec],
        values: Option<&mut [f64]>,
        keep: &[bool],
    ) {
        self.resisting_impl(model, state, fnode, values, Some(keep));
    }

    fn resisting_impl(
        &self,
        model: &Model,
        state: &State,
        fnode: &mut [NodeVec],
        mut values: Option<&mut [f64]>,
        keep: Option<&[bool]>,
    ) {
        if values.is_none() && keep.is_none() && !self.parts.is_empty() {
            forces_in_parts(model, state, &self.parts, fnode);
            return;
        }
        fnode.fill([0.0; 6]);
        if let Some(v) = values.as_deref_mut() {
            v.fill(0.0);
        }
        let mut f = [0.0; 12];
        let mut k = SMatrix::<f64, 12, 12>::zeros();
        for (id, e) in model.elements.iter().enumerate() {
            if keep.is_some_and(|k| !k[id]) {
                continue;
            }
            f.fill(0.0);
            let want_k = values.is_some();
            element_response(model, state, id, &mut f, want_k.then_some(&mut k));
            add_force(e, &f, fnode, 0..fnode.len());
            if let Some(v) = values.as_deref_mut() {
                self.scatter(&self.elems[id], state, &k, v);
            }
        }
        if let Some(v) = values {
            self.constraint_stiffness(state, fnode, v);
        }
    }

    /// The geometric stiffness of the rigid links: a slave force `F` acts on its master
    /// through the rotating offset `r`, `M = r × F`, so `δM = S(F)·S(r)·δθ_m` (symmetric part
    /// added to the master's rotational block).
    fn constraint_stiffness(&self, state: &State, fnode: &[NodeVec], values: &mut [f64]) {
        let skew = |a: &[f64; 3]| [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
        let mut k = SMatrix::<f64, 12, 12>::zeros();
        for (n, nd) in self.dofs.nodes.iter().enumerate() {
            let NodeDofs::Slave { master, offset } = *nd else {
                continue;
            };
            let f = [fnode[n][0], fnode[n][1], fnode[n][2]];
            if f == [0.0; 3] {
                continue;
            }
            let r = rotated_offset(&state.rot[master], &offset);
            let (sf, sr) = (skew(&f), skew(&r));
            k.fill(0.0);
            for i in 0..3 {
                for j in 0..3 {
                    let fr: f64 = (0..3).map(|l| sf[i][l] * sr[l][j]).sum();
                    let rf: f64 = (0..3).map(|l| sr[i][l] * sf[l][j]).sum();
                    k[(3 + i, 3 + j)] = 0.5 * (fr + rf);
                }
            }
            self.scatter(&self.node_maps[master], state, &k, values);
        }
    }

    /// Assemble the mass matrix (upper triangle, zeroed first): consistent beam mass, lumped
    /// cable mass (Eq. 10 of the paper) and nodal masses.
    pub fn mass(&self, model: &Model, state: &State, values: &mut [f64]) {
        self.mass_impl(model, state, values, None);
    }

    /// As [`Assembler::mass`], from the elements with `elems[id]` and the lumped masses of
    /// the nodes with `nodes[n]` alone (the region of a damping matrix).
    pub fn mass_of(
        &self,
        model: &Model,
        state: &State,
        values: &mut [f64],
        elems: &[bool],
        nodes: &[bool],
    ) {
        self.mass_impl(model, state, values, Some((elems, nodes)));
    }

    fn mass_impl(
        &self,
        model: &Model,
        state: &State,
        values: &mut [f64],
        keep: Option<(&[bool], &[bool])>,
    ) {
        values.fill(0.0);
        let mut m = SMatrix::<f64, 12, 12>::zeros();
        for (id, e) in model.elements.iter().enumerate() {
            if keep.is_some_and(|(k, _)| !k[id]) {
                continue;
            }
            m.fill(0.0);
            if e.element().mass(model, &mut m) {
                self.scatter(&self.elems[id], state, &m, values);
            }
        }
        for (n, &mn) in model.mass.iter().enumerate() {
            if mn == 0.0 || keep.is_some_and(|(_, k)| !k[n]) {
                continue;
            }
            m.fill(0.0);
            for i in 0..3 {
                m[(i, i)] = mn;
            }
            self.scatter(&self.node_maps[n], state, &m, values);
        }
    }

    /// Assemble the damping matrix of the elements' own dashpots (upper triangle, zeroed
    /// first). Rayleigh damping is built by the transient solver from the mass and
    /// stiffness.
    pub fn damping(&self, model: &Model, state: &State, values: &mut [f64]) {
        values.fill(0.0);
        let mut c = SMatrix::<f64, 12, 12>::zeros();
        for (id, e) in model.elements.iter().enumerate() {
            if e.element().damping(&mut c) {
                self.scatter(&self.elems[id], state, &c, values);
            }
        }
    }

    /// `y = A x` for a symmetric matrix `A` stored as this pattern's upper triangle.
    pub fn sym_mul(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        for j in 0..self.neq() {
            let xj = x[j];
            let mut acc = 0.0;
            let (s, e) = (self.col_ptr[j], self.col_ptr[j + 1]);
            for (&i, &v) in self.row_idx[s..e].iter().zip(&values[s..e]) {
                if i == j {
                    acc += v * xj;
                } else {
                    y[i] += v * xj;
                    acc += v * x[i];
                }
            }
            y[j] += acc;
        }
    }

    /// `ya = A xa` and `yb = B xb` for two symmetric matrices of this pattern (upper
    /// triangles): the mass and damping products of a transient residual. On a large
    /// system with threads to spare the two run side by side; otherwise in one pass over
    /// the pattern, which would otherwise be read twice.
    pub fn sym_mul_pair(
        &self,
        (a, xa, ya): (&[f64], &[f64], &mut [f64]),
        (b, xb, yb): (&[f64], &[f64], &mut [f64]),
    ) {
        if !self.parts.is_empty() {
            rayon::join(|| self.sym_mul(a, xa, ya), || self.sym_mul(b, xb, yb));
            return;
        }
        ya.fill(0.0);
        yb.fill(0.0);
        for j in 0..self.neq() {
            let (xaj, xbj) = (xa[j], xb[j]);
            let (mut acc_a, mut acc_b) = (0.0, 0.0);
            let (s, e) = (self.col_ptr[j], self.col_ptr[j + 1]);
            for ((&i, &va), &vb) in self.row_idx[s..e].iter().zip(&a[s..e]).zip(&b[s..e]) {
                if i == j {
                    acc_a += va * xaj;
                    acc_b += vb * xbj;
                } else {
                    ya[i] += va * xaj;
                    acc_a += va * xa[i];
                    yb[i] += vb * xbj;
                    acc_b += vb * xb[i];
                }
            }
            ya[j] += acc_a;
            yb[j] += acc_b;
        }
    }

    /// Transfer node-space forces of rigid-link slaves to their masters
    /// (`F_m += F_s`, `M_m += r × F_s + M_s`) and gather the equation vector.
    pub fn gather(&self, state: &State, fnode: &mut [NodeVec], out: &mut [f64]) {
        for (n, nd) in self.dofs.nodes.iter().enumerate() {
            if let NodeDofs::Slave { master, offset } = *nd {
                let f = fnode[n];
                let r = rotated_offset(&state.rot[master], &offset);
                let m = [
                    r[1] * f[2] - r[2] * f[1],
                    r[2] * f[0] - r[0] * f[2],
                    r[0] * f[1] - r[1] * f[0],
                ];
                for i in 0..3 {
                    fnode[master][i] += f[i];
                    fnode[master][3 + i] += m[i] + f[3 + i];
                }
                fnode[n] = [0.0; 6];
            }
        }
        out.fill(0.0);
        for (q, &(n, d)) in self.dofs.eq_dof.iter().enumerate() {
            out[q] = fnode[n][d];
        }
    }

    /// Apply an equation-space increment `dx` to `state`: translations add, rotations
    /// compose (R ← exp(S(Δθ))·R); slaves follow their masters exactly.
    pub fn update(&self, state: &mut State, dx: &[f64]) {
        for (n, nd) in self.dofs.nodes.iter().enumerate() {
            if let NodeDofs::Own(eq) = nd {
                let get = |d: usize| if eq[d] == NONE { 0.0 } else { dx[eq[d]] };
                for d in 0..3 {
                    state.u[n][d] += get(d);
                }
                if self.dofs.rotational[n] {
                    let w = [get(3), get(4), get(5)];
                    if w != [0.0; 3] {
                        state.spin(n, &w);
                    }
                }
            }
        }
        self.follow_masters(state);
    }

    /// Component `d` (0–5) of node `n`'s motion in an equation-space vector `x` (an
    /// increment, a mode shape, a sensitivity): zero where fixed or absent, and for a
    /// rigid-link slave the motion its master gives it (`x_m + θ_m × r` for translations).
    pub fn node_component(&self, state: &State, x: &[f64], n: usize, d: usize) -> f64 {
        let own = |eq: &[usize; 6], k: usize| if eq[k] == NONE { 0.0 } else { x[eq[k]] };
        match self.dofs.nodes[n] {
            NodeDofs::Own(eq) => own(&eq, d),
            NodeDofs::Slave { master, offset } => {
                let NodeDofs::Own(eq) = self.dofs.nodes[master] else {
                    return 0.0;
                };
                if d >= 3 {
                    return own(&eq, d);
                }
                let r = rotated_offset(&state.rot[master], &offset);
                let (e1, e2) = ((d + 1) % 3, (d + 2) % 3);
                own(&eq, d) + own(&eq, 3 + e1) * r[e2] - own(&eq, 3 + e2) * r[e1]
            }
        }
    }

    /// Place every rigid-link slave where its master puts it: `u_s = u_m + (R_m − I)·r0`.
    pub fn follow_masters(&self, state: &mut State) {
        for (n, nd) in self.dofs.nodes.iter().enumerate() {
            if let NodeDofs::Slave { master, offset } = *nd {
                let r = rotated_offset(&state.rot[master], &offset);
                for d in 0..3 {
                    state.u[n][d] = state.u[master][d] + r[d] - offset[d];
                }
                state.rot[n] = state.rot[master];
            }
        }
    }
}

/// The resisting force (local DOFs) of element `id` at `state`, and optionally its tangent
/// (symmetric part), written into `f` and `k` (leading `n×n` block used).
pub fn element_response(
    model: &Model,
    state: &State,
    id: usize,
    f: &mut [f64; 12],
    k: Option<&mut SMatrix<f64, 12, 12>>,
) {
    let e = model.elements[id].element();
    e.response(model, &state.trial(model, e), &state.elements[id], f, k);
}

/// Add element `e`'s end forces `f` to those of its nodes in `nodes`, whose forces are
/// `fnode` (from `nodes.start` on).
fn add_force(e: &ElementDef, f: &[f64; 12], fnode: &mut [NodeVec], nodes: std::ops::Range<usize>) {
    let nd = e.element().node_dofs();
    for (k, n) in e.nodes().into_iter().enumerate() {
        if nodes.contains(&n) {
            for d in 0..nd {
                fnode[n - nodes.start][d] += f[k * nd + d];
            }
        }
    }
}

/// The resisting forces of `parts` (node ranges in order, covering `fnode`) assembled on
/// as many threads: halves of the list run side by side on disjoint halves of `fnode`.
fn forces_in_parts(model: &Model, state: &State, parts: &[Part], fnode: &mut [NodeVec]) {
    if let [part] = parts {
        fnode.fill([0.0; 6]);
        let mut f = [0.0; 12];
        for &id in &part.elements {
            f.fill(0.0);
            element_response(model, state, id, &mut f, None);
            add_force(&model.elements[id], &f, fnode, part.nodes.clone());
        }
        return;
    }
    let mid = parts.len() / 2;
    let (lo, hi) = fnode.split_at_mut(parts[mid].nodes.start - parts[0].nodes.start);
    rayon::join(
        || forces_in_parts(model, state, &parts[..mid], lo),
        || forces_in_parts(model, state, &parts[mid..], hi),
    );
}

/// Rotate a slave's offset with its master: `R_m · (x_s − x_m)`.
pub fn rotated_offset(rot: &M3<f64>, offset: &[f64; 3]) -> [f64; 3] {
    mat_vec(rot, offset)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::cable::StaySpec;

    /// A beam with a rigid-link offset anchor, a stay to it and a spring.
    fn model() -> Model {
        let mut m = Model::new();
        add_unit(&mut m, 0.0);
        m
    }

    /// One copy of [`model`]'s structure, shifted `y` sideways.
    fn add_unit(m: &mut Model, y: f64) {
        let (mat, sec) = crate::model::fixtures::steel_section(m);
        let node = |m: &mut Model, p: [f64; 3]| m.add_node([p[0], p[1] + y, p[2]]).unwrap();
        let a = node(m, [0.0, 0.0, 0.0]);
        let b = node(m, [10.0, 0.0, 0.0]);
        let c = node(m, [20.0, 0.0, 0.0]);
        m.add_beam(a, b, mat, sec, None).unwrap();
        m.add_beam(b, c, mat, sec, None).unwrap();
        m.fix(a, "all").unwrap();
        let anchor = node(m, [10.0, 3.0, 0.5]);
        m.add_rigid(b, anchor).unwrap();
        let top = node(m, [0.0, 3.0, 12.0]);
        m.fix(top, "all").unwrap();
        m.add_stay(
            top,
            anchor,
            StaySpec {
                e: 1.95e11,
                area: 0.002,
                rho: 7850.0,
                tension: 4e5,
                segments: 3,
                slack: false,
            },
        )
        .unwrap();
        let g = node(m, [20.0, -2.0, 0.0]);
        m.add_rigid(c, g).unwrap();
        let ground = node(m, [20.0, -2.0, -1.0]);
        m.fix(ground, "all").unwrap();
        m.add_spring(g, ground, [1e6, 2e6, 3e6], [0.0; 3]).unwrap();
    }

    /// Requirement: resisting forces assembled in parts on several threads equal the
    /// serial assembly bit for bit (beams, stay segments, springs, rigid-link slaves).
    #[test]
    fn parallel_forces_equal_serial_forces() {
        let mut m = Model::new();
        for k in 0..700 {
            add_unit(&mut m, 10.0 * k as f64);
        }
        assert!(m.elements.len() >= PARALLEL_MIN_ELEMENTS);
        let asm = Assembler::new(&m).unwrap();
        let mut st = State::undeformed(&m);
        let dx: Vec<f64> = (0..asm.neq())
            .map(|i| 0.01 * ((i as f64 * 1.7).sin()))
            .collect();
        asm.update(&mut st, &dx);
        let mut serial = vec![[1.0; 6]; m.nodes.len()];
        asm.resisting_of(&m, &st, &mut serial, None, &vec![true; m.elements.len()]);
        for threads in [2, 3, 7] {
            let parts = partition(&m, threads);
            assert_eq!(parts.len(), threads);
            let mut par = vec![[1.0; 6]; m.nodes.len()];
            forces_in_parts(&m, &st, &parts, &mut par);
            assert!(
                serial == par,
                "{threads} parts differ from the serial forces"
            );
        }
        assert!(serial.iter().flatten().any(|f| f.abs() > 1.0));
    }

    /// Requirement: the assembled tangent (rigid-link slaves eliminated) is the derivative
    /// of the assembled residual: symmetric parts agree with central differences to 1e-6.
    #[test]
    fn assembled_tangent_matches_central_differences() {
        let m = model();
        let asm = Assembler::new(&m).unwrap();
        let n = asm.neq();
        let mut st = State::undeformed(&m);
        // A deformed trial state.
        let dx: Vec<f64> = (0..n).map(|i| 0.01 * ((i as f64 * 1.7).sin())).collect();
        asm.update(&mut st, &dx);
        let mut fnode = vec![[0.0; 6]; m.nodes.len()];
        let mut values = vec![0.0; asm.nnz()];
        asm.resisting(&m, &st, &mut fnode, Some(&mut values));
        let mut k = vec![vec![0.0; n]; n];
        #[allow(clippy::needless_range_loop)] // symmetric fill needs both indices
        for c in 0..n {
            let cols = asm.col_ptr[c]..asm.col_ptr[c + 1];
            for (&r, &v) in asm.row_idx[cols.clone()].iter().zip(&values[cols]) {
                k[r][c] = v;
                k[c][r] = v;
            }
        }
        let force = |s: &State| {
            let mut f = vec![[0.0; 6]; m.nodes.len()];
            asm.resisting(&m, s, &mut f, None);
            let mut out = vec![0.0; n];
            asm.gather(s, &mut f, &mut out);
            out
        };
        let h = 1e-6;
        let mut kn = vec![vec![0.0; n]; n];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = h;
            let mut sp = st.clone();
            asm.update(&mut sp, &e);
            e[j] = -h;
            let mut sm = st.clone();
            asm.update(&mut sm, &e);
            let (fp, fm) = (force(&sp), force(&sm));
            for i in 0..n {
                kn[i][j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let scale = k.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                let sym = 0.5 * (kn[i][j] + kn[j][i]);
                assert!(
                    (sym - k[i][j]).abs() <= 1e-6 * scale,
                    "K[{i}][{j}] = {} but differences give {sym} (eq {:?}, {:?})",
                    k[i][j],
                    asm.dofs.describe(i),
                    asm.dofs.describe(j)
                );
            }
        }
    }

    /// Requirement: the paired product equals two products with the full symmetric
    /// matrices (from the stored upper triangles), to round-off.
    #[test]
    fn paired_symmetric_products_match_dense_products() {
        let m = model();
        let asm = Assembler::new(&m).unwrap();
        let n = asm.neq();
        let nnz = asm.nnz();
        let a: Vec<f64> = (0..nnz).map(|i| (i as f64 * 0.37).sin()).collect();
        let b: Vec<f64> = (0..nnz).map(|i| (i as f64 * 1.13).cos()).collect();
        let xa: Vec<f64> = (0..n).map(|i| 1.0 + (i as f64 * 0.7).sin()).collect();
        let xb: Vec<f64> = (0..n).map(|i| (i as f64 * 2.3).cos()).collect();
        let dense = |v: &[f64], x: &[f64]| {
            let mut y = vec![0.0; n];
            for c in 0..n {
                let cols = asm.col_ptr[c]..asm.col_ptr[c + 1];
                for (&r, &vp) in asm.row_idx[cols.clone()].iter().zip(&v[cols]) {
                    y[r] += vp * x[c];
                    if r != c {
                        y[c] += vp * x[r];
                    }
                }
            }
            y
        };
        let (mut ya, mut yb) = (vec![0.0; n], vec![0.0; n]);
        asm.sym_mul_pair((&a, &xa, &mut ya), (&b, &xb, &mut yb));
        for (y, d) in [(&ya, dense(&a, &xa)), (&yb, dense(&b, &xb))] {
            for i in 0..n {
                assert!(
                    (y[i] - d[i]).abs() <= 1e-12 * (1.0 + d[i].abs()),
                    "{i}: {} vs {}",
                    y[i],
                    d[i]
                );
            }
        }
    }
}
