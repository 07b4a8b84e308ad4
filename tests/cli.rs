//! The `cableloop` command line: files, JSON lines, exit statuses.

use std::path::Path;
use std::process::{Command, Output};

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018.toml");

fn cableloop(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cableloop"))
        .args(args)
        .output()
        .unwrap()
}

/// `cableloop args…`, which must exit 0 (its stderr shown when it does not).
fn succeeds(args: &[&str]) -> Output {
    let r = cableloop(args);
    assert_eq!(
        r.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    r
}

fn lines(out: &Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn run_writes_results_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    succeeds(&["run", SCENE, "--out", out.to_str().unwrap()]);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with(
        "s,px,py,delta_t,theta1_deg,theta2_deg,thetap1_deg,thetap2_deg,t1,t2,t3,l1,l2,l3,taut,stable"
    ));
    // 301 samples × 5 δt, plus the header.
    assert_eq!(csv.lines().count(), 1 + 301 * 5);
    assert!(!csv.contains("NaN") && !csv.to_lowercase().contains("inf"));
    let first = csv.lines().nth(1).unwrap();
    assert!(first.starts_with("0,-1,0,0,"), "{first}");
    let last = csv.lines().last().unwrap();
    assert!(last.starts_with("1,1,0,40,"), "{last}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["via"].as_array().unwrap().len(), 7 * 5);
    assert_eq!(summary["path"].as_array().unwrap().len(), 5);
    assert!(out.join("summary.md").exists());
    // Nothing but the finished files: every temporary file was renamed.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected = vec![
        "fig4_natural.png",
        "fig5_loaded.png",
        "fig6_parasitic.png",
        "poses.png",
        "results.csv",
        "summary.json",
        "summary.md",
    ];
    if cfg!(feature = "rerun") {
        expected.push("recording.rrd");
        expected.sort();
        keep_recording(&out.join("recording.rrd"), "run");
    }
    assert_eq!(names, expected);
    for png in ["fig4_natural.png", "poses.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
        assert!(bytes.len() > 20_000, "{png} is only {} bytes", bytes.len());
    }
}

/// Copies a recording a test made to `$CABLELOOP_KEEP_RRD/<name>.rrd` when that is set, so that
/// CI can run `rerun rrd verify` on every recording the tests make.
fn keep_recording(path: &Path, name: &str) {
    assert!(path.exists(), "{} missing", path.display());
    if let Ok(dir) = std::env::var("CABLELOOP_KEEP_RRD") {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::copy(path, Path::new(&dir).join(format!("{name}.rrd"))).unwrap();
    }
}

#[test]
fn no_rrd_skips_the_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let r = cableloop(&[
        "run",
        SCENE,
        "--no-sim",
        "--no-rrd",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(0));
    assert!(dir.path().join("results.csv").exists());
    assert!(!dir.path().join("recording.rrd").exists());
    let r = cableloop(&[
        "simulate",
        SCENE,
        "--duration",
        "2",
        "--no-rrd",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(0));
    assert!(dir.path().join("dynamic.csv").exists());
    assert!(!dir.path().join("dynamic.rrd").exists());
}

#[test]
fn solve_prints_one_line_per_point_and_delta_t() {
    let r = succeeds(&[
        "solve",
        SCENE,
        "--at",
        "0,1",
        "--at=-1,0.65",
        "--delta-t",
        "0",
        "--delta-t",
        "20",
    ]);
    let v = lines(&r);
    assert_eq!(v.len(), 4);
    assert_eq!(v[0]["p"], serde_json::json!([0.0, 1.0]));
    assert_eq!(v[0]["delta_t"], 0.0);
    assert!(v[0].get("parasitic").is_none());
    assert_eq!(v[1]["delta_t"], 20.0);
    let a1 = &v[1]["approach1"];
    assert_eq!(a1["taut"], true);
    assert_eq!(a1["stable"], true);
    assert_eq!(a1["tensions"].as_array().unwrap().len(), 3);
    assert_eq!(a1["lengths"].as_array().unwrap().len(), 3);
    assert!(a1["equilibria"].as_array().unwrap().len() >= 2);
    let a2 = &v[1]["approach2"];
    assert!(!a2["roots_deg"].as_array().unwrap().is_empty());
    assert_eq!(a2["icr"].as_array().unwrap().len(), 2);
    // θp = θm − θn; at V4 θn = 0, so θp equals θm.
    let p1 = v[1]["parasitic"]["approach1_deg"].as_f64().unwrap();
    assert!((p1 - a1["theta_deg"].as_f64().unwrap()).abs() < 1e-9);
    // δt = t2 − t1 in the tensions.
    let t = a1["tensions"].as_array().unwrap();
    assert!((t[1].as_f64().unwrap() - t[0].as_f64().unwrap() - 20.0).abs() < 1e-9);
    assert_eq!(v[2]["p"], serde_json::json!([-1.0, 0.65]));
}

#[test]
fn solve_defaults_to_the_study_and_reads_points() {
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("p.csv");
    std::fs::write(&pts, "x,y\n0.0,1.0\n0.5, 0.8\n\n").unwrap();
    let r = cableloop(&["solve", SCENE, "--points", pts.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0));
    let v = lines(&r);
    assert_eq!(v.len(), 2 * 5);
    assert_eq!(v[6]["p"], serde_json::json!([0.5, 0.8]));
}

#[test]
fn slack_pose_exits_3_and_names_the_cable() {
    let r = cableloop(&[
        "solve",
        SCENE,
        "--at",
        "1,0",
        "--at",
        "0,1",
        "--delta-t",
        "40",
    ]);
    assert_eq!(r.status.code(), Some(3));
    let v = lines(&r);
    assert_eq!(v.len(), 2);
    assert_eq!(v[0]["approach1"]["taut"], false);
    assert_eq!(v[0]["approach1"]["slack"], serde_json::json!(["C1"]));
    assert!(v[0]["approach1"]["theta_deg"].is_null());
    assert_eq!(v[1]["approach1"]["taut"], true);
}

fn assert_bad_input(args: &[&str], needle: &str) {
    let r = cableloop(args);
    assert_eq!(r.status.code(), Some(2), "{args:?}");
    assert!(r.stdout.is_empty(), "{args:?}: stdout not empty");
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains(needle), "{args:?}: {err}");
}

#[test]
fn bad_input_exits_2_with_a_clear_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("x.toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replacen("mass = 12.0", "mass = -12", 1);
    std::fs::write(&bad, text).unwrap();
    let out = dir.path().join("never");
    assert_bad_input(
        &["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()],
        "x.toml: platform.mass: must be > 0, got -12",
    );
    assert!(!out.exists(), "a bad scene wrote output");
    assert_bad_input(
        &["solve", bad.to_str().unwrap(), "--at", "0,1"],
        "platform.mass",
    );
    assert_bad_input(&["solve", SCENE, "--at", "0;1"], "expected X,Y");
    assert_bad_input(&["solve", SCENE, "--at", "0,nan"], "not a finite number");
    assert_bad_input(&["solve", SCENE], "give at least one --at");
    assert_bad_input(
        &["solve", SCENE, "--at", "0,1", "--delta-t", "inf"],
        "--delta-t",
    );
    let pts = dir.path().join("p.csv");
    std::fs::write(&pts, "x,y\n0,1\n2,abc\n").unwrap();
    assert_bad_input(
        &["solve", SCENE, "--points", pts.to_str().unwrap()],
        "p.csv: line 3",
    );
    assert_bad_input(&["solve", SCENE, "--points", "/no/such.csv"], "cannot read");
    assert_bad_input(&["frobnicate"], "unrecognized subcommand");
    assert_bad_input(
        &["run", "/no/such/scene.toml"],
        "/no/such/scene.toml: (file): cannot read",
    );
}

#[test]
fn unsupported_architecture_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let four = dir.path().join("four.toml");
    let text = std::fs::read_to_string(SCENE).unwrap().replacen(
        "[[loops]]",
        "[[cables]]\nname = \"C4\"\nexit = [0.0, 3.5]\nanchor = [0.0, 0.3]\n\n[[loops]]",
        1,
    );
    // Three plain cables and a loop hold the MP's 3 DoF: a determined robot, whose scene needs
    // its tension bounds; with them, the commands built on Approach 1 refuse it naming its
    // class (and `run` holds it).
    std::fs::write(&four, &text).unwrap();
    assert_bad_input(
        &[
            "run",
            four.to_str().unwrap(),
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ],
        "tensions: this robot is determined (4 cables and 1 loop(s) hold its 3 degrees",
    );
    std::fs::write(&four, text + "\n[tensions]\nmin = 10.0\nmax = 1000.0\n").unwrap();
    assert_bad_input(
        &["modes", four.to_str().unwrap(), "--at=-1,0"],
        "Approach 1 does not handle this robot: it takes under-constrained robots",
    );
}

#[test]
fn help_on_every_subcommand_has_an_example() {
    for sub in [
        &["--help"][..],
        &["run", "--help"],
        &["solve", "--help"],
        &["simulate", "--help"],
        &["map", "--help"],
        &["compensate", "--help"],
        &["optimize", "--help"],
    ] {
        let r = cableloop(sub);
        assert_eq!(r.status.code(), Some(0));
        let text = String::from_utf8_lossy(&r.stdout);
        assert!(
            text.contains("Example:") && text.contains("cableloop"),
            "{sub:?}: {text}"
        );
    }
}

#[test]
fn run_default_out_dir_is_out_slash_stem() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("mine.toml");
    std::fs::copy(SCENE, &scene).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_cableloop"))
        .args(["run", "mine.toml"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0));
    assert!(Path::new(&dir.path().join("out/mine/results.csv")).exists());
}

/// A robot that Approach 1 handles but Approach 2 does not (two plain cables): `run` says so
/// and leaves Approach 2's columns empty.
#[test]
fn run_with_a_robot_approach_2_does_not_handle() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two.toml");
    std::fs::write(
        &scene,
        "[platform]\nmass = 4.2\ncom = [0.02, -0.15]\n\
         [[cables]]\nname = \"L\"\nexit = [-1.3, 2.2]\nanchor = [-0.2, 0.1]\n\
         [[cables]]\nname = \"R\"\nexit = [1.1, 2.6]\nanchor = [0.15, 0.12]\n\
         [path]\nvia = [[0.0, 0.5], [0.2, 0.6]]\nsamples = 5\n",
    )
    .unwrap();
    let out = dir.path().join("o");
    let r = succeeds(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("Approach 2 does not handle this robot"));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert!(!row[4].is_empty() && row[5].is_empty(), "{row:?}");
    assert_eq!(
        csv.lines()
            .next()
            .unwrap()
            .split(',')
            .filter(|h| h.starts_with('t') && h.len() == 2)
            .count(),
        2
    );
    // `map` needs Approach 2: it refuses the robot with status 2 before it creates anything.
    let map_out = dir.path().join("map");
    assert_bad_input(
        &[
            "map",
            scene.to_str().unwrap(),
            "--out",
            map_out.to_str().unwrap(),
        ],
        "Approach 2 does not handle this robot",
    );
    assert!(!map_out.exists());
}

fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (
        header,
        lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect(),
    )
}

/// `run` adds the simulation's columns; θ_sim follows θ1 along the whole path wherever both
/// exist, and the slack samples of δt = 40 N are slack in the simulation too.
#[test]
fn run_adds_the_simulation_and_no_sim_skips_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    succeeds(&["run", SCENE, "--out", out.to_str().unwrap()]);
    let (header, rows) = csv_rows(&std::fs::read_to_string(out.join("results.csv")).unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    for name in [
        "theta_sim_deg",
        "t1_sim",
        "t2_sim",
        "t3_sim",
        "dt_sim",
        "sim_steps",
    ] {
        col(name);
    }
    let (t1, ts, slack, sim_slack) = (
        col("theta1_deg"),
        col("theta_sim_deg"),
        col("slack"),
        col("sim_slack"),
    );
    let mut compared = 0;
    for row in &rows {
        if let (Ok(a), Ok(b)) = (row[t1].parse::<f64>(), row[ts].parse::<f64>()) {
            assert!((a - b).abs() < 0.01, "{row:?}");
            compared += 1;
        }
        if !row[slack].is_empty() {
            assert!(row[ts].is_empty(), "a slack sample has no θ_sim: {row:?}");
            assert_eq!(row[sim_slack], row[slack], "{row:?}");
        }
    }
    assert_eq!(compared, 301 * 5 - 16);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["simulation"]["contact"], "fixed");
    assert!(summary["via"][0]["sim"]["settled"].as_bool().unwrap());

    if cfg!(feature = "rerun") {
        keep_recording(&out.join("recording.rrd"), "run_with_sim");
    }
    let out2 = dir.path().join("analytic");
    let r = cableloop(&["run", SCENE, "--no-sim", "--out", out2.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0));
    let csv = std::fs::read_to_string(out2.join("results.csv")).unwrap();
    assert!(!csv.lines().next().unwrap().contains("sim"));
}

#[test]
fn solve_sim_adds_the_settled_pose() {
    let r = succeeds(&[
        "solve",
        SCENE,
        "--at",
        "0,1",
        "--at=-1,0.65",
        "--delta-t",
        "20",
        "--sim",
        "--contact",
        "wrap",
    ]);
    let ls = lines(&r);
    assert_eq!(ls.len(), 2);
    for l in &ls {
        let sim = &l["sim"];
        assert_eq!(sim["settled"], true);
        let p = sim["p"].as_array().unwrap();
        let target = l["p"].as_array().unwrap();
        for k in 0..2 {
            assert!((p[k].as_f64().unwrap() - target[k].as_f64().unwrap()).abs() < 1e-6);
        }
        assert!((sim["delta_t"].as_f64().unwrap() - 20.0).abs() < 0.02);
        // wrap contact is not the paper's model: θ differs from Approach 1, by 0.06–0.12°.
        let gap = sim["theta_minus_theta1_deg"].as_f64().unwrap();
        assert!(gap > 0.03 && gap < 0.2, "{gap}");
        assert!(sim["steps"].as_u64().unwrap() > 0);
        assert!(sim["sim_time_s"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn sim_needs_a_mechanism() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bare.toml");
    let text = std::fs::read_to_string(SCENE).unwrap();
    let cut = text.find("[mechanism]").unwrap();
    let end = text.find("[dynamic]").unwrap();
    let bare = format!("{}{}", &text[..cut], &text[end..]);
    std::fs::write(&scene, bare).unwrap();
    let r = cableloop(&["solve", scene.to_str().unwrap(), "--at", "0,1", "--sim"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stdout.is_empty());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("no [mechanism] section"), "{err}");
    let r = cableloop(&[
        "simulate",
        scene.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(!dir.path().join("dynamic.csv").exists());
}

/// The dynamic run: P from V1 to V7, the end-effector two turns out and back, a row per 10 ms.
#[test]
fn simulate_writes_the_dynamic_run() {
    let dir = tempfile::tempdir().unwrap();
    succeeds(&[
        "simulate",
        SCENE,
        "--duration",
        "12",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(dir.path().join("dynamic.csv")).unwrap();
    assert!(!text.contains("NaN") && !text.to_lowercase().contains("inf"));
    if cfg!(feature = "rerun") {
        keep_recording(&dir.path().join("dynamic.rrd"), "simulate");
    }
    let (header, rows) = csv_rows(&text);
    assert_eq!(rows.len(), 1201);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let f = |row: &Vec<String>, name: &str| row[col(name)].parse::<f64>().unwrap();
    let psi: Vec<f64> = rows
        .iter()
        .map(|r| f(r, "psi_deg") - f(&rows[0], "psi_deg"))
        .collect();
    let peak = psi.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    // Measured: 720.15° and back to −0.30°; before the winch table was relabelled to the start's
    // drum angle the drum's drift along the table brought it back ~8° off.
    assert!((peak - 720.0).abs() < 2.0, "the EE turned {peak}° at most");
    assert!(
        psi.last().unwrap().abs() < 1.0,
        "and came back to {}",
        psi.last().unwrap()
    );
    let last = rows.last().unwrap();
    assert!((f(last, "px") - 1.0).abs() < 0.01 && f(last, "py").abs() < 0.01);
    // At rest at the end, near the quasi-static answer at the measured P.
    assert!((f(last, "theta_deg") - f(last, "thetam1_deg")).abs() < 1.0);
}

#[test]
fn map_writes_csv_figures_and_recording() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    succeeds(&[
        "map",
        SCENE,
        "--grid",
        "21,11",
        "--delta-t",
        "20",
        "--out",
        out,
    ]);
    let csv = std::fs::read_to_string(dir.path().join("map.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 21 * 11);
    assert!(!csv.contains("NaN"));
    for name in ["thetap", "capacity", "a2_error", "equilibria"] {
        assert!(
            dir.path().join(format!("map_{name}.png")).exists(),
            "{name}"
        );
    }
    if cfg!(feature = "rerun") {
        keep_recording(&dir.path().join("map.rrd"), "map");
    }
    for (args, message) in [
        (vec!["--grid", "1,5"], "--grid: needs at least 2 × 2 points"),
        (
            vec!["--region=1,-1,0,1"],
            "--region: needs x0 < x1 and y0 < y1",
        ),
        (
            vec!["--region", "0,1,2"],
            "--region: expected 4 comma-separated numbers",
        ),
    ] {
        let mut all = vec!["map", SCENE, "--out", out];
        all.extend(args);
        let r = cableloop(&all);
        assert_eq!(r.status.code(), Some(2));
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(message), "{err}");
    }
}

#[test]
fn compensate_writes_csv_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("small.toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("samples = 61 ", "samples = 3 ")
        .replace(
            "ee_orientation = [0.0, 0.0]",
            "ee_orientation = [0.0, 30.0]\ndelta_t = [0.0, 40.0]",
        );
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("o");
    let r = succeeds(&[
        "compensate",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let csv = std::fs::read_to_string(out.join("compensation.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    assert_eq!(
        header[..7],
        [
            "s",
            "px",
            "py",
            "delta_t",
            "method",
            "ee_error_deg",
            "p_error_m"
        ]
        .map(String::from)
    );
    // 3 samples + 7 via points − 3 shared (s = 0, 0.5, 1), 2 δt, 3 methods.
    assert_eq!(rows.len(), 7 * 2 * 3);
    assert!(!csv.contains("NaN") && !csv.to_lowercase().contains("inf"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // V7 at δt = 40 N: no taut equilibrium, so Approach 1 gives no command and says why.
    let v7 = rows
        .iter()
        .find(|r| {
            r[col("via")] == "V7" && r[col("delta_t")] == "40" && r[col("method")] == "approach1"
        })
        .unwrap();
    assert!(v7[col("status")].contains("C1"), "{v7:?}");
    assert!(v7[col("ee_error_deg")].is_empty());
    assert!(out.join("compensation.png").exists());
    let table = String::from_utf8_lossy(&r.stdout);
    assert!(table.contains("| 40 | approach1 |"), "{table}");
    // No [mechanism]: refused as bad input.
    let bare = dir.path().join("bare.toml");
    let text = std::fs::read_to_string(SCENE).unwrap();
    let cut = text.find("[mechanism]").unwrap();
    let end = text.find("[simulation]").unwrap();
    std::fs::write(&bare, format!("{}{}", &text[..cut], &text[end..])).unwrap();
    assert_bad_input(
        &[
            "compensate",
            bare.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        "mechanism",
    );
}

/// What `optimize` writes.
const OPTIMIZE_FILES: [&str; 5] = [
    "optimized.toml",
    "optimize.csv",
    "optimize_trace.csv",
    "optimize_thetap.png",
    "optimize_trace.png",
];

#[test]
fn optimize_writes_a_scene_that_run_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("small.toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("iterations = 40 ", "iterations = 3 ")
        .replace("polish_iterations = 150", "polish_iterations = 5");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("o");
    succeeds(&[
        "optimize",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in OPTIMIZE_FILES {
        assert!(out.join(f).exists(), "{f}");
    }
    let summary = std::fs::read_to_string(out.join("optimize.csv")).unwrap();
    assert!(summary.starts_with("quantity,unit,before,after\n"));
    assert!(summary.contains("worst |θp| at the via points (simulation),deg,"));
    let trace = std::fs::read_to_string(out.join("optimize_trace.csv")).unwrap();
    // The start, 24 particles × (3 + 1) swarm evaluations, then the polish.
    assert!(trace.lines().count() > 1 + 1 + 24 * 4);
    succeeds(&[
        "run",
        out.join("optimized.toml").to_str().unwrap(),
        "--no-sim",
        "--no-rrd",
        "--out",
        dir.path().join("run").to_str().unwrap(),
    ]);
    // A scene without [optimize] is bad input.
    let bare = dir.path().join("bare.toml");
    let text = std::fs::read_to_string(SCENE).unwrap();
    let cut = text.find("# `cableloop optimize`").unwrap();
    std::fs::write(&bare, &text[..cut]).unwrap();
    let r = cableloop(&[
        "optimize",
        bare.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("no [optimize] section"));
}

/// A part in C3's way (a disc across its segment at V4): `run` flags it in results.csv, for
/// Approach 1 and for the simulation, and says on stderr that the simulated cable passes
/// through; `solve` names it in its JSON.
#[test]
fn interference_is_flagged_by_run_and_solve() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bar.toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replace("samples = 301", "samples = 5")
        .replace(
            "[simulation]\ncontact",
            "[[interference.shapes]]\nname = \"bar\"\ncentre = [1.125, 1.125]\nradius = 0.05\n\n\
             [simulation]\ncontact",
        );
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("o");
    let r = succeeds(&[
        "run",
        scene.to_str().unwrap(),
        "--no-rrd",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(stderr.contains("sample(s) interfere"), "{stderr}");
    assert!(
        stderr.contains("in the simulation a cable crosses a body"),
        "{stderr}"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    let (a, s) = (
        header.iter().position(|h| h == "interference").unwrap(),
        header.iter().position(|h| h == "sim_interference").unwrap(),
    );
    // The sample at s = 0.5 is V4, where the disc sits on C3.
    let v4 = rows.iter().find(|r| r[0] == "0.5" && r[3] == "20").unwrap();
    assert_eq!(v4[a], "C3×bar");
    assert_eq!(v4[s], "C3×bar");
    let first = rows.iter().find(|r| r[0] == "0").unwrap();
    assert_eq!(first[a], "none");
    let r = cableloop(&[
        "solve",
        scene.to_str().unwrap(),
        "--at",
        "0,1",
        "--delta-t",
        "20",
    ]);
    let line = &lines(&r)[0];
    assert_eq!(line["interference"], serde_json::json!(["C3×bar"]));
}

/// The drum model in `solve`'s JSON, and a drum that swallows an exit refused as bad input with
/// nothing written.
#[test]
fn solve_reports_the_drum_model_and_a_bad_drum_is_refused() {
    let r = cableloop(&["solve", SCENE, "--at", "0,1", "--delta-t", "20"]);
    assert_eq!(r.status.code(), Some(0));
    let v = &lines(&r)[0];
    let w = &v["approach1_wrap"];
    assert_eq!(w["taut"], true);
    assert_eq!(w["stable"], true);
    assert_eq!(w["tensions"].as_array().unwrap().len(), 3);
    assert!(w["equilibria"].as_array().unwrap().len() >= 2);
    // The loop still carries δt, and θ is the drum model's, not the paper's.
    let t = w["tensions"].as_array().unwrap();
    assert!((t[1].as_f64().unwrap() - t[0].as_f64().unwrap() - 20.0).abs() < 1e-9);
    let (a1, a1w) = (
        v["approach1"]["theta_deg"].as_f64().unwrap(),
        w["theta_deg"].as_f64().unwrap(),
    );
    assert!((a1w - a1).abs() > 0.05, "{a1} vs {a1w}");
    let pw = v["parasitic"]["approach1_wrap_deg"].as_f64().unwrap();
    let nw = v["natural"]["approach1_wrap_deg"].as_f64().unwrap();
    assert!((pw - (a1w - nw)).abs() < 1e-9);

    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("big.toml");
    let text = std::fs::read_to_string(SCENE)
        .unwrap()
        .replacen("anchor = [-0.28, 0.25]", "anchor = [-3.25, 0.25]", 1)
        .replacen("anchor = [-0.22, 0.25]", "anchor = [2.75, 0.25]", 1)
        .replacen("drum_radius = 0.03", "drum_radius = 3.0", 1);
    std::fs::write(&bad, text).unwrap();
    let out = dir.path().join("never");
    assert_bad_input(
        &["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()],
        "big.toml: loops[0].drum_radius:",
    );
    assert!(!out.exists(), "a bad scene wrote output");
}

/// `modes`: one line per point and δt with five frequencies in ascending order, damping ratios
/// and unit mode shapes over the five coordinates; a slack pose exits 3 with nulls; no
/// [mechanism] is bad input.
#[test]
fn modes_prints_frequencies_and_shapes() {
    let r = succeeds(&[
        "modes",
        SCENE,
        "--at",
        "0,1",
        "--at=-1,0",
        "--delta-t",
        "0",
        "--delta-t",
        "20",
    ]);
    let v = lines(&r);
    assert_eq!(v.len(), 4);
    for l in &v {
        let f: Vec<f64> = l["frequencies_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(f.len(), 5);
        assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
        assert_eq!(l["modes"].as_array().unwrap().len(), 5);
        assert_eq!(l["damping_ratios"].as_array().unwrap().len(), 5);
        assert_eq!(
            l["coordinates"],
            serde_json::json!(["px", "py", "theta", "phi", "psi"])
        );
        assert_eq!(l["contact"], "fixed");
    }
    let r = cableloop(&["modes", SCENE, "--at", "1,0", "--delta-t", "40"]);
    assert_eq!(r.status.code(), Some(3));
    let v = &lines(&r)[0];
    assert!(v["frequencies_hz"].is_null());
    assert_eq!(v["slack"], serde_json::json!(["C1"]));
    let dir = tempfile::tempdir().unwrap();
    let bare = dir.path().join("bare.toml");
    let text = std::fs::read_to_string(SCENE).unwrap();
    let cut = text.find("[mechanism]").unwrap();
    let end = text.find("[simulation]").unwrap();
    std::fs::write(&bare, format!("{}{}", &text[..cut], &text[end..])).unwrap();
    assert_bad_input(
        &["modes", bare.to_str().unwrap(), "--at", "0,1"],
        "no [mechanism] section: the natural frequencies need",
    );
}

/// `simulate --release-from K` writes the ring-down of mode K with the linearised frequency
/// in its recording's title; a mode that does not exist is bad input.
#[test]
fn simulate_releases_a_mode() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let r = succeeds(&[
        "simulate",
        SCENE,
        "--release-from",
        "2",
        "--duration",
        "0.5",
        "--out",
        out,
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(stderr.contains("mode 2: 12.3"), "{stderr}");
    let (header, rows) =
        csv_rows(&std::fs::read_to_string(dir.path().join("ringdown.csv")).unwrap());
    assert_eq!(header[..2], ["time_s", "eta"].map(String::from));
    assert!(rows.len() > 100);
    if cfg!(feature = "rerun") {
        keep_recording(&dir.path().join("ringdown.rrd"), "ringdown");
    }
    assert_bad_input(
        &["simulate", SCENE, "--release-from", "9", "--out", out],
        "--release-from: the MP has 5 modes",
    );
}

/// `solve` on a spatial scene: one JSON line per P and δt with P in 3-D, the physical
/// equilibrium's roll-pitch-yaw, quaternion and angle beside the tensions, every equilibrium;
/// a planar command refuses the scene, naming `dimension`.
#[test]
fn solve_on_a_spatial_scene() {
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33.toml");
    let r = succeeds(&["solve", grab, "--at=-0.25,1.18,-0.6"]);
    let l = lines(&r);
    assert_eq!(l.len(), 1);
    assert_eq!(l[0]["p"], serde_json::json!([-0.25, 1.18, -0.6]));
    let s = &l[0]["statics"];
    assert_eq!(s["taut"], true);
    assert_eq!(s["stable"], true);
    let q: Vec<f64> = serde_json::from_value(s["quaternion"].clone()).unwrap();
    let angle = s["angle_deg"].as_f64().unwrap();
    // The quaternion's angle is the rotation's: 2 acos w.
    assert!(
        (2.0 * q[0].acos().to_degrees() - angle).abs() < 1e-6,
        "{q:?} {angle}"
    );
    assert_eq!(s["rpy_deg"].as_array().unwrap().len(), 3);
    assert_eq!(s["tensions"].as_array().unwrap().len(), 3);
    assert!(s["equilibria"].as_array().unwrap().len() > 1);
    assert!(l[0].get("statics_wrap").is_none(), "GRAB has no loop");
    // With --sim: the settled pose beside the statics; above the exits (no taut equilibrium)
    // the line says the simulation did not settle, and the exit status is 3.
    let r = cableloop(&["solve", grab, "--at=-0.25,1.18,-0.6", "--at=0,1,2", "--sim"]);
    assert_eq!(
        r.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let l = lines(&r);
    assert_eq!(l[0]["sim"]["settled"], true);
    assert!(l[0]["sim"]["error_deg"].as_f64().unwrap() < 0.01);
    assert_eq!(l[1]["sim"]["settled"], false);
    assert!(
        l[1]["sim"]["error"]
            .as_str()
            .unwrap()
            .contains("did not settle")
    );
    assert_bad_input(&["solve", grab, "--at=-0.25,1.18"], "X,Y,Z");
    // --points reads x,y,z rows (header optional): the same lines as the same points by --at,
    // after them; a row of two numbers is refused, naming its line.
    let dir = tempfile::tempdir().unwrap();
    let pts = dir.path().join("p.csv");
    std::fs::write(&pts, "x,y,z\n-0.25,1.18,-0.6\n\n0.1, 1.0, -0.5\n").unwrap();
    let by_file = succeeds(&[
        "solve",
        grab,
        "--at=0,1.1,-0.7",
        "--points",
        pts.to_str().unwrap(),
    ]);
    let by_at = succeeds(&[
        "solve",
        grab,
        "--at=0,1.1,-0.7",
        "--at=-0.25,1.18,-0.6",
        "--at=0.1,1.0,-0.5",
    ]);
    assert_eq!(lines(&by_file).len(), 3);
    assert_eq!(by_file.stdout, by_at.stdout);
    std::fs::write(&pts, "-0.25,1.18,-0.6\n0.1,1.0\n").unwrap();
    assert_bad_input(
        &["solve", grab, "--points", pts.to_str().unwrap()],
        "line 2: expected X,Y,Z, got `0.1,1.0`",
    );
    assert_bad_input(
        &["simulate", grab, "--release-from", "7"],
        "--release-from: the MP has 6 modes, numbered 1 to 6; got 7",
    );
    // With a loop, a tilt far below acos's resolution (δt = 1e-7 N): the rotation vector is finite, its
    // norm the rotation's angle, and both scale with δt (1e-5 N gives 100 times as much).
    let looped = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let tilt = |d: &str| {
        let r = cableloop(&["solve", looped, "--at=-0.25,1.18,-0.6", "--delta-t", d]);
        let p = lines(&r)[0]["statics"]["parasitic"].clone();
        let v: Vec<f64> = serde_json::from_value(p["rotation_vector_deg"].clone()).unwrap();
        let angle = p["angle_deg"].as_f64().unwrap();
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm / angle - 1.0).abs() < 1e-9, "δt = {d}: {v:?} {angle}");
        angle
    };
    let (small, large) = (tilt("1e-7"), tilt("1e-5"));
    assert!(
        (large / small / 100.0 - 1.0).abs() < 1e-3,
        "{small} {large}"
    );
}

/// One δt per loop (`--delta-t 10,0`) on GRAB with two loops: `solve`'s and `modes`' JSON
/// write it as one number per loop, the fixed-anchor tensions carry t2 − t1 = 10 N and
/// t5 − t4 = 0, and a single value still loads every loop; the dynamic run's measured δt of
/// each loop at rest is the statics'; the wrong count is bad input, as is a per-loop load on
/// the planar robot (one loop).
#[test]
fn a_load_per_loop() {
    let two = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_two_loops.toml");
    let r = succeeds(&[
        "solve",
        two,
        "--at=-0.25,1.18,-0.6",
        "--delta-t",
        "10,0",
        "--delta-t",
        "10",
    ]);
    let l = lines(&r);
    assert_eq!(l[0]["delta_t"], serde_json::json!([10.0, 0.0]));
    assert_eq!(l[1]["delta_t"], serde_json::json!(10.0));
    let t: Vec<f64> = serde_json::from_value(l[0]["statics"]["tensions"].clone()).unwrap();
    assert!(
        (t[1] - t[0] - 10.0).abs() < 1e-9 && (t[4] - t[3]).abs() < 1e-9,
        "{t:?}"
    );
    let t: Vec<f64> = serde_json::from_value(l[1]["statics"]["tensions"].clone()).unwrap();
    assert!(
        (t[1] - t[0] - 10.0).abs() < 1e-9 && (t[4] - t[3] - 10.0).abs() < 1e-9,
        "{t:?}"
    );
    let r = succeeds(&["modes", two, "--at=-0.25,1.18,-0.6", "--delta-t", "0,10"]);
    let l = &lines(&r)[0];
    assert_eq!(l["delta_t"], serde_json::json!([0.0, 10.0]));
    assert_eq!(l["frequencies_hz"].as_array().unwrap().len(), 10);
    // The dynamic run under (10, 0): during the first rest at V1 the simulation's measured
    // t2 − t1 and t5 − t4 are the drum model's (`solve`, the scene's contact `wrap`).
    let v1 = cableloop(&["solve", two, "--at=-0.5,0.8,-0.2", "--delta-t", "10,0"]);
    let t: Vec<f64> =
        serde_json::from_value(lines(&v1)[0]["statics_wrap"]["tensions"].clone()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    succeeds(&[
        "simulate",
        two,
        "--delta-t",
        "10,0",
        "--duration",
        "2",
        "--no-rrd",
        "--out",
        out,
    ]);
    let (header, rows) =
        csv_rows(&std::fs::read_to_string(dir.path().join("dynamic.csv")).unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (time, a, b) = (col("time_s"), col("loop_dt_sim"), col("loop_b_dt_sim"));
    let rest: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[time].parse::<f64>().unwrap() < 1.9)
        .collect();
    assert!(rest.len() > 100);
    for r in rest {
        let (da, db) = (r[a].parse::<f64>().unwrap(), r[b].parse::<f64>().unwrap());
        assert!((da - (t[1] - t[0])).abs() < 1e-3, "{da} vs {}", t[1] - t[0]);
        assert!((db - (t[4] - t[3])).abs() < 1e-3, "{db} vs {}", t[4] - t[3]);
    }
    assert_bad_input(
        &["solve", two, "--at=-0.25,1.18,-0.6", "--delta-t", "10,0,3"],
        "--delta-t: 3 values of δt given, but the robot has 2 loop(s)",
    );
    assert_bad_input(
        &["modes", SCENE, "--at", "0,1", "--delta-t", "10,0"],
        "--delta-t: 2 values of δt given, but the robot has 1 loop(s)",
    );
}

/// `run` and `map` on GRAB with two loops take the study's per-loop loads (`[10.0, 0.0]` in
/// `[study] delta_t`, `--delta-t 10,0` on `map`): results.csv and map.csv name each loop's δt
/// in a column of its own; under (10, 0) the fixed-anchor tensions carry t2 − t1 = 10 N and
/// t5 − t4 = 0 (each loop's balance: loading both alike would give t5 − t4 = 10 N), the
/// rapier3d simulation settles on the statics (its own load per end-effector) within 1e-3°,
/// and a map cell is `solve`'s answer at its point.
#[test]
fn run_and_map_take_a_load_per_loop() {
    let two = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_two_loops.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    succeeds(&["run", two, "--no-rrd", "--out", out]);
    let (header, rows) =
        csv_rows(&std::fs::read_to_string(dir.path().join("results.csv")).unwrap());
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name} in {header:?}"))
    };
    assert!(!header.iter().any(|h| h == "delta_t"), "{header:?}");
    let (a, b) = (col("delta_t_loop"), col("delta_t_loop_b"));
    let f = |row: &[String], name: &str| row[col(name)].parse::<f64>().unwrap();
    let loads: Vec<(&str, &str)> = rows[..4]
        .iter()
        .map(|r| (r[a].as_str(), r[b].as_str()))
        .collect();
    assert_eq!(loads, [("0", "0"), ("10", "0"), ("0", "10"), ("10", "10")]);
    assert_eq!(rows.len(), 5 * 4);
    for row in &rows {
        let (da, db) = (f(row, "delta_t_loop"), f(row, "delta_t_loop_b"));
        assert!((f(row, "t2") - f(row, "t1") - da).abs() < 1e-9, "{row:?}");
        assert!((f(row, "t5") - f(row, "t4") - db).abs() < 1e-9, "{row:?}");
        assert!(f(row, "sim_error_deg") < 1e-3, "{row:?}");
    }
    let map_dir = dir.path().join("map");
    succeeds(&[
        "map",
        two,
        "--grid",
        "3,2,1",
        "--delta-t",
        "10,0",
        "--delta-t",
        "0",
        "--no-rrd",
        "--out",
        map_dir.to_str().unwrap(),
    ]);
    let (header, rows) = csv_rows(&std::fs::read_to_string(map_dir.join("map.csv")).unwrap());
    assert_eq!(header[3..5], ["delta_t_loop", "delta_t_loop_b"]);
    assert_eq!((rows[0][3].as_str(), rows[0][4].as_str()), ("10", "0"));
    let at = format!("--at={},{},{}", rows[0][0], rows[0][1], rows[0][2]);
    let s = cableloop(&["solve", two, &at, "--delta-t", "10,0"]);
    let angle = lines(&s)[0]["statics_wrap"]["parasitic"]["angle_deg"]
        .as_f64()
        .unwrap();
    let p = header
        .iter()
        .position(|h| h == "parasitic_wrap_deg")
        .unwrap();
    let mapped: f64 = rows[0][p].parse().unwrap();
    assert!(
        angle > 0.1 && (mapped - angle).abs() < 1e-9,
        "{mapped} vs {angle}"
    );
    let r = cableloop(&["map", two, "--delta-t", "1,2,3", "--no-rrd", "--out", out]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&r.stderr).contains("--delta-t: 3 values of δt given"),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
}

/// `modes` and `simulate --release-from` on a spatial scene: 6 + 2 coordinates for GRAB with
/// its loop, the orientation as `solve` gives it, ascending frequencies; the ring-down's
/// columns name the loop's angles; `--at` with a planar point names the dimension.
#[test]
fn modes_and_ring_down_on_a_spatial_scene() {
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let r = succeeds(&["modes", grab, "--at=-0.25,1.18,-0.6", "--delta-t", "10"]);
    let l = &lines(&r)[0];
    let coords: Vec<String> = serde_json::from_value(l["coordinates"].clone()).unwrap();
    let want = ["px", "py", "pz", "wx", "wy", "wz", "loop_phi", "loop_psi"];
    assert_eq!(coords, want.map(String::from));
    let f: Vec<f64> = serde_json::from_value(l["frequencies_hz"].clone()).unwrap();
    assert_eq!(f.len(), 8);
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert_eq!(l["modes"].as_array().unwrap().len(), 8);
    assert_eq!(l["quaternion"].as_array().unwrap().len(), 4);
    assert_eq!(l["taut"], true);
    assert_bad_input(
        &["modes", grab, "--at=-0.25,1.18"],
        "the scene is spatial (dimension 3)",
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let r = succeeds(&[
        "simulate",
        grab,
        "--release-from",
        "1",
        "--at=-0.25,1.18,-0.6",
        "--duration",
        "1",
        "--out",
        out,
    ]);
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(
        stderr.contains(&format!("mode 1: {:.3} Hz", f[0])),
        "{stderr}"
    );
    let (header, rows) =
        csv_rows(&std::fs::read_to_string(dir.path().join("ringdown.csv")).unwrap());
    assert_eq!(
        header[..8],
        [
            "time_s",
            "eta",
            "px",
            "py",
            "pz",
            "roll_deg",
            "pitch_deg",
            "yaw_deg"
        ]
        .map(String::from)
    );
    assert_eq!(
        header[8..10],
        ["loop_phi_deg", "loop_psi_deg"].map(String::from)
    );
    assert!(rows.len() > 30);
    if cfg!(feature = "rerun") {
        keep_recording(&dir.path().join("ringdown.rrd"), "spatial_ringdown");
    }
    assert_bad_input(
        &[
            "simulate",
            grab,
            "--release-from",
            "1",
            "--at=-0.25,1.18",
            "--out",
            out,
        ],
        "the scene is spatial (dimension 3): --at X,Y,Z",
    );
    // A planar scene's --at with three numbers: an error, not clap's panic.
    assert_bad_input(
        &[
            "simulate",
            SCENE,
            "--release-from",
            "1",
            "--at",
            "0,1,2",
            "--out",
            out,
        ],
        "the scene is planar (dimension 2): --at X,Y",
    );
}

/// `simulate` on a spatial scene: dynamic.csv with a row per 10 ms (rests included), the orientation as
/// roll-pitch-yaw and the distance from the statics at the measured P, the end-effector's
/// command and measurement; a 3-D recording (kept for CI's `rerun rrd verify`). A path of one
/// via point cannot be travelled: exit 2 naming `path.via`.
#[test]
fn simulate_on_a_spatial_scene() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    succeeds(&["simulate", scene, "--duration", "6", "--out", out]);
    let text = std::fs::read_to_string(dir.path().join("dynamic.csv")).unwrap();
    assert!(!text.contains("NaN") && !text.to_lowercase().contains("inf"));
    if cfg!(feature = "rerun") {
        keep_recording(&dir.path().join("dynamic.rrd"), "simulate_spatial");
    }
    let (header, rows) = csv_rows(&text);
    // 6 s of travel and the scene's 2 s rest at each of its 5 via points, at 100 rows a second.
    assert_eq!(rows.len(), (6 + 5 * 2) * 100 + 1);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name} in {header:?}"))
    };
    let f = |row: &Vec<String>, name: &str| row[col(name)].parse::<f64>().unwrap();
    let last = rows.last().unwrap();
    // The scene's contact model is the drum's: the statics columns say so. (After a 6 s run's
    // last 2 s rest the MP still swings: 1.41° from the statics at the end, 0.74° without
    // GRAB's pulleys; the scene's 30 s run ends at 0.016°.)
    assert!(f(last, "from_statics_wrap_deg") < 2.0);
    assert!(f(last, "parasitic_sim_wrap_deg") > 0.1);
    let turned = rows
        .iter()
        .map(|r| f(r, "loop_psi_deg") - f(&rows[0], "loop_psi_deg"))
        .fold(0.0f64, f64::max);
    assert!((turned - 720.0).abs() < 2.0, "{turned}");
    for c in ["px", "py", "pz", "roll_deg", "pitch_deg", "yaw_deg", "t4"] {
        col(c);
    }
    let one = dir.path().join("one.toml");
    let text = std::fs::read_to_string(scene).unwrap();
    let line = text.lines().find(|l| l.starts_with("via = ")).unwrap();
    let t = text.replace(line, "via = [[-0.5, 0.8, -0.2]]");
    std::fs::write(&one, t).unwrap();
    assert_bad_input(
        &["simulate", one.to_str().unwrap(), "--out", out],
        "path.via",
    );
}

/// `run` on a spatial scene: results.csv with a row per via point and δt, the statics of both
/// contact models and the simulation's settled pose within 0.01° of the statics; a 3-D
/// recording (kept for CI's `rerun rrd verify`).
#[test]
fn run_on_a_spatial_scene() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    succeeds(&["run", scene, "--out", out.to_str().unwrap()]);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    // 5 via points × 4 δt.
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 20);
    for name in [
        "angle_deg",
        "parasitic_wrap_deg",
        "t4_wrap",
        "sim_error_deg",
        "sim_t4",
    ] {
        assert!(header.contains(&name), "{name} missing: {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in &rows {
        let err: f64 = row[col("sim_error_deg")].parse().unwrap();
        assert!(err < 0.01, "{row:?}");
    }
    assert!(!csv.contains("NaN") && !csv.to_lowercase().contains("inf"));
    keep_recording(&out.join("recording.rrd"), "run_spatial");
}

/// `map` on a spatial scene over a box: map.csv with a row per grid point and δt, the drum
/// model's columns named `_wrap`, no NaN; a 3-D map.rrd (kept for CI). A planar region on a
/// spatial scene is refused.
#[test]
fn map_on_a_spatial_scene() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let dir = tempfile::tempdir().unwrap();
    // `map` over `region` on `grid` at the loads `dts` into `out`, which must succeed.
    let map = |region: &str, grid: &str, dts: &[&str], out: &Path| {
        let mut args = vec!["map", scene, region, "--grid", grid];
        for d in dts {
            args.extend(["--delta-t", d]);
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let r = cableloop(&args);
        assert_eq!(
            r.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&r.stderr)
        );
    };
    let out = dir.path().join("m");
    map(
        "--region=-0.6,0.1,0.7,1.6,-0.8,-0.2",
        "4,3,2",
        &["0", "20"],
        &out,
    );
    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("x,y,z,delta_t,roll_wrap_deg"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 1 + 4 * 3 * 2 * 2);
    assert!(!csv.contains("NaN") && !csv.to_lowercase().contains("inf"));
    keep_recording(&out.join("map.rrd"), "map_spatial");
    assert!(
        !out.join("map_thetap.png").exists(),
        "a box has no plane to draw"
    );
    // A plane (one z point) also gets the planar map's figure of θp.
    let plane = dir.path().join("p");
    map(
        "--region=-0.6,0.1,0.7,1.6,-0.4,-0.4",
        "5,4,1",
        &["20"],
        &plane,
    );
    assert!(plane.join("map_thetap.png").exists());
    assert_bad_input(
        &[
            "map",
            scene,
            "--region=-1,1,0,1",
            "--out",
            out.to_str().unwrap(),
        ],
        "X0,X1,Y0,Y1,Z0,Z1",
    );
}

/// The interference checks on a spatial scene: `solve` on the lifted paper robot names what
/// the planar `solve` names (P = (0.1, 2.6): the strands meet, `C1×C2`), under both contact
/// models and at rapier3d's settled pose; `run` on GRAB with its loop writes `interference`,
/// `interference_wrap` and `sim_interference` (the sketched parts are clear of the path).
#[test]
fn spatial_interference_in_solve_and_run() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let plane = cableloop(&[
        "solve",
        &format!("{dir}/scenes/cirp2018.toml"),
        "--at=0,2.7",
        "--delta-t",
        "20",
    ]);
    let expected = lines(&plane)[0]["interference"].clone();
    assert_eq!(expected, serde_json::json!(["C1×C2"]));
    let space = cableloop(&[
        "solve",
        &format!("{dir}/scenes/cirp2018_3d.toml"),
        "--at=0.1,2.6,0",
        "--delta-t",
        "20",
        "--sim",
    ]);
    let l = &lines(&space)[0];
    assert_eq!(l["statics"]["interference"], expected);
    assert_eq!(l["statics_wrap"]["interference"], expected);
    assert_eq!(l["sim"]["settled"], true, "{l}");
    assert_eq!(l["sim"]["interference"], expected, "{l}");
    let out = tempfile::tempdir().unwrap();
    succeeds(&[
        "run",
        &format!("{dir}/scenes/grab33_loop.toml"),
        "--no-rrd",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    let (header, rows) =
        csv_rows(&std::fs::read_to_string(out.path().join("results.csv")).unwrap());
    let n = header.len();
    assert_eq!(
        header[n - 3..],
        ["interference", "interference_wrap", "sim_interference"]
    );
    assert!(
        rows.iter().all(|r| r[n - 3..] == ["none", "none", "none"]),
        "{rows:?}"
    );
    // `map` on the lifted robot: the column, and its figure on a plane; the cell at (0.1, 2.6)
    // is `solve`'s answer there.
    let m = out.path().join("map");
    succeeds(&[
        "map",
        &format!("{dir}/scenes/cirp2018_3d.toml"),
        "--region=0.1,0.3,2.4,2.6,0,0",
        "--grid",
        "2,2,1",
        "--delta-t",
        "20",
        "--no-rrd",
        "--out",
        m.to_str().unwrap(),
    ]);
    assert!(m.join("map_interference.png").is_file());
    let (header, rows) = csv_rows(&std::fs::read_to_string(m.join("map.csv")).unwrap());
    let col = header.iter().position(|h| h == "interference").unwrap();
    let at: Vec<&str> = rows.iter().map(|r| r[col].as_str()).collect();
    assert_eq!((at[0], at[2]), ("none", "C1×C2"), "{rows:?}");
}

/// An anchor a pulley has no tangent line to is a per-pose condition, not an error: GRAB with
/// C1's pulley grown to a 3 m groove (the MP inside its circle at P = (−0.25, 1.18, −0.6)).
/// `solve` has no equilibrium there (exit 3, no NaN in the JSON, no `pulleys` numbers), and
/// `--sim` says the pose did not settle because the cable has no tangent line over its pulley.
#[test]
fn a_pulley_with_no_tangent_line_is_a_per_pose_condition() {
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33.toml");
    let text = std::fs::read_to_string(grab).unwrap();
    let from = "radius = 0.017042763371291";
    assert!(text.contains(from));
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    std::fs::write(&big, text.replacen(from, "radius = 3.0", 1)).unwrap();
    let big = big.to_str().unwrap();
    let r = cableloop(&["solve", big, "--at=-0.25,1.18,-0.6", "--sim"]);
    assert_eq!(
        r.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let out = String::from_utf8_lossy(&r.stdout);
    assert!(!out.contains("NaN") && !out.contains("null,null"), "{out}");
    let v = &lines(&r)[0];
    assert_eq!(v["statics"]["equilibria"], serde_json::json!([]), "{v}");
    assert_eq!(v["sim"]["settled"], false);
    let error = v["sim"]["error"].as_str().unwrap();
    assert!(
        error.contains("cable C1 has no tangent line over its pulley"),
        "{error}"
    );
}

/// `compensate` on a spatial robot without a loop has no end-effector to orient: exit 2 naming
/// why, no files.
#[test]
fn compensate_refuses_a_robot_without_a_loop() {
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_bad_input(
        &["compensate", grab, "--out", out.to_str().unwrap()],
        "compensate needs a cable loop",
    );
    assert!(!out.exists());
}

/// `optimize` on a spatial scene (GRAB with its loop, over its pulleys): the five files, a
/// table in the spatial statics' name, an optimized.toml that `run` accepts and that holds the
/// design of optimize.csv's "after" column (its drum centre read back from the file), comments
/// kept; the simulation's re-check agrees with the statics within 1e-4° (measured 4.2e-5°).
#[test]
fn optimize_on_a_spatial_scene() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let r = succeeds(&["optimize", scene, "--out", out.to_str().unwrap()]);
    let table = String::from_utf8_lossy(&r.stdout);
    assert!(
        table.contains("worst |θp| (statics over SO(3) on the drum)"),
        "{table}"
    );
    for f in OPTIMIZE_FILES {
        assert!(out.join(f).exists(), "{f}");
    }
    let (_, rows) = csv_rows(&std::fs::read_to_string(out.join("optimize.csv")).unwrap());
    let value = |q: &str, col: usize| -> f64 {
        rows.iter()
            .find(|r| r[0] == q)
            .unwrap_or_else(|| panic!("{q}"))[col]
            .parse()
            .unwrap()
    };
    let worst = "worst |θp| (statics over SO(3) on the drum)";
    assert!(value(worst, 3) < value(worst, 2));
    assert!(value("max |θp sim − θp1| at the via points", 3) < 1e-4);
    let text = std::fs::read_to_string(out.join("optimized.toml")).unwrap();
    assert!(text.contains("# the loop's first strand"));
    let back = match cableloop::scene::AnyScene::from_toml(&text, "optimized.toml").unwrap() {
        cableloop::scene::AnyScene::Spatial(s) => s,
        _ => panic!("optimized.toml is not spatial"),
    };
    let c = back.robot.loops[0].c_p;
    assert!((c.x - value("loops[0].drum_centre[0]", 3)).abs() < 1e-9);
    assert!((c.y - value("loops[0].drum_centre[1]", 3)).abs() < 1e-9);
    assert_eq!(c.z, 0.26, "a closed bound keeps its value");
    // A planar bound on a spatial scene is bad input naming the field.
    let short = dir.path().join("short.toml");
    let text = std::fs::read_to_string(scene)
        .unwrap()
        .replace("lower = [-0.23, -0.32, 0.26]", "lower = [-0.23, -0.32]");
    std::fs::write(&short, text).unwrap();
    assert_bad_input(
        &[
            "optimize",
            short.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        "optimize.free[0].lower: `loops[0].drum_centre` needs 3 number(s), got 2",
    );
    succeeds(&[
        "run",
        out.join("optimized.toml").to_str().unwrap(),
        "--no-sim",
        "--no-rrd",
        "--out",
        dir.path().join("run").to_str().unwrap(),
    ]);
}

/// `run` on a redundant robot (CoGiRo with a loop): at each via point and study δt the MP
/// held level by winches set at δt = 0, both contact models and rapier3d holding the same
/// winches: results.csv, tilt.png, recording.rrd. The simulation (its own cable geometry) is
/// within 1e-5° and 1e-6 m of the elasto-geometric statics in every row, while the tilts are
/// 5e-4–3.6e-3° (so a load the simulation dropped fails by 50×); the rows at δt = 0 are the
/// round trip (no tilt); the tilt grows linearly with δt (200 N over 50 N: 4 within 1 %: a
/// load dropped or squared fails) and is even in δt (±200 N within 1e-4 relative); the
/// drum-model rows equal `solve`'s rest at the same via point.
#[test]
fn run_on_a_redundant_robot_holds_each_via_point_and_simulates_it() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cogiro_loop.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    succeeds(&["run", scene, "--out", out.to_str().unwrap()]);
    for f in ["results.csv", "tilt.png", "recording.rrd"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    let val = |r: &[String], name: &str| -> f64 { r[col(name)].parse().expect(name) };
    assert_eq!(rows.len(), 5 * 4, "5 via points x 4 study loads");
    let mut worst = (0.0f64, 0.0f64);
    for r in &rows {
        let d = val(r, "delta_t");
        for w in ["", "_wrap"] {
            assert_eq!(r[col(&format!("stable{w}"))], "true", "{r:?}");
            assert_eq!(r[col(&format!("why{w}"))], "", "{r:?}");
        }
        let tilt = val(r, "tilt_wrap_deg");
        if d == 0.0 {
            assert!(tilt < 1e-9, "round trip: {r:?}");
        } else {
            assert!(tilt > 4e-4, "{r:?}");
        }
        worst.0 = worst.0.max(val(r, "sim_error_deg"));
        worst.1 = worst.1.max(val(r, "sim_p_error"));
        assert!((val(r, "sim_tilt_deg") - tilt).abs() < 1e-5, "{r:?}");
    }
    assert!(
        worst.0 < 1e-5 && worst.1 < 1e-6,
        "simulation against statics: {worst:?}"
    );
    for via in ["V1", "V2", "V3", "V4", "V5"] {
        let at = |d: f64, w: &str| {
            let r = rows
                .iter()
                .find(|r| r[0] == via && val(r, "delta_t") == d)
                .unwrap();
            val(r, &format!("tilt{w}_deg"))
        };
        for w in ["", "_wrap"] {
            let ratio = at(200.0, w) / at(50.0, w);
            assert!((ratio - 4.0).abs() < 0.04, "{via}{w}: {ratio}");
            let even = (at(200.0, w) - at(-200.0, w)).abs() / at(200.0, w);
            assert!(even < 1e-4, "{via}{w}: {even}");
        }
    }
    let json = succeeds(&["solve", scene, "--at", "0,0,2", "--delta-t", "200"]);
    let q = &lines(&json)[0];
    let solved = q["statics_wrap"]["rest"]["tilt_deg"].as_f64().unwrap();
    let v1 = rows
        .iter()
        .find(|r| r[0] == "V1" && val(r, "delta_t") == 200.0)
        .unwrap();
    assert!((val(v1, "tilt_wrap_deg") - solved).abs() < 1e-12);
}

/// The paper's robot held from below (`scenes/cirp2018_held.toml`, planar, redundant):
/// `solve` (X,Y points; --sim in rapier2d), `run` (results.csv at 7 via points × 5 loads,
/// tilt.png) and `map` (map.csv over the plane) take it as its lift into z = 0; the simulation
/// is within 1e-5° of the statics in every row while the tilts under load are 0.005–0.2°; the
/// commands built on Approach 1 refuse it naming its class and the commands that take it; a
/// roll or pitch is refused.
#[test]
fn a_planar_held_robot_solves_runs_and_maps() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cirp2018_held.toml");
    let out = succeeds(&[
        "solve",
        scene,
        "--at=-1,0",
        "--delta-t",
        "0",
        "--delta-t",
        "20",
        "--sim",
    ]);
    let l = lines(&out);
    assert_eq!(l.len(), 2);
    for (q, dt) in l.iter().zip([0.0, 20.0]) {
        assert_eq!(q["class"], "redundant");
        assert_eq!(q["p"], serde_json::json!([-1.0, 0.0, 0.0]));
        assert_eq!(q["statics"]["winches"]["redundancy"], 1);
        let rest = &q["statics"]["rest"];
        assert_eq!(rest["stable"], true);
        assert_eq!(rest["p"][2].as_f64().unwrap(), 0.0, "in the plane");
        let tilt = rest["tilt_deg"].as_f64().unwrap();
        assert_eq!(tilt > 1e-2, dt != 0.0, "δt {dt}: tilt {tilt}");
        assert_eq!(q["sim"]["settled"], true, "{}", q["sim"]);
        assert!(
            q["sim"]["error_deg"].as_f64().unwrap() < 1e-5,
            "{}",
            q["sim"]
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("r");
    succeeds(&["run", scene, "--out", run.to_str().unwrap(), "--no-rrd"]);
    assert!(run.join("tilt.png").exists());
    let csv = std::fs::read_to_string(run.join("results.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    assert_eq!(rows.len(), 7 * 5);
    for r in &rows {
        let tilt: f64 = r[col("tilt_deg")].parse().unwrap();
        let err: f64 = r[col("sim_error_deg")].parse().unwrap();
        assert_eq!(r[col("taut")], "true", "{r:?}");
        assert!(err < 1e-5, "{r:?}");
        assert_eq!(tilt > 4e-3, r[col("delta_t")] != "0", "{r:?}");
    }
    let map = dir.path().join("m");
    succeeds(&[
        "map",
        scene,
        "--grid",
        "3,2",
        "--delta-t",
        "20",
        "--out",
        map.to_str().unwrap(),
        "--no-rrd",
    ]);
    let csv = std::fs::read_to_string(map.join("map.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    assert_eq!(header[..6].join(","), "x,y,z,delta_t,margin,feasible");
    assert_eq!(rows.len(), 6);
    for cmd in ["modes", "simulate", "optimize", "compensate"] {
        let args: Vec<&str> = match cmd {
            "modes" => vec![cmd, scene, "--at=-1,0"],
            "simulate" => vec![cmd, scene, "--no-rrd"],
            _ => vec![cmd, scene],
        };
        assert_bad_input(
            &args,
            "this one is redundant: 5 cables and 1 loop(s), 4 holding",
        );
    }
    assert_bad_input(
        &["solve", scene, "--at=-1,0", "--rpy", "1,0,0"],
        "a planar robot's MP turns about z only",
    );
    // Without [mechanism] (and so without the interference shapes on its parts) `run` notes
    // that there is no simulation and writes the statics' columns, as on a hanging robot.
    let text = std::fs::read_to_string(scene).unwrap();
    let (head, tail) = text.split_once("# The articulated MP").unwrap();
    let bare = dir.path().join("bare.toml");
    std::fs::write(
        &bare,
        format!("{head}{}", &tail[tail.find("# The schema").unwrap()..]),
    )
    .unwrap();
    let out = dir.path().join("bare");
    let r = succeeds(&[
        "run",
        bare.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-rrd",
    ]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("the simulation columns stay out"));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(!csv.lines().next().unwrap().contains("sim_"));
    // --every-equilibrium: the rest first, then the MP turned over (taut, unstable).
    let out = succeeds(&[
        "solve",
        scene,
        "--at=-1,0",
        "--delta-t",
        "20",
        "--every-equilibrium",
    ]);
    let q = &lines(&out)[0];
    for key in ["statics", "statics_wrap"] {
        let all = q[key]["equilibria"].as_array().unwrap();
        assert_eq!(all.len(), 2, "{key}");
        assert_eq!(all[0]["tilt_deg"], q[key]["rest"]["tilt_deg"]);
        assert_eq!(all[0]["stable"], true);
        assert_eq!(all[1]["stable"], false);
        assert!(all[1]["tilt_deg"].as_f64().unwrap() > 170.0);
    }
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    assert_bad_input(
        &["solve", grab, "--at", "0,1,-0.2", "--every-equilibrium"],
        "--every-equilibrium is for a robot whose winches fix its pose",
    );
}

/// `solve` on a redundant robot (CoGiRo with a loop): the class, both distributions, the winch
/// lengths and the rest under each δt with the winches held, the simulation beside it; the
/// commands built on the geometrico-static search refuse the robot naming its class, and
/// `--rpy` on an under-constrained robot is refused.
#[test]
fn solve_on_a_redundant_robot_gives_distribution_winches_and_rest() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cogiro_loop.toml");
    let out = succeeds(&[
        "solve",
        scene,
        "--at",
        "1,-1,2",
        "--rpy",
        "2,0,0",
        "--delta-t",
        "0",
        "--delta-t",
        "100",
        "--sim",
    ]);
    let l = lines(&out);
    assert_eq!(l.len(), 2);
    for (q, dt) in l.iter().zip([0.0, 100.0]) {
        assert_eq!(q["class"], "redundant");
        assert_eq!(q["delta_t"], dt);
        assert_eq!(q["rpy_deg"][0].as_f64().unwrap(), 2.0);
        for key in ["statics", "statics_wrap"] {
            let s = &q[key];
            assert_eq!(s["winches"]["method"], "minimum-norm");
            assert_eq!(s["winches"]["lengths"].as_array().unwrap().len(), 9);
            assert_eq!(s["winches"]["redundancy"], 2);
            for m in ["minimum-norm", "closed-form"] {
                let t = s["distributions"][m]["tensions"].as_array().unwrap();
                assert!(
                    t.iter()
                        .all(|t| (100.0 - 1e-6..=5000.0 + 1e-6).contains(&t.as_f64().unwrap()))
                );
            }
            let rest = &s["rest"];
            assert_eq!(rest["stable"], true);
            let tilt = rest["tilt_deg"].as_f64().unwrap();
            assert_eq!(tilt > 1e-4, dt != 0.0, "{key} δt {dt}: tilt {tilt}");
        }
        let sim = &q["sim"];
        assert_eq!(sim["settled"], true, "{sim}");
        assert!(sim["error_deg"].as_f64().unwrap() < 1e-5, "{sim}");
    }
    assert_bad_input(
        &["simulate", scene, "--no-rrd"],
        "this one is redundant: 9 cables and 1 loop(s), 8 holding",
    );
    assert_bad_input(
        &["modes", scene, "--at", "0,0,2"],
        "`cableloop solve` gives its tension distribution",
    );
    // map: the wrench-feasible layer, the capacity and the held tilt, a row per cell and δt.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    succeeds(&[
        "map",
        scene,
        "--grid",
        "3,2,1",
        "--delta-t",
        "0",
        "--delta-t",
        "300",
        "--out",
        out.to_str().unwrap(),
        "--no-rrd",
    ]);
    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    let (header, rows) = csv_rows(&csv);
    assert_eq!(
        header.join(","),
        "x,y,z,delta_t,margin_wrap,feasible_wrap,capacity_wrap,capacity_min_wrap,\
         tilt_wrap_deg,displacement_wrap,min_tension_wrap,held_wrap"
    );
    assert_eq!(rows.len(), 12);
    for r in &rows {
        let margin: f64 = r[4].parse().unwrap();
        let capacity: f64 = r[6].parse().unwrap();
        let d: f64 = r[3].parse().unwrap();
        // Feasible exactly when the margin is ≥ 0, and then the load is within the capacity.
        assert_eq!(r[5] == "true", margin >= 0.0, "{r:?}");
        if r[5] == "true" {
            assert!(d <= capacity + 1e-6, "{r:?}");
        }
    }
    for f in ["map_margin.png", "map_capacity_loop.png", "map_tilt.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let grab = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/grab33_loop.toml");
    assert_bad_input(
        &["solve", grab, "--at", "0,1,-0.2", "--rpy", "0,0,0"],
        "this one is under-constrained: its orientation follows from P",
    );
}
