//! A cable of the spatial simulation: its line of action, effective length and moment on its
//! drum, computed here from the support's pose and the drum's rotation — not by the statics'
//! functions ([`crate::model::spatial`]), so that "settled = statics" compares two codes.
//!
//! With the support at (P, R) and a cable's anchor ^p b:
//! - **plain cable**: it pulls at B = P + R b; ℓ = |A − B|;
//! - **`fixed` strand** (the paper's anchors): it pulls at B; ℓ = |A − B| + σ r φ, σ = +1 for
//!   the loop's first strand and −1 for the second, φ the drum's rotation relative to the
//!   support (unwrapped); its moment about the drum's axis is −σ r t;
//! - **strand on the drum** (`wrap`): the drum's centre C = P + R c and axis k = R ^p k; seen in
//!   the drum's plane the exit is at v⊥ = (A − C) − ((A − C)·k) k, d = |v⊥|, n = v⊥/d. The
//!   strand leaves the rim at the tangent point T = C + r (cos α n + σ sin α k × n), cos α =
//!   r/d (the side that turns the drum by −σ), and pulls there along u = (A − T)/|A − T|; it is
//!   wound on the drum from its anchor, so ℓ = |A − T| − σ r Δγ + σ r φ, with Δγ the angle about
//!   k from R(b − c) to T − C (the wrapped arc shrinks as T moves round); its moment about the
//!   axis is ((T − C) × t u)·k (−σ r t cos β out of the drum's plane, β the fleet angle). With
//!   d ≤ r the exit is inside the drum's cylinder: no tangent line.
//!
//! **Swivel pulley** at the exit (written here in cdpr_matlab's formulation, independent of the
//! statics' [`crate::model::pulley`]): D the entry point, (i, j, k) the pulley's frame (k the
//! swivel axis, the cable travelling along +k at D). Towards the point X the cable reaches next
//! (the anchor, or the drum's tangent point), with v = X − D: the swivel angle
//! σ = atan2(j·v, i·v) turns the pulley's plane to u = i cos σ + j sin σ; the tangent angle
//! ψ = 2 atan(q + √(1 − 2r/(u·v) + q²)), q = (k·v)/(u·v), puts the groove's normal at the
//! leaving point at n = u cos ψ + k sin ψ; the cable leaves at B = D + r (u + n) after wrapping
//! π − ψ, so ℓ gains r (π − ψ) and the cable pulls X towards B. A negative root's argument
//! means X is inside the groove's circle: no tangent line. For a strand on the drum B and T
//! depend on each other: alternated from B = D until the next move of B, extrapolated from the
//! last two, would be below 1e-15 m.

use nalgebra::{Rotation3, Unit, Vector3};

/// Where a cable ends on the MP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum End {
    /// A plain cable, anchored on the support.
    Support,
    /// A loop strand on drum `drum` (its index), the paper's fixed anchor.
    FixedStrand { drum: usize, sigma_r: f64 },
    /// A loop strand leaving its drum at the tangent point.
    OnDrum {
        drum: usize,
        sigma: f64,
        /// Drum centre and axis, frame p; radius [m].
        c_p: Vector3<f64>,
        axis_p: Unit<Vector3<f64>>,
        radius: f64,
    },
}

/// One cable of the world: exit ^b a, anchor ^p b and how it ends.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Cable3 {
    pub name: String,
    pub a_b: Vector3<f64>,
    pub b_p: Vector3<f64>,
    pub end: End,
    /// The swivel pulley entered at `a_b`, if any.
    pub pulley: Option<Groove>,
}

/// A swivel pulley: its frame (i, j, k) in frame b (k the swivel axis) and radius [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groove {
    pub i_b: Vector3<f64>,
    pub j_b: Vector3<f64>,
    pub k_b: Vector3<f64>,
    pub radius: f64,
}

impl Groove {
    /// The pulley's frame from its axis and a reference direction normal to it (i = the
    /// reference, j = k × i).
    pub fn new(k_b: Vector3<f64>, reference_b: Vector3<f64>, radius: f64) -> Self {
        let k_b = k_b.normalize();
        let i_b = (reference_b - k_b * reference_b.dot(&k_b)).normalize();
        Self {
            i_b,
            j_b: k_b.cross(&i_b),
            k_b,
            radius,
        }
    }

    /// Entered at `d_b`, towards `x_b`: where the cable leaves the groove and the length it
    /// wraps [m] (see the module doc); `None` without a tangent line.
    pub(crate) fn leave(
        &self,
        d_b: &Vector3<f64>,
        x_b: &Vector3<f64>,
    ) -> Option<(Vector3<f64>, f64)> {
        let v = x_b - d_b;
        let swivel = self.j_b.dot(&v).atan2(self.i_b.dot(&v));
        let u = self.i_b * swivel.cos() + self.j_b * swivel.sin();
        let (uv, q) = (u.dot(&v), self.k_b.dot(&v));
        if uv <= 0.0 {
            return None;
        }
        let q = q / uv;
        let root = 1.0 - 2.0 * self.radius / uv + q * q;
        if root.is_nan() || root <= 0.0 {
            return None;
        }
        let psi = 2.0 * (q + root.sqrt()).atan();
        let n = u * psi.cos() + self.k_b * psi.sin();
        Some((
            d_b + (u + n) * self.radius,
            self.radius * (std::f64::consts::PI - psi),
        ))
    }
}

/// A cable's geometry at a pose; vectors in frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Geometry3 {
    /// ℓ [m].
    pub length: f64,
    /// Where it pulls [m].
    pub point_b: Vector3<f64>,
    /// Unit vector towards the exit.
    pub u_b: Vector3<f64>,
    /// Its moment about its drum's axis per newton of tension (0 for a plain cable) [m].
    pub drum_arm: f64,
    /// Where it leaves the frame: the exit, or its pulley's leaving point [m].
    pub exit_b: Vector3<f64>,
}

impl Cable3 {
    /// Where the cable leaves the frame towards `x_b` and the length it wraps on its pulley
    /// (the exit and 0 without one); `None` without a tangent line.
    fn leave(&self, x_b: &Vector3<f64>) -> Option<(Vector3<f64>, f64)> {
        match &self.pulley {
            None => Some((self.a_b, 0.0)),
            Some(g) => g.leave(&self.a_b, x_b),
        }
    }

    /// The geometry with the support at (`p_b`, `rot_bp`) and the drums turned by `phi`;
    /// `None` for a strand whose exit is inside its drum's cylinder or a cable with no tangent
    /// line to its pulley.
    pub fn geometry(
        &self,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        phi: &[f64],
    ) -> Option<Geometry3> {
        let anchor_b = p_b + rot_bp * self.b_p;
        match self.end {
            End::Support => {
                let (exit_b, wrapped) = self.leave(&anchor_b)?;
                let (length, u_b) = unit(exit_b - anchor_b);
                Some(Geometry3 {
                    length: wrapped + length,
                    point_b: anchor_b,
                    u_b,
                    drum_arm: 0.0,
                    exit_b,
                })
            }
            End::FixedStrand { drum, sigma_r } => {
                let (exit_b, wrapped) = self.leave(&anchor_b)?;
                let (free, u_b) = unit(exit_b - anchor_b);
                Some(Geometry3 {
                    length: wrapped + free + sigma_r * phi[drum],
                    point_b: anchor_b,
                    u_b,
                    drum_arm: -sigma_r,
                    exit_b,
                })
            }
            End::OnDrum {
                drum,
                sigma,
                c_p,
                axis_p,
                radius,
            } => {
                let c_b = p_b + rot_bp * c_p;
                let k = rot_bp * axis_p.into_inner();
                // T − C for a strand arriving from `e_b`.
                let tangent = |e_b: &Vector3<f64>| {
                    let v = e_b - c_b;
                    let (d, n) = unit(v - k * v.dot(&k));
                    if d <= radius {
                        return None;
                    }
                    let cos_a = radius / d;
                    let sin_a = (1.0 - cos_a * cos_a).sqrt();
                    Some((n * cos_a + k.cross(&n) * (sigma * sin_a)) * radius)
                };
                let (mut exit_b, mut wrapped) = (self.a_b, 0.0);
                let mut tc = tangent(&exit_b)?;
                if self.pulley.is_some() {
                    let (mut rounds, mut before) = (0, f64::INFINITY);
                    loop {
                        let (e, w) = self.leave(&(c_b + tc))?;
                        let moved = (e - exit_b).norm();
                        (exit_b, wrapped) = (e, w);
                        tc = tangent(&exit_b)?;
                        rounds += 1;
                        // Done when the next move (this one times the ratio of the last two,
                        // from the third round on) would be below 1e-15 m.
                        let ratio = moved / before;
                        if moved < 1e-15
                            || (rounds > 2 && ratio < 0.5 && moved * ratio / (1.0 - ratio) < 1e-15)
                        {
                            break;
                        }
                        if rounds == 100 {
                            return None;
                        }
                        before = moved;
                    }
                }
                let t_b = c_b + tc;
                // Δγ about k from the anchor's radius to the tangent point's.
                let bc = rot_bp * (self.b_p - c_p);
                let d_gamma = bc.cross(&tc).dot(&k).atan2(bc.dot(&tc));
                let (free, u_b) = unit(exit_b - t_b);
                Some(Geometry3 {
                    length: wrapped + free - sigma * radius * d_gamma + sigma * radius * phi[drum],
                    point_b: t_b,
                    u_b,
                    drum_arm: tc.cross(&u_b).dot(&k),
                    exit_b,
                })
            }
        }
    }

    /// The drum this cable is a strand of.
    pub fn drum(&self) -> Option<usize> {
        match self.end {
            End::Support => None,
            End::FixedStrand { drum, .. } | End::OnDrum { drum, .. } => Some(drum),
        }
    }
}

/// |v| and v/|v| (zero for a zero vector).
fn unit(v: Vector3<f64>) -> (f64, Vector3<f64>) {
    let n = v.norm();
    (n, if n > 0.0 { v / n } else { Vector3::zeros() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strand from A = (0.5, 0, 0.5) to a drum of radius 0.03 at the origin, axis z, wound as
    /// a first strand: T = (r²/d, r s/d, 0) with d = 0.5, s = √(d² − r²) (by hand), its moment
    /// arm −r cos β with cos β = s/√(s² + 0.5²) = 0.706470, and its length |A − T| − r Δγ for
    /// an anchor at (0, r, 0): Δγ = angle from +y to T − C.
    #[test]
    fn a_strand_off_its_drums_plane_leaves_at_the_tangent_point_by_hand() {
        let (d, r) = (0.5, 0.03);
        let cable = Cable3 {
            name: "C1".into(),
            a_b: Vector3::new(d, 0.0, 0.5),
            b_p: Vector3::new(0.0, r, 0.0),
            pulley: None,
            end: End::OnDrum {
                drum: 0,
                sigma: 1.0,
                c_p: Vector3::zeros(),
                axis_p: Unit::new_normalize(Vector3::z()),
                radius: r,
            },
        };
        let g = cable
            .geometry(&Vector3::zeros(), &Rotation3::identity(), &[0.0])
            .unwrap();
        let s = (d * d - r * r).sqrt();
        let t = Vector3::new(r * r / d, r * s / d, 0.0);
        assert!((g.point_b - t).norm() < 1e-15);
        assert!((g.drum_arm - (-r * s / (s * s + 0.25).sqrt())).abs() < 1e-15);
        assert!((g.drum_arm + 0.0211941).abs() < 1e-7);
        let d_gamma = -(r * r / d / r).asin();
        assert!((g.length - ((cable.a_b - t).norm() - r * d_gamma)).abs() < 1e-14);
        // Inside the cylinder (d < r seen in the plane): no tangent line.
        let inside = Cable3 {
            a_b: Vector3::new(0.01, 0.0, 1.0),
            ..cable
        };
        assert!(
            inside
                .geometry(&Vector3::zeros(), &Rotation3::identity(), &[0.0])
                .is_none()
        );
    }

    /// The pulley by hand (the same case as `tests/pulley.rs`, worked out there): D = 0,
    /// k = z, r = 0.1 m, A = (1, 0, 1) m: the cable leaves at B = (0.0308486, 0, 0.0722363) m
    /// after β = 0.8072131 rad, L = r β + |A − B| = 1.4223621 m. Here from the tangent angle:
    /// v = A, u = x (swivel 0 from i = x), q = 1, ψ = 2 atan(1 + √(1 − 0.2 + 1)) = 2.3343795,
    /// π − ψ = 0.8072131. The anchor swivelled to (0, 1, 1) leaves the pulley turned by 90°.
    #[test]
    fn a_pulley_lets_the_cable_go_at_its_tangent_point_by_hand() {
        let g = Groove::new(Vector3::z(), Vector3::x(), 0.1);
        let (b, wrapped) = g
            .leave(&Vector3::zeros(), &Vector3::new(1.0, 0.0, 1.0))
            .unwrap();
        assert!(
            (b - Vector3::new(0.0308486, 0.0, 0.0722363)).norm() < 1e-7,
            "{b:?}"
        );
        assert!((wrapped - 0.1 * 0.8072131).abs() < 1e-8);
        let free = (Vector3::new(1.0, 0.0, 1.0) - b).norm();
        assert!((wrapped + free - 1.4223621).abs() < 1e-7);
        let (b90, _) = g
            .leave(&Vector3::zeros(), &Vector3::new(0.0, 1.0, 1.0))
            .unwrap();
        assert!((b90 - Vector3::new(0.0, 0.0308486, 0.0722363)).norm() < 1e-7);
        // Inside the groove's circle (centre (0.1, 0, 0)), and on the swivel axis: no line.
        assert!(
            g.leave(&Vector3::zeros(), &Vector3::new(0.12, 0.0, 0.01))
                .is_none()
        );
        assert!(
            g.leave(&Vector3::zeros(), &Vector3::new(0.0, 0.0, 1.0))
                .is_none()
        );
    }

    /// A strand over a pulley onto the drum leaves both on one common tangent: the free span
    /// B → T is normal to the drum's radius at T (in the drum's plane) and to the groove's
    /// radius at B (the strand in that plane: A in the drum's plane z = 0, the pulley's axis
    /// in it too).
    #[test]
    fn a_strand_over_a_pulley_onto_its_drum_is_a_common_tangent() {
        let cable = Cable3 {
            name: "C1".into(),
            a_b: Vector3::new(0.8, 1.0, 0.0),
            b_p: Vector3::new(0.0, 0.03, 0.0),
            pulley: Some(Groove::new(-Vector3::x(), Vector3::y(), 0.02)),
            end: End::OnDrum {
                drum: 0,
                sigma: 1.0,
                c_p: Vector3::zeros(),
                axis_p: Unit::new_normalize(Vector3::z()),
                radius: 0.03,
            },
        };
        let g = cable
            .geometry(&Vector3::zeros(), &Rotation3::identity(), &[0.0])
            .unwrap();
        let span = g.exit_b - g.point_b;
        assert!(span.dot(&g.point_b).abs() < 1e-12 * span.norm());
        // The groove's centre: D + r u, u normal to k towards the drum (−y here).
        let centre = cable.a_b + Vector3::new(0.0, -0.02, 0.0);
        assert!(span.dot(&(g.exit_b - centre)).abs() < 1e-12 * span.norm());
        assert!(((g.exit_b - centre).norm() - 0.02).abs() < 1e-14);
    }
}
