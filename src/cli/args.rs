//! The options several commands share, each defined once and flattened into the commands
//! that take it, and the typed value parsers of the options that need more than `f64`.

use cableloop::error::EXIT_BAD_INPUT;
use cableloop::model::{ContactModel, Loads};
use cableloop::record::{self, Recording, Viewer};
use cableloop::scene::values::{self, Grid, Region};
use cableloop::scene::{Scene, SceneFile, Simulation, SpatialScene};
use cableloop::solvers::{approach1, approach2};
use cableloop::{Error, report};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The cable–drum contact model (overrides the scene's `simulation.contact`).
#[derive(Clone, Copy, ValueEnum)]
pub enum Contact {
    /// The paper's assumption: strands pull at the anchor points B_i.
    Fixed,
    /// The physical drum: strands leave it tangentially; length = free segment + wrapped arc.
    Wrap,
}

impl From<Contact> for ContactModel {
    fn from(c: Contact) -> Self {
        match c {
            Contact::Fixed => ContactModel::Fixed,
            Contact::Wrap => ContactModel::Wrap,
        }
    }
}

/// The scene every command reads.
#[derive(Args)]
pub struct SceneArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
}

impl SceneArgs {
    /// The scene's text, the file as parsed, and the validated scene (for `optimize`, which
    /// writes a changed copy of the text).
    pub fn read(&self) -> Result<(String, SceneFile, Scene), Error> {
        let (text, source) = cableloop::scene::read_text(&self.scene)?;
        let raw = cableloop::scene::parse(&text, &source)?;
        let scene = self.checked(Scene::from_file(&raw, &source)?)?;
        Ok((text, raw, scene))
    }

    /// A spatial scene's check for the commands built on the geometrico-static search: its
    /// robot must be under-constrained.
    pub fn spatial_checked(&self, scene: &SpatialScene) -> Result<(), Error> {
        cableloop::solvers::spatial::check_architecture(&scene.robot).map_err(|source| {
            Error::Unsupported {
                file: Some(self.scene.display().to_string()),
                source,
            }
        })
    }

    /// A planar scene's checks: Approach 1 must handle its robot, and Approach 2 not handling
    /// it is a note.
    pub fn checked(&self, scene: Scene) -> Result<Scene, Error> {
        approach1::check_architecture(&scene.robot).map_err(|source| Error::Unsupported {
            file: Some(self.scene.display().to_string()),
            source,
        })?;
        if let Err(e) = approach2::check_architecture(&scene.robot) {
            super::note(format!("note: {e}; its columns stay empty"));
        }
        Ok(scene)
    }
}

/// The contact model a command runs with.
#[derive(Args)]
pub struct ContactArgs {
    /// Cable–drum contact model, of the simulation and of Approach 1's statics (fixed: the
    /// paper's anchor points; wrap: the drum) [default: the scene's simulation.contact].
    #[arg(long, value_enum)]
    pub contact: Option<Contact>,
}

impl ContactArgs {
    /// `--contact`, else the scene's `simulation.contact` (planar or spatial).
    pub fn model(&self, settings: &Simulation) -> ContactModel {
        self.contact.map_or(settings.contact, ContactModel::from)
    }
}

/// Where a command writes its files.
#[derive(Args)]
pub struct OutArgs {
    /// Output directory [default: out/<scene file stem>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

impl OutArgs {
    /// `--out`, else `out/<scene file stem>`.
    pub fn dir(&self, scene: &Path) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            let stem = scene.file_stem().unwrap_or_default();
            Path::new("out").join(stem)
        })
    }

    /// Creates the directory.
    pub fn make(&self, scene: &Path) -> Result<PathBuf, Error> {
        let dir = self.dir(scene);
        report::make_dir(&dir)?;
        Ok(dir)
    }
}

/// Where a command's Rerun recording goes: its file and, live, a viewer (the flags of
/// Rerun's own examples).
#[derive(Args)]
pub struct RecordArgs {
    /// Do not write the Rerun recording file (DIR/*.rrd).
    #[arg(long)]
    pub no_rrd: bool,
    /// Also stream the recording to a running Rerun viewer (`rerun`) at URL [URL default:
    /// rerun+http://127.0.0.1:9876/proxy, the viewer's local address].
    #[arg(long, value_name = "URL", num_args = 0..=1, require_equals = false,
          default_missing_value = record::DEFAULT_CONNECT_URL, value_parser = parse_viewer)]
    pub connect: Option<Viewer>,
    /// Start a Rerun viewer (`rerun` on PATH: `pip install rerun-sdk==0.36.3`), or use the one
    /// already listening on its default port, and stream the recording to it.
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
}

impl RecordArgs {
    /// The recording's destinations. With `--spawn` the viewer is started here, before the
    /// command's work, so that a missing `rerun` stops it at once (exit status 2).
    pub fn recording(&self) -> Result<Recording, Error> {
        let viewer = match (&self.connect, self.spawn) {
            (Some(v), _) => Some(v.clone()),
            (None, true) => Some(record::spawn_viewer()?),
            (None, false) => None,
        };
        Ok(Recording {
            file: !self.no_rrd,
            viewer,
        })
    }
}

/// `--connect URL`: a viewer's gRPC proxy address.
fn parse_viewer(s: &str) -> Result<Viewer, ArgError> {
    Viewer::new(s).map_err(|e| ArgError(format!("--connect: {e}")))
}

/// An argument's value that parsed but breaks a rule: the flag and the problem, shown as
/// `cableloop: <flag>: <problem>` with exit status 2 (see [`render`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArgError(pub String);

impl std::fmt::Display for ArgError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ArgError {}

type ParseError = Box<dyn std::error::Error + Send + Sync>;

/// Shows a command-line error: a value that broke one of our rules as `cableloop: …` (exit
/// 2), anything else as clap shows it (usage errors exit 2, `--help` and `--version` 0).
pub fn render(e: clap::Error) -> ExitCode {
    use std::error::Error as _;
    if let Some(arg) = e.source().and_then(|s| s.downcast_ref::<ArgError>()) {
        eprintln!("cableloop: {arg}");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let _ = e.print();
    ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(EXIT_BAD_INPUT))
}

/// `X,Y` (N = 2) or `X,Y,Z` (N = 3) [m], each finite.
pub fn parse_point<const N: usize>(s: &str) -> Result<[f64; N], String> {
    parse_named(s, &["X", "Y", "Z"][..N.min(3)])
}

/// `--rpy R,P,Y`: roll, pitch, yaw [deg], each finite.
pub fn parse_rpy(s: &str) -> Result<[f64; 3], String> {
    parse_named(s, &["R", "P", "Y"])
}

/// N comma-separated finite numbers, the error naming the form `names` (`X,Y,Z`).
fn parse_named<const N: usize>(s: &str, names: &[&str]) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!("expected {}, got `{s}`", names.join(",")));
    }
    let mut point = [0.0; N];
    for (x, v) in point.iter_mut().zip(parts) {
        *x = v
            .parse::<f64>()
            .ok()
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("`{v}` is not a finite number"))?;
    }
    Ok(point)
}

/// A point X,Y or X,Y,Z (a planar or a spatial scene's), each finite.
pub fn parse_coords(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(format!("expected X,Y or X,Y,Z, got `{s}`"));
    }
    parts
        .iter()
        .map(|v| {
            v.parse::<f64>()
                .ok()
                .filter(|f| f.is_finite())
                .ok_or_else(|| format!("`{v}` is not a finite number"))
        })
        .collect()
}

/// `n` comma-separated numbers for `flag`.
fn numbers<T: std::str::FromStr>(flag: &str, text: &str, n: usize) -> Result<Vec<T>, ArgError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(ArgError(format!(
            "{flag}: expected {n} comma-separated numbers, got `{text}`"
        )));
    }
    parts
        .iter()
        .map(|p| {
            p.parse::<T>()
                .map_err(|_| ArgError(format!("{flag}: `{p}` is not a valid number")))
        })
        .collect()
}

/// `--region X0,X1,Y0,Y1`: a map region (the scene's rule for `map.region`).
pub fn parse_region(s: &str) -> Result<Region, ArgError> {
    let v: Vec<f64> = numbers("--region", s, 4)?;
    for (k, x) in v.iter().enumerate() {
        values::finite(*x).map_err(|b| ArgError(format!("--region[{k}]: {b}")))?;
    }
    Region::new([v[0], v[1], v[2], v[3]]).map_err(|b| ArgError(format!("--region: {b}")))
}

/// `--region`: X0,X1,Y0,Y1 (a planar scene's map) or X0,X1,Y0,Y1,Z0,Z1 (a spatial scene's box;
/// Z0 = Z1 with one z point for a plane).
#[derive(Debug, Clone, Copy)]
pub enum RegionArg {
    Planar(Region),
    Box([f64; 6]),
}

pub fn parse_region_arg(s: &str) -> Result<RegionArg, ArgError> {
    let n = s.split(',').count();
    if n != 6 {
        return parse_region(s).map(RegionArg::Planar);
    }
    let v: Vec<f64> = numbers("--region", s, 6)?;
    for (k, x) in v.iter().enumerate() {
        values::finite(*x).map_err(|b| ArgError(format!("--region[{k}]: {b}")))?;
    }
    for (axis, k) in [("X", 0), ("Y", 2), ("Z", 4)] {
        if v[k] > v[k + 1] {
            return Err(ArgError(format!(
                "--region: {axis}0 = {} must not exceed {axis}1 = {}",
                v[k],
                v[k + 1]
            )));
        }
    }
    Ok(RegionArg::Box([v[0], v[1], v[2], v[3], v[4], v[5]]))
}

/// `--grid`: NX,NY (a planar map) or NX,NY,NZ (a spatial one, each ≥ 1, at most 10⁶ points).
#[derive(Debug, Clone, Copy)]
pub enum GridArg {
    Planar(Grid),
    Spatial([usize; 3]),
}

pub fn parse_grid_arg(s: &str) -> Result<GridArg, ArgError> {
    if s.split(',').count() != 3 {
        return parse_grid(s).map(GridArg::Planar);
    }
    let v: Vec<usize> = numbers("--grid", s, 3)?;
    if v.contains(&0) || v.iter().product::<usize>() > 1_000_000 {
        return Err(ArgError(format!(
            "--grid: each count must be ≥ 1 and their product at most 1000000, got {s}"
        )));
    }
    Ok(GridArg::Spatial([v[0], v[1], v[2]]))
}

/// `--grid NX,NY`: a map grid (the scene's rule for `map.grid`).
pub fn parse_grid(s: &str) -> Result<Grid, ArgError> {
    let v: Vec<usize> = numbers("--grid", s, 2)?;
    Grid::new([v[0], v[1]]).map_err(|b| ArgError(format!("--grid: {b}")))
}

/// `--delta-t D`: a finite load [N].
pub fn parse_delta_t(s: &str) -> Result<f64, ParseError> {
    let d: f64 = s.parse()?;
    values::finite(d).map_err(|b| Box::new(ArgError(format!("--delta-t: {b}"))) as ParseError)
}

/// `--delta-t D` or, for a robot with several loops, `--delta-t D1,D2,…` (one per loop, in
/// the scene's loop order): each finite.
pub fn parse_loads(s: &str) -> Result<Loads, ParseError> {
    let values = s
        .split(',')
        .map(|v| parse_delta_t(v.trim()))
        .collect::<Result<Vec<f64>, _>>()?;
    Ok(Loads::per_loop(values))
}

/// The single δt of each of `loads` for a planar robot (one loop), or the error naming
/// `--delta-t` when one gives several.
pub fn planar_loads(loads: &[Loads]) -> Result<Vec<f64>, Error> {
    loads
        .iter()
        .map(|l| {
            l.check(1)
                .map(|()| l.of(0))
                .map_err(|e| Error::Arguments(format!("--delta-t: {e}")))
        })
        .collect()
}

/// Each of `loads` checked against a spatial robot with `loops` loops.
pub fn spatial_loads(loads: Vec<Loads>, loops: usize) -> Result<Vec<Loads>, Error> {
    for l in &loads {
        l.check(loops)
            .map_err(|e| Error::Arguments(format!("--delta-t: {e}")))?;
    }
    Ok(loads)
}

/// `--duration S`: a positive duration [s].
pub fn parse_duration(s: &str) -> Result<f64, ParseError> {
    let d: f64 = s.parse()?;
    if d.is_finite() && d > 0.0 {
        Ok(d)
    } else {
        Err(Box::new(ArgError(format!(
            "--duration: must be a number > 0, got {d}"
        ))))
    }
}

/// `--at` with the wrong number of coordinates for the scene.
pub fn wrong_at(given: usize, dim: usize) -> Error {
    let (kind, form) = if dim == 2 {
        ("planar", "X,Y")
    } else {
        ("spatial", "X,Y,Z")
    };
    Error::Arguments(format!(
        "--at: {given} coordinates given, but the scene is {kind} (dimension {dim}): --at {form}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points() {
        assert_eq!(parse_point::<2>("0,1"), Ok([0.0, 1.0]));
        assert_eq!(parse_point::<2>(" -1 , 0.65 "), Ok([-1.0, 0.65]));
        assert_eq!(
            parse_point::<2>("0;1").unwrap_err(),
            "expected X,Y, got `0;1`"
        );
        assert_eq!(
            parse_point::<2>("0,nan").unwrap_err(),
            "`nan` is not a finite number"
        );
        assert_eq!(
            parse_point::<2>("1,2,3").unwrap_err(),
            "expected X,Y, got `1,2,3`"
        );
        assert_eq!(parse_point::<3>("1, 2,-3"), Ok([1.0, 2.0, -3.0]));
        assert_eq!(
            parse_point::<3>("1,2").unwrap_err(),
            "expected X,Y,Z, got `1,2`"
        );
    }

    #[test]
    fn regions_and_grids() {
        assert_eq!(
            parse_region("-1,1,0,2").unwrap().bounds(),
            [-1.0, 1.0, 0.0, 2.0]
        );
        assert_eq!(
            parse_region("1,-1,0,1").unwrap_err().0,
            "--region: needs x0 < x1 and y0 < y1, got [1.0, -1.0, 0.0, 1.0]"
        );
        assert_eq!(
            parse_region("0,1,2").unwrap_err().0,
            "--region: expected 4 comma-separated numbers, got `0,1,2`"
        );
        assert_eq!(
            parse_region("0,inf,0,1").unwrap_err().0,
            "--region[1]: must be a finite number, got inf"
        );
        assert_eq!(
            parse_region("0,x,0,1").unwrap_err().0,
            "--region: `x` is not a valid number"
        );
        assert_eq!(parse_grid("21,11").unwrap().size(), [21, 11]);
        assert_eq!(
            parse_grid("1,5").unwrap_err().0,
            "--grid: needs at least 2 × 2 points, got [1, 5]"
        );
        assert_eq!(
            parse_grid("-3,5").unwrap_err().0,
            "--grid: `-3` is not a valid number"
        );
    }

    #[test]
    fn spatial_regions_and_grids() {
        assert!(matches!(
            parse_region_arg("-1,1,0,2,-0.5,-0.5").unwrap(),
            RegionArg::Box([-1.0, 1.0, 0.0, 2.0, -0.5, -0.5])
        ));
        assert!(matches!(
            parse_region_arg("-1,1,0,2").unwrap(),
            RegionArg::Planar(_)
        ));
        assert_eq!(
            parse_region_arg("0,1,0,1,1,0").unwrap_err().0,
            "--region: Z0 = 1 must not exceed Z1 = 0"
        );
        assert!(matches!(
            parse_grid_arg("4,3,1").unwrap(),
            GridArg::Spatial([4, 3, 1])
        ));
        assert!(parse_grid_arg("4,0,2").unwrap_err().0.contains("≥ 1"));
        assert!(
            parse_grid_arg("1000,1000,2")
                .unwrap_err()
                .0
                .contains("1000000")
        );
    }

    #[test]
    fn loads_and_durations() {
        assert_eq!(parse_delta_t("-20").unwrap(), -20.0);
        let e = parse_delta_t("inf").unwrap_err();
        assert_eq!(e.to_string(), "--delta-t: must be a finite number, got inf");
        assert!(e.downcast_ref::<ArgError>().is_some());
        // Not a number at all: clap's own message (and not ours).
        let e = parse_delta_t("abc").unwrap_err();
        assert_eq!(e.to_string(), "invalid float literal");
        assert!(e.downcast_ref::<ArgError>().is_none());
        assert_eq!(
            parse_duration("-1").unwrap_err().to_string(),
            "--duration: must be a number > 0, got -1"
        );
        assert_eq!(parse_duration("12").unwrap(), 12.0);
    }
}
