//! A cable as a tendon-like force element: exit point, winch, unilateral spring–damper.
//!
//! The cable runs from its fixed exit point A_i (frame b) to the MP. Its **effective length**
//! ℓ_i is the length the cable would have if it were inextensible, for the current pose; the
//! **winch** holds its unstretched length L_i. The tension is
//!
//! t_i = max(0, k_i (ℓ_i − L_i) + c_i (ℓ̇_i − L̇_i)) while ℓ_i > L_i, and 0 otherwise,
//!
//! a spring–damper that cannot push (nor pull while it is slack). How a loop strand meets the drum is the [`ContactModel`]:
//! - `fixed` (the paper's assumption): the strand pulls at B_i, fixed in the support frame, and
//!   ℓ_i = |A_i − B_i| + σ_i r φ, with φ the drum's rotation relative to the support and σ = +1
//!   for the first strand, −1 for the second ([`crate::model::CableLoop`]). The force acts on
//!   the support at B_i and the loop's couple −σ r t on the drum (its reaction on the support).
//! - `wrap`: the strand leaves the drum tangentially at T_i, the tangent point of the line from
//!   A_i on the side that turns the drum the strand's way; ℓ_i = |A_i − T_i| − σ r Δγ_i + σ r φ,
//!   where Δγ_i is the angle from B_i to T_i round the drum centre (the wrapped arc changes by
//!   r Δγ as the tangent point moves). The force acts on the drum at T_i. At T_i = B_i both
//!   models agree.

use crate::model::{cross, perp, rot_bp};
use crate::scene::ContactModel;
use crate::sim3d::cable::Groove;
use nalgebra::Vector2;

/// The winch: the cable's unstretched length and its rate of change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Winch {
    /// Unstretched length L_i [m].
    pub rest_length: f64,
    /// dL_i/dt [m/s].
    pub rate: f64,
}

/// Where a cable ends on the MP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attachment {
    /// A plain cable, anchored at B_i on the support.
    Support,
    /// A loop strand on the drum.
    Strand {
        /// +1 for the loop's first strand, −1 for the second.
        sigma: f64,
        /// Drum centre, frame p [m].
        c_p: Vector2<f64>,
        /// Drum radius r [m].
        radius: f64,
        contact: ContactModel,
    },
}

/// Effective length of a cable at a configuration, and where and which way it pulls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableGeometry {
    /// ℓ_i [m].
    pub length: f64,
    /// Point where the force acts (B_i, or T_i for `wrap`), frame b [m].
    pub point_b: Vector2<f64>,
    /// Unit vector from that point towards A_i, frame b (zero for a cable of zero length).
    pub u_b: Vector2<f64>,
}

/// What a cable does at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pull {
    pub geometry: CableGeometry,
    /// dℓ_i/dt [m/s].
    pub length_rate: f64,
    /// Tension t_i ≥ 0 [N].
    pub tension: f64,
    /// `wrap`: the force t_i u_i acts on the drum at T_i, applied as the same force at the
    /// drum's axis plus the couple `drum_couple` = (T_i − C) × t_i u_i = −σ r t_i on the drum
    /// alone. Otherwise the force acts on the support at B_i, and `drum_couple` (`fixed`
    /// strands: −σ r t_i) acts on the drum with its opposite on the support.
    pub on_drum: bool,
    /// Couple on the drum [N·m] (see `on_drum`).
    pub drum_couple: f64,
}

/// One cable: A_i, B_i, stiffness, damping and its winch.
#[derive(Debug, Clone, PartialEq)]
pub struct CableElement {
    pub name: String,
    /// Exit point A_i, frame b [m].
    pub a_b: Vector2<f64>,
    /// Anchor point B_i, frame p [m].
    pub b_p: Vector2<f64>,
    pub attachment: Attachment,
    /// k_i [N/m] (for a cable given by its modulus and section a representative value; its
    /// tendon takes E·A / L, [`Self::stiffness_now`]).
    pub stiffness: f64,
    /// E·A [N], when the cable is given by its modulus and section.
    pub axial: Option<f64>,
    /// c_i [N·s/m].
    pub damping: f64,
    pub winch: Winch,
    /// The pulley at the exit, in the plane z = 0 of the spatial simulation's groove (its own
    /// tangent construction, cdpr_matlab's, not the statics'); `None`: the cable leaves at A_i.
    pub pulley: Option<Groove>,
}

/// The tendon law, in both dimensions: t = max(0, k s + c ṡ) for a stretch s = ℓ − L > 0
/// stretching at ṡ = ℓ̇ − L̇, and 0 for a cable that is not stretched (slack even if it is being
/// pulled in fast) [N].
#[inline]
pub fn tendon_tension(stiffness: f64, damping: f64, stretch: f64, rate: f64) -> f64 {
    if stretch > 0.0 {
        (stiffness * stretch + damping * rate).max(0.0)
    } else {
        0.0
    }
}

impl CableElement {
    /// The tendon's stiffness with the winch at its rest length L [N/m]: k_i, or E·A / L.
    #[inline]
    pub fn stiffness_now(&self) -> f64 {
        self.axial
            .map_or(self.stiffness, |ea| ea / self.winch.rest_length)
    }
}

/// Unit vector of `v`, or zero.
fn unit(v: Vector2<f64>) -> (f64, Vector2<f64>) {
    let n = v.norm();
    (n, if n > 0.0 { v / n } else { Vector2::zeros() })
}

impl CableElement {
    /// ℓ_i, the pull point and direction for the support at (`p_b`, θ) and the drum turned by
    /// φ relative to the support.
    pub fn geometry(&self, p_b: &Vector2<f64>, theta: f64, phi: f64) -> CableGeometry {
        let rot = rot_bp(theta);
        let b_b = p_b + rot * self.b_p;
        match self.attachment {
            Attachment::Support => {
                let (exit_b, arc) = self.leave(&b_b);
                let (free, u_b) = unit(exit_b - b_b);
                CableGeometry {
                    length: arc + free,
                    point_b: b_b,
                    u_b,
                }
            }
            Attachment::Strand {
                sigma,
                radius,
                contact: ContactModel::Fixed,
                ..
            } => {
                let (exit_b, arc) = self.leave(&b_b);
                let (free, u_b) = unit(exit_b - b_b);
                CableGeometry {
                    length: arc + free + sigma * radius * phi,
                    point_b: b_b,
                    u_b,
                }
            }
            Attachment::Strand {
                sigma,
                c_p,
                radius,
                contact: ContactModel::Wrap,
            } => {
                let c_b = p_b + rot * c_p;
                // T − C = r (cos β n + σ sin β E n), cos β = r / |E − C| for a strand from E:
                // the tangent point on the side where the pull turns the drum by −σ
                // (clockwise for the first strand).
                let tangent = |e_b: &Vector2<f64>| {
                    let (dist, n) = unit(e_b - c_b);
                    let cos_b = (radius / dist.max(radius)).min(1.0);
                    let sin_b = (1.0 - cos_b * cos_b).sqrt();
                    (n * cos_b + perp(&n) * (sigma * sin_b)) * radius
                };
                // Over a pulley, E is where the strand leaves the groove for T, and T depends
                // on E: each in turn from the other until E moves less than 1e-14 m.
                let (mut exit_b, mut arc) = (self.a_b, 0.0);
                let mut tc = tangent(&exit_b);
                if self.pulley.is_some() {
                    for _ in 0..50 {
                        let (e, a) = self.leave(&(c_b + tc));
                        let moved = (e - exit_b).norm();
                        (exit_b, arc) = (e, a);
                        tc = tangent(&exit_b);
                        if moved < 1e-14 {
                            break;
                        }
                    }
                }
                let t_b = c_b + tc;
                let bc = b_b - c_b;
                let d_gamma = cross(&bc, &tc).atan2(bc.dot(&tc));
                let (free, u_b) = unit(exit_b - t_b);
                CableGeometry {
                    length: arc + free - sigma * radius * d_gamma + sigma * radius * phi,
                    point_b: t_b,
                    u_b,
                }
            }
        }
    }

    /// Where the cable leaves the frame towards `x_b` and the length it wraps on its pulley:
    /// A_i and 0 without one, and also where the groove has no tangent line to `x_b` (an
    /// anchor inside the groove or on its axis, which the statics reports as no equilibrium).
    fn leave(&self, x_b: &Vector2<f64>) -> (Vector2<f64>, f64) {
        let lift = |v: &Vector2<f64>| nalgebra::Vector3::new(v.x, v.y, 0.0);
        self.pulley
            .as_ref()
            .and_then(|g| g.leave(&lift(&self.a_b), &lift(x_b)))
            .map_or((self.a_b, 0.0), |(e, arc)| (Vector2::new(e.x, e.y), arc))
    }

    /// The cable's pull for the support and drum in the given states; `theta` and `phi` are the
    /// unwrapped support angle and drum-relative-to-support angle [rad].
    pub fn pull(
        &self,
        support: &super::BodyState,
        drum: &super::BodyState,
        theta: f64,
        phi: f64,
    ) -> Pull {
        let geometry = self.geometry(&support.origin_b, theta, phi);
        let (length_rate, on_drum, sigma_r) = match self.attachment {
            Attachment::Support => (
                -geometry.u_b.dot(&support.velocity_at(&geometry.point_b)),
                false,
                0.0,
            ),
            Attachment::Strand {
                sigma,
                radius,
                contact: ContactModel::Fixed,
                ..
            } => (
                -geometry.u_b.dot(&support.velocity_at(&geometry.point_b))
                    + sigma * radius * (drum.angvel - support.angvel),
                false,
                sigma * radius,
            ),
            // ℓ = |A − T| − σ r γ_T + σ r θ_drum + const depends on the drum alone; by the
            // envelope property ∂|A − T|/∂C − σ r ∂γ_T/∂C = −u.
            Attachment::Strand {
                sigma,
                radius,
                contact: ContactModel::Wrap,
                ..
            } => (
                -geometry.u_b.dot(&drum.vel_b) + sigma * radius * drum.angvel,
                true,
                sigma * radius,
            ),
        };
        let stretch = geometry.length - self.winch.rest_length;
        let rate = length_rate - self.winch.rate;
        let tension = tendon_tension(self.stiffness_now(), self.damping, stretch, rate);
        Pull {
            geometry,
            length_rate,
            tension,
            on_drum,
            drum_couple: -sigma_r * tension,
        }
    }
}
