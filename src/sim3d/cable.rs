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
}

impl Cable3 {
    /// The geometry with the support at (`p_b`, `rot_bp`) and the drums turned by `phi`;
    /// `None` for a strand whose exit is inside its drum's cylinder.
    pub fn geometry(
        &self,
        p_b: &Vector3<f64>,
        rot_bp: &Rotation3<f64>,
        phi: &[f64],
    ) -> Option<Geometry3> {
        let anchor_b = p_b + rot_bp * self.b_p;
        match self.end {
            End::Support => {
                let (length, u_b) = unit(self.a_b - anchor_b);
                Some(Geometry3 {
                    length,
                    point_b: anchor_b,
                    u_b,
                    drum_arm: 0.0,
                })
            }
            End::FixedStrand { drum, sigma_r } => {
                let (free, u_b) = unit(self.a_b - anchor_b);
                Some(Geometry3 {
                    length: free + sigma_r * phi[drum],
                    point_b: anchor_b,
                    u_b,
                    drum_arm: -sigma_r,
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
                let v = self.a_b - c_b;
                let (d, n) = unit(v - k * v.dot(&k));
                if d <= radius {
                    return None;
                }
                let cos_a = radius / d;
                let sin_a = (1.0 - cos_a * cos_a).sqrt();
                let tc = (n * cos_a + k.cross(&n) * (sigma * sin_a)) * radius;
                let t_b = c_b + tc;
                // Δγ about k from the anchor's radius to the tangent point's.
                let bc = rot_bp * (self.b_p - c_p);
                let d_gamma = bc.cross(&tc).dot(&k).atan2(bc.dot(&tc));
                let (free, u_b) = unit(self.a_b - t_b);
                Some(Geometry3 {
                    length: free - sigma * radius * d_gamma + sigma * radius * phi[drum],
                    point_b: t_b,
                    u_b,
                    drum_arm: tc.cross(&u_b).dot(&k),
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
}
