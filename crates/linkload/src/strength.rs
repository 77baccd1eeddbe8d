//! The worst case of the cycle for strength: per link, the extremes of the
//! internal forces along its length (exact, between the sampled sections
//! too) and of the stresses and safety factor; per joint, the extremes of the
//! actuator effort.

use crate::internal::InternalComponent;
use crate::kinematics::Workspace;
use crate::model::Robot;
use crate::stress::{SectionProperties, Stresses};

/// A peak of a quantity along a link at one instant of the cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The value, in the quantity's unit.
    pub value: f64,
    /// Arclength from the centerline start, m (0 for joint efforts).
    pub s: f64,
    /// Instant, s.
    pub t: f64,
    /// Step k.
    pub step: usize,
}

/// The smallest and largest value of a quantity over the cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakRange {
    /// Smallest (most negative) value.
    pub min: Peak,
    /// Largest value.
    pub max: Peak,
}

impl PeakRange {
    fn empty() -> PeakRange {
        let none = |value| Peak {
            value,
            s: 0.0,
            t: 0.0,
            step: 0,
        };
        PeakRange {
            min: none(f64::INFINITY),
            max: none(f64::NEG_INFINITY),
        }
    }

    fn offer_min(&mut self, p: Peak) {
        if p.value < self.min.value {
            self.min = p;
        }
    }

    fn offer_max(&mut self, p: Peak) {
        if p.value > self.max.value {
            self.max = p;
        }
    }
}

/// The worst values of one link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkStrength {
    /// Extremes of N, Qv, Qw, T, Mv, Mw (in [`InternalComponent::ALL`] order).
    pub internal: [PeakRange; 6],
    /// Largest equivalent stress, Pa.
    pub sigma_eq: Peak,
    /// Smallest safety factor against yield (infinite without a yield
    /// strength or without stress).
    pub safety: Peak,
}

/// Strength extremes of every link and joint over the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthEnvelope {
    links: Vec<LinkStrength>,
    efforts: Vec<PeakRange>,
    sections: Vec<SectionProperties>,
    yields: Vec<Option<f64>>,
    sampled: usize,
}

/// Uniform samples per piece scanned for the largest equivalent stress
/// before refining it (σ_eq is not a polynomial in s).
const STRESS_SCAN: usize = 16;

impl StrengthEnvelope {
    /// An envelope for `robot`, with `sections` sampled sections per link,
    /// that has seen no sample yet.
    pub fn new(robot: &Robot, sections: usize) -> StrengthEnvelope {
        let empty = PeakRange::empty();
        let none = |value| Peak {
            value,
            s: 0.0,
            t: 0.0,
            step: 0,
        };
        StrengthEnvelope {
            links: vec![
                LinkStrength {
                    internal: [empty; 6],
                    sigma_eq: none(f64::NEG_INFINITY),
                    safety: none(f64::INFINITY),
                };
                robot.dof()
            ],
            efforts: vec![empty; robot.dof()],
            sections: robot
                .links()
                .iter()
                .map(|l| SectionProperties::new(&l.body.shape))
                .collect(),
            yields: robot
                .links()
                .iter()
                .map(|l| l.body.material.yield_strength)
                .collect(),
            sampled: sections,
        }
    }

    /// Takes in the internal forces and joint reactions in `ws` at step
    /// `step`, instant `t` (s).
    pub fn update(&mut self, ws: &Workspace, step: usize, t: f64) {
        for (i, (link, internal)) in self.links.iter_mut().zip(&ws.internal.links).enumerate() {
            for c in InternalComponent::ALL {
                let ((lo, s_lo), (hi, s_hi)) = internal.extremes(c);
                let range = &mut link.internal[c.index()];
                range.offer_min(Peak {
                    value: lo,
                    s: s_lo,
                    t,
                    step,
                });
                range.offer_max(Peak {
                    value: hi,
                    s: s_hi,
                    t,
                    step,
                });
            }
            let (sigma_eq, s) = worst_stress(&self.sections[i], internal, self.sampled);
            if sigma_eq > link.sigma_eq.value {
                link.sigma_eq = Peak {
                    value: sigma_eq,
                    s,
                    t,
                    step,
                };
            }
            let safety = safety_factor(self.yields[i], sigma_eq);
            if safety < link.safety.value {
                link.safety = Peak {
                    value: safety,
                    s,
                    t,
                    step,
                };
            }
        }
        for (range, reaction) in self.efforts.iter_mut().zip(&ws.internal.joints) {
            let p = Peak {
                value: reaction.effort,
                s: 0.0,
                t,
                step,
            };
            range.offer_min(p);
            range.offer_max(p);
        }
    }

    /// The worst values of link `i` (from 0).
    pub fn link(&self, i: usize) -> &LinkStrength {
        &self.links[i]
    }

    /// The extremes of the effort of joint `i` (from 0), N·m or N.
    pub fn effort(&self, i: usize) -> &PeakRange {
        &self.efforts[i]
    }

    /// The smallest safety factor of the arm: (link index from 0, peak), or
    /// `None` when no link has a yield strength.
    pub fn min_safety(&self) -> Option<(usize, Peak)> {
        self.links
            .iter()
            .enumerate()
            .filter(|(i, _)| self.yields[*i].is_some())
            .map(|(i, l)| (i, l.safety))
            .min_by(|a, b| a.1.value.total_cmp(&b.1.value))
    }
}

/// Safety factor `yield / σ_eq`; infinite without a yield strength or
/// without stress.
pub fn safety_factor(yield_strength: Option<f64>, sigma_eq: f64) -> f64 {
    match yield_strength {
        Some(y) if sigma_eq > 0.0 => y / sigma_eq,
        _ => f64::INFINITY,
    }
}

/// The stresses at arclength `s` of a link.
pub fn stresses_at(
    section: &SectionProperties,
    internal: &crate::internal::LinkInternal,
    s: f64,
    yield_strength: Option<f64>,
) -> Stresses {
    crate::stress::stresses(
        section,
        &internal.at(s).into(),
        yield_strength.unwrap_or(f64::INFINITY),
    )
}

/// The largest equivalent stress along a link (Pa) and where (m).
///
/// σ_eq(s) combines absolute values and a square root of the internal
/// forces, so it is not a polynomial: the `sections` sampled sections are
/// candidates, and each piece is scanned at its ends, at the critical points
/// of every internal force and at [`STRESS_SCAN`] uniform points; the best
/// candidate of each piece is refined by golden-section search on its
/// neighbourhood.
pub fn worst_stress(
    section: &SectionProperties,
    internal: &crate::internal::LinkInternal,
    sections: usize,
) -> (f64, f64) {
    let mut best = (f64::NEG_INFINITY, 0.0);
    // The sampled sections themselves, as the per-section outputs evaluate
    // them: the worst found is never below theirs.
    let length = internal.pieces.last().map_or(0.0, |p| p.s1);
    for j in 0..sections.max(2) {
        let s = crate::loads::section_s(length, sections.max(2), j);
        let v = crate::stress::stresses(section, &internal.at(s).into(), f64::INFINITY).sigma_eq;
        if v > best.0 {
            best = (v, s);
        }
    }
    for piece in &internal.pieces {
        let f =
            |s: f64| crate::stress::stresses(section, &piece.at(s).into(), f64::INFINITY).sigma_eq;
        let (a, b) = (piece.s0, piece.s1);
        let mut local = (f(a), a);
        let consider = |s: f64, local: &mut (f64, f64)| {
            let v = f(s);
            if v > local.0 {
                *local = (v, s);
            }
        };
        consider(b, &mut local);
        for c in InternalComponent::ALL {
            for s in piece.polynomial(c).critical_points(a, b) {
                consider(s, &mut local);
            }
        }
        let h = (b - a) / STRESS_SCAN as f64;
        for k in 1..STRESS_SCAN {
            consider(a + h * k as f64, &mut local);
        }
        // Golden-section refinement on the bracket around the best candidate.
        let (mut lo, mut hi) = ((local.1 - h).max(a), (local.1 + h).min(b));
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            if hi - lo <= 1e-12 * (b - a).max(1e-300) {
                break;
            }
            let x1 = hi - ratio * (hi - lo);
            let x2 = lo + ratio * (hi - lo);
            if f(x1) >= f(x2) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        consider(0.5 * (lo + hi), &mut local);
        if local.0 > best.0 {
            best = local;
        }
    }
    best
}
