//! The README's results tables are what the program prints now.

mod common;

use cableloop::model::ContactModel;
use cableloop::study::{Models, run_path_study};

/// The rows of the Markdown table that follows `heading` in `md` (up to its first blank line).
fn table_rows<'a>(md: &'a str, heading: &str) -> Vec<&'a str> {
    md.split(heading)
        .nth(1)
        .unwrap_or_else(|| panic!("no `{heading}` in the summary"))
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter(|l| l.starts_with("| V"))
        .collect()
}

#[test]
fn readme_tables_match_the_program() {
    let scene = common::cirp2018();
    let study = run_path_study(&scene, Models::PAPER).unwrap();
    let drum = run_path_study(&scene, Models::approach1(ContactModel::Wrap)).unwrap();
    let summary = cableloop::report::summary("scenes/cirp2018.toml", &scene, &study, &drum, None);
    let md = cableloop::report::summary_markdown(&summary);
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let paper = table_rows(&md, "## δt = 20 N");
    assert_eq!(paper.len(), 7);
    for line in paper {
        assert!(
            readme.contains(line),
            "README lacks the current row:\n{line}"
        );
    }
    // The θp table at the top of the README: the analytic columns as printed now (the README's
    // rows go on with the `wrap` simulation's column, from `run --contact wrap`).
    let four = table_rows(&md, "### θp at δt = 20 N");
    assert_eq!(four.len(), 7);
    for line in four {
        let prefix = line.trim_end_matches('|');
        assert!(
            readme.contains(prefix),
            "README lacks the current θp row:\n{prefix}"
        );
    }
    let nat = summary.max_abs_thetan1_minus_thetan2_deg.unwrap();
    assert!(
        readme.contains(&format!("**{nat:.4}°**")),
        "README's max |θn1 − θn2| is stale: {nat:.4}"
    );
}
