//! The default scene mutated at random — numbers made NaN, infinite, negative or huge, fields
//! removed, values of another type, arrays shortened or lengthened — never makes loading panic:
//! it either succeeds or fails naming a field (a dotted path, never a position in the file:
//! the text is valid TOML).

use cableloop::scene::Scene;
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

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]
    #[test]
    fn a_mutated_scene_loads_or_names_a_field(
        steps in proptest::collection::vec((any::<prop::sample::Index>(), mutation()), 1..4)
    ) {
        let mut doc: Value = toml::from_str(SCENE).unwrap();
        for (which, m) in &steps {
            let mut all = Vec::new();
            paths(&doc, &mut Vec::new(), &mut all);
            if all.is_empty() {
                break;
            }
            let path = which.get(&all).clone();
            apply(&mut doc, &path, *m);
        }
        let Ok(text) = toml::to_string(&doc) else {
            // A document TOML cannot write (e.g. a table inside an inline array) is no scene.
            return Ok(());
        };
        let loaded = std::panic::catch_unwind(|| Scene::from_toml(&text, "mutated.toml"));
        prop_assert!(loaded.is_ok(), "loading panicked on\n{text}");
        if let Err(e) = loaded.unwrap() {
            prop_assert!(
                !e.field.is_empty()
                    && e.field != "(document)"
                    && !e.field.starts_with("line ")
                    && !e.problem.is_empty(),
                "an error that names no field: {e}\n{text}"
            );
            prop_assert_eq!(e.file, "mutated.toml");
        }
    }
}

/// The mutations reach what they are meant to: a NaN mass is refused at `platform.mass`, a
/// removed `cables` at `cables`, a string drum radius at `loops[0].drum_radius`.
#[test]
fn the_mutations_reach_the_rules() {
    let cases: [(&[&str], Mutation, &str); 3] = [
        (&["platform", "mass"], Mutation::Nan, "platform.mass"),
        (&["cables"], Mutation::Remove, "cables"),
        (
            &["loops", "0", "drum_radius"],
            Mutation::ToString,
            "loops[0].drum_radius",
        ),
    ];
    for (path, m, field) in cases {
        let mut doc: Value = toml::from_str(SCENE).unwrap();
        let path: Vec<Step> = path
            .iter()
            .map(|s| match s.parse() {
                Ok(i) => Step::Index(i),
                Err(_) => Step::Key(s.to_string()),
            })
            .collect();
        apply(&mut doc, &path, m);
        let e = Scene::from_toml(&toml::to_string(&doc).unwrap(), "m.toml").unwrap_err();
        assert_eq!(e.field, field, "{e}");
    }
}
