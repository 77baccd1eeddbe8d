//! Cross-section shapes of link bodies and their geometric properties.
//!
//! Every shape is described in the section axes (v, w) of SPEC §2: `h` is the
//! extent along v (the "vertical" principal axis), `b` the extent along w.
//! All shapes here are doubly symmetric, so v and w are principal axes through
//! the centroid.

use crate::error::{ModelError, positive};

/// The shape of a link's cross-section, dimensions in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Solid rectangle: `h` along v, `b` along w (m).
    Rectangle {
        /// Extent along v, m.
        h: f64,
        /// Extent along w, m.
        b: f64,
    },
    /// Hollow rectangle (box section) of uniform wall thickness `t` (m).
    HollowRectangle {
        /// Outer extent along v, m.
        h: f64,
        /// Outer extent along w, m.
        b: f64,
        /// Wall thickness, m; `2t` must be less than both `h` and `b`.
        t: f64,
    },
    /// Solid circle of diameter `d` (m).
    Circle {
        /// Diameter, m.
        d: f64,
    },
    /// Circular tube of outer diameter `d` and wall thickness `t` (m).
    Tube {
        /// Outer diameter, m.
        d: f64,
        /// Wall thickness, m; `2t` must be less than `d`.
        t: f64,
    },
}

impl Shape {
    /// Checks that the dimensions describe a real section. Error paths are
    /// relative to the section table (`h`, `t`, …).
    pub fn validate(&self) -> Result<(), ModelError> {
        match *self {
            Shape::Rectangle { h, b } => {
                positive("h", h, "m")?;
                positive("b", b, "m")?;
            }
            Shape::HollowRectangle { h, b, t } => {
                positive("h", h, "m")?;
                positive("b", b, "m")?;
                positive("t", t, "m")?;
                if 2.0 * t >= h.min(b) {
                    return Err(ModelError::new(
                        "t",
                        format!(
                            "wall thickness {t} m leaves no hollow in a {h} m × {b} m box \
                             (2t must be less than both h and b); use shape = \"rectangle\" \
                             for a solid section"
                        ),
                    ));
                }
            }
            Shape::Circle { d } => {
                positive("d", d, "m")?;
            }
            Shape::Tube { d, t } => {
                positive("d", d, "m")?;
                positive("t", t, "m")?;
                if 2.0 * t >= d {
                    return Err(ModelError::new(
                        "t",
                        format!(
                            "wall thickness {t} m leaves no bore in a tube of outer diameter \
                             {d} m (2t must be less than d); use shape = \"circle\" for a \
                             solid bar"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The shape's name as written in model files.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Rectangle { .. } => "rectangle",
            Shape::HollowRectangle { .. } => "hollow_rectangle",
            Shape::Circle { .. } => "circle",
            Shape::Tube { .. } => "tube",
        }
    }

    /// Area of the section, m².
    pub fn area(&self) -> f64 {
        match *self {
            Shape::Rectangle { h, b } => h * b,
            Shape::HollowRectangle { h, b, t } => h * b - (h - 2.0 * t) * (b - 2.0 * t),
            Shape::Circle { d } => std::f64::consts::PI * d * d / 4.0,
            Shape::Tube { d, t } => {
                let di = d - 2.0 * t;
                std::f64::consts::PI * (d * d - di * di) / 4.0
            }
        }
    }

    /// Second moment of area about the v axis, `I_v = ∫ w² dA`, m⁴.
    pub fn second_moment_v(&self) -> f64 {
        match *self {
            Shape::Rectangle { h, b } => h * b.powi(3) / 12.0,
            Shape::HollowRectangle { h, b, t } => {
                (h * b.powi(3) - (h - 2.0 * t) * (b - 2.0 * t).powi(3)) / 12.0
            }
            Shape::Circle { .. } | Shape::Tube { .. } => self.round_second_moment(),
        }
    }

    /// Second moment of area about the w axis, `I_w = ∫ v² dA`, m⁴.
    pub fn second_moment_w(&self) -> f64 {
        match *self {
            Shape::Rectangle { h, b } => b * h.powi(3) / 12.0,
            Shape::HollowRectangle { h, b, t } => {
                (b * h.powi(3) - (b - 2.0 * t) * (h - 2.0 * t).powi(3)) / 12.0
            }
            Shape::Circle { .. } | Shape::Tube { .. } => self.round_second_moment(),
        }
    }

    fn round_second_moment(&self) -> f64 {
        let (d, di) = match *self {
            Shape::Circle { d } => (d, 0.0),
            Shape::Tube { d, t } => (d, d - 2.0 * t),
            _ => unreachable!("only round shapes"),
        };
        std::f64::consts::PI * (d.powi(4) - di.powi(4)) / 64.0
    }

    /// Squared radius of gyration about v, `k_v² = ∫ w² dA / A`, m².
    ///
    /// This is a property of the shape alone; with an area override the
    /// slice inertia is still `μ k_v²` (SPEC §4).
    pub fn gyration_sq_v(&self) -> f64 {
        self.second_moment_v() / self.area()
    }

    /// Squared radius of gyration about w, `k_w² = ∫ v² dA / A`, m².
    pub fn gyration_sq_w(&self) -> f64 {
        self.second_moment_w() / self.area()
    }

    /// Outer extents `(along v, along w)`, m: what a drawing of the section spans.
    pub fn extents(&self) -> (f64, f64) {
        match *self {
            Shape::Rectangle { h, b } | Shape::HollowRectangle { h, b, .. } => (h, b),
            Shape::Circle { d } | Shape::Tube { d, .. } => (d, d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
    }

    #[test]
    fn rectangle_matches_textbook_formulas() {
        let s = Shape::Rectangle { h: 0.12, b: 0.10 };
        assert!(close(s.area(), 0.012));
        assert!(close(s.gyration_sq_v(), 0.10 * 0.10 / 12.0));
        assert!(close(s.gyration_sq_w(), 0.12 * 0.12 / 12.0));
    }

    #[test]
    fn hollow_rectangle_is_outer_minus_inner() {
        let s = Shape::HollowRectangle {
            h: 0.1,
            b: 0.06,
            t: 0.005,
        };
        let outer = Shape::Rectangle { h: 0.1, b: 0.06 };
        let inner = Shape::Rectangle { h: 0.09, b: 0.05 };
        assert!(close(s.area(), outer.area() - inner.area()));
        assert!(close(
            s.second_moment_v(),
            outer.second_moment_v() - inner.second_moment_v()
        ));
        assert!(close(
            s.second_moment_w(),
            outer.second_moment_w() - inner.second_moment_w()
        ));
    }

    #[test]
    fn round_sections_match_textbook_formulas() {
        let c = Shape::Circle { d: 0.08 };
        assert!(close(c.area(), PI * 0.0016));
        assert!(close(c.gyration_sq_v(), 0.08 * 0.08 / 16.0));
        let t = Shape::Tube { d: 0.08, t: 0.01 };
        assert!(close(t.area(), PI * (0.0064 - 0.0036) / 4.0));
        assert!(close(t.gyration_sq_w(), (0.0064 + 0.0036) / 16.0));
    }

    #[test]
    fn impossible_dimensions_are_rejected_with_the_key() {
        let bad = [
            (Shape::Rectangle { h: -0.1, b: 0.1 }, "h"),
            (
                Shape::Rectangle {
                    h: 0.1,
                    b: f64::NAN,
                },
                "b",
            ),
            (
                Shape::HollowRectangle {
                    h: 0.1,
                    b: 0.1,
                    t: 0.05,
                },
                "t",
            ),
            (Shape::Circle { d: 0.0 }, "d"),
            (Shape::Tube { d: 0.1, t: 0.06 }, "t"),
        ];
        for (shape, key) in bad {
            let err = shape.validate().expect_err("must be rejected");
            assert_eq!(err.path, key, "{shape:?}: {err}");
        }
    }
}
