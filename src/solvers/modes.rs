//! Natural frequencies and mode shapes: the generalised eigenproblem K v = ω² M v of the
//! linearised MP ([`crate::model::dynamics`]), and each mode's damping ratio — one code for the
//! planar MP's 5 coordinates and the spatial one's 6 + 2L, generic over nalgebra's dimension
//! (a fixed size in the plane, where the map asks for one frequency per cell, a dynamic one in
//! space).
//!
//! M is symmetric positive definite: with its Cholesky factor M = L Lᵀ the problem becomes the
//! symmetric A y = ω² y, A = L⁻¹ K L⁻ᵀ, v = L⁻ᵀ y (so vᵀ M v = 1). A stable equilibrium has every
//! ω² > 0. The damping ratio of mode i is the modal one, ζ_i = v_iᵀ C v_i / (2 ω_i): exact when
//! the damping is proportional, and the first-order (small-coupling) value otherwise — it
//! neglects the coupling of the modes through C, and ζ > 1 says the mode is overdamped.

use nalgebra::allocator::Allocator;
use nalgebra::{DVector, DefaultAllocator, Dim, DimDiff, DimSub, OMatrix, U1};

/// The modes at one equilibrium, in ascending frequency, over the MP's n coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// ω_i [rad/s].
    pub omega: Vec<f64>,
    /// ζ_i, modal (see the module's note).
    pub damping_ratio: Vec<f64>,
    /// v_i, mass-normalised (v_iᵀ M v_i = 1).
    pub shapes: Vec<DVector<f64>>,
}

impl Modes {
    /// f_i = ω_i / 2π [Hz].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect()
    }

    /// Mode `i` scaled so that its largest component is +1 (for reading it).
    pub fn shape_unit(&self, i: usize) -> DVector<f64> {
        let v = &self.shapes[i];
        v / v[v.iamax()]
    }

    /// The modal coordinate of mode `i` for a displacement `dq` from the equilibrium, M the
    /// mass matrix: η_i = v_iᵀ M dq (the amplitude of mode i in dq, with mass-normalised shapes).
    pub fn coordinate(&self, m: &nalgebra::DMatrix<f64>, i: usize, dq: &DVector<f64>) -> f64 {
        self.shapes[i].dot(&(m * dq))
    }
}

/// A square matrix over the MP's coordinates.
type Square<D> = OMatrix<f64, D, D>;

/// A = L⁻¹ K L⁻ᵀ (symmetrised) and L⁻¹, with M = L Lᵀ; `None` when M is not positive definite.
fn reduced<D: Dim>(m: &Square<D>, k: &Square<D>) -> Option<(Square<D>, Square<D>)>
where
    DefaultAllocator: Allocator<D, D>,
{
    let l = m.clone().cholesky()?.l();
    let l_inv = l.try_inverse()?;
    let a = &l_inv * k * l_inv.transpose();
    Some(((&a + a.transpose()) * 0.5, l_inv))
}

/// The lowest natural frequency ω_1 [rad/s] of K v = ω² M v alone — the eigenvalues of the same
/// A as [`modes`], without the shapes or the damping (what the map's frequency layer needs);
/// `None` exactly where [`modes`] is.
pub fn lowest_omega<D: DimSub<U1>>(m: &OMatrix<f64, D, D>, k: &OMatrix<f64, D, D>) -> Option<f64>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let (a, _) = reduced(m, k)?;
    let eig = a.symmetric_eigenvalues();
    let mut lowest = f64::INFINITY;
    for &w2 in eig.iter() {
        if w2.is_nan() || w2 <= 0.0 {
            return None;
        }
        lowest = lowest.min(w2);
    }
    Some(lowest.sqrt())
}

/// The modes of K v = ω² M v with damping C; `None` when M is not positive definite or some
/// ω² is not positive (an unstable equilibrium has no natural frequency).
pub fn modes<D: DimSub<U1>>(
    m: &OMatrix<f64, D, D>,
    k: &OMatrix<f64, D, D>,
    c: &OMatrix<f64, D, D>,
) -> Option<Modes>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let (a, l_inv) = reduced(m, k)?;
    let n = a.nrows();
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut modes = Modes {
        omega: Vec::with_capacity(n),
        damping_ratio: Vec::with_capacity(n),
        shapes: Vec::with_capacity(n),
    };
    for &i in &order {
        let w2 = eig.eigenvalues[i];
        if w2.is_nan() || w2 <= 0.0 {
            return None;
        }
        let v = l_inv.transpose() * eig.eigenvectors.column(i);
        let w = w2.sqrt();
        modes.omega.push(w);
        modes.damping_ratio.push(v.dot(&(c * &v)) / (2.0 * w));
        modes.shapes.push(DVector::from_column_slice(v.as_slice()));
    }
    Some(modes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dynamics::{DOF, Matrix5};

    /// Two masses on springs, hand-solved: m = diag(1, 2), K = [[3, −1], [−1, 1]] padded with
    /// three unit oscillators. det(K − λM) = (3 − λ)(1 − 2λ) − 1 = 2λ² − 7λ + 2 = 0 gives
    /// λ = (7 ∓ √33)/4.
    #[test]
    fn two_masses_by_hand() {
        let mut m = Matrix5::identity();
        m[(1, 1)] = 2.0;
        let mut k = Matrix5::identity() * 10.0;
        k[(0, 0)] = 3.0;
        k[(0, 1)] = -1.0;
        k[(1, 0)] = -1.0;
        k[(1, 1)] = 1.0;
        // Damping proportional to M: ζ = c / (2ω).
        let c = m * 0.2;
        let modes = modes(&m, &k, &c).unwrap();
        let l1 = (7.0 - 33f64.sqrt()) / 4.0;
        let l2 = (7.0 + 33f64.sqrt()) / 4.0;
        assert!((modes.omega[0] - l1.sqrt()).abs() < 1e-12);
        assert!((modes.omega[1] - l2.sqrt()).abs() < 1e-12);
        assert!((modes.omega[4] - 10f64.sqrt()).abs() < 1e-12);
        for i in 0..DOF {
            let v = &modes.shapes[i];
            let m = nalgebra::DMatrix::from_column_slice(DOF, DOF, m.as_slice());
            assert!((v.dot(&(&m * v)) - 1.0).abs() < 1e-12);
            assert!((modes.damping_ratio[i] - 0.2 / (2.0 * modes.omega[i])).abs() < 1e-12);
        }
        // The lowest frequency alone is the same number.
        assert!((lowest_omega(&m, &k).unwrap() - l1.sqrt()).abs() < 1e-12);
        // An unstable equilibrium has no modes.
        k[(4, 4)] = -1.0;
        assert!(super::modes(&m, &k, &c).is_none());
        assert!(lowest_omega(&m, &k).is_none());
    }
}
