//! Every real root of a real polynomial, by isolating intervals on which it is monotone.
//!
//! Between two consecutive real roots of p′ the polynomial p is monotone, so it has at most one
//! root there, and it has one exactly when p changes sign between the two ends. The roots of
//! p′ come from the same method one degree lower (a quadratic in closed form at the bottom), and
//! the outermost intervals end at Cauchy's bound 1 + max |c_i / c_n|, beyond which p has no
//! root. Each bracketed root is found by Newton steps kept inside the bracket (a bisection when a
//! step leaves it), so none is lost and none is found twice: the all-roots guarantee of the
//! companion-matrix eigenvalues it replaces, without the 4 × 4 Schur decomposition (about four
//! times as fast on Approach 2's quartic).
//!
//! **Touching roots.** Where p has a double root (or a pair of roots closer than rounding can
//! tell apart, or a complex pair whose imaginary part is below rounding) p does not change sign:
//! p′ vanishes there and |p| at that critical point is within the rounding error of its
//! evaluation, γ·Σ|c_i||t|^i. Such a critical point is reported as one root. The eigenvalue
//! method reports the same cluster as two nearly equal reals or as a complex pair, depending on
//! rounding; the tests compare the two on a million random quartics with that in mind.

/// Horner evaluation of Σ c_i tⁱ (`c` ascending) and of its derivative.
#[inline]
pub(crate) fn eval(c: &[f64], t: f64) -> (f64, f64) {
    let (mut p, mut dp) = (0.0, 0.0);
    for &ci in c.iter().rev() {
        dp = dp * t + p;
        p = p * t + ci;
    }
    (p, dp)
}

/// Σ |c_i| |t|^i: what the rounding error of [`eval`] at `t` is proportional to.
#[cfg(test)]
fn magnitude(c: &[f64], t: f64) -> f64 {
    let at = t.abs();
    c.iter().rev().fold(0.0, |m, &ci| m * at + ci.abs())
}

/// Rounding error bound of Horner's rule of degree n, relative to [`magnitude`]: γ_2n ≈ 2n ε.
/// It also covers a perturbation of the coefficients by a few ε (they come from arithmetic on
/// the scene), which can turn an exact double root into a complex pair |p| ≈ ε Σ|c_i||t|^i
/// above the axis.
fn rounding(deg: usize) -> f64 {
    2.0 * deg as f64 * f64::EPSILON
}

/// Horner evaluation of p, p′ and [`magnitude`] at `t` in one pass.
#[inline]
fn eval_with_magnitude(c: &[f64], t: f64) -> (f64, f64, f64) {
    let at = t.abs();
    let (mut p, mut dp, mut m) = (0.0, 0.0, 0.0);
    for &ci in c.iter().rev() {
        dp = dp * t + p;
        p = p * t + ci;
        m = m * at + ci.abs();
    }
    (p, dp, m)
}

/// A point splitting `[lo, hi]`: zero if it is inside, the geometric mean where the ends differ
/// by more than a factor 4 (the outer intervals run to Cauchy's bound, which can be 1e12 for a
/// nearly vanishing leading coefficient: halving them would take 40 steps), else the midpoint.
fn split(lo: f64, hi: f64) -> f64 {
    if lo < 0.0 && hi > 0.0 {
        return 0.0;
    }
    let (a, b) = (lo.abs().min(hi.abs()), lo.abs().max(hi.abs()));
    if a > f64::MIN_POSITIVE && b > 4.0 * a {
        (a * b).sqrt().copysign(lo + hi)
    } else {
        0.5 * (lo + hi)
    }
}

/// The root of the monotone Σ c_i tⁱ in `[lo, hi]`, where p(lo) and p(hi) have opposite signs
/// (`p_lo` the value at `lo`): Newton steps, a split ([`split`]) when a step leaves the
/// bracket. Stops when |p| is within its rounding error (after one last Newton step) or the
/// bracket is one ulp wide.
fn bracketed(c: &[f64], mut lo: f64, mut hi: f64, p_lo: f64) -> f64 {
    let rising = p_lo < 0.0;
    let tol = rounding(c.len() - 1);
    let mut t = split(lo, hi);
    for _ in 0..200 {
        let (p, dp, m) = eval_with_magnitude(c, t);
        if p == 0.0 {
            return t;
        }
        if (p < 0.0) == rising {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - p / dp;
        let inside = dp != 0.0 && newton > lo && newton < hi;
        if p.abs() <= tol * m {
            return if inside { newton } else { t };
        }
        let next = if inside { newton } else { split(lo, hi) };
        if hi - lo <= 2.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
            return next;
        }
        t = next;
    }
    t
}

/// Polynomials here have degree at most this (Approach 2's Eq. 31 is of degree 6).
pub const MAX_DEGREE: usize = 8;

/// Every real root of Σ c_i tⁱ (`c` ascending, `c.last()` non-zero, 1 ≤ degree ≤
/// [`MAX_DEGREE`]), ascending; a touching root (see the module doc) once.
pub fn real_roots(c: &[f64]) -> Vec<f64> {
    let mut out = [0.0; MAX_DEGREE + 2];
    let n = push_roots(c, &mut out);
    out[..n].to_vec()
}

/// Writes the roots of `c` (ascending) into `out` (at least `c.len() + 1` long), returns how
/// many. No allocation.
pub(crate) fn push_roots(c: &[f64], out: &mut [f64]) -> usize {
    let deg = c.len() - 1;
    assert!(deg <= MAX_DEGREE, "degree {deg} above {MAX_DEGREE}");
    let lead = c[deg];
    match deg {
        0 => 0,
        1 => {
            out[0] = -c[0] / lead;
            1
        }
        2 => quadratic(c[2], c[1], c[0], out),
        _ => {
            let bound = 1.0
                + c[..deg]
                    .iter()
                    .fold(0.0_f64, |m, x| m.max((x / lead).abs()));
            let mut derivative = [0.0; MAX_DEGREE];
            for i in 1..=deg {
                derivative[i - 1] = i as f64 * c[i];
            }
            let mut knots = [0.0; MAX_DEGREE + 2];
            knots[0] = -bound;
            let crit = push_roots(&derivative[..deg], &mut knots[1..]);
            // Critical points lie in the hull of the roots (Gauss–Lucas), inside the bound.
            let mut n = 1;
            for k in 1..=crit {
                if knots[k].abs() < bound {
                    knots[n] = knots[k];
                    n += 1;
                }
            }
            knots[n] = bound;
            n += 1;
            let tol = rounding(deg);
            let mut values = [0.0; MAX_DEGREE + 2];
            for k in 0..n {
                let (p, _, m) = eval_with_magnitude(c, knots[k]);
                let inner = k > 0 && k + 1 < n;
                values[k] = if inner && p.abs() <= tol * m { 0.0 } else { p };
            }
            let mut found = 0;
            for k in 0..n {
                if values[k] == 0.0 {
                    if found == 0 || out[found - 1] != knots[k] {
                        out[found] = knots[k];
                        found += 1;
                    }
                } else if k + 1 < n
                    && values[k + 1] != 0.0
                    && (values[k] < 0.0) != (values[k + 1] < 0.0)
                {
                    out[found] = bracketed(c, knots[k], knots[k + 1], values[k]);
                    found += 1;
                }
            }
            found
        }
    }
}

/// a t² + b t + c = 0 in closed form (the cancellation-free form of the two roots), a touching
/// root where the discriminant is within its rounding error of zero.
fn quadratic(a: f64, b: f64, c: f64, out: &mut [f64]) -> usize {
    let disc = b * b - 4.0 * a * c;
    let tol = rounding(2) * (b * b + 4.0 * (a * c).abs());
    if disc < -tol {
        return 0;
    }
    if disc <= tol {
        out[0] = -b / (2.0 * a);
        return 1;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 {
        // b = 0 and c = 0: a double root at zero already handled above; here b = 0, c < 0.
        let r = (-c / a).sqrt();
        (-r, r)
    } else {
        (q / a, c / q)
    };
    out[0] = r1.min(r2);
    out[1] = r1.max(r2);
    2
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σ c_i tⁱ from its roots (real `re`, complex pairs `re ± i im`), scaled by `lead`.
    fn from_roots(real: &[f64], pairs: &[(f64, f64)], lead: f64) -> Vec<f64> {
        let mut c = vec![lead];
        let mul = |c: &[f64], f: &[f64]| {
            let mut out = vec![0.0; c.len() + f.len() - 1];
            for (i, a) in c.iter().enumerate() {
                for (j, b) in f.iter().enumerate() {
                    out[i + j] += a * b;
                }
            }
            out
        };
        for &r in real {
            c = mul(&c, &[-r, 1.0]);
        }
        for &(re, im) in pairs {
            c = mul(&c, &[re * re + im * im, -2.0 * re, 1.0]);
        }
        c
    }

    #[test]
    fn low_degrees_by_hand() {
        // 2t − 3: 1.5. t² − 5t + 6 = (t − 2)(t − 3). t² + 1: none. (t − 1)²: one touching root.
        assert_eq!(real_roots(&[-3.0, 2.0]), vec![1.5]);
        assert_eq!(real_roots(&[6.0, -5.0, 1.0]), vec![2.0, 3.0]);
        assert!(real_roots(&[1.0, 0.0, 1.0]).is_empty());
        assert_eq!(real_roots(&[1.0, -2.0, 1.0]), vec![1.0]);
        // t² − 4 (b = 0): ±2.
        assert_eq!(real_roots(&[-4.0, 0.0, 1.0]), vec![-2.0, 2.0]);
    }

    #[test]
    fn quartics_from_known_roots() {
        // (t + 3)(t + 0.5)(t − 1)(t − 10) and (t − 2)(t + 1)(t² + 1): exact roots to 1e-13.
        for (roots, pairs) in [
            (vec![-3.0, -0.5, 1.0, 10.0], vec![]),
            (vec![-1.0, 2.0], vec![(0.0, 1.0)]),
            (vec![], vec![(1.0, 1.0), (-2.0, 0.5)]),
        ] {
            let got = real_roots(&from_roots(&roots, &pairs, 2.5));
            assert_eq!(got.len(), roots.len(), "{got:?} vs {roots:?}");
            for (g, r) in got.iter().zip(&roots) {
                assert!((g - r).abs() < 1e-13 * (1.0 + r.abs()), "{g} vs {r}");
            }
        }
    }

    #[test]
    fn a_double_root_is_found_once_and_close() {
        // (t − 0.7)² (t + 2)(t − 5): the double root's position is known to √ε ≈ 1.5e-8 at
        // best (p there is O(δ²)); reported once.
        let got = real_roots(&from_roots(&[0.7, 0.7, -2.0, 5.0], &[], 1.0));
        assert_eq!(got.len(), 3, "{got:?}");
        assert!((got[1] - 0.7).abs() < 1e-7, "{got:?}");
        assert!((got[0] + 2.0).abs() < 1e-12 && (got[2] - 5.0).abs() < 1e-12);
    }

    /// SplitMix64: a reproducible stream of uniforms in [0, 1) without a dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
        fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
            10f64.powf(self.range(lo, hi))
        }
        fn sign(&mut self) -> f64 {
            if self.next() < 0.5 { -1.0 } else { 1.0 }
        }
    }

    /// The oracle: the eigenvalues of the 4 × 4 companion matrix (nalgebra's Schur
    /// decomposition), the method this module replaced in Approach 2. For an exact double
    /// root nalgebra 0.34 returns the pair with a NaN imaginary part (seen here: the old
    /// `real_roots` counted it as two real roots); that is read as 0.
    fn companion_eigenvalues(c: &[f64]) -> Vec<nalgebra::Complex<f64>> {
        let mut m = nalgebra::Matrix4::<f64>::zeros();
        for i in 1..4 {
            m[(i, i - 1)] = 1.0;
        }
        for i in 0..4 {
            m[(i, 3)] = -c[i] / c[4];
        }
        m.complex_eigenvalues()
            .iter()
            .map(|z| nalgebra::Complex::new(z.re, if z.im.is_nan() { 0.0 } else { z.im }))
            .collect()
    }

    /// p(t) by compensated Horner (error-free transformations; Graillat, Langlois & Louvet
    /// 2005): as accurate as Horner in twice the working precision, to referee a disagreement.
    fn accurate(c: &[f64], t: f64) -> f64 {
        let (mut s, mut e) = (0.0_f64, 0.0_f64);
        for &ci in c.iter().rev() {
            let prod = s * t;
            let prod_err = s.mul_add(t, -prod);
            let sum = prod + ci;
            let z = sum - prod;
            let sum_err = (prod - (sum - z)) + (ci - z);
            s = sum;
            e = e * t + (prod_err + sum_err);
        }
        s + e
    }

    /// A million random quartics in five families — random coefficients over six decades;
    /// four real roots; two real roots and a complex pair; a near-double real pair (gap δ from
    /// 1e-9 to 1e-2); a complex pair whose imaginary part δ runs from 1e-9 to 1e-2 — compared
    /// with the eigenvalues of the companion matrix:
    /// (a) every root found is a root: |p(t)| ≤ 100 ε Σ|c_i||t|^i (a few roundings of Horner's
    ///     rule; a point one ulp from the root already has |p| ≈ ε |t p′|);
    /// (b) where the four eigenvalues are pairwise apart by more than 1e-3 (1 + |z|) (no
    ///     cluster for rounding to merge or split), the two methods find the same number of
    ///     real roots (an eigenvalue is real when |Im z| ≤ 1e-7 (1 + |z|), the old rule), each
    ///     within τ(t) of the other. τ is the eigenvalues' own forward error: the Schur
    ///     decomposition is backward stable for the matrix, and without balancing the roots it
    ///     gives are those of the monic polynomial with coefficients moved by about ε ‖C‖²
    ///     (‖C‖ = 1 + max |c_i / c_4|, the companion matrix's size; Edelman & Murakami 1995),
    ///     so τ = 100 ε ‖C‖² Σ|c_i||t|^i /
    ///     |p′(t)| + 1e-12 (1 + |t|) — or, where the two differ by more, the root found here is
    ///     the better root: |p| evaluated in doubled precision is smaller there than at the
    ///     eigenvalue. (On one random quartic with a root cluster at −36.3 the eigenvalue is
    ///     7.9e-5 off, p = −1.7e-4 there in exact rational arithmetic, while the root found here
    ///     has p = −7.8e-11, below one rounding of the 4.5e7 terms.)
    /// (c) every root found is an eigenvalue (real or not): within τ(t) of one (or a better
    ///     root than a real eigenvalue 1e-3 (1 + |t|) from it, as in (b)) where no other
    ///     eigenvalue is within 1e-3 (1 + |t|); inside the cluster where several are. A
    ///     cluster's eigenvalues say little more: the error of an m-fold eigenvalue is of order
    ///     (ε ‖C‖)^(1/m), and one quartic here, evaluated exactly in rationals, has p = +8.9e-12
    ///     at the touching root this module reports, where the eigenvalues say a complex pair
    ///     1.3e-5 off the axis. Inside a cluster the check that counts is (a);
    /// (d) a near-double real pair (a, a + δ) whose depth — |p| at the midpoint, from the roots
    ///     the quartic was built from — is 100 times the rounding bound there is found as two
    ///     roots, each within δ / 10 of where it was put; a shallower pair gives one or two
    ///     roots within δ + 1e-6 (1 + |a|) + w of it.
    ///
    /// If a bracket were skipped (a root lost), (b) fails on the separated quartics; if a
    /// touching root were reported at a critical point that is not one, (a) or (c) fails.
    #[test]
    fn a_million_random_quartics_agree_with_the_companion_eigenvalues() {
        let mut rng = Rng(0x00C0_FFEE);
        let (mut separated, mut close_pairs_checked) = (0usize, 0usize);
        for n in 0..1_000_000 {
            let family = n % 5;
            let lead = rng.sign() * rng.log_range(-2.0, 2.0);
            let scale = rng.log_range(-1.0, 1.0);
            let mut pair = None;
            let c = match family {
                0 => (0..5)
                    .map(|_| rng.sign() * rng.log_range(-3.0, 3.0))
                    .collect::<Vec<_>>(),
                1 => {
                    let r: Vec<f64> = (0..4).map(|_| scale * rng.range(-5.0, 5.0)).collect();
                    from_roots(&r, &[], lead)
                }
                2 => {
                    let r: Vec<f64> = (0..2).map(|_| scale * rng.range(-5.0, 5.0)).collect();
                    let z = (
                        scale * rng.range(-5.0, 5.0),
                        scale * rng.log_range(-3.0, 0.7),
                    );
                    from_roots(&r, &[z], lead)
                }
                3 => {
                    let a = scale * rng.range(-5.0, 5.0);
                    let d = (1.0 + a.abs()) * rng.log_range(-9.0, -2.0);
                    let r = [
                        a,
                        a + d,
                        scale * rng.range(-5.0, 5.0),
                        scale * rng.range(-5.0, 5.0),
                    ];
                    let m = a + 0.5 * d;
                    let depth = r.iter().map(|x| (m - x).abs()).product::<f64>() * lead.abs();
                    pair = Some((a, d, depth));
                    from_roots(&r, &[], lead)
                }
                _ => {
                    let a = scale * rng.range(-5.0, 5.0);
                    let d = (1.0 + a.abs()) * rng.log_range(-9.0, -2.0);
                    let r = [scale * rng.range(-5.0, 5.0), scale * rng.range(-5.0, 5.0)];
                    from_roots(&r, &[(a, d)], lead)
                }
            };
            let got = real_roots(&c);
            let eig = companion_eigenvalues(&c);
            let near = |t: f64, r: f64| eig.iter().filter(|z| (*z - t).norm() <= r).count();
            let size = 1.0 + c[..4].iter().fold(0.0_f64, |m, x| m.max((x / c[4]).abs()));
            let tau = |t: f64| {
                let slope = eval(&c, t).1.abs().max(f64::MIN_POSITIVE);
                100.0 * f64::EPSILON * size * size * magnitude(&c, t) / slope
                    + 1e-12 * (1.0 + t.abs())
            };
            let derivative: Vec<f64> = (1..=4).map(|i| i as f64 * c[i]).collect();
            let flat = |t: f64| {
                let curvature = eval(&derivative, t).1.abs().max(f64::MIN_POSITIVE);
                (2.0 * rounding(4) * magnitude(&c, t) / curvature).sqrt()
            };
            for &t in &got {
                let (p, _) = eval(&c, t);
                assert!(
                    p.abs() <= 100.0 * f64::EPSILON * magnitude(&c, t),
                    "(a) {c:?}: p({t}) = {p:e}"
                );
                let wide = 1e-3 * (1.0 + t.abs());
                let better = |z: &nalgebra::Complex<f64>| {
                    (z.re - t).abs() <= wide && accurate(&c, t).abs() <= accurate(&c, z.re).abs()
                };
                assert!(
                    near(t, wide) >= 2 || near(t, tau(t)) >= 1 || eig.iter().any(better),
                    "(c) {c:?}: {t} is not near any of {eig:?}"
                );
            }
            let apart = (0..4)
                .all(|i| (0..i).all(|j| (eig[i] - eig[j]).norm() > 1e-3 * (1.0 + eig[i].norm())));
            if apart {
                separated += 1;
                let mut real: Vec<f64> = eig
                    .iter()
                    .filter(|z| z.im.abs() <= 1e-7 * (1.0 + z.norm()))
                    .map(|z| z.re)
                    .collect();
                real.sort_by(f64::total_cmp);
                assert_eq!(got.len(), real.len(), "(b) {c:?}: {got:?} vs {eig:?}");
                for (g, r) in got.iter().zip(&real) {
                    assert!(
                        (g - r).abs() <= tau(*g)
                            || accurate(&c, *g).abs() <= accurate(&c, *r).abs(),
                        "(b) {c:?}: {got:?} vs {real:?}"
                    );
                }
            }
            if let Some((a, d, depth)) = pair {
                let near: Vec<f64> = got
                    .iter()
                    .copied()
                    .filter(|&t| (t - a).abs() <= d + 1e-6 * (1.0 + a.abs()) + flat(t))
                    .collect();
                let m = a + 0.5 * d;
                if depth > 100.0 * rounding(4) * magnitude(&c, m) {
                    close_pairs_checked += 1;
                    // The other two roots may fall inside the window; keep the two nearest.
                    let hit = |x: f64| near.iter().any(|t| (t - x).abs() <= d / 10.0);
                    assert!(
                        hit(a) && hit(a + d),
                        "(d) {c:?}: {got:?}, pair at {a} + {d:e}"
                    );
                } else {
                    assert!(!near.is_empty(), "(d) {c:?}: {got:?}, pair at {a} + {d:e}");
                }
            }
        }
        // The strong check (b) ran on most quartics, the two-root pair check on much of family 3.
        eprintln!("{separated} separated quartics, {close_pairs_checked} resolvable close pairs");
        assert!(separated > 500_000, "{separated}");
        assert!(close_pairs_checked > 50_000, "{close_pairs_checked}");
    }
}
