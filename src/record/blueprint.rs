//! The layout a recording opens with: the robot in 2-D beside its plots.

use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Grid, Horizontal, SelectionPanel, Spatial2DView, TextDocumentView,
    TimePanel, TimeSeriesView, Vertical,
};

/// Side panels folded away, so the views get the window.
fn panels(b: Blueprint, timeline: &str) -> Blueprint {
    b.with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(TimePanel::new().with_timeline(timeline))
}

/// `cableloop run`: the robot (left), θ, θp and the tensions (right), on the `path` timeline.
pub(crate) fn run_blueprint(shown_delta_t: f64) -> Blueprint {
    let b = Blueprint::new(
        Horizontal::new([
            Spatial2DView::new(format!("robot (δt = {shown_delta_t} N)"))
                .with_origin("/")
                .with_contents(["/world/**"])
                .into(),
            Vertical::new([
                TimeSeriesView::new(format!("θ [°], δt = {shown_delta_t} N"))
                    .with_origin("/plots/theta")
                    .into(),
                TimeSeriesView::new("θp [°], every δt")
                    .with_origin("/plots/thetap")
                    .into(),
                TimeSeriesView::new("tensions [N]")
                    .with_origin("/plots/tension")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([0.6, 0.4]),
    );
    panels(b, "path")
}

/// `cableloop simulate`: the robot, θ beside the quasi-static θ, the tensions, the EE angle.
pub(crate) fn dynamic_blueprint() -> Blueprint {
    let b = Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("robot")
                .with_origin("/")
                .with_contents(["/world/**"])
                .into(),
            Vertical::new([
                TimeSeriesView::new("θ [°]")
                    .with_origin("/plots/theta")
                    .into(),
                TimeSeriesView::new("tensions [N]")
                    .with_origin("/plots/tension")
                    .into(),
                TimeSeriesView::new("end-effector ψ [°]")
                    .with_origin("/plots/ee")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([0.6, 0.4]),
    );
    panels(b, "sim_time")
}

/// `cableloop simulate --release-from`: the robot (titled with the mode), η, θ, tensions and
/// the energy.
pub(crate) fn ringdown_blueprint(title: &str) -> Blueprint {
    let b = Blueprint::new(
        Horizontal::new([
            Spatial2DView::new(title)
                .with_origin("/")
                .with_contents(["/world/**"])
                .into(),
            Vertical::new([
                TimeSeriesView::new("modal coordinate η")
                    .with_origin("/plots/mode")
                    .into(),
                TimeSeriesView::new("θ [°]")
                    .with_origin("/plots/theta")
                    .into(),
                TimeSeriesView::new("tensions [N]")
                    .with_origin("/plots/tension")
                    .into(),
                TimeSeriesView::new("energy [J]")
                    .with_origin("/plots/energy")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([0.6, 0.4]),
    );
    panels(b, "sim_time")
}

/// `cableloop map`: one image view per layer, each above its colour-scale note.
pub(crate) fn map_blueprint(layers: &[&str]) -> Blueprint {
    let cells = layers.iter().map(|name| {
        Vertical::new([
            Spatial2DView::new(*name)
                .with_origin(format!("/maps/{name}"))
                .into(),
            TextDocumentView::new(format!("{name}: scale"))
                .with_origin(format!("/maps/{name}/scale"))
                .into(),
        ])
        .with_row_shares([0.8, 0.2])
        .into()
    });
    let b = Blueprint::new(Grid::new(cells));
    b.with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}
