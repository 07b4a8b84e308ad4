//! The spatial robot (scenes with `dimension = 3`) and the statics of its MP over SO(3).
//!
//! Frames as in the plane: b is the fixed frame, p the MP's, ^bR_p its orientation (`rot_bp`)
//! and P its reference point. Each cable leaves the frame at A_i (frame b), or, with a swivel
//! pulley entered at A_i ([`super::pulley`]), at the pulley's tangent point B_i, which moves
//! with the pose; its length then gains the arc r_p β_i it wraps, whose derivative along the
//! pull point's motion is the free span's unit vector, so the force, the wrench and the
//! potential below need nothing else. A plain cable, or a
//! loop strand under the paper's `fixed` model, pulls at B_i (frame p). A strand on the drum
//! (`wrap`) leaves the drum (centre ^p c, radius r, unit axis ^p k) at its tangent point T_i.
//!
//! **Drum strands in 3-D.** With C = P + R c, k = R ^p k and v = A − C, let v⊥ = v − (v·k) k be
//! the exit seen in the drum's plane, d = |v⊥|, n = v⊥/d and s = √(d² − r²). The tangent point
//! is T − C = (r/d)(r n + σ s k × n), σ = +1 for the loop's first strand, −1 for the second:
//! the planar formula of [`super::anchor`] with E n = k × n. Then (A − T)·(T − C) = 0, so the
//! line A T touches the drum's cylinder at T. When A lies in the drum's plane (every planar
//! robot) this is exact and the strand's moment about the drum axis is −σ r. Out of that plane
//! the strand is taken as wound in the plane and leaving it at T with a fleet angle β (its
//! angle to the plane); its moment about the axis is then −σ r cos β, and the helix's pitch is
//! neglected. The loop's load is a moment on the drum, so the loop's equation is the drum's
//! balance about its axis, Σ (moment arm) t = r δt: t_second − t_first = δt exactly in the
//! drum's plane (and always with fixed anchors), t_2 cos β_2 − t_1 cos β_1 = δt out of it.
//!
//! **Wrench.** The wrench of the tensions t on the MP, about P, in frame b:
//! W(R, t) = Σ t_i [u_i; (X_i − P) × u_i] + [m g; (R h) × m g], X_i the pull point (B_i or T_i),
//! u_i the unit vector from X_i towards A_i. An equilibrium is W = 0 with each loop's drum in
//! balance ([`SpatialRobot::drum_arm`]): 6 equations in the 3 parameters of R and the m − L free tensions, determined
//! when m = 3 + L (the planar problem's m = 2 + L; a planar robot seen in 3-D has one equation
//! per loop more than unknowns, and satisfies it by symmetry).
//!
//! **Potential.** Generalised coordinates q = (p, ω, φ_1 … φ_L): P's position (frame b), a
//! rotation vector ω with R = exp([ω]×) R_0 (frame b, left increment at the equilibrium's
//! orientation R_0) and each drum's rotation φ_j about its axis relative to the support. Each
//! cable is a spring of stiffness k_i whose unstretched length the winch holds, its effective
//! length ℓ_i: |A_i − B_i| (+ σ r φ_j for a `fixed` strand), or |A_i − T_i| − σ r Δγ_i + σ r φ_j
//! on the drum (Δγ the angle about k from R(b_i − c) to T_i − C). V(q) = Σ ½ k_i (ℓ_i − L_i)² −
//! m g·(p + R h) − Σ m_fr,j φ_j. Its gradient is −W (in the rotation block the moment) and,
//! for each drum, minus the strands' moment about its axis minus m_fr (exactly ∂V/∂φ in the
//! drum's plane; out of it the fleet angle's cos β makes the drum's generalised force
//! non-conservative, and ∇²V below is then the Jacobian of those forces); an equilibrium is **stable** when ∇²V is positive definite,
//! computed here as the central-difference Jacobian of that gradient at fixed unstretched
//! lengths ([`SpatialRobot::hessian`]) — checked against second differences of V in
//! `tests/spatial.rs`.

use super::ContactModel;
use super::pulley::{Pulley, Wrapped};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3, Vector6};

/// One cable from exit A_i (frame b) to anchor B_i (frame p).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialCable {
    pub name: String,
    /// Exit point A_i, frame b [m].
    pub a_b: Vector3<f64>,
    /// Anchor point B_i, frame p [m].
    pub b_p: Vector3<f64>,
    /// Axial stiffness of the whole cable [N/m]. For a cable given by its modulus and section
    /// (`axial`) a representative value, E·A over its length with P at the path's first via
    /// point and the MP level (the simulation's time-step check takes it); the statics and
    /// the simulation take E·A / L with L what the winch holds ([`Self::stiffness_at`]).
    pub stiffness: f64,
    /// E·A, the cable's modulus times its section [N], when the scene gives them: its
    /// stiffness is then E·A / L for an unstretched length L.
    pub axial: Option<f64>,
    /// Axial damping of the whole cable [N·s/m]; used by the simulation only.
    pub damping: f64,
    /// The swivel pulley at the exit, entered at A_i (`None`: the cable leaves from A_i).
    pub pulley: Option<Pulley<3>>,
}

impl SpatialCable {
    /// The stiffness of the cable when its winch holds the unstretched length `rest` [N/m]:
    /// `stiffness`, or E·A / `rest` for a cable given by its modulus and section.
    #[inline]
    pub fn stiffness_at(&self, rest: f64) -> f64 {
        self.axial.map_or(self.stiffness, |ea| ea / rest)
    }

    /// The unstretched length L at which the cable carries `tension` when its effective
    /// length is `length` [m]: t = k (ℓ − L), so L = ℓ − t / k; with k = E·A / L,
    /// L = ℓ / (1 + t / (E·A)).
    #[inline]
    pub fn unstretched(&self, length: f64, tension: f64) -> f64 {
        match self.axial {
            None => length - tension / self.stiffness,
            Some(ea) => length / (1.0 + tension / ea),
        }
    }
}

/// One rigid part of the articulated spatial MP.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialPart {
    /// [kg].
    pub mass: f64,
    /// Centre of mass, frame p at the reference configuration [m].
    pub com_p: Vector3<f64>,
    /// Inertia tensor about the centre of mass, frame p [kg·m²].
    pub inertia_p: Matrix3<f64>,
}

/// A loop's drum and the end-effector geared to it.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialLoopParts {
    /// The drum; its centre of mass is the loop's drum centre and it turns about the drum axis.
    pub drum: SpatialPart,
    /// The end-effector; its centre of mass is on its axis.
    pub end_effector: SpatialPart,
    /// The end-effector's axis, frame p (unit).
    pub ee_axis_p: Unit<Vector3<f64>>,
    /// n = ω_ee / ω_drum relative to the support.
    pub gear_ratio: f64,
    /// Mesh stiffness at the end-effector [N·m/rad].
    pub gear_stiffness: f64,
    /// [N·m·s/rad].
    pub gear_damping: f64,
}

/// The articulated spatial MP: the support and, per loop, a drum and a geared end-effector.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialMechanism {
    pub support: SpatialPart,
    /// One per [`SpatialRobot::loops`], in order.
    pub loops: Vec<SpatialLoopParts>,
}

/// A cable loop: two strands wound round one drum turning about `axis_p`.
///
/// Sign convention as in the plane ([`super::CableLoop`]): δt = t_second − t_first, and the
/// loop's moment on the drum is r δt about +`axis_p` (right-handed).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialLoop {
    pub name: String,
    /// Indices into [`SpatialRobot::cables`]: `[first, second]`.
    pub strands: [usize; 2],
    /// Drum centre, frame p [m].
    pub c_p: Vector3<f64>,
    /// Drum radius [m].
    pub radius: f64,
    /// The drum's axis, frame p (unit).
    pub axis_p: Unit<Vector3<f64>>,
}

/// The robot of a spatial scene, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialRobot {
    pub name: String,
    /// Total mass m of the MP [kg].
    pub mass: f64,
    /// Centre of mass H, frame p [m].
    pub h_p: Vector3<f64>,
    /// Gravity acceleration g, frame b [m/s²].
    pub g_b: Vector3<f64>,
    pub cables: Vec<SpatialCable>,
    pub loops: Vec<SpatialLoop>,
    /// A planar scene's robot lifted into z = 0 ([`SpatialRobot::lift`]): its MP moves in the
    /// plane only (x, y, the rotation about z), so it has 3 degrees of freedom, and the
    /// statics of a held robot (tension distribution, elasto-geometric statics) keep to the
    /// plane's rows and coordinates.
    pub planar: bool,
}

/// One cable's line of action at a pose; every vector in frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialLine {
    /// Where the force acts: B_i, or the tangent point T_i [m].
    pub at_b: Vector3<f64>,
    /// Unit vector from `at_b` towards A_i.
    pub u_b: Vector3<f64>,
    /// |E_i − `at_b`|, E_i where the cable leaves the frame [m].
    pub free_length: f64,
    /// E_i: A_i, or with a pulley the point B_i where the cable leaves its groove [m].
    pub exit_b: Vector3<f64>,
    /// The pulley's wrap angle β_i from A_i to B_i (0 without a pulley) [rad].
    pub pulley_wrap: f64,
    /// r_p β_i, the length wrapped on the pulley (0 without one) [m].
    pub pulley_arc: f64,
    /// Moment about P of a unit tension: (X_i − P) × u_i [m].
    pub moment_b: Vector3<f64>,
    /// Δγ of the wrapped arc for a drum strand (0 for a point anchor) [rad].
    pub arc: f64,
}

/// Where `cable` leaves the frame towards `to_b`: (E, β, r_p β) — its exit A with (0, 0)
/// without a pulley, the pulley's tangent point B, wrap angle and wrapped length with one;
/// `None` where the pulley has no tangent line to `to_b`.
fn leave(cable: &SpatialCable, to_b: &Vector3<f64>) -> Option<(Vector3<f64>, f64, f64)> {
    match &cable.pulley {
        None => Some((cable.a_b, 0.0, 0.0)),
        Some(p) => {
            let w = p.wrap_to(to_b).ok()?;
            Some((w.exit_b, w.wrap, p.radius * w.wrap))
        }
    }
}

/// σ of a loop's strand by its side: +1 for the first strand, −1 for the second.
pub fn sigma(side: usize) -> f64 {
    if side == 0 { 1.0 } else { -1.0 }
}

impl SpatialRobot {
    /// Under-constrained, determined or redundant from its cables and loops (6 DoF, 3 for a
    /// planar robot).
    pub fn class(&self) -> super::RobotClass {
        super::RobotClass::of(self.dofs(), self.cables.len(), self.loops.len())
    }

    /// The MP's degrees of freedom: 6, or 3 in the plane ([`Self::planar`]).
    pub fn dofs(&self) -> usize {
        if self.planar { 3 } else { 6 }
    }

    /// The rows of a wrench about P (force, then moment; frame b) that a planar robot keeps:
    /// the force's x and y and the moment about z (all six in space).
    pub fn wrench_rows(&self) -> &'static [usize] {
        if self.planar {
            &[0, 1, 5]
        } else {
            &[0, 1, 2, 3, 4, 5]
        }
    }

    /// `(loop index, 0 for the first strand / 1 for the second)` when cable `i` is a strand.
    pub fn loop_of(&self, i: usize) -> Option<(usize, usize)> {
        self.loops
            .iter()
            .enumerate()
            .find_map(|(j, l)| l.strands.iter().position(|&s| s == i).map(|side| (j, side)))
    }

    /// `(loop index, σ r)` when cable `i` is a strand: σ = +1 for the first strand, −1 for the
    /// second ([`sigma`]), r its drum's radius [m].
    pub fn strand_sigma_r(&self, i: usize) -> Option<(usize, f64)> {
        self.loop_of(i)
            .map(|(j, side)| (j, sigma(side) * self.loops[j].radius))
    }

    /// Weight of the MP, frame b [N].
    pub fn weight_b(&self) -> Vector3<f64> {
        self.g_b * self.mass
    }

    /// The cables whose tension is an unknown of the statics, in scene order: every cable but
    /// the loops' second strands (t_second = t_first + δt).
    pub fn unknown_cables(&self) -> Vec<usize> {
        (0..self.cables.len())
            .filter(|&i| self.loop_of(i).is_none_or(|(_, side)| side == 0))
            .collect()
    }

    /// Cable `i`'s line of action with P at `p_b` and orientation `rot_bp` under `contact`;
    /// `None` where it has none (a point anchor on its exit, a drum strand whose exit is within
    /// the drum radius of the drum's axis, an anchor on its pulley's swivel axis or inside its
    /// groove's circle).
    ///
    /// With a pulley the cable leaves the frame at the pulley's tangent point B towards the
    /// point X it pulls ([`Pulley::wrap_to`]). For a strand on the drum X is the drum's tangent
    /// point T, which depends on B: the common tangent of the groove and the drum
    /// ([`super::pulley::alternate`]).
    pub fn line(
        &self,
        contact: ContactModel,
        i: usize,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
    ) -> Option<SpatialLine> {
        let cable = &self.cables[i];
        let drum = match contact {
            ContactModel::Wrap => self.loop_of(i),
            ContactModel::Fixed => None,
        };
        let Some((j, side)) = drum else {
            let rho_b = rot_bp * cable.b_p;
            let at_b = p_b + rho_b;
            let (exit_b, pulley_wrap, pulley_arc) = leave(cable, &at_b)?;
            let d = exit_b - at_b;
            let l = d.norm();
            return (l > 0.0).then(|| {
                let u_b = d / l;
                SpatialLine {
                    at_b,
                    u_b,
                    free_length: l,
                    exit_b,
                    pulley_wrap,
                    pulley_arc,
                    moment_b: rho_b.cross(&u_b),
                    arc: 0.0,
                }
            });
        };
        let lp = &self.loops[j];
        let sigma = sigma(side);
        let r = lp.radius;
        let k_b = rot_bp * lp.axis_p.into_inner();
        let c_b = p_b + rot_bp * lp.c_p;
        // T − C for a strand coming from `e_b` (see the module doc).
        let tangent = |e_b: &Vector3<f64>| -> Option<Vector3<f64>> {
            let v = e_b - c_b;
            let v_perp = v - k_b * v.dot(&k_b);
            let d2 = v_perp.norm_squared();
            let s2 = d2 - r * r;
            if s2.is_nan() || s2 <= 0.0 {
                return None;
            }
            let (d, s) = (d2.sqrt(), s2.sqrt());
            let n = v_perp / d;
            Some((n * r + k_b.cross(&n) * (sigma * s)) * (r / d))
        };
        let ((exit_b, pulley_wrap, pulley_arc), t_rel) = match cable.pulley {
            None => ((cable.a_b, 0.0, 0.0), tangent(&cable.a_b)?),
            Some(_) => super::pulley::alternate(&cable.a_b, &c_b, |x| leave(cable, x), tangent)?,
        };
        let at_b = c_b + t_rel;
        let free = exit_b - at_b;
        let l = free.norm();
        let u_b = free / l;
        // Δγ: from the anchor's direction R (b − c), seen in the drum's plane, to T − C.
        let e = rot_bp * (cable.b_p - lp.c_p);
        let e = e - k_b * e.dot(&k_b);
        let arc = k_b.cross(&e).dot(&t_rel).atan2(e.dot(&t_rel));
        Some(SpatialLine {
            at_b,
            u_b,
            free_length: l,
            exit_b,
            pulley_wrap,
            pulley_arc,
            moment_b: (at_b - p_b).cross(&u_b),
            arc,
        })
    }

    /// Cable `i`'s pulley over to the point `to_b` (frame b), `None` without a pulley or
    /// without a tangent line.
    pub fn pulley_wrap(&self, i: usize, to_b: &Vector3<f64>) -> Option<Wrapped<3>> {
        self.cables[i].pulley.as_ref()?.wrap_to(to_b).ok()
    }

    /// The moment about loop `j`'s drum axis of a unit tension in its strand `side` (0 first,
    /// 1 second) pulling along `line`, with P at `p_b` and orientation `rot_bp` [m]: −σ r with
    /// fixed anchors (the paper's model), ((T − C) × u)·k on the drum, which is −σ r cos β with
    /// β the strand's fleet angle out of the drum's plane (−σ r in the plane).
    pub fn drum_arm(
        &self,
        contact: ContactModel,
        j: usize,
        side: usize,
        line: &SpatialLine,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
    ) -> f64 {
        let lp = &self.loops[j];
        let sigma = sigma(side);
        match contact {
            ContactModel::Fixed => -sigma * lp.radius,
            ContactModel::Wrap => {
                let c_b = p_b + rot_bp * lp.c_p;
                let k_b = rot_bp * lp.axis_p.into_inner();
                (line.at_b - c_b).cross(&line.u_b).dot(&k_b)
            }
        }
    }

    /// Every cable's line of action, or `None` if one has none.
    pub fn lines(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
    ) -> Option<Vec<SpatialLine>> {
        (0..self.cables.len())
            .map(|i| self.line(contact, i, p_b, rot_bp))
            .collect()
    }

    /// The external wrench of gravity about P, frame b: [m g; (R h) × m g] [N, N·m].
    pub fn gravity_wrench(&self, rot_bp: &Rotation3<f64>) -> Vector6<f64> {
        let w = self.weight_b();
        let m = (rot_bp * self.h_p).cross(&w);
        Vector6::new(w.x, w.y, w.z, m.x, m.y, m.z)
    }

    /// W(R, t): the wrench of `tensions` and gravity on the MP about P, frame b (see the module
    /// doc); zero at an equilibrium.
    pub fn wrench(lines: &[SpatialLine], tensions: &[f64], gravity: &Vector6<f64>) -> Vector6<f64> {
        let mut w = *gravity;
        for (l, t) in lines.iter().zip(tensions) {
            w += column(l) * *t;
        }
        w
    }

    /// The effective length ℓ_i of cable `i` pulling along `line` with the drums turned by `phi`
    /// relative to the support (see the module doc): the arc on its pulley (if any) and the free
    /// length, minus σ r Δγ of the
    /// wrapped arc (Δγ = 0 for a point anchor), plus σ r φ for a loop strand [m].
    pub fn effective_length(&self, i: usize, line: &SpatialLine, phi: &[f64]) -> f64 {
        let from_exit = line.pulley_arc + line.free_length;
        match self.strand_sigma_r(i) {
            Some((j, sr)) => from_exit - sr * line.arc + sr * phi[j],
            None => from_exit,
        }
    }

    /// Each loop's moment on its drum about the drum's axis from the strands' `tensions` along
    /// `lines`: Σ [`Self::drum_arm`] t over its two strands [N·m].
    pub fn drum_moments(
        &self,
        contact: ContactModel,
        lines: &[SpatialLine],
        tensions: &[f64],
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
    ) -> Vec<f64> {
        (0..self.loops.len())
            .map(|j| {
                (0..2)
                    .map(|side| {
                        let i = self.loops[j].strands[side];
                        self.drum_arm(contact, j, side, &lines[i], p_b, rot_bp) * tensions[i]
                    })
                    .sum()
            })
            .collect()
    }

    /// The lines and effective lengths ℓ_i of every cable at generalised coordinates `q` about
    /// the orientation `rot0`; `None` where a line is undefined.
    fn effective_lengths(
        &self,
        contact: ContactModel,
        q: &DVector<f64>,
        rot0: &Rotation3<f64>,
    ) -> Option<(Vec<SpatialLine>, Vec<f64>)> {
        let (p_b, rot) = pose_of(q, rot0);
        let lines = self.lines(contact, &p_b, &rot)?;
        let phi = q.as_slice()[6..].to_vec();
        let lengths = lines
            .iter()
            .enumerate()
            .map(|(i, l)| self.effective_length(i, l, &phi))
            .collect();
        Some((lines, lengths))
    }

    /// The potential V(q) of the module doc for unstretched lengths `rest` and load moments
    /// `m_fr` [J]; `None` where a line is undefined. For the tests of [`Self::hessian`].
    pub fn potential(
        &self,
        contact: ContactModel,
        q: &DVector<f64>,
        rot0: &Rotation3<f64>,
        rest: &[f64],
        m_fr: &[f64],
    ) -> Option<f64> {
        let (p_b, rot) = pose_of(q, rot0);
        let (_, lengths) = self.effective_lengths(contact, q, rot0)?;
        let mut v = -self.weight_b().dot(&(p_b + rot * self.h_p));
        for ((c, l), r) in self.cables.iter().zip(&lengths).zip(rest) {
            v += 0.5 * c.stiffness_at(*r) * (l - r).powi(2);
        }
        for (j, m) in m_fr.iter().enumerate() {
            v -= m * q[6 + j];
        }
        Some(v)
    }

    /// ∇V at `q` (the generalised forces, sign reversed): the force and moment blocks are −W
    /// with tensions t_i = k_i (ℓ_i − L_i), each drum's −(the strands' moment about its axis) − m_fr.
    fn gradient(
        &self,
        contact: ContactModel,
        q: &DVector<f64>,
        rot0: &Rotation3<f64>,
        rest: &[f64],
        m_fr: &[f64],
    ) -> Option<DVector<f64>> {
        let (p_b, rot) = pose_of(q, rot0);
        let phi = &q.as_slice()[6..];
        let spring = |i: usize, stretch: f64| self.cables[i].stiffness_at(rest[i]) * stretch;
        self.spring_force(contact, &p_b, &rot, phi, rest, m_fr, spring)
            .map(|(g, _)| g)
    }

    /// The generalised force, sign reversed, at (`p_b`, `rot_bp`, drums at `phi`) with cable
    /// i's tension `tension(i, ℓ_i − L_i)` for unstretched lengths `rest`: [−W; each drum's
    /// −(the strands' moment about its axis) − m_fr], and the tensions. [`Self::gradient`]'s
    /// springs are k_i (ℓ_i − L_i); the elasto-geometric statics
    /// ([`crate::solvers::elastic`]) drops slack cables from them. `None` where a line is
    /// undefined.
    #[allow(clippy::too_many_arguments)]
    pub fn spring_force(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        phi: &[f64],
        rest: &[f64],
        m_fr: &[f64],
        tension: impl Fn(usize, f64) -> f64,
    ) -> Option<(DVector<f64>, Vec<f64>)> {
        let lines = self.lines(contact, p_b, rot_bp)?;
        let tensions: Vec<f64> = lines
            .iter()
            .enumerate()
            .map(|(i, l)| tension(i, self.effective_length(i, l, phi) - rest[i]))
            .collect();
        let w = Self::wrench(&lines, &tensions, &self.gravity_wrench(rot_bp));
        let mut g = DVector::zeros(6 + self.loops.len());
        for k in 0..6 {
            g[k] = -w[k];
        }
        let on_drums = self.drum_moments(contact, &lines, &tensions, p_b, rot_bp);
        for (j, on_drum) in on_drums.iter().enumerate() {
            g[6 + j] = -on_drum - m_fr[j];
        }
        Some((g, tensions))
    }

    /// The unstretched lengths L_i = ℓ_i − t_i / k_i ([`SpatialCable::unstretched`]) that make the cables carry `tensions` [N]
    /// with the MP at (`p_b`, `rot_bp`) and the drums at their reference (φ = 0): what the
    /// winches hold there [m], with the lines of action. `None` where a line is undefined.
    pub fn unstretched(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        tensions: &[f64],
    ) -> Option<(Vec<SpatialLine>, Vec<f64>)> {
        let mut q0 = DVector::zeros(6 + self.loops.len());
        q0.fixed_rows_mut::<3>(0).copy_from(p_b);
        let (lines, lengths) = self.effective_lengths(contact, &q0, rot_bp)?;
        let rest = self
            .cables
            .iter()
            .zip(&lengths)
            .zip(tensions)
            .map(|((c, l), t)| c.unstretched(*l, *t))
            .collect();
        Some((lines, rest))
    }

    /// ∇²V at the equilibrium (`p_b`, `rot_bp`, φ = 0) carrying `tensions`, under `contact`:
    /// the central-difference Jacobian of [`Self::gradient`] at the unstretched lengths that
    /// give those tensions, symmetrised. Rows and columns: p (3, m), ω (3, rad), φ (one per
    /// loop, rad). `None` where a line is undefined near the pose.
    pub fn hessian(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        tensions: &[f64],
    ) -> Option<DMatrix<f64>> {
        let n = 6 + self.loops.len();
        let mut q0 = DVector::zeros(n);
        q0.fixed_rows_mut::<3>(0).copy_from(p_b);
        let (lines, rest) = self.unstretched(contact, p_b, rot_bp, tensions)?;
        // The load moments that hold the drums there: m_fr = −(the strands' moment).
        let m_fr: Vec<f64> = self
            .drum_moments(contact, &lines, tensions, p_b, rot_bp)
            .iter()
            .map(|m| -m)
            .collect();
        let h = 1e-6;
        let mut hess = DMatrix::zeros(n, n);
        for k in 0..n {
            let mut plus = q0.clone();
            plus[k] += h;
            let mut minus = q0.clone();
            minus[k] -= h;
            let gp = self.gradient(contact, &plus, rot_bp, &rest, &m_fr)?;
            let gm = self.gradient(contact, &minus, rot_bp, &rest, &m_fr)?;
            hess.set_column(k, &((gp - gm) / (2.0 * h)));
        }
        Some((&hess + hess.transpose()) * 0.5)
    }

    /// ∇ℓ_i of every cable's effective length over q = (p, ω, φ_1 … φ_L) at (`p_b`, `rot_bp`),
    /// the drums at their reference (central differences, step 1e-6) [1, m]; `None` where a
    /// line of action is undefined. What the cables' damping acts on (ℓ̇_i = ∇ℓ_i · q̇).
    pub fn length_gradients(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
    ) -> Option<Vec<DVector<f64>>> {
        let n = 6 + self.loops.len();
        let mut q0 = DVector::zeros(n);
        q0.fixed_rows_mut::<3>(0).copy_from(p_b);
        let h = 1e-6;
        let mut grads = vec![DVector::zeros(n); self.cables.len()];
        for k in 0..n {
            let mut plus = q0.clone();
            plus[k] += h;
            let mut minus = q0.clone();
            minus[k] -= h;
            let (_, lp) = self.effective_lengths(contact, &plus, rot_bp)?;
            let (_, lm) = self.effective_lengths(contact, &minus, rot_bp)?;
            for (g, (a, b)) in grads.iter_mut().zip(lp.iter().zip(&lm)) {
                g[k] = (a - b) / (2.0 * h);
            }
        }
        Some(grads)
    }

    /// The smallest eigenvalue of [`Self::hessian`] and whether the equilibrium is stable (the
    /// smallest above 1e-9 times the largest in magnitude, the planar rule).
    pub fn classify(
        &self,
        contact: ContactModel,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        tensions: &[f64],
    ) -> Option<(f64, bool)> {
        let h = self.hessian(contact, p_b, rot_bp, tensions)?;
        let eig = h.symmetric_eigenvalues();
        let min = eig.min();
        let scale = eig.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
        Some((min, min > 1e-9 * scale))
    }
}

/// The wrench of a unit tension along `line`: [u; (X − P) × u].
#[inline]
pub fn column(line: &SpatialLine) -> Vector6<f64> {
    let (u, m) = (line.u_b, line.moment_b);
    Vector6::new(u.x, u.y, u.z, m.x, m.y, m.z)
}

/// The angle of `rot` about `axis_p` (unit, frame p): the twist of the swing–twist
/// decomposition ^bR_p = S · Rot(axis_p, τ), where the swing S turns about an axis normal to
/// `axis_p`; τ = 2 atan2(q_v · a, q_w) for the rotation's unit quaternion q, wrapped to
/// (−π, π]. A rotation about `axis_p` itself gives its own angle, so a planar robot's θ.
///
/// The angle of an end-effector about its axis in frame b is this twist of the support's
/// ^bR_p about the end-effector's axis plus its ψ: ^bR_e = ^bR_p Rot(a, ψ) = S Rot(a, τ + ψ).
pub fn twist_angle(rot: &Rotation3<f64>, axis_p: &Unit<Vector3<f64>>) -> f64 {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(rot);
    super::wrap_angle(2.0 * q.imag().dot(axis_p).atan2(q.w))
}

/// exp([ω]×): the rotation by |ω| about ω (frame b).
#[inline]
pub fn exp_so3(omega: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::new(*omega)
}

/// P and ^bR_p of generalised coordinates `q` about `rot0`: R = exp([ω]×) R_0.
fn pose_of(q: &DVector<f64>, rot0: &Rotation3<f64>) -> (Vector3<f64>, Rotation3<f64>) {
    let p = Vector3::new(q[0], q[1], q[2]);
    let omega = Vector3::new(q[3], q[4], q[5]);
    (p, exp_so3(&omega) * rot0)
}

/// [v]×, the matrix of v × ·.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    v.cross_matrix()
}

#[cfg(test)]
mod tests {
    use super::twist_angle;
    use nalgebra::{Rotation3, Unit, Vector3};

    /// By hand: Rot(x, 0.2) · Rot(z, 0.5) is a swing about x (normal to z) after a twist of 0.5
    /// about z, and so is Rot(z, 0.5) · Rot(x, 0.2) = Rot(R_z x, 0.2) · Rot(z, 0.5) (its swing
    /// axis R_z(0.5) x is normal to z too); a swing alone has no twist; a turn of 3 rad about
    /// −z is a twist of −3 about z, and of 3 about −z.
    #[test]
    fn the_twist_is_the_turn_about_the_axis_left_after_the_swing() {
        let (x, z) = (Vector3::x_axis(), Vector3::z_axis());
        let rx = Rotation3::from_axis_angle(&x, 0.2);
        let rz = Rotation3::from_axis_angle(&z, 0.5);
        assert!((twist_angle(&(rx * rz), &z) - 0.5).abs() < 1e-14);
        assert!((twist_angle(&(rz * rx), &z) - 0.5).abs() < 1e-14);
        assert!(twist_angle(&rx, &z).abs() < 1e-14);
        let minus_z = Unit::new_normalize(-z.into_inner());
        let r = Rotation3::from_axis_angle(&minus_z, 3.0);
        assert!((twist_angle(&r, &z) + 3.0).abs() < 1e-12);
        assert!((twist_angle(&r, &minus_z) - 3.0).abs() < 1e-12);
    }
}
