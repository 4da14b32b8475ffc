//! Float formatting for the run's large text outputs, written by hand because the output must be
//! byte-identical to what `format!("{v:.N}")` and `format!("{v}")` print (the files' values stay
//! what they were), and neither `ryu` (shortest digits, scientific notation) nor `itoa` offers a
//! fixed-precision mode: the fast path scales and rounds in integers, and every case it cannot
//! decide exactly (a value near a rounding tie, too large, not finite) goes to `std`'s
//! formatter. `tests` checks both against `std` on a seeded campaign of a million values.

use std::io::Write;

/// Appends `v` with `D` digits after the point (at most 9), exactly as `{v:.D$}`.
#[inline]
pub fn push_fixed<const D: usize>(out: &mut Vec<u8>, v: f64) {
    const { assert!(D <= 9) };
    let scale = 10u64.pow(D as u32);
    let s = v.abs() * scale as f64;
    // integers below 2^53 are exact and the product is within one ulp of |v|·10^D, so its
    // rounding is exact unless it lies within a few ulps of a tie (then, and for NaN, infinities
    // and huge values, std decides)
    if s.is_nan() || s >= 9.0e15 {
        return slow_fixed(out, v, D);
    }
    let floor = s as u64;
    let frac = s - floor as f64;
    if (frac - 0.5).abs() <= 4.0 * f64::EPSILON * s.max(1.0) {
        return slow_fixed(out, v, D);
    }
    let r = floor + u64::from(frac > 0.5);
    let (int, mut f) = (r / scale, r % scale);
    let mut buf = [0u8; 32];
    let mut at = buf.len();
    for _ in 0..D / 2 {
        let pair = (f % 100) as usize * 2;
        f /= 100;
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
    if D % 2 == 1 {
        at -= 1;
        buf[at] = b'0' + f as u8;
    }
    if D > 0 {
        at -= 1;
        buf[at] = b'.';
    }
    at = digits_before(&mut buf, at, int);
    if v.is_sign_negative() {
        at -= 1;
        buf[at] = b'-';
    }
    out.extend_from_slice(&buf[at..]);
}

/// "00".."99": two digits at a time.
const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
2021222324252627282930313233343536373839\
4041424344454647484950515253545556575859\
6061626364656667686970717273747576777879\
8081828384858687888990919293949596979899";

fn slow_fixed(out: &mut Vec<u8>, v: f64, d: usize) {
    let _ = write!(out, "{v:.d$}");
}

/// Appends an unsigned integer in decimal.
pub fn push_u64(out: &mut Vec<u8>, n: u64) {
    let mut digits = [0u8; 20];
    let at = digits_before(&mut digits, 20, n);
    out.extend_from_slice(&digits[at..]);
}

/// Writes the decimal digits of `n` into `buf` ending just before `end`, two at a time;
/// returns where they start.
fn digits_before(buf: &mut [u8], end: usize, mut n: u64) -> usize {
    let mut at = end;
    while n >= 100 {
        let pair = (n % 100) as usize * 2;
        n /= 100;
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
    if n >= 10 {
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[n as usize * 2..n as usize * 2 + 2]);
    } else {
        at -= 1;
        buf[at] = b'0' + n as u8;
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64, d: usize) {
        let mut out = Vec::new();
        match d {
            0 => push_fixed::<0>(&mut out, v),
            1 => push_fixed::<1>(&mut out, v),
            2 => push_fixed::<2>(&mut out, v),
            3 => push_fixed::<3>(&mut out, v),
            4 => push_fixed::<4>(&mut out, v),
            5 => push_fixed::<5>(&mut out, v),
            6 => push_fixed::<6>(&mut out, v),
            7 => push_fixed::<7>(&mut out, v),
            8 => push_fixed::<8>(&mut out, v),
            _ => push_fixed::<9>(&mut out, v),
        }
        let want = format!("{v:.d$}");
        assert_eq!(
            String::from_utf8(out).unwrap(),
            want,
            "{v:e} with {d} decimals"
        );
    }

    #[test]
    fn fixed_formatting_equals_std_on_a_million_values() {
        let mut seed = 0x5eed_u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            seed
        };
        for _ in 0..1_000_000 {
            let bits = next();
            // random magnitudes from 1e-12 to 1e12, both signs, and raw bit patterns
            let v = match bits % 4 {
                0 => f64::from_bits(next()),
                1 => {
                    let e = (next() % 25) as i32 - 12;
                    let m = (next() >> 11) as f64 / (1u64 << 53) as f64;
                    (m * 10f64.powi(e)) * if bits & 8 == 0 { 1.0 } else { -1.0 }
                }
                // dyadic values: exact ties at some precision (1/128 = 0.0078125)
                2 => (next() % 100_000) as f64 / 128.0 * if bits & 8 == 0 { 1.0 } else { -1.0 },
                _ => ((next() % 2_000_001) as f64 - 1e6) * 1e-6,
            };
            check(v, 3);
            check(v, 6);
        }
        for v in [
            0.0, -0.0, 0.5, -0.5, 1.5, 2.5, 0.0005, 0.0015, 1e-9, -1e-9, 9.0e9, 1e300,
        ] {
            for d in 0..=9 {
                check(v, d);
            }
        }
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            check(v, 6);
        }
    }

    #[test]
    fn integers_print_as_std() {
        for n in [0u64, 1, 9, 10, 99, 12345, u64::MAX] {
            let mut out = Vec::new();
            push_u64(&mut out, n);
            assert_eq!(String::from_utf8(out).unwrap(), n.to_string());
        }
    }
}
