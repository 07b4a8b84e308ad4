//! Helpers shared by the integration tests.
#![allow(dead_code)]

use cableloop::scene::Scene;

/// The paper's Table 1 robot and path.
pub fn cirp2018() -> Scene {
    Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml")).unwrap()
}

/// A robot that differs from Table 1 in every number: the loop on the right, the plain cable
/// on the left, exit points at different heights, another mass, CoM and drum, gravity tilted.
pub const OTHER_ROBOT: &str = r#"
name = "other"
[platform]
mass = 7.5
com = [0.04, -0.21]
gravity = [0.3, -9.7]

[[cables]]
name = "left"
exit = [-1.6, 2.4]
anchor = [-0.18, 0.12]

[[cables]]
name = "s1"
exit = [1.72, 2.75]
anchor = [0.105, 0.16]
stiffness = 3e4

[[cables]]
name = "s2"
exit = [1.81, 2.75]
anchor = [0.185, 0.16]
stiffness = 4e4

[[loops]]
strands = ["s1", "s2"]
drum_centre = [0.145, 0.16]
drum_radius = 0.04

[path]
via = [[-0.5, 0.3], [0.2, 0.9], [0.7, 0.4]]
samples = 41

[study]
delta_t = [0.0, 3.0, 12.0]
"#;

pub fn other() -> Scene {
    Scene::from_toml(OTHER_ROBOT, "other.toml").unwrap()
}
