//! How a loop strand meets its drum: the paper's fixed anchor points, or the physical drum.

use serde::Deserialize;
use std::fmt;

/// The contact model of a loop strand with its drum, used by the statics (Approach 1 and the
/// drum model) and by the simulation alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// The paper's assumption: the strand pulls at B_i, fixed in the support frame, and its
    /// length changes by ±r·φ as the drum turns. The loop's moment about the drum centre is
    /// then r·cos(angle between strand and rim tangent at B_i)·δt-like, not r·δt.
    Fixed,
    /// The physical drum: the strand leaves the drum tangentially at the tangent point T_i of
    /// the line from its exit A_i (on the side it is wound), a point that moves as the MP
    /// tilts; its length is the free segment plus the wrapped arc, and the loop's moment about
    /// the drum centre is exactly r·δt. The schema's default.
    #[default]
    Wrap,
}

impl ContactModel {
    /// Both models, the paper's first.
    pub const ALL: [ContactModel; 2] = [ContactModel::Fixed, ContactModel::Wrap];

    /// The name in scene files, on the command line and in outputs: `fixed` or `wrap`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Fixed => "fixed",
            Self::Wrap => "wrap",
        }
    }

    /// What the statics of this contact is called in reports: `Approach 1` (the paper's
    /// geometrico-static model) or `Approach 1 on the drum`.
    pub fn statics_name(&self) -> &'static str {
        match self {
            Self::Fixed => "Approach 1",
            Self::Wrap => "Approach 1 on the drum",
        }
    }

    /// Suffix of output columns and keys computed with this statics model: empty for the
    /// paper's model, `_wrap` for the drum model (`theta1_wrap_deg`, `approach1_wrap`).
    pub fn suffix(&self) -> &'static str {
        match self {
            Self::Fixed => "",
            Self::Wrap => "_wrap",
        }
    }
}

impl fmt::Display for ContactModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
