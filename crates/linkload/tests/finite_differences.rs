//! The recursive Newton–Euler velocities and accelerations against central
//! finite differences of the forward kinematics (poses only), on random arms.
//!
//! Differences use h = 1e-3 s with one Richardson step (combining h and h/2),
//! so truncation is O(h⁴) ≈ 1e-12·(sixth derivative) and round-off about
//! 4·ε·|x|/(h/2)² ≈ 1e-8 for second derivatives of positions of a few metres.
//! Both are far below the asserted 1e-6 of the quantity's scale: the largest
//! norm of that quantity over the arm's frames at that instant (floored at 1
//! in its SI unit, so that an arm at rest is held to 1e-6 absolute).

mod common;

use common::{RandomArm, random_arm, seeded};
use linkload::{Mat3, MotionLaw, Vec3, Workspace, forward_kinematics, kinematics};
use proptest::prelude::*;

const H: f64 = 1e-3;
const REL: f64 = 1e-6;

/// Poses at t: (rotation, origin) of every frame, from positions only.
fn poses(arm: &RandomArm, ws: &mut Workspace, t: f64) -> Vec<(Mat3, Vec3)> {
    for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
        *state = law.eval(t);
    }
    forward_kinematics(&arm.robot, ws);
    ws.frames
        .iter()
        .map(|f| (f.rotation_base, f.origin_base))
        .collect()
}

fn skew_part(m: &Mat3) -> Vec3 {
    // The axial vector of (m − mᵀ)/2.
    Vec3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// First and second central differences of a pose-valued function, with one
/// Richardson extrapolation step.
struct Derivatives {
    first: Vec<(Mat3, Vec3)>,
    second: Vec<(Mat3, Vec3)>,
}

fn differentiate(arm: &RandomArm, t: f64) -> Derivatives {
    let mut ws = Workspace::new(&arm.robot);
    let at = |ws: &mut Workspace, dt: f64| poses(arm, ws, t + dt);
    let p0 = at(&mut ws, 0.0);
    let stencil = |ws: &mut Workspace, h: f64| {
        let plus = at(ws, h);
        let minus = at(ws, -h);
        let d1: Vec<(Mat3, Vec3)> = plus
            .iter()
            .zip(&minus)
            .map(|(p, m)| ((p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h)))
            .collect();
        let d2: Vec<(Mat3, Vec3)> = plus
            .iter()
            .zip(&minus)
            .zip(&p0)
            .map(|((p, m), c)| {
                (
                    (p.0 - c.0 * 2.0 + m.0) / (h * h),
                    (p.1 - c.1 * 2.0 + m.1) / (h * h),
                )
            })
            .collect();
        (d1, d2)
    };
    let (d1h, d2h) = stencil(&mut ws, H);
    let (d1h2, d2h2) = stencil(&mut ws, H / 2.0);
    let richardson = |coarse: &[(Mat3, Vec3)], fine: &[(Mat3, Vec3)]| {
        coarse
            .iter()
            .zip(fine)
            .map(|(c, f)| ((f.0 * 4.0 - c.0) / 3.0, (f.1 * 4.0 - c.1) / 3.0))
            .collect()
    };
    Derivatives {
        first: richardson(&d1h, &d1h2),
        second: richardson(&d2h, &d2h2),
    }
}

/// A time at which no law has a breakpoint within the stencil.
fn smooth_time(motion: &[MotionLaw], t: f64) -> bool {
    motion
        .iter()
        .flat_map(MotionLaw::breakpoints)
        .all(|b| (b - t).abs() > 3.0 * H)
}

fn check(
    what: &str,
    frame: usize,
    exact: &Vec3,
    approx: &Vec3,
    scale: f64,
) -> Result<(), TestCaseError> {
    let tol = REL * scale.max(1.0);
    let err = (exact - approx).norm();
    prop_assert!(
        err <= tol,
        "frame {}: {what} recursive {exact:?} vs finite difference {approx:?} (error {err:e} > {tol:e})",
        frame + 1
    );
    Ok(())
}

proptest! {
    #![proptest_config(seeded(200, 0x5eed_0001))]

    #[test]
    fn recursive_frame_kinematics_match_finite_differences(arm in random_arm(), t in 0.0..2.0f64) {
        prop_assume!(smooth_time(&arm.motion, t));
        let mut ws = Workspace::new(&arm.robot);
        for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
            *state = law.eval(t);
        }
        kinematics(&arm.robot, &mut ws);
        let fd = differentiate(&arm, t);
        let scale = |f: fn(&linkload::FrameState) -> Vec3| {
            ws.frames.iter().map(|fr| f(fr).norm()).fold(0.0, f64::max)
        };
        let (sw, se, sv, sa) = (
            scale(|f| f.omega_base),
            scale(|f| f.epsilon_base),
            scale(|f| f.velocity_base),
            scale(|f| f.accel_base),
        );
        for (i, frame) in ws.frames.iter().enumerate() {
            let r = frame.rotation_base;
            // Ṙ = [ω]× R, and R̈ Rᵀ = [ε]× + [ω]×², whose skew part is [ε]×.
            let omega_fd = skew_part(&(fd.first[i].0 * r.transpose()));
            let epsilon_fd = skew_part(&(fd.second[i].0 * r.transpose()));
            check("ω", i, &frame.omega_base, &omega_fd, sw)?;
            check("ε", i, &frame.epsilon_base, &epsilon_fd, se)?;
            check("v", i, &frame.velocity_base, &fd.first[i].1, sv)?;
            check("a", i, &frame.accel_base, &fd.second[i].1, sa)?;
        }
    }

    #[test]
    fn section_point_motion_matches_finite_differences(
        arm in random_arm(),
        t in 0.0..2.0f64,
        fraction in 0.0..=1.0f64,
    ) {
        prop_assume!(smooth_time(&arm.motion, t));
        let mut ws = Workspace::new(&arm.robot);
        for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
            *state = law.eval(t);
        }
        kinematics(&arm.robot, &mut ws);
        let fd = differentiate(&arm, t);
        let robot = &arm.robot;
        let mut exact = Vec::new();
        let mut approx = Vec::new();
        for (i, (link, props)) in robot.links().iter().zip(robot.props()).enumerate() {
            let p = props.centerline_point(&link.body, fraction * props.length);
            let frame = &ws.frames[i];
            // The point's position is O + R p: its derivatives follow from those of O and R.
            let v_fd = fd.first[i].1 + fd.first[i].0 * p;
            let a_fd = fd.second[i].1 + fd.second[i].0 * p;
            exact.push((frame.point_velocity(&p), frame.point_accel(&p)));
            approx.push((v_fd, a_fd));
        }
        let sv = exact.iter().map(|e| e.0.norm()).fold(0.0, f64::max);
        let sa = exact.iter().map(|e| e.1.norm()).fold(0.0, f64::max);
        for (i, (e, a)) in exact.iter().zip(&approx).enumerate() {
            check("v of section point", i, &e.0, &a.0, sv)?;
            check("a of section point", i, &e.1, &a.1, sa)?;
        }
    }
}
