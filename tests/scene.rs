//! Every validation rule, each with a broken scene, and the error naming file and field.

mod common;

use cableloop::scene::Scene;

fn broken(from: &str, to: &str) -> String {
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
            .unwrap();
    assert!(base.contains(from), "test setup: `{from}` not in the scene");
    base.replacen(from, to, 1)
}

fn error(text: &str) -> String {
    Scene::from_toml(text, "scenes/x.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn the_default_scene_is_table_1() {
    let s = common::cirp2018();
    assert_eq!(s.robot.mass, 12.0);
    assert_eq!(s.robot.cables.len(), 3);
    assert_eq!(s.robot.loops[0].radius, 0.03);
    assert_eq!(s.path.via_b.len(), 7);
    assert_eq!(s.path.samples, 301);
    assert_eq!(s.study.delta_t.values(), [0.0, 5.0, 10.0, 20.0, 40.0]);
}

#[test]
fn each_rule_names_file_field_and_problem() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "mass = 12.0",
            "mass = -12",
            "scenes/x.toml: platform.mass: must be > 0, got -12",
        ),
        (
            "mass = 12.0",
            "mass = nan",
            "scenes/x.toml: platform.mass: must be a finite number",
        ),
        (
            "com = [0.0, -0.3]",
            "com = [inf, -0.3]",
            "platform.com[0]: must be a finite number",
        ),
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, 0.0]",
            "platform.gravity: must not be zero",
        ),
        (
            "exit = [-1.97, 3.0]",
            "exit = [-2.03, 3.0]",
            "cables[1].exit: exit point [-2.03, 3.0] coincides with cables[0].exit",
        ),
        (
            "name = \"C2\"",
            "name = \"C1\"",
            "cables[1].name: `C1` is already the name of cables[0]",
        ),
        (
            "name = \"C3\"",
            "name = \" \"",
            "cables[2].name: must not be empty",
        ),
        (
            "anchor = [0.25, 0.25]",
            "anchor = [0.25, 0.25]\nstiffness = 0",
            "cables[2].stiffness: must be > 0, got 0",
        ),
        (
            "strands = [\"C1\", \"C2\"]",
            "strands = [\"C1\", \"C4\"]",
            "loops[0].strands[1]: no cable is named `C4`",
        ),
        (
            "strands = [\"C1\", \"C2\"]",
            "strands = [\"C1\", \"C1\"]",
            "loops[0].strands: the two strands must be different cables",
        ),
        (
            "strands = [\"C1\", \"C2\"]",
            "strands = [\"C2\", \"C1\"]",
            "loops[0].strands: strand `C2` (from cables[1].exit to cables[1].anchor, at path.via[0] with the MP level) turns the drum counter-clockwise but the first strand must turn it clockwise",
        ),
        (
            "drum_radius = 0.03 ",
            "drum_radius = -0.03 ",
            "loops[0].drum_radius: must be > 0, got -0.03",
        ),
        (
            "drum_radius = 0.03 ",
            "drum_radius = 0.031 ",
            "cables[0].anchor: strand 1 of loops[0] must leave the drum on its rim",
        ),
        (
            "drum_centre = [-0.25, 0.25]",
            "drum_centre = [-0.25, 0.28]",
            "cables[0].anchor: strand 1 of loops[0] must leave the drum on its rim",
        ),
        (
            "anchor = [-0.22, 0.25]",
            "anchor = [-0.25, 0.28]",
            "loops[0].strands: the anchors of `C1` and `C2` must be diametrically opposite",
        ),
        (
            "samples = 301",
            "samples = 1",
            "path.samples: must be >= 2, got 1",
        ),
        (
            "via = [[-1.0, 0.0], [-1.0, 0.65],",
            "via = [[-1.0, 0.0], [-1.0, 0.0],",
            "path.via[1]: repeats the previous via point",
        ),
        (
            "via = [[-1.0, 0.0], [-1.0, 0.65], [-0.65, 1.0], [0.0, 1.0], [0.65, 1.0], [1.0, 0.65], [1.0, 0.0]]",
            "via = [[-1.0, 0.0]]",
            "path.via: needs at least 2 via points, got 1",
        ),
        (
            "samples = 301",
            "samples = 301\nvia_names = [\"a\"]",
            "path.via_names: has 1 names for 7 via points",
        ),
        (
            "delta_t = [0.0, 5.0, 10.0, 20.0, 40.0]",
            "delta_t = []",
            "study.delta_t: must list at least one value",
        ),
        (
            "delta_t = [0.0, 5.0, 10.0, 20.0, 40.0]",
            "delta_t = [0.0, inf]",
            "study.delta_t[1]: must be a finite number",
        ),
        (
            "delta_t = [0.0, 5.0, 10.0, 20.0, 40.0]",
            "delta_t = [0.0, [10.0, 0.0]]",
            "study.delta_t[1]: loads the loops differently ((10, 0)), but a planar robot's \
             statics load every loop with one δt: give one number",
        ),
        (
            "mass = 12.0",
            "masss = 12.0",
            "scenes/x.toml: platform.masss: unknown field `masss`, expected one of `mass`",
        ),
        (
            "mass = 12.0",
            "mass = \"heavy\"",
            "scenes/x.toml: platform.mass: invalid type: string \"heavy\", expected f64",
        ),
        ("[platform]", "[platform", "scenes/x.toml: line "),
    ];
    for (from, to, expected) in cases {
        let msg = error(&broken(from, to));
        assert!(
            msg.contains(expected),
            "`{from}` → `{to}`:\n  got      {msg}\n  expected {expected}"
        );
    }
}

/// A cable is a strand of at most one loop.
#[test]
fn a_strand_belongs_to_one_loop() {
    let text = broken(
        "[path]",
        "[[loops]]\nstrands = [\"C1\", \"C3\"]\ndrum_centre = [0.0, 0.0]\ndrum_radius = 0.1\n\n[path]",
    );
    let msg = error(&text);
    assert!(
        msg.contains("loops[1].strands[0]: cable `C1` is already a strand of loops[0]"),
        "{msg}"
    );
}

#[test]
fn missing_cables_and_missing_file() {
    let text = "[platform]\nmass = 1.0\ncom = [0.0, 0.0]\ncables = []\n[path]\nvia = [[0.0, 0.0], [1.0, 0.0]]\n";
    let text = text.replace("cables = []\n", "");
    let text = format!("cables = []\n{text}");
    assert!(
        error(&text).contains("cables: at least one cable is needed"),
        "{}",
        error(&text)
    );
    let e = Scene::load("no/such/scene.toml").unwrap_err().to_string();
    assert!(
        e.starts_with("no/such/scene.toml: (file): cannot read"),
        "{e}"
    );
}

#[test]
fn mechanism_and_simulation_rules_name_their_field() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "mass = 10.0",
            "mass = 9.0",
            "scenes/x.toml: mechanism: the parts' masses add up to 11 kg but platform.mass is 12 kg",
        ),
        (
            "com = [0.05, -0.3875]",
            "com = [0.05, -0.38]",
            "scenes/x.toml: mechanism: the parts' centre of mass is [0, -0.29375] m but platform.com is [0, -0.3] m",
        ),
        (
            "inertia = 0.002",
            "inertia = 0",
            "scenes/x.toml: mechanism.drum.inertia: must be > 0, got 0",
        ),
        (
            "gear_ratio = -0.5",
            "gear_ratio = 0",
            "scenes/x.toml: mechanism.gear_ratio: must not be zero",
        ),
        (
            "contact = \"fixed\"",
            "contact = \"glued\"",
            "scenes/x.toml: simulation.contact: unknown variant `glued`, expected `fixed` or `wrap`",
        ),
        (
            "timestep = 0.001",
            "timestep = -1",
            "scenes/x.toml: simulation.timestep: must be > 0, got -1",
        ),
        (
            "duration = 30.0",
            "duration = 0",
            "scenes/x.toml: dynamic.duration: must be > 0, got 0",
        ),
    ];
    for (from, to, expected) in cases {
        let text = broken(from, to);
        assert_eq!(&error(&text), expected, "{from} -> {to}");
    }
}

/// A time step too long for the stiffest mode is refused before anything runs, naming the
/// field, the mode and the longest step that would do.
#[test]
fn too_long_a_timestep_is_refused_by_the_simulation() {
    let text = broken("timestep = 0.001", "timestep = 0.01");
    let scene = Scene::from_toml(&text, "x.toml").unwrap();
    let mech = scene.mechanism.unwrap();
    let err = cableloop::sim::Settler::new(
        &scene.robot,
        &mech,
        &scene.simulation,
        scene.simulation.contact,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        err.starts_with("simulation.timestep: 0.01 s is too long"),
        "{err}"
    );
    assert!(err.contains("gear mesh"), "{err}");
}

#[test]
fn map_rules_name_their_field() {
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
            .unwrap();
    for (section, expected) in [
        (
            "[map]\ngrid = [1, 10]\n",
            "scenes/x.toml: map.grid: needs at least 2 × 2 points, got [1, 10]",
        ),
        (
            "[map]\nregion = [0.0, 0.0, 0.0, 1.0]\n",
            "scenes/x.toml: map.region: needs x0 < x1 and y0 < y1, got [0.0, 0.0, 0.0, 1.0]",
        ),
        (
            "[map]\ndelta_t = []\n",
            "scenes/x.toml: map.delta_t: must list at least one value",
        ),
    ] {
        assert_eq!(error(&format!("{base}\n{section}")), expected);
    }
    let s = common::cirp2018();
    assert_eq!(s.map.grid.size(), [121, 81]);
    assert_eq!(s.map_region().bounds(), [-1.4, 1.4, -0.4, 1.4]);
    assert_eq!(s.map_delta_t(), &s.study.delta_t);
}

#[test]
fn optimize_rules_name_their_field() {
    for ((from, to), expected) in [
        (
            (
                "parameter = \"cables[2].anchor\"",
                "parameter = \"cables[0].anchor\"",
            ),
            "scenes/x.toml: optimize.free[0].parameter: `cables[0].anchor` is a strand of \
             loops[0] and must stay on the drum's rim; free loops[0].drum_centre or \
             loops[0].drum_radius instead",
        ),
        (
            (
                "parameter = \"cables[2].anchor\"",
                "parameter = \"cables[7].exit\"",
            ),
            "scenes/x.toml: optimize.free[0].parameter: `cables[7].exit`: the scene has 3 cables",
        ),
        (
            (
                "parameter = \"cables[2].anchor\"",
                "parameter = \"platform.mass\"",
            ),
            "scenes/x.toml: optimize.free[0].parameter: `platform.mass` is not a design \
             parameter (one of cables[i].exit, cables[i].anchor, platform.com, \
             loops[j].drum_centre, loops[j].drum_radius)",
        ),
        (
            ("lower = [0.0, 0.0]", "lower = [0.3, 0.0]"),
            "scenes/x.toml: optimize.free[0].lower: the scene's cables[2].anchor[0] = 0.25 lies \
             outside [0.3, 0.5]; the bounds must contain the design to start from",
        ),
        (
            ("lower = [0.0, 0.0]", "lower = [0.0]"),
            "scenes/x.toml: optimize.free[0].lower: `cables[2].anchor` needs 2 number(s), got 1",
        ),
        (
            ("delta_t = 20.0            # design", "delta_t = 0.0 #"),
            "scenes/x.toml: optimize.delta_t: must not be 0: θp is zero there (give a design δt \
             or a study δt ≠ 0)",
        ),
        (
            ("particles = 24", "particles = 1"),
            "scenes/x.toml: optimize.particles: must be >= 2, got 1",
        ),
    ] {
        assert_eq!(error(&broken(from, to)), expected);
    }
    let s = common::cirp2018();
    let o = s.optimize.unwrap();
    assert_eq!((o.delta_t, o.tension_margin, o.seed), (20.0, 1.0, 2018));
}

#[test]
fn compensate_rules_name_their_field() {
    for ((from, to), expected) in [
        (
            ("samples = 61                  #", "samples = 1 #"),
            "scenes/x.toml: compensate.samples: must be >= 2, got 1",
        ),
        (
            (
                "ee_orientation = [0.0, 0.0]",
                "ee_orientation = [0.0, 0.0]\ndelta_t = []",
            ),
            "scenes/x.toml: compensate.delta_t: must list at least one value",
        ),
    ] {
        assert_eq!(error(&broken(from, to)), expected);
    }
    let s = common::cirp2018();
    assert_eq!(s.compensate_delta_t(), &s.study.delta_t);
    assert_eq!(
        [s.compensate.ee_at(0.0), s.compensate.ee_at(1.0)],
        [0.0, 0.0]
    );
}

/// The scene with several replacements made.
fn edited(pairs: &[(&str, &str)]) -> String {
    let mut text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml"))
            .unwrap();
    for (from, to) in pairs {
        assert!(text.contains(from), "test setup: `{from}` not in the scene");
        text = text.replacen(from, to, 1);
    }
    text
}

/// The drum model's two rules. A drum of radius 3 m (anchors on its rim, diametrically
/// opposite, the first strand still turning it clockwise): with P at V1 = (−1, 0) the drum
/// centre is at (−1.25, 0.25), 2.86 m from A1 = (−2.03, 3) — inside the drum, so no tangent
/// line. And an anchor on the line from the drum centre to its exit (at V1, MP level): the
/// side it is wound on cannot be read.
#[test]
fn drum_model_rules_name_their_field() {
    let big = edited(&[
        ("anchor = [-0.28, 0.25]", "anchor = [-3.25, 0.25]"),
        ("anchor = [-0.22, 0.25]", "anchor = [2.75, 0.25]"),
        ("drum_radius = 0.03", "drum_radius = 3.0"),
    ]);
    let msg = error(&big);
    assert!(
        msg.contains(
            "scenes/x.toml: loops[0].drum_radius: 3 m puts the exit of strand `C1` inside the drum"
        ),
        "{msg}"
    );
    let in_line = edited(&[
        (
            "anchor = [-0.28, 0.25]",
            "anchor = [-0.2581861728355575, 0.27886150679202976]",
        ),
        (
            "anchor = [-0.22, 0.25]",
            "anchor = [-0.24181382716444247, 0.22113849320797024]",
        ),
    ]);
    let msg = error(&in_line);
    assert!(
        msg.contains("cables[0].anchor: the side strand `C1` is wound on cannot be read"),
        "{msg}"
    );
}

/// A scene that does not name its contact model gets the physical one, the drum; the paper's
/// scene names `fixed`.
#[test]
fn the_schema_default_contact_is_the_drum() {
    use cableloop::scene::ContactModel;
    assert_eq!(common::other().simulation.contact, ContactModel::Wrap);
    assert_eq!(common::cirp2018().simulation.contact, ContactModel::Fixed);
}
