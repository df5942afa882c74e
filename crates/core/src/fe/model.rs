//! A general 3D frame model: nodes, beam elements with rigid end offsets,
//! six-component springs, point masses, fixed DOFs and exact constraints;
//! assembled into sparse K and M on the free DOFs.
//!
//! Full DOF numbering: 6·node + (ux, uy, uz, rx, ry, rz), global axes.

use super::FeError;
use super::beam::{self, LocalBlock, MassMatrix, Mat12};
use super::constraint::DofMap;
use super::frame::{Mat6, Vec3, member_frame, offset_map, rotate6};
use super::restraint::Restraint;
use super::section::BeamProperties;
use super::sparse::{SparseMatrix, from_triplets};
use faer::sparse::Triplet;
use nalgebra::{DMatrix, Dyn, Matrix3, OMatrix, SMatrix, SVector, U6, U12};

/// DOFs per node.
pub const DOFS_PER_NODE: usize = 6;

/// The member group an element belongs to (mode classification, output).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    /// Track beam `beam` (0 = left), span `span`.
    TrackBeam {
        /// Track-beam index.
        beam: usize,
        /// Span index.
        span: usize,
    },
    /// Column of the pier at support `support`.
    Pier {
        /// Support index.
        support: usize,
    },
    /// Pier cap (rigid; its mass).
    PierCap {
        /// Support index.
        support: usize,
    },
    /// Cross-beam between the track beams.
    CrossBeam,
    /// Plan bracing.
    Bracing,
    /// Bearing springs.
    Bearing,
    /// Anything else (user-built models).
    Other,
}

/// A point rigidly attached to a node: the node plus an offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeRef {
    /// Node index.
    pub node: usize,
    /// Offset from the node to the point, global m.
    pub offset: Vec3,
}

impl NodeRef {
    /// The node itself.
    pub fn at(node: usize) -> Self {
        NodeRef {
            node,
            offset: Vec3::zeros(),
        }
    }

    /// A point at `offset` from `node`.
    pub fn offset(node: usize, offset: Vec3) -> Self {
        NodeRef { node, offset }
    }
}

/// A 12-DOF beam between two points attached to two nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamElement {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Rigid offsets from the nodes to the element ends.
    pub offsets: [Vec3; 2],
    /// Local axes (rows e_x, e_y, e_z).
    pub frame: Matrix3<f64>,
    /// Flexible length between the element ends, m.
    pub length_m: f64,
    /// Stiffness and inertia.
    pub props: BeamProperties,
    /// Timoshenko shear deformation.
    pub shear: bool,
    /// Consistent or lumped mass.
    pub mass: MassMatrix,
    /// Member group.
    pub group: Group,
}

impl BeamElement {
    /// Full DOF indices of the element (12).
    pub fn dofs(&self) -> [usize; 12] {
        let mut d = [0; 12];
        for (k, n) in self.nodes.iter().enumerate() {
            for i in 0..6 {
                d[6 * k + i] = 6 * n + i;
            }
        }
        d
    }

    /// G: global node DOFs → local element-end DOFs (offsets, then rotation).
    pub fn transform(&self) -> Mat12 {
        let r6 = rotate6(&self.frame);
        let mut g = Mat12::zeros();
        for k in 0..2 {
            g.fixed_view_mut::<6, 6>(6 * k, 6 * k)
                .copy_from(&(r6 * offset_map(&self.offsets[k])));
        }
        g
    }

    /// Local stiffness.
    pub fn local_stiffness(&self) -> Mat12 {
        beam::local_stiffness(&self.props, self.length_m, self.shear)
    }

    /// Local mass.
    pub fn local_mass(&self) -> Mat12 {
        match self.mass {
            MassMatrix::Consistent => {
                beam::local_consistent_mass(&self.props, self.length_m, self.shear)
            }
            MassMatrix::Lumped => beam::local_lumped_mass(&self.props, self.length_m),
        }
    }
}

/// A six-component spring between a point of node `a` and a point of node
/// `b` (or the ground), in its own axes.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringElement {
    /// First end.
    pub a: NodeRef,
    /// Second end; `None` is the ground.
    pub b: Option<NodeRef>,
    /// Spring axes (rows), global.
    pub frame: Matrix3<f64>,
    /// Stiffness (x, y, z translations N/m; rotations N·m/rad) in those axes.
    pub stiffness: [f64; 6],
    /// Member group.
    pub group: Group,
}

impl SpringElement {
    /// Full DOFs (6 or 12) and the relative-displacement map B (6 × 12,
    /// only the first 6 columns used for a grounded spring): d = B q with
    /// d = R (u_b − u_a).
    fn kinematics(&self) -> (Vec<usize>, SMatrix<f64, 6, 12>) {
        relative_map(&self.a, self.b.as_ref(), &self.frame)
    }

    /// Element stiffness on its full DOFs (6 or 12, returned first): Bᵀ diag(k) B.
    pub fn stiffness_matrix(&self) -> (Vec<usize>, SMatrix<f64, 12, 12>) {
        let (dofs, b) = self.kinematics();
        let k = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from(self.stiffness));
        (dofs, b.transpose() * k * b)
    }
}

/// The relative displacement d = R (u_b − u_a) of two attached points as a
/// 6 × 12 map on (node a DOFs, node b DOFs). With `b = None` the point is
/// measured against the ground and only node a's six DOFs appear
/// (d = −R u_a).
fn relative_map(
    a: &NodeRef,
    b: Option<&NodeRef>,
    frame: &Matrix3<f64>,
) -> (Vec<usize>, SMatrix<f64, 6, 12>) {
    let r6 = rotate6(frame);
    let mut map = SMatrix::<f64, 6, 12>::zeros();
    map.fixed_view_mut::<6, 6>(0, 0)
        .copy_from(&(-(r6 * offset_map(&a.offset))));
    let mut dofs: Vec<usize> = (0..6).map(|i| 6 * a.node + i).collect();
    if let Some(b) = b {
        map.fixed_view_mut::<6, 6>(0, 6)
            .copy_from(&(r6 * offset_map(&b.offset)));
        dofs.extend((0..6).map(|i| 6 * b.node + i));
    }
    (dofs, map)
}

/// A rigid body (mass and inertia about its centroid, global axes)
/// attached to a node at an offset.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// Where its centroid is.
    pub at: NodeRef,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Moments of inertia about global x, y, z through the centroid, kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Member group.
    pub group: Group,
}

impl PointMass {
    /// Mass matrix on the node's six DOFs: Eᵀ diag(m, m, m, I) E.
    pub fn mass_matrix(&self) -> Mat6 {
        let e = offset_map(&self.at.offset);
        let [ix, iy, iz] = self.inertia_kg_m2;
        let m = self.mass_kg;
        let d = Mat6::from_diagonal(&SVector::<f64, 6>::from([m, m, m, ix, iy, iz]));
        e.transpose() * d * e
    }
}

/// Builds a [`Model`] element by element.
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    nodes: Vec<Vec3>,
    beams: Vec<BeamElement>,
    springs: Vec<SpringElement>,
    masses: Vec<PointMass>,
    fixed: Vec<bool>,
    constraints: Vec<Vec<(usize, f64)>>,
}

impl ModelBuilder {
    /// An empty model.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a node at `xyz` (m) and returns its index.
    pub fn add_node(&mut self, xyz: Vec3) -> usize {
        self.nodes.push(xyz);
        self.fixed.extend([false; DOFS_PER_NODE]);
        self.nodes.len() - 1
    }

    /// Number of nodes so far.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Coordinates of a node.
    pub fn node(&self, i: usize) -> Vec3 {
        self.nodes[i]
    }

    fn check_node(&self, n: usize) -> Result<(), FeError> {
        if n < self.nodes.len() {
            Ok(())
        } else {
            Err(FeError::Build(format!(
                "node {n} does not exist ({} nodes)",
                self.nodes.len()
            )))
        }
    }

    /// Adds a beam between the points `a` and `b`; its local axes follow
    /// [`member_frame`]. Returns the element index.
    pub fn add_beam(
        &mut self,
        a: NodeRef,
        b: NodeRef,
        props: BeamProperties,
        shear: bool,
        mass: MassMatrix,
        group: Group,
    ) -> Result<usize, FeError> {
        self.add_beam_rolled(a, b, props, shear, mass, group, None)
    }

    /// [`Self::add_beam`] with the local z axis the part of `up` normal to
    /// the element axis (a canted track beam on a chord of a curve);
    /// `None`: [`member_frame`]. `up` must not be parallel to the axis.
    #[allow(clippy::too_many_arguments)]
    pub fn add_beam_rolled(
        &mut self,
        a: NodeRef,
        b: NodeRef,
        props: BeamProperties,
        shear: bool,
        mass: MassMatrix,
        group: Group,
        up: Option<Vec3>,
    ) -> Result<usize, FeError> {
        self.check_node(a.node)?;
        self.check_node(b.node)?;
        let pa = self.nodes[a.node] + a.offset;
        let pb = self.nodes[b.node] + b.offset;
        let axis = pb - pa;
        let length = axis.norm();
        if length.is_nan() || length <= 1e-9 {
            return Err(FeError::Build(format!(
                "beam between nodes {} and {} has zero length",
                a.node, b.node
            )));
        }
        let frame = match up {
            None => member_frame(axis),
            Some(up) => {
                let ex = axis / length;
                let ez = (up - ex * ex.dot(&up)).normalize();
                let ey = ez.cross(&ex);
                Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()])
            }
        };
        self.beams.push(BeamElement {
            nodes: [a.node, b.node],
            offsets: [a.offset, b.offset],
            frame,
            length_m: length,
            props,
            shear,
            mass,
            group,
        });
        Ok(self.beams.len() - 1)
    }

    /// A straight member from `from` to `to` (m) of `n` equal beam elements:
    /// adds its `n + 1` nodes and returns them in order.
    #[allow(clippy::too_many_arguments)]
    pub fn add_member(
        &mut self,
        from: Vec3,
        to: Vec3,
        n: usize,
        props: BeamProperties,
        shear: bool,
        mass: MassMatrix,
        group: Group,
    ) -> Result<Vec<usize>, FeError> {
        let n = n.max(1);
        let nodes: Vec<usize> = (0..=n)
            .map(|i| self.add_node(from + (to - from) * (i as f64 / n as f64)))
            .collect();
        for w in nodes.windows(2) {
            self.add_beam(
                NodeRef::at(w[0]),
                NodeRef::at(w[1]),
                props,
                shear,
                mass,
                group,
            )?;
        }
        Ok(nodes)
    }

    /// Connects two points (or a point and the ground, `b = None`) in the
    /// axes `frame` with one [`Restraint`] per component: springs for
    /// numbers, exact constraints for `Rigid`, nothing for `Free`.
    pub fn connect(
        &mut self,
        a: NodeRef,
        b: Option<NodeRef>,
        frame: Matrix3<f64>,
        components: [Restraint; 6],
        group: Group,
    ) -> Result<(), FeError> {
        self.check_node(a.node)?;
        if let Some(b) = &b {
            self.check_node(b.node)?;
        }
        let mut stiffness = [0.0; 6];
        let mut any_spring = false;
        let (dofs, map) = relative_map(&a, b.as_ref(), &frame);
        for (i, c) in components.iter().enumerate() {
            match *c {
                Restraint::Spring(k) => {
                    stiffness[i] = k;
                    any_spring = true;
                }
                Restraint::Rigid => {
                    let row: Vec<(usize, f64)> = dofs
                        .iter()
                        .enumerate()
                        .map(|(j, d)| (*d, map[(i, j)]))
                        .filter(|(_, c)| *c != 0.0)
                        .collect();
                    self.constraints.push(row);
                }
                Restraint::Free => {}
            }
        }
        if any_spring {
            self.springs.push(SpringElement {
                a,
                b,
                frame,
                stiffness,
                group,
            });
        }
        Ok(())
    }

    /// Ties node `slave` rigidly to the point `master` (u_s = u_m + θ_m × r,
    /// θ_s = θ_m, r from the master node to the slave node).
    pub fn rigid_link(&mut self, master: usize, slave: usize) -> Result<(), FeError> {
        self.check_node(master)?;
        self.check_node(slave)?;
        let r = self.nodes[slave] - self.nodes[master];
        self.connect(
            NodeRef::offset(master, r),
            Some(NodeRef::at(slave)),
            Matrix3::identity(),
            [Restraint::Rigid; 6],
            Group::Other,
        )
    }

    /// Adds a point mass.
    pub fn add_mass(&mut self, m: PointMass) -> Result<(), FeError> {
        self.check_node(m.at.node)?;
        self.masses.push(m);
        Ok(())
    }

    /// Fixes DOF `dof` (0..6: ux, uy, uz, rx, ry, rz) of `node`.
    pub fn fix(&mut self, node: usize, dof: usize) -> Result<(), FeError> {
        self.check_node(node)?;
        if dof >= DOFS_PER_NODE {
            return Err(FeError::Build(format!("DOF {dof} of node {node}")));
        }
        self.fixed[6 * node + dof] = true;
        Ok(())
    }

    /// Adds the constraint Σ c u = 0 on full DOFs.
    pub fn add_constraint(&mut self, terms: Vec<(usize, f64)>) {
        self.constraints.push(terms);
    }

    /// Eliminates the constraints and assembles K and M on the free DOFs.
    pub fn build(self) -> Result<Model, FeError> {
        let n_full = DOFS_PER_NODE * self.nodes.len();
        let dofs = DofMap::new(n_full, &self.fixed, &self.constraints)?;
        let n = dofs.n_free();
        let mut kt = Vec::new();
        let mut mt = Vec::new();
        let mut k_diag = vec![0.0; n];
        let mut m_diag = vec![0.0; n];
        let push = |out: &mut Vec<Triplet<usize, usize, f64>>,
                    diag: &mut [f64],
                    ids: &[usize],
                    mat: &dyn Fn(usize, usize) -> f64| {
            for (a, &da) in ids.iter().enumerate() {
                for (b, &db) in ids.iter().enumerate() {
                    let v = mat(a, b);
                    if v == 0.0 {
                        continue;
                    }
                    for (fa, ca) in dofs.row(da) {
                        for (fb, cb) in dofs.row(db) {
                            let w = ca * cb * v;
                            out.push(Triplet::new(fa, fb, w));
                            if fa == fb {
                                diag[fa] += w;
                            }
                        }
                    }
                }
            }
        };
        for e in &self.beams {
            let g = e.transform();
            let k = g.transpose() * e.local_stiffness() * g;
            let m = g.transpose() * e.local_mass() * g;
            let ids = e.dofs();
            push(&mut kt, &mut k_diag, &ids, &|a, b| k[(a, b)]);
            push(&mut mt, &mut m_diag, &ids, &|a, b| m[(a, b)]);
        }
        for s in &self.springs {
            let (ids, k) = s.stiffness_matrix();
            push(&mut kt, &mut k_diag, &ids, &|a, b| k[(a, b)]);
        }
        for p in &self.masses {
            let m = p.mass_matrix();
            let ids: Vec<usize> = (0..6).map(|i| 6 * p.at.node + i).collect();
            push(&mut mt, &mut m_diag, &ids, &|a, b| m[(a, b)]);
        }
        for (j, (kd, md)) in k_diag.iter().zip(&m_diag).enumerate() {
            if !(*kd > 0.0 || *md > 0.0) {
                let d = dofs.free_to_full()[j];
                return Err(FeError::Build(format!(
                    "DOF {} of node {} has neither stiffness nor mass (nothing attached)",
                    ["ux", "uy", "uz", "rx", "ry", "rz"][d % 6],
                    d / 6
                )));
            }
        }
        let total = total_translational_mass(&self.beams, &self.masses);
        Ok(Model {
            k: from_triplets(n, &kt),
            m: from_triplets(n, &mt),
            nodes: self.nodes,
            beams: self.beams,
            springs: self.springs,
            masses: self.masses,
            dofs,
            total_mass_kg: total,
        })
    }
}

/// Σ m̄ L over beams plus the point masses (the mass a rigid translation
/// carries).
fn total_translational_mass(beams: &[BeamElement], masses: &[PointMass]) -> f64 {
    beams
        .iter()
        .map(|e| e.props.mass_per_length_kg_per_m * e.length_m)
        .sum::<f64>()
        + masses.iter().map(|m| m.mass_kg).sum::<f64>()
}

/// An assembled FE model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Node coordinates, m.
    pub nodes: Vec<Vec3>,
    /// Beam elements.
    pub beams: Vec<BeamElement>,
    /// Springs.
    pub springs: Vec<SpringElement>,
    /// Point masses.
    pub masses: Vec<PointMass>,
    /// Full ↔ free DOF map (constraints eliminated).
    pub dofs: DofMap,
    /// Stiffness on the free DOFs.
    pub k: SparseMatrix,
    /// Mass on the free DOFs.
    pub m: SparseMatrix,
    /// Total mass, kg.
    pub total_mass_kg: f64,
}

/// Energy of one element in a displacement field, split by the global
/// axis its motion is along: x, y, z, and rotation about the member's own
/// axis (torsion) as a fourth entry.
///
/// Beam energies split exactly by local block (axial → e_x, bending x–y →
/// e_y, bending x–z → e_z, torsion), each block assigned to the global axis
/// closest to its local direction; springs split by component; point masses
/// by translation axis (rotary inertia in the fourth entry).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementEnergy {
    /// Group of the element.
    pub group: Group,
    /// Energy along x, y, z and in torsion/rotation, J (for unit scaling).
    pub by_axis: [f64; 4],
}

/// Index (0, 1, 2) of the global axis closest to a direction.
fn dominant_axis(v: &[f64; 3]) -> usize {
    (0..3)
        .max_by(|a, b| v[*a].abs().total_cmp(&v[*b].abs()))
        .unwrap_or(0)
}

impl Model {
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Number of elements (beams, springs and point masses).
    pub fn n_elements(&self) -> usize {
        self.beams.len() + self.springs.len() + self.masses.len()
    }

    /// Strain (`stiffness = true`) or kinetic-type (½ uᵀ M u) energy of
    /// each element for the full-DOF field `u`.
    pub fn element_energies(&self, u: &[f64], stiffness: bool) -> Vec<ElementEnergy> {
        let mut out = Vec::new();
        for e in &self.beams {
            let g = e.transform();
            let q = SVector::<f64, 12>::from_iterator(e.dofs().iter().map(|d| u[*d]));
            let ql = g * q;
            let mat = if stiffness {
                e.local_stiffness()
            } else {
                e.local_mass()
            };
            let f = mat * ql;
            let row = |r: usize| {
                let v = e.frame.row(r);
                dominant_axis(&[v[0], v[1], v[2]])
            };
            let axis_of = [row(0), row(1), row(2), 3];
            let mut by_axis = [0.0; 4];
            for i in 0..12 {
                by_axis[axis_of[LocalBlock::of_dof(i) as usize]] += 0.5 * ql[i] * f[i];
            }
            out.push(ElementEnergy {
                group: e.group,
                by_axis,
            });
        }
        if stiffness {
            for s in &self.springs {
                let (ids, b) = s.kinematics();
                let q = SVector::<f64, 12>::from_iterator(
                    (0..12).map(|i| ids.get(i).map_or(0.0, |d| u[*d])),
                );
                let d = b * q;
                let mut by_axis = [0.0; 4];
                for c in 0..6 {
                    let axis = if c < 3 {
                        let v = s.frame.row(c);
                        dominant_axis(&[v[0], v[1], v[2]])
                    } else {
                        3
                    };
                    by_axis[axis] += 0.5 * s.stiffness[c] * d[c] * d[c];
                }
                out.push(ElementEnergy {
                    group: s.group,
                    by_axis,
                });
            }
        } else {
            for p in &self.masses {
                let q = SVector::<f64, 6>::from_iterator((0..6).map(|i| u[6 * p.at.node + i]));
                let pt = offset_map(&p.at.offset) * q;
                let mut by_axis = [0.0; 4];
                for a in 0..3 {
                    by_axis[a] = 0.5 * p.mass_kg * pt[a] * pt[a];
                    by_axis[3] += 0.5 * p.inertia_kg_m2[a] * pt[3 + a] * pt[3 + a];
                }
                out.push(ElementEnergy {
                    group: p.group,
                    by_axis,
                });
            }
        }
        out
    }

    /// vᵀ M_full u over all elements (full-DOF fields; includes the inertia
    /// coupling to fixed DOFs, as base-excitation participation needs).
    pub fn mass_inner(&self, v: &[f64], u: &[f64]) -> f64 {
        let mut s = 0.0;
        for e in &self.beams {
            let g = e.transform();
            let ids = e.dofs();
            let qv = g * SVector::<f64, 12>::from_iterator(ids.iter().map(|d| v[*d]));
            let qu = g * SVector::<f64, 12>::from_iterator(ids.iter().map(|d| u[*d]));
            s += (qv.transpose() * e.local_mass() * qu)[0];
        }
        for p in &self.masses {
            let m = p.mass_matrix();
            let ids = 6 * p.at.node;
            let qv = SVector::<f64, 6>::from_iterator((0..6).map(|i| v[ids + i]));
            let qu = SVector::<f64, 6>::from_iterator((0..6).map(|i| u[ids + i]));
            s += (qv.transpose() * m * qu)[0];
        }
        s
    }

    /// Vᵀ M_full V of a set of full-DOF fields: entry (i, j) is
    /// `mass_inner(&fields[i], &fields[j])` up to rounding — the same element
    /// sums, all pairs at once (one 12 × n block per element instead of n²
    /// passes over the elements), for orthonormality checks of many modes.
    pub fn mass_gram(&self, fields: &[Vec<f64>]) -> DMatrix<f64> {
        let n = fields.len();
        let mut gram = DMatrix::<f64>::zeros(n, n);
        for e in &self.beams {
            let g = e.transform();
            let ids = e.dofs();
            let mut q = OMatrix::<f64, U12, Dyn>::zeros(n);
            for (j, f) in fields.iter().enumerate() {
                q.set_column(
                    j,
                    &(g * SVector::<f64, 12>::from_iterator(ids.iter().map(|d| f[*d]))),
                );
            }
            gram += q.transpose() * (e.local_mass() * &q);
        }
        for p in &self.masses {
            let m = p.mass_matrix();
            let ids = 6 * p.at.node;
            let mut q = OMatrix::<f64, U6, Dyn>::zeros(n);
            for (j, f) in fields.iter().enumerate() {
                q.set_column(
                    j,
                    &SVector::<f64, 6>::from_iterator((0..6).map(|i| f[ids + i])),
                );
            }
            gram += q.transpose() * (m * &q);
        }
        gram
    }

    /// Unit rigid translation along global axis `axis` on the full DOFs.
    pub fn rigid_translation(&self, axis: usize) -> Vec<f64> {
        let mut r = vec![0.0; self.dofs.n_full()];
        for n in 0..self.nodes.len() {
            r[6 * n + axis] = 1.0;
        }
        r
    }
}
