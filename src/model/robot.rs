//! The validated robot: cables, cable loops and the moving platform's inertial data.

use nalgebra::Vector2;

/// One cable from exit point A_i on the frame to anchor point B_i on the MP.
#[derive(Debug, Clone, PartialEq)]
pub struct Cable {
    pub name: String,
    /// Exit point A_i, frame b [m].
    pub a_b: Vector2<f64>,
    /// Anchor point B_i, frame p [m].
    pub b_p: Vector2<f64>,
    /// Axial stiffness of the whole cable [N/m]. For a cable given by its modulus and section
    /// (`axial`) a representative value, E·A over its length with P at the path's first via
    /// point and the MP level; the held statics and the simulation take E·A / L with L what
    /// the winch holds.
    pub stiffness: f64,
    /// E·A, the cable's modulus times its section [N], when the scene gives them.
    pub axial: Option<f64>,
    /// Axial damping of the whole cable [N·s/m]; used by the simulation only.
    pub damping: f64,
    /// A pulley entered at A_i, in the robot's plane (none: the cable leaves from A_i).
    pub pulley: Option<crate::model::pulley::Pulley<2>>,
}

/// A cable loop: two strands (cables) wound round one drum, driven by two motors.
///
/// Sign convention (the paper's Eq. 9–10): δt = t_second − t_first, and the loop puts the moment
/// r·δt on the drum, counter-clockwise positive. Turning the drum counter-clockwise by φ draws
/// cable from the first strand (its effective length grows by r·φ, so it stretches) and pays
/// it out into the second.
#[derive(Debug, Clone, PartialEq)]
pub struct CableLoop {
    pub name: String,
    /// Indices into [`Robot::cables`]: `[first, second]`.
    pub strands: [usize; 2],
    /// Drum centre, frame p [m].
    pub c_p: Vector2<f64>,
    /// Drum radius r_p [m].
    pub radius: f64,
}

/// The robot of a scene, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub name: String,
    /// Total mass m of the MP [kg].
    pub mass: f64,
    /// Centre of mass H, frame p [m].
    pub h_p: Vector2<f64>,
    /// Gravity acceleration g, frame b [m/s²].
    pub g_b: Vector2<f64>,
    pub cables: Vec<Cable>,
    pub loops: Vec<CableLoop>,
}

impl Robot {
    /// Under-constrained, determined or redundant from its cables and loops (x, y, θ: 3 DoF).
    pub fn class(&self) -> super::RobotClass {
        super::RobotClass::of(3, self.cables.len(), self.loops.len())
    }

    /// Indices of the cables that are not a loop strand.
    pub fn plain_cables(&self) -> Vec<usize> {
        (0..self.cables.len())
            .filter(|&i| self.loop_of(i).is_none())
            .collect()
    }

    /// `(loop index, 0 for the first strand / 1 for the second)` when cable `i` is a strand.
    pub fn loop_of(&self, i: usize) -> Option<(usize, usize)> {
        self.loops
            .iter()
            .enumerate()
            .find_map(|(j, l)| l.strands.iter().position(|&s| s == i).map(|side| (j, side)))
    }

    /// Weight of the MP, frame b [N].
    pub fn weight_b(&self) -> Vector2<f64> {
        self.g_b * self.mass
    }
}
