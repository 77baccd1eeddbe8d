//! The search for the largest equivalent stress along a link
//! ([`worst_stress`]) and the strength envelope built on it:
//!
//! - on random arms and on random polynomial pieces, the value returned is
//!   σ_eq recomputed at the returned s, is not below a dense sampling of the
//!   pieces by more than [`STRESS_TOLERANCE`], and agrees with an independent
//!   brute-force maximizer (grid, then golden-section search around the best
//!   grid points);
//! - pieces solvable by hand: an interior maximum at a critical point of a
//!   cubic moment, one between critical points (a normal force and a moment
//!   peaking at opposite ends), maxima at an end, at a concentrated mass;
//! - [`StrengthEnvelope::update`], which skips the exact search for instants
//!   that cannot beat the cycle's worst, gives the fold of [`worst_stress`]
//!   over every sample (largest σ_eq, earliest step on ties), through
//!   [`run_cycle`] too, and also when an instant is one ulp worse than the
//!   worst so far.
//!
//! Two hand cases pin behaviour a search can get wrong: a higher second peak
//! between the same cuts (where a force changes sign), and a tie between a
//! piece's end and a point inside it (the smaller s is reported).
//!
//! Round-off: every value is compared with σ_eq evaluated by the library's
//! own `Piece::at` and `stress::stresses`, so the only differences beyond the
//! search's tolerance come from evaluating the polynomials at different
//! points. Horner's rule on a cubic errs by at most γ₆ ≈ 6.7e-16 of
//! Σ|cᵢ||s|ⁱ (Higham, *Accuracy and Stability of Numerical Algorithms*,
//! §5.1), and σ_eq is a seminorm of the six forces, so its error is at most
//! σ_eq of the forces' errors: γ₆ times σ_eq of the term magnitudes
//! ([`round_off_scale`]), plus the ten or so roundings of `stresses`. Two
//! such evaluations differ by under 4e-15 of that scale; [`ROUND_OFF`] is
//! 1e-14 of it.

mod common;

use common::{dh, evaluate, link, random_arm, seeded, shape};
use linkload::internal::{LinkInternal, Piece, SectionWrench};
use linkload::strength::{Peak, STRESS_TOLERANCE, StrengthEnvelope, safety_factor, worst_stress};
use linkload::stress::{SectionProperties, stresses};
use linkload::{
    Cycle, JointType, Mat3, Model, PointMass, Robot, Shape, VAxis, Vec3, Workspace, run_cycle,
};
use proptest::prelude::*;

/// Round-off allowance, relative to [`round_off_scale`] (see the module
/// documentation).
const ROUND_OFF: f64 = 1e-14;

/// Intervals per piece of the dense sampling (its points include both ends).
const DENSE: usize = 2000;

/// Grid maxima refined by golden-section search, per piece.
const REFINED: usize = 6;

/// σ_eq of six internal forces, Pa.
fn sigma_eq(section: &SectionProperties, w: SectionWrench) -> f64 {
    stresses(section, &w.into(), f64::INFINITY).sigma_eq
}

/// σ_eq of the magnitudes of the polynomial terms of `piece` at its far
/// end: the scale of the round-off of σ_eq anywhere on it.
fn round_off_scale(section: &SectionProperties, piece: &Piece) -> f64 {
    let x = piece.s0.abs().max(piece.s1.abs());
    let (f, m) = (&piece.force, &piece.moment);
    let force = f[0].abs() + (f[1].abs() + f[2].abs() * x) * x;
    let moment = m[0].abs() + (m[1].abs() + (m[2].abs() + m[3].abs() * x) * x) * x;
    sigma_eq(section, SectionWrench { force, moment })
}

/// Point k of the dense grid of `piece`, k = 0..=DENSE, ends exact.
fn grid(piece: &Piece, k: usize) -> f64 {
    if k == DENSE {
        piece.s1
    } else {
        piece.s0 + (piece.s1 - piece.s0) * (k as f64 / DENSE as f64)
    }
}

/// What the brute force finds on one piece.
struct BruteForce {
    /// The largest σ_eq of the dense grid, Pa.
    dense: f64,
    /// The largest σ_eq evaluated at all, Pa, and where, m.
    best: (f64, f64),
}

fn offer(best: &mut (f64, f64), value: f64, s: f64) {
    if value > best.0 {
        *best = (value, s);
    }
}

/// The largest σ_eq on `piece` without [`worst_stress`]'s bounds: the dense
/// grid, then a golden-section search over the two grid steps around each
/// of the [`REFINED`] best local maxima of the grid. The maxima of σ_eq are
/// smooth or at an end (its kinks, where a force changes sign, are convex),
/// and forces of degree ≤ 3 cannot hide a peak between two grid points, so
/// the search converges on the largest value to round-off.
fn brute_force(section: &SectionProperties, piece: &Piece) -> BruteForce {
    let f = |s: f64| sigma_eq(section, piece.at(s));
    let values: Vec<f64> = (0..=DENSE).map(|k| f(grid(piece, k))).collect();
    let mut best = (f64::NEG_INFINITY, piece.s0);
    for (k, &v) in values.iter().enumerate() {
        offer(&mut best, v, grid(piece, k));
    }
    let dense = best.0;
    // Local maxima of the grid (the first point of a plateau), best first.
    let mut peaks: Vec<usize> = (0..=DENSE)
        .filter(|&k| {
            (k == 0 || values[k] > values[k - 1]) && (k == DENSE || values[k] >= values[k + 1])
        })
        .collect();
    peaks.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    for &k in peaks.iter().take(REFINED) {
        let (mut a, mut b) = (
            grid(piece, k.saturating_sub(1)),
            grid(piece, (k + 1).min(DENSE)),
        );
        let (mut c, mut d) = (b - inv_phi * (b - a), a + inv_phi * (b - a));
        let (mut fc, mut fd) = (f(c), f(d));
        offer(&mut best, fc, c);
        offer(&mut best, fd, d);
        // 0.618⁸⁰ of a grid step is far below an ulp of s.
        for _ in 0..80 {
            if fc >= fd {
                (b, d, fd) = (d, c, fc);
                c = b - inv_phi * (b - a);
                fc = f(c);
                offer(&mut best, fc, c);
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + inv_phi * (b - a);
                fd = f(d);
                offer(&mut best, fd, d);
            }
        }
    }
    BruteForce { dense, best }
}

/// Checks [`worst_stress`] on the internal forces of a link of length
/// `length` (m) and returns its result.
fn check_worst_stress(
    section: &SectionProperties,
    internal: &LinkInternal,
    length: f64,
) -> Result<(f64, f64), TestCaseError> {
    let (worst, s) = worst_stress(section, internal);
    prop_assert!((0.0..=length).contains(&s), "s = {s} outside [0, {length}]");
    // (a) The value is σ_eq at the returned s, recomputed through the same
    // evaluation (`Piece::at`, `stresses`), so bit for bit. At a
    // concentrated mass both one-sided values are σ_eq at s, and the larger
    // counts: `internal.at(s)` gives the outboard one, so the inboard piece
    // is evaluated too.
    let at_s = internal
        .pieces
        .iter()
        .filter(|p| p.s0 <= s && s <= p.s1)
        .map(|p| sigma_eq(section, p.at(s)))
        .fold(sigma_eq(section, internal.at(s)), f64::max);
    prop_assert!(
        worst == at_s,
        "worst_stress gives {worst:e} at s = {s}, σ_eq there is {at_s:e}"
    );
    let scale = internal
        .pieces
        .iter()
        .map(|p| round_off_scale(section, p))
        .fold(0.0, f64::max);
    let (mut dense, mut brute) = (f64::NEG_INFINITY, (f64::NEG_INFINITY, 0.0));
    for piece in &internal.pieces {
        let b = brute_force(section, piece);
        dense = dense.max(b.dense);
        offer(&mut brute, b.best.0, b.best.1);
    }
    let below = STRESS_TOLERANCE * worst + ROUND_OFF * scale;
    // (b) Not below any sampled value by more than the search's tolerance.
    prop_assert!(
        dense <= worst + below,
        "worst_stress {worst:e} at s = {s} is below the dense sampling's {dense:e} \
         by {:e} (allowed {below:e})",
        dense - worst
    );
    // (c) Agrees with the brute force: not below it by more than the
    // tolerance, and not above it by more than round-off (the brute force
    // converges on the maximum; `worst_stress` returns a value at a point).
    prop_assert!(
        brute.0 <= worst + below,
        "worst_stress {worst:e} at s = {s} is below the brute force's {:e} at s = {} \
         by {:e} (allowed {below:e})",
        brute.0,
        brute.1,
        brute.0 - worst
    );
    prop_assert!(
        worst <= brute.0 + ROUND_OFF * scale,
        "worst_stress {worst:e} at s = {s} is above the brute force's {:e} at s = {} \
         by {:e} (allowed {:e})",
        brute.0,
        brute.1,
        worst - brute.0,
        ROUND_OFF * scale
    );
    Ok((worst, s))
}

/// Internal forces of a uniform moment `mw` (N·m) on [0, 1].
fn uniform_mw(mw: f64) -> LinkInternal {
    one_piece(piece(
        0.0,
        1.0,
        [[0.0; 3]; 3],
        [[0.0, 0.0, mw], [0.0; 3], [0.0; 3], [0.0; 3]],
    ))
}

/// The sharpest case for the envelope's skip: an instant with `internal`
/// (whose [`worst_stress`] is `worst`) after one whose σ_eq is the largest a
/// uniform moment gives below `worst`, about an ulp below, must raise the
/// envelope to it; after one equal to it (when a uniform moment gives
/// exactly `worst`), it must not (ties keep the earlier step).
fn check_envelope_at_the_margin(
    shape: Shape,
    internal: &LinkInternal,
    (worst, s): (f64, f64),
) -> Result<(), TestCaseError> {
    if worst <= 0.0 {
        return Ok(());
    }
    let robot = Robot::new(
        Vec3::zeros(),
        vec![link(
            JointType::Revolute,
            dh(0.0, 0.0, 0.0, 0.0),
            Vec3::zeros(),
            Vec3::x(),
            shape,
            VAxis::Default,
        )],
    )
    .expect("valid");
    let section = SectionProperties::new(&shape);
    let sigma_of = |mw: f64| worst_stress(&section, &uniform_mw(mw)).0;
    // The largest uniform moment whose σ_eq is below `worst`.
    let mut mw = worst / sigma_of(1.0);
    while sigma_of(mw) >= worst {
        mw = mw.next_down();
    }
    while sigma_of(mw.next_up()) < worst {
        mw = mw.next_up();
    }
    for (before, later_wins) in [(mw, true), (mw.next_up(), false)] {
        let sigma_before = sigma_of(before);
        if !later_wins && sigma_before != worst {
            continue; // no uniform moment gives exactly `worst`
        }
        let mut ws = Workspace::new(&robot);
        let mut envelope = StrengthEnvelope::new(&robot);
        ws.internal.links[0] = uniform_mw(before);
        envelope.update(&ws, 0, 0.0);
        ws.internal.links[0] = internal.clone();
        envelope.update(&ws, 1, 1.0);
        let expected = if later_wins {
            Peak {
                value: worst,
                s,
                t: 1.0,
                step: 1,
            }
        } else {
            Peak {
                value: sigma_before,
                s: 0.0,
                t: 0.0,
                step: 0,
            }
        };
        prop_assert_eq!(
            envelope.link(0).sigma_eq,
            expected,
            "worst so far {:e}, new instant {:e}",
            sigma_before,
            worst
        );
    }
    Ok(())
}

/// Concentrated masses to add to an arm: per entry, link index (mod the
/// joints), mass (kg), fraction of the centerline, offset (m).
type Masses = Vec<(usize, f64, f64, (f64, f64, f64))>;

fn masses() -> impl Strategy<Value = Masses> {
    prop::collection::vec(
        (
            0usize..7,
            0.1..5.0f64,
            -0.3..1.2f64,
            (-0.05..0.05f64, -0.05..0.05f64, -0.05..0.05f64),
        ),
        0..5,
    )
}

/// `robot` with `masses`, with rotary inertia, so that the moments step at
/// them too.
fn with_masses(robot: &Robot, masses: &Masses) -> Robot {
    let mut robot = robot.clone();
    for &(i, mass, fraction, (dx, dy, dz)) in masses {
        let i = i % robot.dof();
        let body = &robot.links()[i].body;
        let at = body.start + (body.end - body.start) * fraction + Vec3::new(dx, dy, dz);
        let inertia = Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.04)) * mass;
        robot = robot
            .with_point_mass(
                i + 1,
                PointMass {
                    name: "m".into(),
                    mass,
                    position_local: at,
                    inertia_local: inertia,
                },
            )
            .expect("valid mass");
    }
    robot
}

/// Coefficients of one internal force of degree `degree`: zero, or random
/// of a random magnitude (0.1 to 1000).
fn coefficients(degree: usize) -> impl Strategy<Value = [f64; 4]> {
    prop_oneof![
        1 => Just([0.0; 4]),
        4 => (-1.0..3.0f64, prop::array::uniform4(-1.0..1.0f64)).prop_map(move |(e, c)| {
            let scale = 10f64.powf(e);
            let mut out = [0.0; 4];
            for (o, c) in out.iter_mut().zip(c).take(degree + 1) {
                *o = c * scale;
            }
            out
        }),
    ]
}

/// Random internal forces of a link of random length (m), in 1 to 4
/// pieces: forces quadratic, moments cubic, each zero or with coefficients
/// of its own magnitude, so that the forces peak at different places and
/// σ_eq often peaks inside a piece, between critical points.
fn random_internal() -> impl Strategy<Value = (LinkInternal, f64)> {
    let piece = (
        0.2..1.0f64,
        prop::array::uniform3(coefficients(2)),
        prop::array::uniform3(coefficients(3)),
    );
    (0.1..1.5f64, prop::collection::vec(piece, 1..5)).prop_map(|(length, pieces)| {
        let total: f64 = pieces.iter().map(|p| p.0).sum();
        let count = pieces.len();
        let (mut s0, mut sum) = (0.0, 0.0);
        let pieces = pieces
            .into_iter()
            .enumerate()
            .map(|(k, (weight, force, moment))| {
                sum += weight;
                let s1 = if k + 1 == count {
                    length
                } else {
                    length * sum / total
                };
                let term = |c: &[[f64; 4]; 3], j: usize| Vec3::new(c[0][j], c[1][j], c[2][j]);
                let piece = Piece {
                    s0,
                    s1,
                    force: [term(&force, 0), term(&force, 1), term(&force, 2)],
                    moment: [
                        term(&moment, 0),
                        term(&moment, 1),
                        term(&moment, 2),
                        term(&moment, 3),
                    ],
                };
                s0 = s1;
                piece
            })
            .collect();
        (LinkInternal { pieces }, length)
    })
}

proptest! {
    #![proptest_config(seeded(128, 0x5eed_0010))]

    #[test]
    fn worst_stress_of_random_arms_is_the_largest_sigma_eq_along_each_link(
        arm in random_arm(),
        t in 0.0..2.0f64,
        masses in masses(),
    ) {
        let robot = with_masses(&arm.robot, &masses);
        let ws = evaluate(&robot, arm.motion.clone(), t);
        for (i, l) in robot.links().iter().enumerate() {
            let internal = &ws.internal.links[i];
            let section = SectionProperties::new(&l.body.shape);
            let worst = check_worst_stress(&section, internal, robot.props()[i].length)?;
            check_envelope_at_the_margin(l.body.shape, internal, worst)?;
        }
    }
}

proptest! {
    #![proptest_config(seeded(256, 0x5eed_0011))]

    #[test]
    fn worst_stress_of_random_pieces_is_the_largest_sigma_eq(
        shape in shape(),
        (internal, length) in random_internal(),
    ) {
        let section = SectionProperties::new(&shape);
        let worst = check_worst_stress(&section, &internal, length)?;
        check_envelope_at_the_margin(shape, &internal, worst)?;
    }
}

// ---------------------------------------------------------------------------
// Pieces solvable by hand.

/// A piece on `[s0, s1]` with the given polynomials (coefficients of s⁰, s¹,
/// …) of `(N, Qv, Qw)` and `(T, Mv, Mw)`.
fn piece(s0: f64, s1: f64, force: [[f64; 3]; 3], moment: [[f64; 3]; 4]) -> Piece {
    Piece {
        s0,
        s1,
        force: force.map(Vec3::from),
        moment: moment.map(Vec3::from),
    }
}

fn one_piece(p: Piece) -> LinkInternal {
    LinkInternal { pieces: vec![p] }
}

/// Solid rectangle h = 0.1 m (along v), b = 0.05 m: A = 5e-3 m²,
/// W_w = b h²/6 = 8.3333e-5 m³.
const RECT: Shape = Shape::Rectangle { h: 0.1, b: 0.05 };
const RECT_AREA: f64 = 0.1 * 0.05;
const RECT_W_W: f64 = 0.05 * 0.1 * 0.1 / 6.0;

/// Round-off of the hand cases, relative: a few ulps of values computed in
/// a few operations (the moduli, one polynomial, `stresses`).
const HAND_ROUND_OFF: f64 = 1e-14;

/// `|got − expected| ≤ tol·|expected|`.
#[track_caller]
fn assert_relative(what: &str, got: f64, expected: f64, tol: f64) {
    common::assert_close(what, got, expected, tol * expected.abs());
}

#[test]
fn a_cubic_moment_peaks_inside_the_link_where_its_derivative_vanishes() {
    // Mw(s) = 1000 (s − s³) N·m on [0, 1]: Mw' = 1000 (1 − 3s²) vanishes at
    // s* = 1/√3 = 0.57735 m, where Mw = 2000/(3√3) = 384.90 N·m, so
    // σ_eq = Mw / W_w = 4.6188e6 Pa. s* is a cut of the search (a critical
    // point), so the value is σ_eq at the computed root: round-off only.
    let section = SectionProperties::new(&RECT);
    let internal = one_piece(piece(
        0.0,
        1.0,
        [[0.0; 3]; 3],
        [[0.0; 3], [0.0, 0.0, 1000.0], [0.0; 3], [0.0, 0.0, -1000.0]],
    ));
    let (sigma, s) = worst_stress(&section, &internal);
    let expected = 2000.0 / (3.0 * 3f64.sqrt()) / RECT_W_W;
    assert_relative("σ_eq", sigma, expected, HAND_ROUND_OFF);
    assert!((sigma - 4.6188e6).abs() < 50.0, "{sigma}");
    assert_relative("s", s, 1.0 / 3f64.sqrt(), HAND_ROUND_OFF);
}

#[test]
fn normal_force_and_moment_peaking_at_opposite_ends_peak_together_in_between() {
    // Rectangle, N(s) = A·1e6 (1 − (s − 0.28)²) and Mw(s) = W_w·4e4 s on
    // [0, 1]: N's critical point s = 0.28 is the only inner cut; on
    // [0.28, 1] N falls and Mw rises, and σ = 1e6 (1 − (s − 0.28)²) + 4e4 s
    // peaks at s* = 0.28 + 4e4/2e6 = 0.3 m, a critical point of neither
    // force (nor a dyadic midpoint), with σ_eq = 999 600 + 12 000
    // = 1 011 600 Pa. The search must find it inside an interval. Within
    // STRESS_TOLERANCE of the value, s is known to √(2·1e-13·σ*/|σ''|)
    // = √(2e-13·1.0116e6/2e6) = 3.2e-7 m.
    let section = SectionProperties::new(&RECT);
    let (a, w, c) = (RECT_AREA, RECT_W_W, 0.28);
    let internal = one_piece(piece(
        0.0,
        1.0,
        [
            [a * 1e6 * (1.0 - c * c), 0.0, 0.0],
            [a * 1e6 * 2.0 * c, 0.0, 0.0],
            [-a * 1e6, 0.0, 0.0],
        ],
        [[0.0; 3], [0.0, 0.0, w * 4e4], [0.0; 3], [0.0; 3]],
    ));
    let (sigma, s) = worst_stress(&section, &internal);
    let expected = 1_011_600.0;
    assert!(
        sigma <= expected * (1.0 + HAND_ROUND_OFF)
            && sigma >= expected * (1.0 - STRESS_TOLERANCE - HAND_ROUND_OFF),
        "σ_eq = {sigma}, expected {expected}"
    );
    assert!((s - 0.3).abs() <= 1e-6, "s = {s}");
    // Both cuts are well below it: σ(0.28) = 1e6 + 11 200, σ(1) = 521 600.
    let at = |s: f64| sigma_eq(&section, internal.at(s));
    assert_relative("σ(0.28)", at(c), 1_011_200.0, HAND_ROUND_OFF);
    assert_relative("σ(1)", at(1.0), 521_600.0, HAND_ROUND_OFF);
    // The envelope takes it after an instant one ulp below.
    check_envelope_at_the_margin(RECT, &internal, (sigma, s)).expect("not skipped");
}

#[test]
fn normal_force_falling_and_moment_rising_linearly_peak_at_the_far_end() {
    // N(s) = 2·A·1e6 (1 − s/0.8), Mw(s) = 3·W_w·1e6 s/0.8 on [0, 0.8]: σ is
    // linear, 2e6 Pa at s = 0 and 3e6 Pa at s = 0.8, so the largest σ_eq is
    // 3e6 Pa where the piece ends. The bound over the piece (5e6 Pa) does
    // not settle it: the search looks inside.
    let section = SectionProperties::new(&RECT);
    let (a, w, l) = (RECT_AREA, RECT_W_W, 0.8);
    let internal = one_piece(piece(
        0.0,
        l,
        [
            [2.0 * a * 1e6, 0.0, 0.0],
            [-2.0 * a * 1e6 / l, 0.0, 0.0],
            [0.0; 3],
        ],
        [[0.0; 3], [0.0, 0.0, 3.0 * w * 1e6 / l], [0.0; 3], [0.0; 3]],
    ));
    let (sigma, s) = worst_stress(&section, &internal);
    assert_eq!(s, l);
    assert_eq!(sigma, sigma_eq(&section, internal.at(l)));
    assert_relative("σ_eq", sigma, 3e6, HAND_ROUND_OFF);
}

#[test]
fn a_resultant_moment_on_a_round_section_peaks_at_the_end_where_it_is_largest() {
    // Circle d = 0.04 m, W = π d³/32. Mv(s) = 100 (1 − s), Mw(s) = 200 s on
    // [0, 1]: |M| = 100 √((1 − s)² + 4s²) is convex, 100 at s = 0 and 200 at
    // s = 1, so σ_eq = 200/W = 3.1831e7 Pa at s = 1. The componentwise bound
    // over the piece, √(100² + 200²)/W, is above it: the search looks
    // inside.
    let d: f64 = 0.04;
    let section = SectionProperties::new(&Shape::Circle { d });
    let internal = one_piece(piece(
        0.0,
        1.0,
        [[0.0; 3]; 3],
        [[0.0, 100.0, 0.0], [0.0, -100.0, 200.0], [0.0; 3], [0.0; 3]],
    ));
    let (sigma, s) = worst_stress(&section, &internal);
    assert_eq!(s, 1.0);
    let w = std::f64::consts::PI * d.powi(3) / 32.0;
    assert_relative("σ_eq", sigma, 200.0 / w, HAND_ROUND_OFF);
}

#[test]
fn torque_falling_and_moment_rising_peak_at_the_end_of_the_larger() {
    // Solid rectangle, T(s) = W_t·1e6 (1 − s), Mw(s) = W_w·2e6 s on [0, 1]:
    // τ = 1e6 (1 − s), σ = 2e6 s, σ_eq² = 4e12 s² + 3e12 (1 − s)² is
    // convex, √3e6 = 1.732e6 Pa at s = 0 and 2e6 Pa at s = 1.
    let section = SectionProperties::new(&RECT);
    let (wt, w) = (RECT.torsion_modulus(), RECT_W_W);
    let internal = one_piece(piece(
        0.0,
        1.0,
        [[0.0; 3]; 3],
        [
            [wt * 1e6, 0.0, 0.0],
            [-wt * 1e6, 0.0, w * 2e6],
            [0.0; 3],
            [0.0; 3],
        ],
    ));
    let (sigma, s) = worst_stress(&section, &internal);
    assert_eq!(s, 1.0);
    assert_relative("σ_eq", sigma, 2e6, HAND_ROUND_OFF);
    assert_relative(
        "σ_eq(0)",
        sigma_eq(&section, internal.at(0.0)),
        3f64.sqrt() * 1e6,
        HAND_ROUND_OFF,
    );
}

#[test]
fn at_a_concentrated_mass_the_larger_one_sided_value_counts() {
    // Two pieces meeting at a mass at s = 0.5. Inboard, Mw = 100 (1 + s):
    // 150 N·m just inboard of the mass; outboard, Mw = 50 N·m. The largest
    // σ_eq is 150/W_w = 1.8e6 Pa at s = 0.5, on the inboard side.
    let section = SectionProperties::new(&RECT);
    let internal = LinkInternal {
        pieces: vec![
            piece(
                0.0,
                0.5,
                [[0.0; 3]; 3],
                [[0.0, 0.0, 100.0], [0.0, 0.0, 100.0], [0.0; 3], [0.0; 3]],
            ),
            piece(
                0.5,
                1.0,
                [[0.0; 3]; 3],
                [[0.0, 0.0, 50.0], [0.0; 3], [0.0; 3], [0.0; 3]],
            ),
        ],
    };
    let (sigma, s) = worst_stress(&section, &internal);
    assert_eq!(s, 0.5);
    assert_relative("σ_eq", sigma, 150.0 / RECT_W_W, HAND_ROUND_OFF);
    assert_eq!(sigma, sigma_eq(&section, internal.pieces[0].at(0.5)));
}

#[test]
fn a_uniform_stress_along_the_link_is_reported_at_its_start() {
    // A uniform moment over two pieces: σ_eq is the same everywhere, and
    // ties keep the smallest s.
    let section = SectionProperties::new(&RECT);
    let uniform = [[0.0, 0.0, 80.0], [0.0; 3], [0.0; 3], [0.0; 3]];
    let internal = LinkInternal {
        pieces: vec![
            piece(0.0, 0.3, [[0.0; 3]; 3], uniform),
            piece(0.3, 0.7, [[0.0; 3]; 3], uniform),
        ],
    };
    let (sigma, s) = worst_stress(&section, &internal);
    assert_eq!(s, 0.0);
    assert_relative("σ_eq", sigma, 80.0 / RECT_W_W, HAND_ROUND_OFF);
}

#[test]
fn a_tie_between_a_piece_end_and_an_inner_point_keeps_the_smaller_s() {
    // Unit section properties make σ = |N| + |Mw| exact in f64. With
    // N = 2 (1 − s²) (falling) and Mw = s³ + 1.25 s (rising) on [0, 1],
    // σ = 2.25 − (s − 0.5)² (1 − s): 2.25 at s = 0.5 and at s = 1, below
    // elsewhere, and exactly 2.25 at both in f64. Neither force has a
    // critical point inside, so s = 0.5 lies inside the search's only
    // interval. "Ties keep the smallest s" (worst_stress's documentation):
    // 0.5.
    let unit = SectionProperties::from_moduli(1.0, [1.0; 3], [1.0; 2], false);
    let internal = one_piece(piece(
        0.0,
        1.0,
        [[2.0, 0.0, 0.0], [0.0; 3], [-2.0, 0.0, 0.0]],
        [[0.0; 3], [0.0, 0.0, 1.25], [0.0; 3], [0.0, 0.0, 1.0]],
    ));
    let at = |s: f64| sigma_eq(&unit, internal.at(s));
    assert_eq!((at(0.5), at(1.0)), (2.25, 2.25));
    // Near the smooth peak at 0.5, σ stays within an ulp of 2.25 for
    // |s − 0.5| up to about √(2 ulp / |σ''|) ≈ 2e-8 (σ'' = −1 there), so the
    // search may report any s of that flat top, never the far end.
    let (value, at_s) = worst_stress(&unit, &internal);
    assert_eq!(value, 2.25);
    assert!((at_s - 0.5).abs() <= 1e-7, "s = {at_s}");
}

#[test]
fn of_two_peaks_between_the_same_cuts_the_higher_is_found() {
    // Rectangle, in MPa of stress: N/A = z − s (changing sign at z, which is
    // not a cut), Mw/W_w = m₁(s) = 0.5 + (1 + β/4 + 3) s − β s²/2 (rising on
    // [0, 1]: m₁'(1) = 4 − 3β/4 > 0), Mv/W_v = m₂(s) = 3.5 − 3 s (falling,
    // positive). No force has a critical point inside, so [0, 1] is one
    // interval. σ = |z − s| + m₁ + m₂ = |z − s| + 4 + (1 + β/4) s − β s²/2
    // has two smooth peaks where σ' = 0: s₁ = 1/4 (left of z, σ' = β (1/4 − s))
    // and s₂ = 11/16 (right of z, σ' = 2 + β (1/4 − s), with β = 32/7). The
    // V at z between them is a local minimum. With z = (s₁ + s₂)/2 − δ/2,
    // σ(s₂) − σ(s₁) = δ = 0.008 (the terms of m₁ + m₂ cancel between the
    // two by symmetry), so the maximum is
    // σ(s₂) = (s₂ − z) + 4 + (1 + β/4) s₂ − β s₂²/2 = 4.615607 MPa at
    // s = 0.6875, 0.17 % above the peak at s = 0.25 (4.607607 MPa). A
    // search that keeps every interval whose bound beats the best value
    // found cannot miss it.
    let section = SectionProperties::new(&RECT);
    let (a, wv, ww) = (RECT_AREA, RECT.section_modulus_v(), RECT_W_W);
    let (s1, s2, delta) = (0.25, 0.6875, 0.008);
    let beta = 2.0 / (s2 - s1);
    let z = (s1 + s2) / 2.0 - delta / 2.0;
    let internal = one_piece(piece(
        0.0,
        1.0,
        [[a * 1e6 * z, 0.0, 0.0], [-a * 1e6, 0.0, 0.0], [0.0; 3]],
        [
            [0.0, wv * 3.5e6, ww * 0.5e6],
            [0.0, -wv * 3e6, ww * 1e6 * (1.0 + beta * s1 + 3.0)],
            [0.0, 0.0, -ww * 1e6 * beta / 2.0],
            [0.0; 3],
        ],
    ));
    let sigma = |s: f64| (s - z).abs() + 4.0 + (1.0 + beta * s1) * s - beta * s * s / 2.0;
    let expected = sigma(s2) * 1e6;
    assert_relative("σ(s₂) − σ(s₁)", sigma(s2) - sigma(s1), delta, 1e-12);
    assert_relative(
        "σ_eq(s₂)",
        sigma_eq(&section, internal.at(s2)),
        expected,
        1e-14,
    );
    let (worst, s) = worst_stress(&section, &internal);
    assert!(
        worst >= expected * (1.0 - STRESS_TOLERANCE - HAND_ROUND_OFF),
        "worst_stress gives {worst:e} at s = {s}; the maximum is {expected:e} at s = {s2}"
    );
    assert!((s - s2).abs() <= 1e-6, "s = {s}");
}

// ---------------------------------------------------------------------------
// The envelope over a cycle.

/// Takes a sample's [`worst_stress`] into the fold: largest, earliest on
/// ties.
fn fold(peak: &mut Option<Peak>, (value, s): (f64, f64), t: f64, step: usize) {
    if peak.is_none_or(|p| value > p.value) {
        *peak = Some(Peak { value, s, t, step });
    }
}

proptest! {
    #![proptest_config(seeded(48, 0x5eed_0012))]

    #[test]
    fn skipping_instants_that_cannot_beat_the_worst_leaves_the_envelope_unchanged(
        arm in random_arm(),
        masses in masses(),
        yields in prop::collection::vec(prop::option::of(1e8..1e9f64), 7),
        steps in 4usize..40,
    ) {
        let mut links = arm.robot.links().to_vec();
        for (l, y) in links.iter_mut().zip(&yields) {
            l.body.material.yield_strength = *y;
        }
        let robot = with_masses(&Robot::new(arm.robot.gravity(), links).expect("valid"), &masses);
        let model = Model::new(
            robot.clone(),
            arm.motion.clone(),
            Cycle { duration: 2.0, steps, sections: 2 },
        )
        .expect("valid");
        let sections: Vec<SectionProperties> =
            robot.links().iter().map(|l| SectionProperties::new(&l.body.shape)).collect();
        let mut ws = Workspace::new(&robot);
        let mut envelope = StrengthEnvelope::new(&robot);
        let mut expected = vec![None; robot.dof()];
        for step in 0..model.cycle().positions() {
            let t = model.cycle().time(step);
            model.evaluate(&mut ws, t);
            envelope.update(&ws, step, t);
            for (i, peak) in expected.iter_mut().enumerate() {
                fold(peak, worst_stress(&sections[i], &ws.internal.links[i]), t, step);
            }
        }
        let summary = run_cycle(&model, |_| Ok::<(), ()>(())).expect("finite");
        for (i, peak) in expected.iter().enumerate() {
            let peak = peak.expect("a sample");
            let safety = Peak { value: safety_factor(yields[i], peak.value), ..peak };
            for (what, got) in [("update", &envelope), ("run_cycle", &summary.strength)] {
                prop_assert_eq!(got.link(i).sigma_eq, peak, "{} link {}: σ_eq", what, i + 1);
                prop_assert_eq!(got.link(i).safety, safety, "{} link {}: safety", what, i + 1);
            }
        }
    }
}

proptest! {
    #![proptest_config(seeded(256, 0x5eed_0011))]

    /// `worst_stress_above` is `worst_stress` bit for bit wherever the
    /// result exceeds the floor, and never claims more than the floor
    /// otherwise: a cycle that passes its worst stress so far as the floor
    /// keeps the same envelope as one that searches every instant.
    #[test]
    fn a_floor_changes_nothing_above_it(
        (internal, _length) in random_internal(),
        shape in shape(),
        fraction in prop_oneof![Just(0.0), Just(1.0), 0.0..1.5f64],
    ) {
        let section = SectionProperties::new(&shape);
        let exact = worst_stress(&section, &internal);
        for floor in [f64::NEG_INFINITY, exact.0 * fraction, exact.0 * (1.0 - 1e-15)] {
            let above = linkload::strength::worst_stress_above(&section, &internal, floor);
            if exact.0 > floor {
                prop_assert_eq!(above.0.to_bits(), exact.0.to_bits(), "floor {}", floor);
                prop_assert_eq!(above.1.to_bits(), exact.1.to_bits(), "floor {}", floor);
            } else {
                prop_assert!(above.0 <= floor, "{:?} above the floor {}", above, floor);
            }
        }
    }
}
