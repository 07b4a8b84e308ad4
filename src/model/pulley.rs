//! A swivel pulley at a cable's exit (issue 33's model), one implementation for both
//! dimensions (`D` = 2 or 3): where the cable leaves the pulley for its anchor, the arc it wraps
//! and its whole length. The spatial statics use it ([`super::spatial`]); the simulation has
//! its own code for the same geometry (`sim3d::cable`), so that the two cross-check.
//!
//! **Data** (frame b): D, where the cable enters the pulley's groove, on the swivel axis; k,
//! the swivel axis (unit), along which the cable travels when it reaches D (it comes from the
//! winch on the −k side); r, the pulley's radius.
//!
//! **Derivation.** The pulley swivels about the line (D, k) until its plane holds the anchor A
//! (the cable pulls the pulley's plane round to it). Let w = (A − D) − ((A − D)·k) k, the part
//! of A − D normal to k; the plane is spanned by k and u = w/|w| (|w| = 0: A on the swivel
//! axis, no plane: [`PulleyError::OnAxis`]). The groove is the circle of radius r about
//! C = D + r u in that plane; D is on it, and the circle's tangent at D is k, so the cable
//! meets the groove at D without a kink. In the plane take the axes e₁ = −u (from C to D) and
//! e₂ = k: the groove is X(γ) = C + r (cos γ e₁ + sin γ e₂), X(0) = D, and dX/dγ at 0 is r k,
//! so the cable, travelling along +k at D, runs round the groove with γ growing. It leaves at
//! the first γ = β where the tangent t(β) = −sin β e₁ + cos β e₂ points at A. With
//! a = A − C = ρ (cos α e₁ + sin α e₂) (a₁ = r − |w|, a₂ = (A − D)·k, ρ = |a|):
//! tangency (A − X)·(X − C) = 0 reads a·(cos β, sin β) = r, i.e. cos(β − α) = r/ρ (ρ ≤ r: A
//! inside the groove's circle, no tangent line: [`PulleyError::Inside`]), and pointing at A,
//! a·t = ρ sin(α − β) > 0, picks β = α − acos(r/ρ), taken in [0, 2π). The tangent point is
//! B = X(β), the free span |A − B| = √(ρ² − r²), and the cable's length from D is
//! **L = r β + |A − B|**. The cable pulls A along A → B.
//!
//! **The force and the length agree**: L depends on A only through |w| and (A − D)·k (turning
//! A about the swivel axis turns the pulley with it), and in the plane dL/dA is the unit vector
//! (A − B)/|A − B| (the arc's growth r dβ cancels the tangent point's slide along the free
//! span), which is normal to the swivel direction: ∇_A L = (A − B)/|A − B| in space too —
//! `tests/pulley.rs` checks it by finite differences.
//!
//! A planar pulley is the same with k and A in the robot's plane (u then lies in it: its swivel
//! is locked by symmetry).

use nalgebra::SVector;

/// A swivel pulley, frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulley<const D: usize> {
    /// D: where the cable enters the groove, on the swivel axis [m].
    pub entry_b: SVector<f64, D>,
    /// k: the swivel axis, unit, the cable's direction of travel at D.
    pub axis_b: SVector<f64, D>,
    /// r > 0 [m].
    pub radius: f64,
    /// The direction normal to k from which the swivel angle is measured (unit; reported only,
    /// the geometry does not need it).
    pub reference_b: SVector<f64, D>,
}

/// Where the cable runs over the pulley towards an anchor A, frame b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrapped<const D: usize> {
    /// C, the groove's centre [m].
    pub centre_b: SVector<f64, D>,
    /// u: unit, normal to k, from D towards A's side (C = D + r u).
    pub towards_b: SVector<f64, D>,
    /// B, where the cable leaves the groove for A [m].
    pub exit_b: SVector<f64, D>,
    /// β, the angle wrapped from D to B, in [0, 2π) [rad].
    pub wrap: f64,
    /// |A − B| [m].
    pub free_length: f64,
    /// L = r β + |A − B| [m].
    pub length: f64,
}

/// Why a pulley has no tangent line to an anchor.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PulleyError {
    #[error("the anchor lies on the pulley's swivel axis (no plane for the pulley)")]
    OnAxis,
    #[error(
        "the anchor is {distance:.4} m from the pulley's centre, inside its radius {radius} m \
         (no tangent line)"
    )]
    Inside { distance: f64, radius: f64 },
}

/// Distances below this count as zero [m].
const TINY: f64 = 1e-12;

impl<const D: usize> Pulley<D> {
    /// The cable over this pulley to the anchor `a_b` (frame b); see the module's derivation.
    pub fn wrap_to(&self, a_b: &SVector<f64, D>) -> Result<Wrapped<D>, PulleyError> {
        let (k, r) = (self.axis_b, self.radius);
        let ad = a_b - self.entry_b;
        let along = ad.dot(&k);
        let w = ad - k * along;
        let wn = w.norm();
        if wn <= TINY {
            return Err(PulleyError::OnAxis);
        }
        let u = w / wn;
        let centre_b = self.entry_b + u * r;
        // a in the plane's axes e₁ = −u, e₂ = k.
        let (a1, a2) = (r - wn, along);
        let rho = a1.hypot(a2);
        if rho <= r + TINY {
            return Err(PulleyError::Inside {
                distance: rho,
                radius: r,
            });
        }
        // The groove's normal at B, (cos β, sin β) = (cos(α − θ₀), sin(α − θ₀)) with
        // cos θ₀ = r/ρ, sin θ₀ = s/ρ (s the free span): expanded, no trigonometry but β's.
        let rho2 = rho * rho;
        let free_length = (rho2 - r * r).sqrt();
        let (n1, n2) = (
            (a1 * r + a2 * free_length) / rho2,
            (a2 * r - a1 * free_length) / rho2,
        );
        let wrap = n2.atan2(n1).rem_euclid(std::f64::consts::TAU);
        let exit_b = centre_b + (-u * n1 + k * n2) * r;
        Ok(Wrapped {
            centre_b,
            towards_b: u,
            exit_b,
            wrap,
            free_length,
            length: r * wrap + free_length,
        })
    }
}

/// Where a cable leaves its pulley: the tangent point B, frame b [m], the wrap angle β [rad]
/// and the wrapped arc r β [m].
pub type Leaving<const D: usize> = (SVector<f64, D>, f64, f64);

/// A drum strand over a pulley: the common tangent of the groove and the drum, found by
/// alternating the two tangencies from the exit `a_b`. `tangent(e)` is the drum's tangent
/// point for a strand from `e`, relative to the drum's centre `centre_b`; `leave(x)` where the
/// cable leaves the groove towards `x` (its point, wrap angle and wrapped arc). Each round
/// shrinks the error by about r r_p/|B − T|² (≈ 2e-4 on GRAB); the rounds stop when the error
/// left (the next move, extrapolated from the contraction of the last two, from the third
/// round) is below 1e-15 m, and 100 rounds without converging give `None`. Returns the exit
/// `(B, β, r β)` and T − C.
pub fn alternate<const D: usize>(
    a_b: &SVector<f64, D>,
    centre_b: &SVector<f64, D>,
    leave: impl Fn(&SVector<f64, D>) -> Option<Leaving<D>>,
    tangent: impl Fn(&SVector<f64, D>) -> Option<SVector<f64, D>>,
) -> Option<(Leaving<D>, SVector<f64, D>)> {
    let mut exit = (*a_b, 0.0, 0.0);
    let mut t_rel = tangent(a_b)?;
    let mut last = f64::INFINITY;
    for round in 0..100 {
        let e = leave(&(centre_b + t_rel))?;
        let moved = (e.0 - exit.0).norm();
        exit = e;
        t_rel = tangent(&exit.0)?;
        // The error left is about the next move, moved × q, q = moved / last the contraction
        // seen (geometric convergence). (From the third round: the first move, from A, says
        // nothing of the contraction.)
        let q = moved / last;
        if moved < 1e-15 || (round >= 2 && q < 0.5 && moved * q / (1.0 - q) < 1e-15) {
            return Some((exit, t_rel));
        }
        last = moved;
    }
    None
}

impl Pulley<3> {
    /// σ, the swivel angle: the angle about k from `reference_b` to u, right-handed [rad], in
    /// (−π, π] (cdpr_matlab's: u = i cos σ + j sin σ with i the reference and j = k × i).
    pub fn swivel_angle(&self, wrapped: &Wrapped<3>) -> f64 {
        let u = wrapped.towards_b;
        self.reference_b
            .cross(&u)
            .dot(&self.axis_b)
            .atan2(self.reference_b.dot(&u))
    }
}
