//! Numbers as CSV text, fast: the exact text of Rust's `{}` for `f64` (the shortest digits
//! that read back as the same `f64`, in plain decimal notation, never an exponent), built from
//! `ryu`'s shortest digits instead of the standard library's formatter, and appended to one
//! buffer instead of a `String` per value.
//!
//! Why: a whole `simulate` sweep writes millions of numbers, and formatting them one `String`
//! at a time was a quarter of its profile. The output is the same byte for byte (tested against
//! `to_string` here on random and edge values, and by the snapshot suite).

/// Appends the text of `v` exactly as `format!("{v}")` writes it (`NaN`, `inf`, `-inf`, `-0`,
/// `0.000001`, `1000000000000000000000`, `0.1`).
pub fn push_f64(out: &mut String, v: f64) {
    if !v.is_finite() {
        out.push_str(if v.is_nan() {
            "NaN"
        } else if v > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    if v == 0.0 {
        out.push_str(if v.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    if may_tie(v) {
        use std::fmt::Write;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let s = buf.format_finite(v);
    let b = s.as_bytes();
    // ryu writes `ddd.ddd`, `ddd.0` or `d.ddde±x` (an exponent of at most 5 bytes at the end).
    let e = b.len().saturating_sub(5);
    let Some(k) = b[e..].iter().position(|&c| c == b'e').map(|k| e + k) else {
        out.push_str(s.strip_suffix(".0").unwrap_or(s));
        return;
    };
    let (mantissa, exp) = (&s[..k], &s[k + 1..]);
    let exp: i32 = exp.parse().unwrap_or(0);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    out.push_str(sign);
    // One digit before the point (ryu's scientific form), the rest after it, if any.
    let (int, frac) = mantissa.split_at(1);
    let frac = frac.strip_prefix('.').unwrap_or(frac);
    let digits = || int.chars().chain(frac.chars());
    let n = 1 + frac.len();
    let point = 1 + exp;
    if point <= 0 {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-point) as usize));
        out.extend(digits());
    } else if point as usize >= n {
        out.extend(digits());
        out.extend(std::iter::repeat_n('0', point as usize - n));
    } else {
        let p = point as usize;
        out.extend(digits().take(p));
        out.push('.');
        out.extend(digits().skip(p));
    }
}

/// Whether `v`'s exact decimal value could lie halfway between two shortest candidates, where
/// `ryu` rounds half to even and the standard library half up (`1690060720831323.25`: `…23.2`
/// against `…23.3`). A tie needs the exact value to have one significant digit more than the
/// shortest (at most 18); with `v = m·2⁻ᵏ`, `m` odd, the exact value has `k` decimals and at
/// least `k·log₁₀5` significant digits, so `k ≤ 25`: `v·2²⁵` is an integer. Integers below 2⁵³
/// are exact with neighbours 1 or less apart, so their shortest text is all their digits.
fn may_tie(v: f64) -> bool {
    const TWO_25: f64 = 33_554_432.0;
    const TWO_53: f64 = 9_007_199_254_740_992.0;
    let scaled = v * TWO_25;
    let integer_exact = v.fract() == 0.0 && v.abs() < TWO_53;
    !integer_exact && (!scaled.is_finite() || scaled.fract() == 0.0)
}

/// Appends one CSV record of numbers (`,` between, `\n` after): numbers never need quoting.
pub fn push_record(out: &mut String, row: &[f64]) {
    for (k, &v) in row.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_f64(out, v);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(v: f64) -> String {
        let mut s = String::new();
        push_f64(&mut s, v);
        s
    }

    #[test]
    fn edge_values_read_as_rust_writes_them() {
        let edge = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.3,
            1.5,
            100.0,
            1e15,
            1e16,
            1e17,
            1e21,
            1e22,
            1.2345e-5,
            1e-4,
            1e-5,
            1e-6,
            1e-7,
            123456789.125,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            std::f64::consts::PI,
            -2.5e-300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in edge {
            assert_eq!(text(v), v.to_string(), "{v:e}");
        }
    }

    #[test]
    fn random_bit_patterns_read_as_rust_writes_them() {
        // A xorshift over every exponent and mantissa, and values of the size a run writes.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..200_000 {
            let bits = f64::from_bits(next());
            assert_eq!(text(bits), bits.to_string(), "{bits:e}");
            let scaled = (next() as f64 / u64::MAX as f64 - 0.5) * 2e4;
            assert_eq!(text(scaled), scaled.to_string(), "{scaled:e}");
        }
    }

    #[test]
    fn ties_and_binary_round_values_read_as_rust_writes_them() {
        // 1690060720831323.25, exactly (the literal would read as too precise).
        assert_eq!(text(6_760_242_883_325_293.0 / 4.0), "1690060720831323.3");
        // Values m·2⁻ᵏ with few binary digits after the point: where the ties are.
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let m = (x >> 11) as f64;
            let k = (x % 90) as i32 - 30;
            let v = m * 2f64.powi(-k);
            assert_eq!(text(v), v.to_string(), "{v:e}");
            assert_eq!(text(-v), (-v).to_string(), "{v:e}");
        }
    }

    #[test]
    fn a_record_is_csv() {
        let mut s = String::new();
        push_record(&mut s, &[1.0, -0.5, 1e-7]);
        assert_eq!(s, "1,-0.5,0.0000001\n");
    }
}
