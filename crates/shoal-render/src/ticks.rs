//! Round numbers for axis ticks and scale bars, and their labels.

/// The largest of 1, 2, 5 x 10^k that is <= `x` (for `x` > 0); 1 for non-positive or
/// non-finite input.
pub fn nice_floor(x: f32) -> f32 {
    if !(x > 0.0 && x.is_finite()) {
        return 1.0;
    }
    let k = x.log10().floor() as i32;
    let m = x / pow10(k, 1.0);
    // Tolerance: log10 round-trip can leave m at 4.9999995 for x = 5 * 10^k.
    let f = if m >= 5.0 - 1e-4 {
        5.0
    } else if m >= 2.0 - 1e-4 {
        2.0
    } else {
        1.0
    };
    pow10(k, f)
}

/// f * 10^k rounded once, so 0.05 is the float nearest 0.05 (tick labels compare equal).
fn pow10(k: i32, f: f32) -> f32 {
    (f as f64 * 10f64.powi(k)) as f32
}

/// A round tick step giving about `target` intervals over `span`.
pub fn nice_step(span: f32, target: u32) -> f32 {
    let raw = span / target.max(1) as f32;
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    // Round to the nearest of 1, 2, 5 rather than down, so the count stays near `target`.
    let k = raw.log10().floor() as i32;
    let m = raw / pow10(k, 1.0);
    let f = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    pow10(k, f)
}

/// Multiples of `step` inside [lo, hi].
pub fn ticks(lo: f32, hi: f32, step: f32) -> Vec<f32> {
    let ordered = lo <= hi && lo.is_finite() && hi.is_finite();
    if !ordered || step.is_nan() || step <= 0.0 {
        return Vec::new();
    }
    let first = (lo / step - 1e-4).ceil() as i64;
    let last = (hi / step + 1e-4).floor() as i64;
    (first..=last.min(first + 1000))
        .map(|k| (k as f64 * step as f64) as f32)
        .collect()
}

/// A label for `v` with just enough decimals for ticks `step` apart ("-2", "0.5", "0.25").
pub fn label(v: f32, step: f32) -> String {
    let decimals = if step >= 1.0 || step <= 0.0 {
        0
    } else {
        (-(step.log10()).floor() as usize + 1).min(6)
    };
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_floor(3.7), 2.0);
        assert_eq!(nice_floor(5.0), 5.0);
        assert_eq!(nice_floor(0.09), 0.05);
        assert_eq!(nice_step(20.0, 5), 5.0);
        assert_eq!(nice_step(1.0, 10), 0.1);
        assert_eq!(ticks(-1.2, 2.1, 1.0), vec![-1.0, 0.0, 1.0, 2.0]);
        assert_eq!(label(-0.0, 1.0), "0");
        assert_eq!(label(2.5, 0.5), "2.5");
        assert_eq!(label(0.25, 0.05), "0.25");
        assert_eq!(label(10.0, 5.0), "10");
    }
}
