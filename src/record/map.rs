//! `DIR/map.rrd` of `cableloop map`: each map layer as an image, with the path over it.

use super::{RecordError, Target, blueprint, save};
use crate::report::{Layer, layer_rgb, value_range};
use crate::scene::Scene;
use crate::study::MapSpec;
use re_sdk_types::archetypes::{Image, LineStrips2D, TextDocument};
use re_sdk_types::components::Color;

/// Writes one image per layer under `maps/<name>`, with the path in pixel coordinates at
/// `maps/<name>/path` and the colour scale as a text note.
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
        let names: Vec<&str> = layers.iter().map(|l| l.name.as_str()).collect();
        blueprint::map_blueprint(&names).send(rec)?;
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
            let (lo, hi) = value_range(&layer.values);
            rec.log_static(
                format!("{base}/scale"),
                &TextDocument::new(format!(
                    "{}\n\n{}: {lo:.4} (dark blue) to {hi:.4} (yellow); grey: undefined.\n\
                     Region x {x0}..{x1} m, y {y0}..{y1} m (frame b), {nx} × {ny} points.",
                    layer.title, layer.unit
                )),
            )?;
        }
        Ok(())
    })
}
