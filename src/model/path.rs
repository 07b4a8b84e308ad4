//! The prescribed path of P: a polyline through via points, sampled by arc length.

use nalgebra::SVector;

/// Cumulative arc length at every via point of a polyline in any dimension [m]; the first is 0.
pub fn cumulative<const D: usize>(via: &[SVector<f64, D>]) -> Vec<f64> {
    let mut acc = vec![0.0];
    for w in via.windows(2) {
        acc.push(acc.last().copied().unwrap_or(0.0) + (w[1] - w[0]).norm());
    }
    acc
}

/// The normalised arc length (0 at the first via point, 1 at the last) of each via point.
pub fn normalised<const D: usize>(via: &[SVector<f64, D>]) -> Vec<f64> {
    let acc = cumulative(via);
    let total = acc.last().copied().unwrap_or(1.0);
    acc.iter().map(|a| a / total).collect()
}

/// The point of the polyline `via` at normalised arc length `s` ∈ [0, 1] (clamped), `acc` its
/// [`cumulative`] lengths.
pub fn point_on<const D: usize>(via: &[SVector<f64, D>], acc: &[f64], s: f64) -> SVector<f64, D> {
    let total = acc.last().copied().unwrap_or(0.0);
    let target = s.clamp(0.0, 1.0) * total;
    for (k, w) in via.windows(2).enumerate() {
        let (s0, s1) = (acc[k], acc[k + 1]);
        if target <= s1 || k + 2 == via.len() {
            let f = ((target - s0) / (s1 - s0)).clamp(0.0, 1.0);
            return w[0] + (w[1] - w[0]) * f;
        }
    }
    via[0]
}

/// A validated polyline path in frame b, in `D` dimensions (the planar robot's by default).
#[derive(Debug, Clone, PartialEq)]
pub struct Path<const D: usize = 2> {
    /// Via points V_k, frame b [m].
    pub via_b: Vec<SVector<f64, D>>,
    /// Labels of the via points (`V1`, …).
    pub via_names: Vec<String>,
    /// Number of samples, both ends included.
    pub samples: usize,
}

/// One sample of the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample<const D: usize = 2> {
    /// Normalised arc length: 0 at the first via point, 1 at the last.
    pub s: f64,
    /// Position of P, frame b [m].
    pub p_b: SVector<f64, D>,
}

impl<const D: usize> Path<D> {
    fn cumulative(&self) -> Vec<f64> {
        cumulative(&self.via_b)
    }

    /// Total length [m].
    pub fn length(&self) -> f64 {
        self.cumulative().last().copied().unwrap_or(0.0)
    }

    /// Normalised arc length of each via point.
    pub fn via_s(&self) -> Vec<f64> {
        normalised(&self.via_b)
    }

    /// Each via point's name with its normalised arc length (the marks of the figures).
    pub fn via_labels(&self) -> Vec<(String, f64)> {
        self.via_names.iter().cloned().zip(self.via_s()).collect()
    }

    /// The point at normalised arc length `s` ∈ [0, 1] (clamped).
    pub fn point_at(&self, s: f64) -> SVector<f64, D> {
        self.point_on(&self.cumulative(), s)
    }

    /// [`Self::point_at`] with the cumulative lengths already computed.
    fn point_on(&self, acc: &[f64], s: f64) -> SVector<f64, D> {
        point_on(&self.via_b, acc, s)
    }

    /// `samples` points equally spaced in arc length, the first and last via points included.
    pub fn sample(&self) -> Vec<PathSample<D>> {
        let n = self.samples;
        let acc = self.cumulative();
        (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                PathSample {
                    s,
                    p_b: self.point_on(&acc, s),
                }
            })
            .collect()
    }

    /// The samples and the via points merged by arc length, in path order: (s, P, the via
    /// point's name); a via point that falls on a sample (within 1e-12 in s) names it.
    pub fn stops(&self) -> Vec<(f64, SVector<f64, D>, Option<String>)> {
        let mut stops: Vec<(f64, SVector<f64, D>, Option<String>)> =
            self.sample().iter().map(|x| (x.s, x.p_b, None)).collect();
        for ((s, p_b), name) in self.via_s().iter().zip(&self.via_b).zip(&self.via_names) {
            match stops.iter_mut().find(|x| (x.0 - s).abs() < 1e-12) {
                Some(x) => x.2 = Some(name.clone()),
                None => stops.push((*s, *p_b, Some(name.clone()))),
            }
        }
        stops.sort_by(|a, b| a.0.total_cmp(&b.0));
        stops
    }
}
