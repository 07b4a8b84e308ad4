//! The robot's class: whether its cables can fix the MP's whole pose.
//!
//! A loop's two strands move the MP together and spin its drum apart: with the loop's δt
//! given, the pair holds the MP as one cable does. So of m cables with L loops, m − L hold the
//! MP's n degrees of freedom (n = 3 in the plane: x, y, θ; n = 6 in space):
//!
//! - **under-constrained** (m − L < n): at a given P the orientation is not commanded but
//!   follows from the balance (gravity, geometry and δt) — the paper's robot (3 cables, 1 loop,
//!   n = 3 counting the MP's angle: 2 < 3) and GRAB (3 < 6);
//! - **determined** (m − L = n): the winches fix the pose and the balance the tensions;
//! - **redundant** (m − L > n): the winches fix the pose and a family of m − L − n dimensions
//!   of tensions holds it: a tension distribution picks one ([`crate::solvers::distribution`]).
//!
//! That is the class from the counts, the robot's. At a pose the geometry decides: the
//! balance's rank r (its rows n + L, one per drum) — a pose where r < n + L is held by no
//! tensions at all unless it is an equilibrium, whatever the counts say
//! ([`crate::solvers::distribution::Distribution::redundancy`] is m − r there).

/// Whether a robot's cables can fix its MP's pose (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RobotClass {
    UnderConstrained,
    Determined,
    Redundant,
}

impl RobotClass {
    /// The class of a robot whose `cables` (loop strands included) with `loops` loops hold an
    /// MP of `dof` degrees of freedom.
    #[must_use]
    pub fn of(dof: usize, cables: usize, loops: usize) -> Self {
        let holding = cables.saturating_sub(loops);
        match holding.cmp(&dof) {
            std::cmp::Ordering::Less => Self::UnderConstrained,
            std::cmp::Ordering::Equal => Self::Determined,
            std::cmp::Ordering::Greater => Self::Redundant,
        }
    }

    /// The class's name as the outputs write it (`under-constrained`, `determined`,
    /// `redundant`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::UnderConstrained => "under-constrained",
            Self::Determined => "determined",
            Self::Redundant => "redundant",
        }
    }

    /// Whether the cables fix the pose (determined or redundant).
    pub fn fixes_pose(self) -> bool {
        self != Self::UnderConstrained
    }
}

impl std::fmt::Display for RobotClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts() {
        // The paper's robot: C1, C2 a loop and C3, planar (3 DoF): 2 hold it.
        assert_eq!(RobotClass::of(3, 3, 1), RobotClass::UnderConstrained);
        // GRAB with its loop: 4 cables, 1 loop in space: 3 < 6.
        assert_eq!(RobotClass::of(6, 4, 1), RobotClass::UnderConstrained);
        // Six plain cables in space; CoGiRo's eight; CoGiRo with a loop for its first cable.
        assert_eq!(RobotClass::of(6, 6, 0), RobotClass::Determined);
        assert_eq!(RobotClass::of(6, 8, 0), RobotClass::Redundant);
        assert_eq!(RobotClass::of(6, 9, 1), RobotClass::Redundant);
        assert_eq!(RobotClass::of(6, 7, 1).as_str(), "determined");
    }
}
