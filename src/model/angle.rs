//! Angles on the circle: wrapping to (−π, π] and the shortest signed difference.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to (−π, π] [rad].
#[inline]
pub fn wrap_angle(theta: f64) -> f64 {
    let mut t = theta.rem_euclid(TAU);
    if t > PI {
        t -= TAU;
    }
    t
}

/// Shortest signed angle from `b` to `a` [rad], in (−π, π].
#[inline]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(a - b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_to_the_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(TAU + 0.25) - 0.25).abs() < 1e-15);
        assert!((angle_diff(0.1, TAU - 0.1) - 0.2).abs() < 1e-15);
        assert!((angle_diff(-3.1, 3.1) - (TAU - 6.2)).abs() < 1e-12);
    }
}
