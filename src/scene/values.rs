//! Values validated by their type while they are deserialised (`#[serde(try_from = …)]`): a
//! number that must be finite, positive or non-negative, a count, a list of loads, a map
//! region and grid. A scene field of one of these types cannot hold a bad value, and the
//! error names the field (serde_path_to_error) with the same words the rule uses everywhere.

use crate::model::Loads;
use serde::Deserialize;
use std::fmt;

/// A rule a value breaks: the problem, in the words every message uses.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Broken(pub String);

impl fmt::Display for Broken {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// `must be a finite number, got …` unless `v` is finite.
pub fn finite(v: f64) -> Result<f64, Broken> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Broken(format!("must be a finite number, got {v}")))
    }
}

/// Finite and > 0.
pub fn positive(v: f64) -> Result<f64, Broken> {
    if finite(v)? > 0.0 {
        Ok(v)
    } else {
        Err(Broken(format!("must be > 0, got {v}")))
    }
}

/// Finite and ≥ 0.
pub fn non_negative(v: f64) -> Result<f64, Broken> {
    if finite(v)? >= 0.0 {
        Ok(v)
    } else {
        Err(Broken(format!("must be >= 0, got {v}")))
    }
}

/// `v` ≥ `min`.
pub fn at_least(v: usize, min: usize) -> Result<usize, Broken> {
    if v >= min {
        Ok(v)
    } else {
        Err(Broken(format!("must be >= {min}, got {v}")))
    }
}

macro_rules! number {
    ($(#[$doc:meta])* $name:ident, $rule:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Deserialize)]
        #[serde(try_from = "f64")]
        pub struct $name(f64);

        impl $name {
            /// The value, checked.
            pub fn new(v: f64) -> Result<Self, Broken> {
                $rule(v).map(Self)
            }

            /// The number.
            #[inline]
            pub fn get(self) -> f64 {
                self.0
            }
        }

        impl TryFrom<f64> for $name {
            type Error = Broken;
            fn try_from(v: f64) -> Result<Self, Broken> {
                Self::new(v)
            }
        }

        impl From<$name> for f64 {
            fn from(v: $name) -> f64 {
                v.0
            }
        }
    };
}

number!(
    /// A finite number.
    Finite,
    finite
);
number!(
    /// A finite number > 0.
    Positive,
    positive
);
number!(
    /// A finite number ≥ 0.
    NonNegative,
    non_negative
);

/// `dimension` of a planar scene: 2.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "i64")]
pub struct Two;

impl TryFrom<i64> for Two {
    type Error = Broken;
    fn try_from(v: i64) -> Result<Self, Broken> {
        if v == 2 {
            Ok(Two)
        } else {
            Err(Broken(format!("a planar scene has dimension 2, got {v}")))
        }
    }
}

/// A count ≥ `MIN`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Deserialize)]
#[serde(try_from = "usize")]
pub struct Count<const MIN: usize>(usize);

impl<const MIN: usize> Count<MIN> {
    /// The count, checked.
    pub fn new(v: usize) -> Result<Self, Broken> {
        at_least(v, MIN).map(Self)
    }

    #[inline]
    pub fn get(self) -> usize {
        self.0
    }
}

impl<const MIN: usize> TryFrom<usize> for Count<MIN> {
    type Error = Broken;
    fn try_from(v: usize) -> Result<Self, Broken> {
        Self::new(v)
    }
}

/// Loads, as loop tension differences δt [N]: at least one, each a number (every loop alike)
/// or a list of one number per loop (`[[10, 0], 10]`), every number finite (one that is not
/// names itself, `study.delta_t[2]`, `study.delta_t[1][0]`). Whether a list fits the robot's
/// loops is the scene's rule ([`DeltaTs::check`]), as it needs the robot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "Vec<LoadItem>")]
pub struct DeltaTs(Vec<Loads>);

/// One item of a load list: a number (every loop alike), or one number per loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadItem(Loads);

impl<'de> Deserialize<'de> for LoadItem {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Item;
        impl<'de> serde::de::Visitor<'de> for Item {
            type Value = LoadItem;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, or a list of one number per loop")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<LoadItem, E> {
                let d = finite(v).map_err(E::custom)?;
                Ok(LoadItem(Loads::every(d)))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<LoadItem, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<LoadItem, E> {
                self.visit_f64(v as f64)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<LoadItem, A::Error> {
                let mut each = Vec::new();
                while let Some(v) = seq.next_element::<Finite>()? {
                    each.push(v.get());
                }
                if each.is_empty() {
                    return Err(serde::de::Error::custom("must list at least one value"));
                }
                Ok(LoadItem(Loads::per_loop(each)))
            }
        }
        d.deserialize_any(Item)
    }
}

impl DeltaTs {
    /// The list of δt values, each on every loop, checked.
    pub fn new(values: Vec<f64>) -> Result<Self, Broken> {
        for v in &values {
            finite(*v)?;
        }
        Self::of_loads(values.into_iter().map(Loads::every).collect())
    }

    /// The list of loads (each one δt for every loop, or one per loop), checked.
    pub fn of_loads(loads: Vec<Loads>) -> Result<Self, Broken> {
        if loads.is_empty() {
            return Err(Broken("must list at least one value".into()));
        }
        for l in &loads {
            if l.values().is_empty() {
                return Err(Broken("a load must list at least one value".into()));
            }
            for v in l.values() {
                finite(*v)?;
            }
        }
        Ok(Self(loads))
    }

    /// δt = 0 alone.
    pub fn zero() -> Self {
        Self(vec![Loads::every(0.0)])
    }

    /// The loads, in the order given.
    pub fn loads(&self) -> &[Loads] {
        &self.0
    }

    /// The δt of each load on loop 0: the whole list for a planar scene, whose every load is one
    /// δt for every loop ([`DeltaTs::check`] with `per_loop` false).
    pub fn values(&self) -> Vec<f64> {
        self.0.iter().map(|l| l.of(0)).collect()
    }

    /// How many loads.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Never (the list has at least one load).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Whether `d` on every loop is in the list.
    pub fn contains_every(&self, d: f64) -> bool {
        self.0.iter().any(|l| l.uniform() == Some(d))
    }

    /// Adds δt = `d` on every loop at the end.
    pub fn push(&mut self, d: Finite) {
        self.0.push(Loads::every(d.get()));
    }

    /// The rule that needs the robot: a list of one value per loop has one per each of the
    /// robot's `loops`; and where `per_loop` is false (the planar statics, which load every
    /// loop alike) a list's values are all equal. The error is `(index, problem)`.
    pub fn check(&self, loops: usize, per_loop: bool) -> Result<(), (usize, String)> {
        for (k, l) in self.0.iter().enumerate() {
            if l.values().len() > 1 {
                if !per_loop && l.uniform().is_none() {
                    return Err((
                        k,
                        format!(
                            "loads the loops differently ({l}), but a planar robot's statics \
                             load every loop with one δt: give one number"
                        ),
                    ));
                }
                l.check(loops).map_err(|e| (k, e))?;
            }
        }
        Ok(())
    }
}

impl TryFrom<Vec<LoadItem>> for DeltaTs {
    type Error = Broken;
    fn try_from(v: Vec<LoadItem>) -> Result<Self, Broken> {
        Self::of_loads(v.into_iter().map(|item| item.0).collect())
    }
}

/// A map region `[x0, x1, y0, y1]`, frame b [m], x0 < x1 and y0 < y1.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "[Finite; 4]")]
pub struct Region([f64; 4]);

impl Region {
    /// The region, checked.
    pub fn new(r: [f64; 4]) -> Result<Self, Broken> {
        for v in r {
            finite(v)?;
        }
        if !(r[0] < r[1] && r[2] < r[3]) {
            return Err(Broken(format!("needs x0 < x1 and y0 < y1, got {r:?}")));
        }
        Ok(Self(r))
    }

    /// `[x0, x1, y0, y1]` [m].
    pub fn bounds(&self) -> [f64; 4] {
        self.0
    }
}

impl TryFrom<[Finite; 4]> for Region {
    type Error = Broken;
    fn try_from(v: [Finite; 4]) -> Result<Self, Broken> {
        Self::new(v.map(Finite::get))
    }
}

/// A map grid `[nx, ny]`: each ≥ 2, at most 25 million points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "[usize; 2]")]
pub struct Grid([usize; 2]);

impl Grid {
    /// Largest number of grid points.
    pub const MAX_POINTS: usize = 25_000_000;

    /// The grid, checked.
    pub fn new(g: [usize; 2]) -> Result<Self, Broken> {
        if g[0] < 2 || g[1] < 2 {
            return Err(Broken(format!("needs at least 2 × 2 points, got {g:?}")));
        }
        if g[0].saturating_mul(g[1]) > Self::MAX_POINTS {
            return Err(Broken(format!(
                "{} points is more than the 25 million allowed",
                g[0].saturating_mul(g[1])
            )));
        }
        Ok(Self(g))
    }

    /// `[nx, ny]`.
    pub fn size(&self) -> [usize; 2] {
        self.0
    }
}

impl Default for Grid {
    /// 121 × 81.
    fn default() -> Self {
        Self([121, 81])
    }
}

impl TryFrom<[usize; 2]> for Grid {
    type Error = Broken;
    fn try_from(v: [usize; 2]) -> Result<Self, Broken> {
        Self::new(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_say_what_is_wrong() {
        assert_eq!(Positive::new(-12.0).unwrap_err().0, "must be > 0, got -12");
        assert_eq!(
            Positive::new(f64::NAN).unwrap_err().0,
            "must be a finite number, got NaN"
        );
        assert_eq!(
            NonNegative::new(-1.0).unwrap_err().0,
            "must be >= 0, got -1"
        );
        assert_eq!(NonNegative::new(0.0).unwrap().get(), 0.0);
        assert_eq!(
            Finite::new(f64::INFINITY).unwrap_err().0,
            "must be a finite number, got inf"
        );
        assert_eq!(Count::<1>::new(0).unwrap_err().0, "must be >= 1, got 0");
        assert_eq!(Count::<2>::new(2).unwrap().get(), 2);
    }

    #[test]
    fn lists_regions_and_grids() {
        assert_eq!(
            DeltaTs::new(vec![]).unwrap_err().0,
            "must list at least one value"
        );
        assert_eq!(DeltaTs::new(vec![0.0, 20.0]).unwrap().values(), [0.0, 20.0]);
        assert_eq!(
            Region::new([1.0, -1.0, 0.0, 1.0]).unwrap_err().0,
            "needs x0 < x1 and y0 < y1, got [1.0, -1.0, 0.0, 1.0]"
        );
        assert!(Region::new([0.0, f64::NAN, 0.0, 1.0]).is_err());
        assert_eq!(
            Grid::new([1, 5]).unwrap_err().0,
            "needs at least 2 × 2 points, got [1, 5]"
        );
        assert_eq!(
            Grid::new([10_000, 10_000]).unwrap_err().0,
            "100000000 points is more than the 25 million allowed"
        );
        assert_eq!(Grid::default().size(), [121, 81]);
    }
}
