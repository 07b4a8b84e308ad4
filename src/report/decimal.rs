//! f64 → text exactly as Rust's `{}` (`Display`) writes it — the shortest digits that read
//! back as the same double, in plain decimal notation, never an exponent — but from ryu's
//! digits, about three times faster: the map's CSV writes millions of these.

/// Whether the shortest digits of `v` might be a tie between two candidates, which ryu breaks
/// to even and `Display` upwards (638388360119546.25: ryu `…546.2`, `Display` `…546.3`). A tie
/// needs v's exact decimal expansion to have at most 18 significant digits, ending in 5: for
/// v = M · 2^E (M odd) with E < 0 those digits are those of M · 5^−E, at least
/// 2^(bits(M) − 1) · 5^−E, so none when bits(M) − 1 + 2.32 (−E) ≥ 59.8 (10^18 < 2^59.8); an
/// integer below 2^52 is printed whole by both. Conservative: `true` sends `v` to `Display`.
fn may_tie(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mut m, mut e) = match biased {
        0 => (fraction, -1074),
        b => (fraction | (1u64 << 52), b - 1075),
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    if e >= 0 {
        return v.abs() >= (1u64 << 52) as f64;
    }
    let significant = 64 - m.leading_zeros();
    f64::from(significant) + 2.3219 * f64::from(-e) < 61.0
}

/// Appends `v` (finite) to `out` as `format!("{v}")` would (ASCII bytes).
pub fn push_display(out: &mut Vec<u8>, v: f64) {
    debug_assert!(v.is_finite());
    if may_tie(v) {
        use std::io::Write as _;
        // Writing to a `Vec` cannot fail.
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let s = buf.format_finite(v);
    let (negative, s) = match s.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, s),
    };
    // ryu writes `d.ddd`, `d.dddeX` or `deX` (also `0.000ddd` and `ddd.ddd`); gather the digits
    // and where the point goes, in one pass over the bytes (finding `e` and `.` with `str`
    // searches was a tenth of the map's formatting).
    let mut digits = [0u8; 40];
    let mut n = 0;
    let mut int_len = 0;
    let mut in_fraction = false;
    let mut exp = 0i32;
    let bytes = s.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'0'..=b'9' => {
                digits[n] = b;
                n += 1;
                if !in_fraction {
                    int_len += 1;
                }
            }
            b'.' => in_fraction = true,
            _ => {
                // `e`, then the exponent, maybe negative.
                let (sign, rest) = match bytes.get(i + 1) {
                    Some(b'-') => (-1, &bytes[i + 2..]),
                    _ => (1, &bytes[i + 1..]),
                };
                exp = sign * rest.iter().fold(0i32, |e, &d| 10 * e + i32::from(d - b'0'));
                break;
            }
        }
    }
    let mut point = int_len + exp;
    // Leading zeros move the point; trailing zeros are not printed by `Display`.
    let mut start = 0;
    while start < n && digits[start] == b'0' {
        start += 1;
        point -= 1;
    }
    while n > start && digits[n - 1] == b'0' {
        n -= 1;
    }
    if negative {
        out.push(b'-');
    }
    let digits = &digits[start..n];
    if digits.is_empty() {
        out.push(b'0');
        return;
    }
    let len = digits.len() as i32;
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-point) as usize, b'0');
        out.extend_from_slice(digits);
    } else if point >= len {
        out.extend_from_slice(digits);
        out.resize(out.len() + (point - len) as usize, b'0');
    } else {
        let (a, b) = digits.split_at(point as usize);
        out.extend_from_slice(a);
        out.push(b'.');
        out.extend_from_slice(b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_xoshiro::Xoshiro256PlusPlus;
    use rand_xoshiro::rand_core::{RngCore, SeedableRng};

    fn same(v: f64) {
        let mut s = Vec::new();
        push_display(&mut s, v);
        assert_eq!(String::from_utf8(s).unwrap(), format!("{v}"), "{v:e}");
    }

    #[test]
    fn hand_picked_values() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            20.0,
            0.5,
            0.1,
            1e-7,
            1.5e-7,
            123456.789,
            1e15,
            1e16,
            1e17,
            1.2345e21,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            0.30000000000000004,
            -11.277802606525388,
            179.99999999999997,
            2.0f64.powi(60),
            5107106880956370.0 / 8.0, // 638388360119546.25: a tie
            0.125,
            -2.5,
            1.0 / 3.0,
        ] {
            same(v);
        }
    }

    /// Two million doubles: random bit patterns (every exponent), values of the map's scales
    /// (angles, tensions, coordinates) and large values with few fractional bits (ties), each
    /// written exactly as `Display` writes it. Without [`may_tie`] the third family fails.
    #[test]
    fn random_doubles_are_written_as_display_writes_them() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for k in 0..2_000_000 {
            let bits = rng.next_u64();
            let v = match k % 3 {
                0 => f64::from_bits(bits),
                // Uniform in ±400 with 53 random bits.
                1 => (bits >> 11) as f64 / (1u64 << 53) as f64 * 800.0 - 400.0,
                // Few fractional bits: where ties between two shortest candidates live.
                _ => (bits >> 11) as f64 / (1u64 << (bits % 8)) as f64,
            };
            if v.is_finite() {
                same(v);
            }
        }
    }
}
