//! Float formatting for the run's large text outputs, written by hand because the output must be
//! byte-identical to what `format!("{v:.N}")` and `format!("{v}")` print (the files' values stay
//! what they were), and neither `ryu` (shortest digits, scientific notation) nor `itoa` offers a
//! fixed-precision mode: the fast path scales and rounds in integers, and every case it cannot
//! decide exactly (a value near a rounding tie, too large, not finite) goes to `std`'s
//! formatter. `tests` checks both against `std` on a seeded campaign of a million values.

use std::io::Write;

const POW10: [f64; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];

/// Appends `v` with `decimals` digits after the point (at most 9), exactly as `{v:.decimals$}`.
pub fn push_fixed(out: &mut Vec<u8>, v: f64, decimals: usize) {
    let d = decimals.min(9);
    let a = v.abs();
    let s = a * POW10[d];
    // integers below 2^53 are exact; the product is within one ulp of a·10^d, so its rounding
    // is exact unless it lies within a few ulps of a tie
    if !(s.is_finite() && s < 9.0e15) {
        return slow_fixed(out, v, d);
    }
    let floor = s.floor();
    let frac = s - floor;
    let ulp = f64::EPSILON * s.max(1.0);
    if (frac - 0.5).abs() <= 4.0 * ulp {
        return slow_fixed(out, v, d);
    }
    let r = if frac > 0.5 { floor + 1.0 } else { floor } as u64;
    if v.is_sign_negative() {
        out.push(b'-');
    }
    let scale = POW10[d] as u64;
    push_u64(out, r / scale);
    if d > 0 {
        out.push(b'.');
        let mut frac_digits = [b'0'; 9];
        let mut f = r % scale;
        for slot in frac_digits[..d].iter_mut().rev() {
            *slot = b'0' + (f % 10) as u8;
            f /= 10;
        }
        out.extend_from_slice(&frac_digits[..d]);
    }
}

fn slow_fixed(out: &mut Vec<u8>, v: f64, d: usize) {
    let _ = write!(out, "{v:.d$}");
}

/// Appends an unsigned integer in decimal.
pub fn push_u64(out: &mut Vec<u8>, mut n: u64) {
    let mut digits = [0u8; 20];
    let mut at = digits.len();
    loop {
        at -= 1;
        digits[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&digits[at..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64, d: usize) {
        let mut out = Vec::new();
        push_fixed(&mut out, v, d);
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
