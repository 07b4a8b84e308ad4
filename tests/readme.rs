//! The README's results table is what the program prints now.

mod common;

#[test]
fn readme_table_matches_the_program() {
    let scene = common::cirp2018();
    let study = cableloop::study::run_path_study(&scene).unwrap();
    let summary = cableloop::report::summary("scenes/cirp2018.toml", &scene, &study, None);
    let md = cableloop::report::summary_markdown(&summary);
    let section: Vec<&str> = md
        .split("## δt = 20 N")
        .nth(1)
        .unwrap()
        .lines()
        .take_while(|l| !l.starts_with("## "))
        .filter(|l| l.starts_with("| V"))
        .collect();
    assert_eq!(section.len(), 7);
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for line in section {
        assert!(
            readme.contains(line),
            "README lacks the current row:\n{line}"
        );
    }
    let nat = summary.max_abs_thetan1_minus_thetan2_deg.unwrap();
    assert!(
        readme.contains(&format!("**{nat:.4}°**")),
        "README's max |θn1 − θn2| is stale: {nat:.4}"
    );
}
