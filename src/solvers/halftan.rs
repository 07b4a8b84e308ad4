//! Trigonometric polynomials in (cos θ, sin θ) written with the half-tangent substitution.

/// `N(t) / (1 + t²)^k` with t = tan(θ/2) (Eq. 29–30): a trigonometric polynomial of degree k in
/// (cos θ, sin θ), k ≤ 3, so that N has degree ≤ 6. `num[i]` is the coefficient of tⁱ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfTan {
    pub num: [f64; 7],
    pub k: usize,
}

impl HalfTan {
    /// `f0 + fc cos θ + fs sin θ` = `(f0 (1+t²) + fc (1−t²) + 2 fs t) / (1+t²)` (Eq. 29).
    pub fn linear(f0: f64, fc: f64, fs: f64) -> Self {
        let mut num = [0.0; 7];
        num[0] = f0 + fc;
        num[1] = 2.0 * fs;
        num[2] = f0 - fc;
        Self { num, k: 1 }
    }

    /// The same function over `(1 + t²)^k` for a larger k.
    fn lift(&self, k: usize) -> Self {
        debug_assert!(k >= self.k && k <= 3);
        let mut out = *self;
        for _ in self.k..k {
            let mut next = [0.0; 7];
            for i in 0..7 {
                next[i] += out.num[i];
                if i + 2 < 7 {
                    next[i + 2] += out.num[i];
                }
            }
            out.num = next;
        }
        out.k = k;
        out
    }

    /// Product; the degrees add (at most 3 in all).
    pub fn mul(&self, o: &Self) -> Self {
        debug_assert!(self.k + o.k <= 3);
        let mut num = [0.0; 7];
        for i in 0..7 {
            for j in 0..7 - i {
                num[i + j] += self.num[i] * o.num[j];
            }
        }
        Self {
            num,
            k: self.k + o.k,
        }
    }

    /// `a·self + b·o`, over the larger denominator.
    pub fn combine(&self, a: f64, o: &Self, b: f64) -> Self {
        let k = self.k.max(o.k);
        let (x, y) = (self.lift(k), o.lift(k));
        let num = std::array::from_fn(|i| a * x.num[i] + b * y.num[i]);
        Self { num, k }
    }

    /// The numerator over `(1+t²)³`: the coefficients C_0..C_6 of Eq. (31).
    pub fn coefficients(&self) -> [f64; 7] {
        self.lift(3).num
    }
}
