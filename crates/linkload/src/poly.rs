//! Small real polynomials (degree ≤ 3) on an interval: values, and exact
//! extrema from the roots of the derivative in closed form.

/// `c[0] + c[1] s + c[2] s² + c[3] s³`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cubic(pub [f64; 4]);

impl Cubic {
    /// Value at `s`.
    pub fn at(&self, s: f64) -> f64 {
        let c = &self.0;
        ((c[3] * s + c[2]) * s + c[1]) * s + c[0]
    }

    /// Real roots of the derivative `c1 + 2 c2 s + 3 c3 s²` inside `(a, b)`.
    pub fn critical_points(&self, a: f64, b: f64) -> impl Iterator<Item = f64> {
        let c = &self.0;
        quadratic_roots(3.0 * c[3], 2.0 * c[2], c[1])
            .into_iter()
            .flatten()
            .filter(move |&s| s > a && s < b)
    }

    /// The smallest and largest value on `[a, b]`, each with where it occurs:
    /// `((min, s_min), (max, s_max))`. Exact: the ends and the critical points.
    pub fn extremes(&self, a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
        let mut lo = (self.at(a), a);
        let mut hi = lo;
        for s in [b].into_iter().chain(self.critical_points(a, b)) {
            let v = self.at(s);
            if v < lo.0 {
                lo = (v, s);
            }
            if v > hi.0 {
                hi = (v, s);
            }
        }
        (lo, hi)
    }
}

/// Real roots of `a x² + b x + c` (degenerate cases included), computed
/// without cancellation.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return [None, None];
    }
    if a.abs() <= 1e-14 * scale {
        // Linear (or constant): b x + c = 0.
        return if b.abs() > 1e-14 * scale {
            [Some(-c / b), None]
        } else {
            [None, None]
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return [Some(0.0), None];
    }
    [Some(q / a), Some(c / q)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extremes_of_a_cubic_are_at_its_critical_points_or_ends() {
        // (s − 1)(s − 2)(s − 3) = s³ − 6 s² + 11 s − 6; critical points 2 ± 1/√3.
        let p = Cubic([-6.0, 11.0, -6.0, 1.0]);
        let ((lo, s_lo), (hi, s_hi)) = p.extremes(1.0, 3.0);
        let r = 1.0 / 3f64.sqrt();
        assert!((s_hi - (2.0 - r)).abs() < 1e-12 && (s_lo - (2.0 + r)).abs() < 1e-12);
        let peak = 2.0 * r * r * r;
        assert!((hi - peak).abs() < 1e-12 && (lo + peak).abs() < 1e-12);
        // On a short interval the ends win.
        let ((lo, s_lo), (hi, s_hi)) = p.extremes(0.0, 0.5);
        assert_eq!((s_lo, s_hi), (0.0, 0.5));
        assert_eq!((lo, hi), (p.at(0.0), p.at(0.5)));
    }

    #[test]
    fn quadratic_roots_are_accurate_even_when_nearly_cancelling() {
        let [r1, r2] = quadratic_roots(1.0, -1e8, 1.0);
        let (r1, r2) = (r1.expect("root"), r2.expect("root"));
        let small = r1.min(r2);
        assert!((small - 1e-8).abs() < 1e-20, "{small:e}");
        assert_eq!(quadratic_roots(0.0, 2.0, -1.0), [Some(0.5), None]);
        assert_eq!(quadratic_roots(1.0, 0.0, 1.0), [None, None]);
    }
}
