//! Fixed-length arrays read with their length checked (`#[serde(deserialize_with = …)]`).
//!
//! serde fills an `[T; N]` from the first N entries of a longer array and drops the rest
//! without a word (toml's deserializer does not say there were more), so `exit = [x, y, z,
//! 99, 42]` read as `[x, y, z]` and a planar scene took `exit = [-2.03, 3.0, 5.0]`. Each
//! function here reads the whole array and refuses any other length, naming the length it
//! got and the one the field needs; the field itself is named by the path
//! (serde_path_to_error) like every other scene error.

use serde::de::{Deserialize, Deserializer, Error};

/// The array at the deserializer, of exactly `N` entries; `what` says what they are. The
/// length is checked before the entries are read, so that a wrong length is what is said
/// even when an extra entry would not read (`[x, y, z, nan]`).
fn exact<'de, D, T, const N: usize>(d: D, what: &str) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    let v: Vec<toml::Value> = Vec::deserialize(d)?;
    let len = v.len();
    if len != N {
        return Err(D::Error::custom(format!("{what}, got {len}")));
    }
    let entries = v
        .into_iter()
        .enumerate()
        .map(|(k, x)| T::deserialize(x).map_err(|e| D::Error::custom(format!("entry {k}: {e}"))))
        .collect::<Result<Vec<T>, _>>()?;
    <[T; N]>::try_from(entries).map_err(|_| D::Error::custom(format!("{what}, got {len}")))
}

/// What a point of `N` coordinates is.
fn coordinates<const N: usize>() -> &'static str {
    match N {
        2 => "must have 2 components [x, y] (the scene is planar: it has no `dimension = 3`)",
        _ => "must have 3 components [x, y, z] (the scene is spatial, dimension = 3)",
    }
}

/// A point or vector of the scene's dimension `N`.
pub fn point<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    exact(d, coordinates::<N>())
}

/// An optional point (absent stays `None`).
pub fn optional_point<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound(deserialize = "T: serde::de::DeserializeOwned"))]
    struct P<T, const N: usize>(#[serde(deserialize_with = "point")] [T; N]);
    Ok(Option::<P<T, N>>::deserialize(d)?.map(|p| p.0))
}

/// A list of points, each of the scene's dimension: an entry of another length is named by
/// its index.
pub fn points<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound(deserialize = "T: serde::de::DeserializeOwned"))]
    struct P<T, const N: usize>(#[serde(deserialize_with = "point")] [T; N]);
    Ok(Vec::<P<T, N>>::deserialize(d)?
        .into_iter()
        .map(|p| p.0)
        .collect())
}

/// An optional list of points (a polygon's corners).
pub fn optional_points<'de, D, T, const N: usize>(d: D) -> Result<Option<Vec<[T; N]>>, D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound(deserialize = "T: serde::de::DeserializeOwned"))]
    struct P<T, const N: usize>(#[serde(deserialize_with = "points")] Vec<[T; N]>);
    Ok(Option::<P<T, N>>::deserialize(d)?.map(|p| p.0))
}

/// A 3 × 3 matrix: three rows of three numbers.
pub fn matrix<'de, D, T>(d: D) -> Result<[[T; 3]; 3], D::Error>
where
    D: Deserializer<'de>,
    T: serde::de::DeserializeOwned,
{
    #[derive(serde::Deserialize)]
    #[serde(transparent, bound(deserialize = "T: serde::de::DeserializeOwned"))]
    struct Row<T>(#[serde(deserialize_with = "row")] [T; 3]);
    fn row<'de, D: Deserializer<'de>, T: serde::de::DeserializeOwned>(
        d: D,
    ) -> Result<[T; 3], D::Error> {
        exact(d, "each row must have 3 entries")
    }
    let rows: [Row<T>; 3] = exact(d, "must have 3 rows of 3 entries (a 3 × 3 tensor)")?;
    Ok(rows.map(|r| r.0))
}

/// A loop's two strands, `[first, second]`.
pub fn strands<'de, D: Deserializer<'de>>(d: D) -> Result<[String; 2], D::Error> {
    exact(d, "must name 2 strands [first, second]")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    struct S {
        #[serde(deserialize_with = "point")]
        p: [f64; 2],
        #[serde(default, deserialize_with = "optional_point")]
        q: Option<[f64; 3]>,
        #[serde(default, deserialize_with = "points")]
        via: Vec<[f64; 3]>,
        #[serde(default = "eye", deserialize_with = "matrix")]
        m: [[f64; 3]; 3],
    }

    fn eye() -> [[f64; 3]; 3] {
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    }

    /// Read as a scene is read: the field by its path, the problem by itself.
    fn read(text: &str) -> Result<S, String> {
        crate::scene::deserialize(text, "t.toml").map_err(|e| format!("{}: {}", e.field, e.problem))
    }

    #[test]
    fn arrays_of_the_right_length_read_as_before() {
        let s = read("p = [1, 2]\nq = [1, 2, 3]\nvia = [[1, 2, 3], [4, 5, 6]]").unwrap();
        assert_eq!(s.p, [1.0, 2.0]);
        assert_eq!(s.q, Some([1.0, 2.0, 3.0]));
        assert_eq!(s.via.len(), 2);
        assert_eq!(s.m, eye());
        assert_eq!(read("p = [1, 2]").unwrap().q, None);
    }

    #[test]
    fn a_longer_or_shorter_array_is_refused_naming_the_field_and_both_lengths() {
        let cases = [
            (
                "p = [1, 2, 3]",
                "p",
                "must have 2 components [x, y] (the scene is planar: it has no `dimension = 3`), got 3",
            ),
            ("p = [1]", "p", "got 1"),
            (
                "p = [1, 2]\nq = [1, 2, 3, 99, 42]",
                "q",
                "[x, y, z] (the scene is spatial, dimension = 3), got 5",
            ),
            ("p = [1, 2]\nvia = [[1, 2, 3], [4, 5]]", "via[1]", "got 2"),
            (
                "p = [1, 2]\nm = [[1, 0, 0], [0, 1, 0], [0, 0, 1, 7]]",
                "m",
                "entry 2: each row must have 3 entries, got 4",
            ),
            (
                "p = [1, 2]\nm = [[1, 0, 0], [0, 1, 0]]",
                "m",
                "must have 3 rows",
            ),
            ("p = [1, nan, 3]", "p", "got 3"),
            ("p = [1, \"x\"]", "p", "entry 1: invalid type"),
        ];
        for (text, field, problem) in cases {
            let e = read(text).unwrap_err();
            assert!(e.starts_with(&format!("{field}: ")), "{text}: {e}");
            assert!(e.contains(problem), "{text}: {e}");
        }
    }
}
