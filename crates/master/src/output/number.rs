//! Numbers as the CSV has always written them, without `core::fmt`.
//!
//! The CSV's text is part of what the project keeps (tests/demo.rs compares
//! the case studies byte for byte): integral values below 1e15 as integers
//! (`314`, `0`, `-2`), everything else as Rust's `{:?}` writes an `f64`,
//! the shortest decimal that reads back to the same bits, in plain notation
//! for 1e-4 <= |x| < 1e16 and as `1.25e-12` outside.
//!
//! `{:?}` through `core::fmt` costs about 55 ns per value here. zmij
//! (already in the build through serde_json) finds the same shortest digits
//! in about 15 ns and lays them out the same way in that range; two things
//! differ and are handled:
//!
//! * its exponential form (`1e+16`, `1.5e-5` written as `0.000015`):
//!   outside the plain range the mantissa and exponent are rewritten;
//! * a value exactly halfway between two shortest candidates (possible only
//!   for values with few significant bits, e.g. 868659195914301.25): zmij
//!   rounds the tie to even, core to the larger digit. Such values are
//!   detected exactly (a power-of-two test on the mantissa, see
//!   [`may_be_tie`]) and formatted by `core::fmt`.
//!
//! The unit tests compare both paths with `{:?}` on millions of values,
//! ties included.

/// Append `x` as the CSV writes a value: integral values below 1e15 as an
/// integer, the rest as [`push_debug`].
pub(crate) fn push_value(out: &mut Vec<u8>, x: f64) {
    // Below 1e15 the cast truncates exactly, so this is `x == x.trunc()`
    // without the libm call (trunc is an instruction only from SSE4.1 on).
    if x.abs() < 1e15 && (x as i64) as f64 == x {
        let mut b = itoa::Buffer::new();
        push_short(out, b.format(x as i64).as_bytes());
    } else {
        push_debug(out, x);
    }
}

/// Append exactly what `format!("{x:?}")` gives.
pub(crate) fn push_debug(out: &mut Vec<u8>, x: f64) {
    if !x.is_finite() || x == 0.0 {
        push_core(out, x);
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    let abs = x.abs();
    if (1e-4..1e16).contains(&abs) {
        // Plain notation: zmij's layout is core's (digits, '.', digits;
        // integral values end in ".0"), except for ties. A tie needs the
        // lowest set bit at 2^(-frac - 1) with 1 <= frac <= 21 digits after
        // the point (17 significant digits and at most 4 zeros before
        // them): values with more bits than that, most of a run's, skip
        // the search for the point.
        if !(-22..=-2).contains(&lowest_bit_exponent(x)) {
            push_short(out, text);
            return;
        }
        if let Some(dot) = text.iter().position(|&c| c == b'.') {
            let frac = text.len() - dot - 1;
            let integral = frac == 1 && text[dot + 1] == b'0';
            // The last digit's decimal exponent: -frac, or 0 for "123.0"
            // (an integral value below 1e16 cannot be a tie: its shortest
            // form is the integer itself).
            if !integral && may_be_tie(x, -(frac as i32)) {
                push_core(out, x);
                return;
            }
        }
        push_short(out, text);
        return;
    }
    // Exponential: zmij writes "d.ddde-7" / "de+16" and, from 1e-5 to
    // 1e-4, "0.0000ddd"; core "d.ddde-7", "de16", "d.dde-5".
    let Some(e) = text.iter().position(|&c| c == b'e') else {
        push_small_exponential(out, x, text);
        return;
    };
    let mantissa = &text[..e];
    let digits_after_point = mantissa.iter().position(|&c| c == b'.').map_or(0, |p| mantissa.len() - p - 1);
    let (negative, magnitude) = match text[e + 1] {
        b'-' => (true, &text[e + 2..]),
        b'+' => (false, &text[e + 2..]),
        _ => (false, &text[e + 1..]),
    };
    let mut exponent: i32 = 0;
    for &d in magnitude {
        exponent = exponent * 10 + i32::from(d - b'0');
    }
    if negative {
        exponent = -exponent;
    }
    if may_be_tie(x, exponent - digits_after_point as i32) {
        push_core(out, x);
        return;
    }
    out.extend_from_slice(mantissa);
    out.push(b'e');
    let mut b = itoa::Buffer::new();
    out.extend_from_slice(b.format(exponent).as_bytes());
}

/// "[-]0.0000ddd" (1e-5 <= |x| < 1e-4) as core's "[-]d.dde-5".
fn push_small_exponential(out: &mut Vec<u8>, x: f64, text: &[u8]) {
    let (sign, plain) = if text[0] == b'-' { (&b"-"[..], &text[1..]) } else { (&b""[..], text) };
    let Some(rest) = plain.strip_prefix(b"0.") else {
        push_core(out, x);
        return;
    };
    let zeros = rest.iter().take_while(|&&c| c == b'0').count();
    let digits = &rest[zeros..];
    let exponent = -(zeros as i32) - 1;
    if digits.is_empty() || may_be_tie(x, exponent - (digits.len() as i32 - 1)) {
        push_core(out, x);
        return;
    }
    out.extend_from_slice(sign);
    out.push(digits[0]);
    if digits.len() > 1 {
        out.push(b'.');
        out.extend_from_slice(&digits[1..]);
    }
    out.push(b'e');
    let mut b = itoa::Buffer::new();
    out.extend_from_slice(b.format(exponent).as_bytes());
}

/// `out.extend_from_slice(s)` for the few bytes of one number, inlined:
/// the call to memcpy that extend_from_slice makes cost as much as the
/// digits themselves (about 10 ns a value). Two overlapping moves of 16, 8,
/// 4 or 1 bytes cover any length up to 32.
#[inline(always)]
fn push_short(out: &mut Vec<u8>, s: &[u8]) {
    let n = s.len();
    if n > 32 {
        out.extend_from_slice(s);
        return;
    }
    out.reserve(32);
    // SAFETY: `out` has room for 32 more bytes; every read is inside `s`
    // (the two moves of each size start at 0 and at n - size, both >= 0
    // because n >= size in that branch), every write inside the room; the
    // new length covers exactly the n bytes written.
    unsafe {
        let src = s.as_ptr();
        let dst = out.as_mut_ptr().add(out.len());
        if n >= 16 {
            dst.cast::<[u8; 16]>().write_unaligned(src.cast::<[u8; 16]>().read_unaligned());
            dst.add(n - 16).cast::<[u8; 16]>().write_unaligned(src.add(n - 16).cast::<[u8; 16]>().read_unaligned());
        } else if n >= 8 {
            dst.cast::<[u8; 8]>().write_unaligned(src.cast::<[u8; 8]>().read_unaligned());
            dst.add(n - 8).cast::<[u8; 8]>().write_unaligned(src.add(n - 8).cast::<[u8; 8]>().read_unaligned());
        } else if n >= 4 {
            dst.cast::<[u8; 4]>().write_unaligned(src.cast::<[u8; 4]>().read_unaligned());
            dst.add(n - 4).cast::<[u8; 4]>().write_unaligned(src.add(n - 4).cast::<[u8; 4]>().read_unaligned());
        } else {
            for k in 0..n {
                *dst.add(k) = *src.add(k);
            }
        }
        out.set_len(out.len() + n);
    }
}

fn push_core(out: &mut Vec<u8>, x: f64) {
    use std::io::Write as _;
    // Writing into a Vec cannot fail.
    let _ = write!(out, "{x:?}");
}

/// Could `x` lie exactly halfway between two decimals whose last digit has
/// the decimal exponent `k`? With x = m 2^e (m odd) and the halfway point
/// (2D + 1) 10^k / 2, equality needs the powers of two to match:
/// e = k - 1 (the odd parts, m and (2D + 1) 5^k, must then be equal as
/// well; not checked: the few values that pass go the slow, exact way).
fn may_be_tie(x: f64, k: i32) -> bool {
    lowest_bit_exponent(x) == k - 1
}

/// e where x = m 2^e with m odd (x finite and not zero).
fn lowest_bit_exponent(x: f64) -> i32 {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 { (fraction, -1074) } else { (fraction | (1u64 << 52), biased - 1075) };
    e + m.trailing_zeros() as i32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn debug(x: f64) -> String {
        let mut v = Vec::new();
        push_debug(&mut v, x);
        String::from_utf8(v).unwrap()
    }

    fn value(x: f64) -> String {
        let mut v = Vec::new();
        push_value(&mut v, x);
        String::from_utf8(v).unwrap()
    }

    /// xorshift64: bit patterns and values of every magnitude.
    fn samples(n: usize, mut seed: u64) -> impl Iterator<Item = f64> {
        (0..n).map(move |k| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            match k % 4 {
                0 => f64::from_bits(seed),
                // Uniform mantissas over 1e-24 .. 1e24.
                1 => (seed >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((k % 48) as i32 - 24),
                // Few significant bits: where ties live.
                2 => ((seed >> 40) as f64) * 2f64.powi((k % 80) as i32 - 60),
                // Values like the plant's: 314 +- small.
                _ => 314.0 + ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-3,
            }
        })
    }

    #[test]
    fn debug_form_is_cores_on_millions_of_values() {
        for x in samples(2_000_000, 0x9E37_79B9_7F4A_7C15) {
            assert_eq!(debug(x), format!("{x:?}"), "bits {:#x}", x.to_bits());
        }
    }

    #[test]
    fn ties_and_edges_are_cores() {
        for x in [
            // 868659195914301.25 (exact; clippy reads the literal as too precise).
            868659195914301.0 + 0.25,
            0.5,
            0.125,
            1e-4,
            9.999999999999999e-5,
            1e16,
            9999999999999998.0,
            1e15 + 0.5,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -0.0,
            0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.25e-12,
            0.1 + 0.2,
            123456789012345.67,
        ] {
            assert_eq!(debug(x), format!("{x:?}"), "{x:e}");
        }
        // Halfway cases with few significant bits, at every scale.
        for odd in (1u64..2000).step_by(2) {
            for p in -70..70 {
                let x = odd as f64 * 2f64.powi(p) * 5f64.powi(p.rem_euclid(7));
                assert_eq!(debug(x), format!("{x:?}"), "{x:e}");
                assert_eq!(debug(-x), format!("{:?}", -x), "{x:e}");
            }
        }
    }

    /// push_value against its definition (integral below 1e15: the
    /// integer; else `{:?}`), on the samples, integers of every size, and
    /// appended after text of every length (the inlined copy's cases).
    #[test]
    fn values_are_their_definition_on_millions_of_values() {
        let integers = (0..200_000).map(|k: i64| ((k * 7919) % 4_000_000_000_000_000 - 2_000_000_000_000_000) as f64);
        let fractions = (0..2000).map(|k| k as f64 * 0.5 - 500.0);
        let mut line = Vec::new();
        for (k, x) in samples(1_000_000, 0x2545_F491_4F6C_DD1D).chain(integers).chain(fractions).enumerate() {
            let want = if x == x.trunc() && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") };
            assert_eq!(value(x), want, "bits {:#x}", x.to_bits());
            line.clear();
            line.extend(std::iter::repeat_n(b'a', k % 37));
            push_value(&mut line, x);
            assert_eq!(&line[k % 37..], want.as_bytes(), "after {} bytes", k % 37);
        }
    }

    #[test]
    fn values_are_integers_below_1e15() {
        assert_eq!(value(314.0), "314");
        assert_eq!(value(-2.0), "-2");
        assert_eq!(value(0.0), "0");
        assert_eq!(value(-0.0), "0");
        assert_eq!(value(1e15), "1000000000000000.0");
        assert_eq!(value(313.99999999999994), "313.99999999999994");
        assert_eq!(value(f64::NAN), "NaN");
    }
}
