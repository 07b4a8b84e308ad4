//! The loops' loads: each loop's tension difference δt_j = t_second − t_first [N].
//!
//! One value loads every loop alike (what a study's `delta_t` list and `--delta-t D` give);
//! a robot with several loops takes one value per loop, in the scene's loop order
//! (`--delta-t 10,0`). Outputs write a uniform load as the number it is (`"delta_t":10`), and
//! a load that differs between loops as one number per loop (`"delta_t":[10,0]`).

/// The loops' tension differences [N].
#[derive(Debug, Clone, PartialEq)]
pub struct Loads(Vec<f64>);

impl Loads {
    /// δt on every loop.
    #[must_use]
    pub fn every(delta_t: f64) -> Self {
        Self(vec![delta_t])
    }

    /// One δt per loop, in the scene's loop order (a single value loads every loop).
    #[must_use]
    pub fn per_loop(values: Vec<f64>) -> Self {
        Self(values)
    }

    /// δt_j of loop `j`.
    pub fn of(&self, j: usize) -> f64 {
        match self.0.as_slice() {
            [d] => *d,
            v => v.get(j).copied().unwrap_or(f64::NAN),
        }
    }

    /// The value every loop carries, when it is one.
    pub fn uniform(&self) -> Option<f64> {
        let first = *self.0.first()?;
        self.0.iter().all(|d| *d == first).then_some(first)
    }

    /// Whether no loop is loaded (the natural pose).
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|d| *d == 0.0)
    }

    /// The values as given (one, or one per loop).
    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// `Ok` when the load fits a robot with `loops` loops: one value, or exactly one per loop;
    /// the error says what was given.
    pub fn check(&self, loops: usize) -> Result<(), String> {
        match self.0.len() {
            1 => Ok(()),
            n if n == loops => Ok(()),
            n => Err(format!(
                "{n} values of δt given, but the robot has {loops} loop(s): give one value for \
                 every loop, or one per loop"
            )),
        }
    }
}

impl std::fmt::Display for Loads {
    /// `10`, or `(10, 0)` one per loop (never `10,0`, which reads as a decimal comma).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.uniform() {
            Some(d) => write!(f, "{d}"),
            None => {
                let v: Vec<String> = self.0.iter().map(f64::to_string).collect();
                write!(f, "({})", v.join(", "))
            }
        }
    }
}

impl serde::Serialize for Loads {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.uniform() {
            Some(d) => s.serialize_f64(d),
            None => self.0.serialize(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Loads;

    #[test]
    fn one_value_loads_every_loop_and_several_one_each() {
        let every = Loads::every(10.0);
        assert_eq!((every.of(0), every.of(3)), (10.0, 10.0));
        assert_eq!(every.to_string(), "10");
        assert_eq!(serde_json::to_string(&every).unwrap(), "10.0");
        let each = Loads::per_loop(vec![10.0, 0.0]);
        assert_eq!((each.of(0), each.of(1)), (10.0, 0.0));
        assert_eq!(each.uniform(), None);
        assert_eq!(each.to_string(), "(10, 0)");
        assert_eq!(serde_json::to_string(&each).unwrap(), "[10.0,0.0]");
        assert!(each.check(2).is_ok() && every.check(2).is_ok());
        assert!(each.check(1).unwrap_err().contains("2 values of δt given"));
        assert!(Loads::per_loop(vec![0.0, 0.0]).is_zero() && !each.is_zero());
    }
}
