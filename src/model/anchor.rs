//! Where, and along which line, each cable pulls on the MP: the statics' view of a cable for
//! one [`ContactModel`].
//!
//! **Point anchors** (plain cables, and loop strands under the paper's `fixed` model): the
//! cable pulls at B_i, fixed in frame p, along u_i = (A_i − B_i)/l_i (Eq. 1–3); its moment about
//! P per unit tension is (R b_i) × u_i.
//!
//! **Drum strands** (`wrap`, the physical drum): the strand is the tangent line from its exit
//! A_i to the drum circle (centre C = P + R c, radius r) on the side it is wound. With
//! d = |A − C|, n = (A − C)/d, s = √(d² − r²) the free (straight) length, and σ = +1 for the
//! loop's first strand, −1 for the second ([`crate::model::CableLoop`]):
//!
//! - tangent point T − C = (r/d)(r n + σ s E n): |T − C|² = (r²/d²)(r² + s²) = r², and
//!   (T − C)·(A − T) = (T − C)·(A − C) − r² = (r/d)·r·d − r² = 0, so A T is tangent at T;
//! - direction u = (A − T)/s = (s n − σ r E n)/d (|u|² = (s² + r²)/d² = 1);
//! - moment of a unit tension about C: (T − C) × u = (r/d²)(r n + σ s E n) × (s n − σ r E n)
//!   = (r/d²)(−σ r² − σ s²) = −σ r, exactly: the first strand turns the drum clockwise, the
//!   second counter-clockwise, and the loop's moment on the drum is r (t_2 − t_1) = r δt
//!   whatever the pose (with fixed anchors it is r times the cosine of the angle between the
//!   strand and the rim's tangent at B_i);
//! - its moment about P: (T − P) × u = (R c) × u − σ r.
//!
//! The strand's effective length (what its winch and the drum's rotation φ hold) is the free
//! segment plus the wrapped arc: ℓ = s − σ r Δγ + σ r φ, Δγ being the angle from the strand's
//! anchor direction B_i − C (turning with the support) to T − C. By the envelope property of the
//! tangent line, ∂ℓ/∂C = −u and ∂ℓ/∂θ|_C = σ r, so the generalised force of a tension t on θ is
//! t [(R c) × u − σ r], the moment above: the potential and the statics agree. Its second
//! derivative in C is (I − u uᵀ)/s, the point anchor's (I − u uᵀ)/l with the free length:
//! [`crate::model::stability`] uses both through [`LineOfAction`].
//!
//! **Pulleys** ([`crate::model::pulley`], the plane's: the groove in the robot's plane): the
//! cable leaves the frame at the groove's tangent point B instead of A_i, and its length gains
//! the wrapped arc r_p β. The envelope property holds again (the length is stationary in the
//! tangent points' positions), so the force is still t u along the free span and its second
//! derivative (I − u uᵀ)/s with s the span between the tangent points: rotating the span by
//! dα moves the distance from each circle's centre to the line by s dα.

use super::pulley::Pulley;
use super::{ContactModel, Robot, cross, perp, rot_bp};
use nalgebra::{Matrix2, Vector2};

/// How one cable is attached, as the statics of one contact model sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    /// Pulls at a point fixed in frame p (B_i).
    Point {
        /// ^p b_i [m].
        b_p: Vector2<f64>,
    },
    /// A loop strand leaving its drum at the tangent point (`wrap`).
    Drum {
        /// Drum centre ^p c [m].
        c_p: Vector2<f64>,
        /// r [m].
        radius: f64,
        /// +1 for the loop's first strand, −1 for the second.
        sigma: f64,
        /// Angle of B_i − C in frame p [rad]: where Δγ of the wrapped arc is counted from.
        gamma_p: f64,
    },
}

/// One cable's line of action at a pose; every vector in frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfAction {
    /// The MP point the line is tied to, relative to P: R b_i for a point anchor, R c (the drum
    /// centre) for a drum strand [m].
    pub pivot_b: Vector2<f64>,
    /// Where the force acts (B_i or the tangent point T_i), frame b [m].
    pub at_b: Vector2<f64>,
    /// Unit vector from `at_b` towards A_i: the direction of the tension on the MP.
    pub u_b: Vector2<f64>,
    /// Straight length from `at_b` to A_i: l_i, or the free tangent segment s_i [m].
    pub free_length: f64,
    /// Moment about the pivot of a unit tension: 0, or −σ r for a drum strand [m].
    pub couple: f64,
    /// Where the cable leaves the frame: A_i, or the tangent point B on its pulley, frame b
    /// [m]; `u_b` points at it.
    pub exit_b: Vector2<f64>,
    /// β, the angle it wraps on its pulley (0 without one) [rad].
    pub pulley_wrap: f64,
    /// r_pulley β [m]: the wrapped arc, part of the cable's length.
    pub pulley_arc: f64,
}

impl LineOfAction {
    /// Moment about P of a unit tension [m]: (R b) × u, or (R c) × u − σ r.
    #[inline]
    pub fn arm(&self) -> f64 {
        cross(&self.pivot_b, &self.u_b) + self.couple
    }
}

/// Where a cable coming from `a_b` (over `pulley`, if it has one) leaves the frame towards
/// `x_b`: the point, the wrap angle and the wrapped arc; `None` where the pulley has no tangent
/// line to `x_b`. Out of line: the pulley-free statics (Approach 1's map) stays as tight as
/// before pulleys.
#[cold]
#[inline(never)]
fn leave(
    a_b: &Vector2<f64>,
    pulley: Option<&Pulley<2>>,
    x_b: &Vector2<f64>,
) -> Option<(Vector2<f64>, f64, f64)> {
    match pulley {
        None => Some((*a_b, 0.0, 0.0)),
        Some(p) => {
            let w = p.wrap_to(x_b).ok()?;
            Some((w.exit_b, w.wrap, p.radius * w.wrap))
        }
    }
}

impl Anchor {
    /// The line of action with P at `p_b` and the support turned by `rot` (^bR_p), for a cable
    /// leaving the frame at `a_b`, over `pulley` when it has one (its tangent point B is then
    /// where it leaves: from the point anchor, [`Pulley::wrap_to`]; for a drum strand, the
    /// groove–drum common tangent, [`crate::model::pulley::alternate`]). `None` when it has
    /// none: a point anchor on its exit, a drum strand whose exit is within the drum radius of
    /// the drum centre (no tangent line), an anchor with no tangent line to the pulley.
    #[inline]
    pub fn line(
        &self,
        a_b: &Vector2<f64>,
        pulley: Option<&Pulley<2>>,
        p_b: &Vector2<f64>,
        rot: &Matrix2<f64>,
    ) -> Option<LineOfAction> {
        match *self {
            Anchor::Point { b_p } => {
                let pivot_b = rot * b_p;
                let at_b = p_b + pivot_b;
                let (exit_b, pulley_wrap, pulley_arc) = match pulley {
                    None => (*a_b, 0.0, 0.0),
                    Some(_) => leave(a_b, pulley, &at_b)?,
                };
                let d = exit_b - at_b;
                let l = d.norm();
                (l > 0.0).then(|| LineOfAction {
                    pivot_b,
                    at_b,
                    u_b: d / l,
                    free_length: l,
                    couple: 0.0,
                    exit_b,
                    pulley_wrap,
                    pulley_arc,
                })
            }
            Anchor::Drum {
                c_p, radius, sigma, ..
            } => {
                let pivot_b = rot * c_p;
                let c_b = p_b + pivot_b;
                let Some(pulley) = pulley else {
                    // The tangent line from A, written out.
                    let (n, d, s) = towards(a_b, &c_b, radius)?;
                    let en = perp(&n);
                    return Some(LineOfAction {
                        pivot_b,
                        at_b: c_b + (n * radius + en * (sigma * s)) * (radius / d),
                        u_b: (n * s - en * (sigma * radius)) / d,
                        free_length: s,
                        couple: -sigma * radius,
                        exit_b: *a_b,
                        pulley_wrap: 0.0,
                        pulley_arc: 0.0,
                    });
                };
                drum_over_pulley(a_b, pulley, pivot_b, c_b, radius, sigma)
            }
        }
    }

    /// The cable's effective length at P = `p_b`, orientation θ and drum rotation φ [m], the
    /// length the potential's spring stretches: l (point anchor; a `fixed` strand adds its
    /// ±r φ in [`crate::model::stability`]) or s − σ r Δγ + σ r φ (drum strand), each with its
    /// pulley's wrapped arc. `None` where [`Self::line`] is.
    pub fn effective_length(
        &self,
        a_b: &Vector2<f64>,
        pulley: Option<&Pulley<2>>,
        p_b: &Vector2<f64>,
        theta: f64,
        phi: f64,
    ) -> Option<f64> {
        let line = self.line(a_b, pulley, p_b, &rot_bp(theta))?;
        match *self {
            Anchor::Point { .. } => Some(line.pulley_arc + line.free_length),
            Anchor::Drum {
                radius,
                sigma,
                gamma_p,
                ..
            } => {
                let tc = line.at_b - p_b - line.pivot_b;
                let (s, c) = (theta + gamma_p).sin_cos();
                let bc = Vector2::new(c, s);
                let d_gamma = cross(&bc, &tc).atan2(bc.dot(&tc));
                Some(
                    line.pulley_arc + line.free_length - sigma * radius * d_gamma
                        + sigma * radius * phi,
                )
            }
        }
    }
}

/// From the drum centre `c_b` towards a strand's exit `e_b`: the unit vector n, the distance
/// d and the free length s = √(d² − r²); `None` unless the exit is strictly outside the drum
/// (also for NaN).
#[inline]
fn towards(
    e_b: &Vector2<f64>,
    c_b: &Vector2<f64>,
    radius: f64,
) -> Option<(Vector2<f64>, f64, f64)> {
    let v = e_b - c_b;
    let d2 = v.norm_squared();
    let s2 = d2 - radius * radius;
    if s2.is_nan() || s2 <= 0.0 {
        return None;
    }
    let d = d2.sqrt();
    Some((v / d, d, s2.sqrt()))
}

/// A drum strand's line over its pulley: the groove–drum common tangent (out of line, as
/// [`leave`]).
#[cold]
#[inline(never)]
fn drum_over_pulley(
    a_b: &Vector2<f64>,
    pulley: &Pulley<2>,
    pivot_b: Vector2<f64>,
    c_b: Vector2<f64>,
    radius: f64,
    sigma: f64,
) -> Option<LineOfAction> {
    // T − C for a strand from `e_b`.
    let tangent = |e_b: &Vector2<f64>| {
        let (n, d, s) = towards(e_b, &c_b, radius)?;
        Some((n * radius + perp(&n) * (sigma * s)) * (radius / d))
    };
    let ((exit_b, pulley_wrap, pulley_arc), t_rel) =
        super::pulley::alternate(a_b, &c_b, |x| leave(a_b, Some(pulley), x), tangent)?;
    let at_b = c_b + t_rel;
    let free = exit_b - at_b;
    let s = free.norm();
    Some(LineOfAction {
        pivot_b,
        at_b,
        u_b: free / s,
        free_length: s,
        couple: -sigma * radius,
        exit_b,
        pulley_wrap,
        pulley_arc,
    })
}

impl Robot {
    /// Cable `i`'s line of action under `contact` with P at `p_b` and the support turned by
    /// `rot` ([`Anchor::line`] with its exit and pulley).
    pub fn line(
        &self,
        contact: ContactModel,
        i: usize,
        p_b: &Vector2<f64>,
        rot: &Matrix2<f64>,
    ) -> Option<LineOfAction> {
        let c = &self.cables[i];
        self.anchor(contact, i)
            .line(&c.a_b, c.pulley.as_ref(), p_b, rot)
    }

    /// Each cable's [`Anchor`] under the contact model `contact`, in scene order.
    pub fn anchors(&self, contact: ContactModel) -> Vec<Anchor> {
        (0..self.cables.len())
            .map(|i| self.anchor(contact, i))
            .collect()
    }

    /// Cable `i`'s [`Anchor`] under `contact`.
    pub fn anchor(&self, contact: ContactModel, i: usize) -> Anchor {
        let b_p = self.cables[i].b_p;
        match (contact, self.loop_of(i)) {
            (ContactModel::Wrap, Some((j, side))) => {
                let l = &self.loops[j];
                let arm = b_p - l.c_p;
                Anchor::Drum {
                    c_p: l.c_p,
                    radius: l.radius,
                    sigma: if side == 0 { 1.0 } else { -1.0 },
                    gamma_p: arm.y.atan2(arm.x),
                }
            }
            _ => Anchor::Point { b_p },
        }
    }

    /// The strands whose exit comes within the drum radius of their drum's centre for some
    /// orientation of the MP with P at `p_b` (they have no tangent line there; the drum model
    /// is undefined at those orientations). The drum centre circles P at |c| as θ turns, so
    /// this is | |A − P| − |c| | ≤ r, exactly. Empty under `fixed`.
    pub fn no_tangent(&self, contact: ContactModel, p_b: &Vector2<f64>) -> Vec<usize> {
        if contact == ContactModel::Fixed {
            return Vec::new();
        }
        (0..self.cables.len())
            .filter(|&i| {
                self.loop_of(i).is_some_and(|(j, _)| {
                    let l = &self.loops[j];
                    ((self.cables[i].a_b - p_b).norm() - l.c_p.norm()).abs() <= l.radius
                })
            })
            .collect()
    }
}
