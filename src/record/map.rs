//! `DIR/map.rrd` of `cableloop map`: each map layer as an image, with the path over it and its
//! colour bar below it.

use super::{RecordError, Target, blueprint, save};
use crate::report::{Layer, layer_rgb, ramp, value_range};
use crate::scene::Scene;
use crate::study::MapSpec;
use re_sdk_types::archetypes::{Image, LineStrips2D, Points2D};
use re_sdk_types::components::Color;

/// A colour bar's image: `BAR` columns of the ramp, 6 rows high; then, for the undefined
/// cells, a gap and a grey swatch.
const BAR: usize = 96;
const BAR_HEIGHT: usize = 6;
const SWATCH: usize = 8;

/// What a colour-bar view shows, in its image's pixels: the bar, its labels under it.
pub(super) const BAR_BOUNDS: [f64; 4] = [-12.0, (BAR + 3 * SWATCH) as f64 + 12.0, -12.0, 18.0];

/// A colour bar at `path` (for a 2-D view of its own, framed on [`BAR_BOUNDS`], whose title
/// says the unit): the ramp from `lo` to `hi` as an image, three ticks under it labelled with
/// their values (more print over each other in a map's small view); `undefined` adds a grey
/// swatch labelled with what grey means.
pub(super) fn log_colour_bar(
    rec: &rerun::RecordingStream,
    path: &str,
    (lo, hi): (f64, f64),
    undefined: Option<&str>,
) -> rerun::RecordingStreamResult<()> {
    let width = if undefined.is_some() {
        BAR + 2 * SWATCH
    } else {
        BAR
    };
    let mut rgb = Vec::with_capacity(width * BAR_HEIGHT * 3);
    for _ in 0..BAR_HEIGHT {
        for k in 0..width {
            let c = match k {
                k if k < BAR => ramp((k as f64 + 0.5) / BAR as f64),
                k if k < BAR + SWATCH => [255, 255, 255],
                _ => crate::report::UNDEFINED,
            };
            rgb.extend_from_slice(&c);
        }
    }
    rec.log_static(
        format!("{path}/bar"),
        &Image::from_rgb24(rgb, [width as u32, BAR_HEIGHT as u32]),
    )?;
    let mut ticks: Vec<([f32; 2], String)> = (0..3)
        .map(|k| {
            let u = k as f64 / 2.0;
            let v = lo + (hi - lo) * u;
            (
                [(u * BAR as f64) as f32, BAR_HEIGHT as f32 + 4.0],
                format!("{v:.4}"),
            )
        })
        .collect();
    if let Some(what) = undefined {
        // Above its swatch: below, it would print over the last tick's value.
        ticks.push(([(BAR + SWATCH + SWATCH / 2) as f32, -4.0], what.to_owned()));
    }
    rec.log_static(
        format!("{path}/ticks"),
        &Points2D::new(ticks.iter().map(|(p, _)| *p))
            .with_labels(ticks.iter().map(|(_, t)| t.as_str()))
            .with_colors([Color::from_rgb(60, 60, 60)])
            .with_radii([0.4]),
    )?;
    Ok(())
}

/// Writes one image per layer under `maps/<name>`, with the path in pixel coordinates at
/// `maps/<name>/path` and its colour bar at `maps/<name>/scale`.
pub fn write_map_recording(
    to: &Target,
    scene: &Scene,
    spec: &MapSpec,
    layers: &[Layer],
) -> Result<(), RecordError> {
    let [nx, ny] = spec.grid;
    let [x0, x1, y0, y1] = spec.region;
    let to_px = |x: f64, y: f64| {
        [
            ((x - x0) / (x1 - x0) * (nx - 1) as f64 + 0.5) as f32,
            ((y1 - y) / (y1 - y0) * (ny - 1) as f64 + 0.5) as f32,
        ]
    };
    let path_px: Vec<[f32; 2]> = scene.path.via_b.iter().map(|v| to_px(v.x, v.y)).collect();
    save(to, |rec| {
        let views: Vec<(&str, &str, &str)> = layers
            .iter()
            .map(|l| (l.name.as_str(), l.title.as_str(), l.unit.as_str()))
            .collect();
        blueprint::map_blueprint(&views).send(rec)?;
        for layer in layers {
            let base = format!("maps/{}", layer.name);
            rec.log_static(
                base.as_str(),
                &Image::from_rgb24(layer_rgb(spec, layer), [nx as u32, ny as u32]),
            )?;
            rec.log_static(
                format!("{base}/path"),
                &LineStrips2D::new([path_px.clone()])
                    .with_colors([Color::from_rgb(255, 255, 255)])
                    .with_radii([1.5]),
            )?;
            log_colour_bar(
                rec,
                &format!("{base}/scale"),
                value_range(&layer.values),
                layer
                    .values
                    .iter()
                    .any(|v| v.is_none())
                    .then_some("undefined"),
            )?;
        }
        Ok(())
    })
}
