//! The bundled scenes mutated at random — numbers made NaN, infinite, negative or huge, fields
//! removed, values of another type, arrays shortened or lengthened (a vector of the wrong
//! length among them) — never make loading panic: a scene either loads or fails naming the
//! field that was mutated (a dotted path, never a position in the file: the text is valid
//! TOML).

use cableloop::scene::AnyScene;
use proptest::prelude::*;
use toml::Value;

const SCENE: &str = include_str!("../scenes/cirp2018.toml");

/// One step of a path into a TOML document.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every path to a node below the root (tables, arrays and values alike).
fn paths(v: &Value, at: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Table(t) => {
            for (k, child) in t {
                at.push(Step::Key(k.clone()));
                out.push(at.clone());
                paths(child, at, out);
                at.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                at.push(Step::Index(i));
                out.push(at.clone());
                paths(child, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn node<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Step::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Step::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// What to do to the chosen node.
#[derive(Debug, Clone, Copy)]
enum Mutation {
    Nan,
    Infinite,
    MinusInfinite,
    Negative,
    Huge,
    Zero,
    Remove,
    ToString,
    ToNumber,
    ToArray,
    ToTable,
    Truncate(usize),
    Grow(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        Just(Mutation::Nan),
        Just(Mutation::Infinite),
        Just(Mutation::MinusInfinite),
        Just(Mutation::Negative),
        Just(Mutation::Huge),
        Just(Mutation::Zero),
        Just(Mutation::Remove),
        Just(Mutation::ToString),
        Just(Mutation::ToNumber),
        Just(Mutation::ToArray),
        Just(Mutation::ToTable),
        (0usize..4).prop_map(Mutation::Truncate),
        (1usize..4).prop_map(Mutation::Grow),
    ]
}

fn apply(doc: &mut Value, path: &[Step], m: Mutation) {
    let number = |v: &Value| match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    if let Mutation::Remove = m {
        let (last, parent) = path.split_last().expect("not the root");
        match (last, node(doc, parent)) {
            (Step::Key(k), Some(Value::Table(t))) => {
                t.remove(k);
            }
            (Step::Index(i), Some(Value::Array(a))) if *i < a.len() => {
                a.remove(*i);
            }
            _ => {}
        }
        return;
    }
    let Some(v) = node(doc, path) else {
        return;
    };
    let x = number(v);
    let old = v.clone();
    *v = match (m, x) {
        (Mutation::Nan, _) => Value::Float(f64::NAN),
        (Mutation::Infinite, _) => Value::Float(f64::INFINITY),
        (Mutation::MinusInfinite, _) => Value::Float(f64::NEG_INFINITY),
        (Mutation::Negative, Some(x)) => match &old {
            Value::Integer(i) => Value::Integer(-(*i).max(1)),
            _ => Value::Float(-x.abs().max(1e-3)),
        },
        (Mutation::Huge, Some(_)) => match &old {
            Value::Integer(_) => Value::Integer(i64::MAX),
            _ => Value::Float(1e300),
        },
        (Mutation::Zero, Some(_)) => match &old {
            Value::Integer(_) => Value::Integer(0),
            _ => Value::Float(0.0),
        },
        (Mutation::ToString, _) => Value::String("x".into()),
        (Mutation::ToNumber, _) => Value::Float(1.5),
        (Mutation::ToArray, _) => Value::Array(vec![old]),
        (Mutation::ToTable, _) => {
            let mut t = toml::map::Map::new();
            t.insert("x".into(), old);
            Value::Table(t)
        }
        (Mutation::Truncate(n), _) => match old {
            Value::Array(a) => Value::Array(a.into_iter().take(n).collect()),
            other => other,
        },
        (Mutation::Grow(n), _) => match old {
            Value::Array(mut a) if !a.is_empty() => {
                for k in 0..n {
                    let extra = a[k % a.len()].clone();
                    a.push(extra);
                }
                Value::Array(a)
            }
            other => other,
        },
        // A number mutation on something that is not a number: leave it (`Remove` was done).
        (_, None) | (Mutation::Remove, _) => old,
    };
}

/// The bundled scenes, planar and spatial.
const SCENES: [(&str, &str); 4] = [
    ("cirp2018.toml", SCENE),
    (
        "cirp2018_3d.toml",
        include_str!("../scenes/cirp2018_3d.toml"),
    ),
    ("grab33.toml", include_str!("../scenes/grab33.toml")),
    (
        "grab33_loop.toml",
        include_str!("../scenes/grab33_loop.toml"),
    ),
];

/// A path as the scene errors write it: `cables[2].exit`, `platform.mass`.
fn dotted(path: &[Step]) -> String {
    let mut out = String::new();
    for s in path {
        match s {
            Step::Key(k) if out.is_empty() => out.push_str(k),
            Step::Key(k) => out.push_str(&format!(".{k}")),
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// How one mutated scene ended.
#[derive(Debug, Default)]
struct Tally {
    cases: usize,
    /// A document TOML cannot write back (a table inside an inline array): no scene.
    unwritable: usize,
    loaded: usize,
    /// Refused at the mutated field, a field inside it, or the table holding it.
    at_the_field: usize,
    /// Refused by a rule that spans fields (the drum's rim, the parts adding up, a strand's
    /// name), at another field whose message names the mutated one.
    by_a_rule_naming_it: usize,
}

/// Every bundled scene mutated at one place at random, 1,000 cases a scene: loading never
/// panics, and either succeeds or fails naming the mutated field (or a field inside it, or
/// the table that holds it), or, for a rule that spans fields, another field whose message
/// names the mutated one. The cases TOML cannot write back are counted, and must stay few.
#[test]
fn a_mutated_scene_loads_or_names_the_mutated_field() {
    use proptest::test_runner::{Config, TestRunner};
    for (name, text) in SCENES {
        let tally = std::cell::RefCell::new(Tally::default());
        let mut runner = TestRunner::new(Config {
            cases: 1000,
            failure_persistence: None,
            ..Config::default()
        });
        let strategy = (any::<prop::sample::Index>(), mutation());
        runner
            .run(&strategy, |(which, m)| {
                let mut t = tally.borrow_mut();
                t.cases += 1;
                let mut doc: Value = toml::from_str(text).unwrap();
                let mut all = Vec::new();
                paths(&doc, &mut Vec::new(), &mut all);
                let path = which.get(&all).clone();
                // A named entry (a cable, a loop, a shape) is named so by the rules that miss it.
                let entry_name = node(&mut doc, &path)
                    .and_then(|v| v.get("name"))
                    .and_then(|n| n.as_str())
                    .map(|n| format!("`{n}`"));
                apply(&mut doc, &path, m);
                let Ok(mutated) = toml::to_string(&doc) else {
                    t.unwritable += 1;
                    return Ok(());
                };
                let loaded = std::panic::catch_unwind(|| AnyScene::from_toml(&mutated, name));
                prop_assert!(loaded.is_ok(), "loading panicked on\n{mutated}");
                let Err(e) = loaded.unwrap() else {
                    t.loaded += 1;
                    return Ok(());
                };
                prop_assert_eq!(&e.file, name);
                let field = dotted(&path);
                // The field as an error names it: a removed array entry is its array's.
                let related = |a: &str, b: &str| {
                    a == b || a.starts_with(&format!("{b}.")) || a.starts_with(&format!("{b}["))
                };
                let parent = dotted(&path[..path.len() - 1]);
                // How a rule's message names the mutated field: by its path down to a key
                // (`platform.com` for `platform.com[1]`), or by that key alone when it says
                // something (`drum_radius`, not `com`).
                let named = (1..=path.len())
                    .filter(|&k| matches!(path[k - 1], Step::Key(_)))
                    .filter(|&k| k > 1 || path.len() == 1)
                    .map(|k| dotted(&path[..k]))
                    .chain(path.iter().rev().find_map(|s| match s {
                        Step::Key(k) if k.len() >= 4 => Some(k.clone()),
                        _ => None,
                    }))
                    .chain(entry_name)
                    .any(|n| e.problem.contains(&n));
                if related(&e.field, &field) || related(&field, &e.field) || e.field == parent {
                    t.at_the_field += 1;
                } else if named {
                    t.by_a_rule_naming_it += 1;
                } else {
                    prop_assert!(
                        false,
                        "{m:?} at {field}: the error names {}: {}\n{mutated}",
                        e.field,
                        e.problem
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let t = tally.into_inner();
        eprintln!("{name}: {t:?}");
        assert_eq!(t.cases, 1000, "{name}");
        assert!(t.unwritable * 20 < t.cases, "{name}: {t:?}");
        assert!(
            t.at_the_field > t.cases / 4 && t.loaded > 0,
            "{name}: {t:?}"
        );
    }
}

/// The mutations reach what they are meant to: a NaN mass is refused at `platform.mass`, a
/// removed `cables` at `cables`, a string drum radius at `loops[0].drum_radius`, and a vector
/// one component too long — planar or spatial, with a NaN in the extra slot — at its field,
/// naming both lengths (serde alone reads the first components and drops the rest).
#[test]
fn the_mutations_reach_the_rules() {
    let spatial = SCENES[3].1;
    let cases: [(&str, &[&str], Mutation, &str, &str); 7] = [
        (
            SCENE,
            &["platform", "mass"],
            Mutation::Nan,
            "platform.mass",
            "",
        ),
        (SCENE, &["cables"], Mutation::Remove, "cables", ""),
        (
            SCENE,
            &["loops", "0", "drum_radius"],
            Mutation::ToString,
            "loops[0].drum_radius",
            "",
        ),
        (
            SCENE,
            &["cables", "0", "exit"],
            Mutation::Grow(1),
            "cables[0].exit",
            "2 components [x, y] (the scene is planar: it has no `dimension = 3`), got 3",
        ),
        (
            spatial,
            &["cables", "0", "exit"],
            Mutation::Grow(2),
            "cables[0].exit",
            "3 components [x, y, z] (the scene is spatial, dimension = 3), got 5",
        ),
        (
            spatial,
            &["loops", "0", "drum_axis"],
            Mutation::Truncate(2),
            "loops[0].drum_axis",
            "got 2",
        ),
        (
            spatial,
            &["path", "via", "1"],
            Mutation::Grow(1),
            "path.via[1]",
            "got 4",
        ),
    ];
    for (text, path, m, field, problem) in cases {
        let mut doc: Value = toml::from_str(text).unwrap();
        let path: Vec<Step> = path
            .iter()
            .map(|s| match s.parse() {
                Ok(i) => Step::Index(i),
                Err(_) => Step::Key(s.to_string()),
            })
            .collect();
        apply(&mut doc, &path, m);
        if let Mutation::Grow(_) = m {
            // The extra slot holds a NaN: still refused for its length, not read.
            if let Some(Value::Array(a)) = node(&mut doc, &path) {
                *a.last_mut().unwrap() = Value::Float(f64::NAN);
            }
        }
        let e = AnyScene::from_toml(&toml::to_string(&doc).unwrap(), "m.toml").unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(e.problem.contains(problem), "{e}");
    }
}
