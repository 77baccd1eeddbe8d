//! Deflections against the textbook cantilever (Euler–Bernoulli, clamped at
//! s = 0): uniform load wL⁴/(8EI) with slope wL³/(6EI), tip force PL³/(3EI),
//! tip moment ML²/(2EI), axial NL/(EA), torsion TL/(GJ); and a straight
//! two-link arm with locked joints, which must bend like one cantilever of
//! the total length. Tolerances are round-off (1e-12 relative).

mod common;

use common::{G, dh, evaluate, link};
use linkload::deflection::{
    ArmDeflection, SectionStiffness, arm_deflection, section_deflection, stiffnesses,
};
use linkload::internal::{LinkInternal, Piece};
use linkload::{JointType, MotionLaw, Robot, Shape, VAxis, Vec3};

const ROUND_OFF: f64 = 1e-12;

fn stiffness() -> SectionStiffness {
    SectionStiffness {
        ea: 3.0e8,
        gj: 2.0e4,
        ei_v: 5.0e4,
        ei_w: 8.0e4,
    }
}

/// A link whose internal forces are one polynomial piece over [0, L].
fn one_piece(length: f64, force: [Vec3; 3], moment: [Vec3; 4]) -> LinkInternal {
    LinkInternal {
        pieces: vec![Piece {
            s0: 0.0,
            s1: length,
            force,
            moment,
        }],
    }
}

#[track_caller]
fn close(what: &str, a: f64, b: f64) {
    assert!(
        (a - b).abs() <= ROUND_OFF * b.abs().max(1e-300),
        "{what}: {a:e} vs {b:e}"
    );
}

#[test]
fn textbook_cantilevers() {
    let k = stiffness();
    let l = 1.3;
    let z = Vec3::zeros();
    // Uniform load w along −v: Mw(s) = −w (L − s)²/2.
    let w = 250.0;
    let uniform = one_piece(
        l,
        [z; 3],
        [
            Vec3::new(0.0, 0.0, -w * l * l / 2.0),
            Vec3::new(0.0, 0.0, w * l),
            Vec3::new(0.0, 0.0, -w / 2.0),
            z,
        ],
    );
    let d = section_deflection(&uniform, &k, l);
    close(
        "uniform: tip deflection",
        d.displacement.y,
        -w * l.powi(4) / (8.0 * k.ei_w),
    );
    close(
        "uniform: tip slope",
        d.rotation.z,
        -w * l.powi(3) / (6.0 * k.ei_w),
    );
    // Tip force P along −w: Mv(s) = −P (L − s)·(u × −w)·v … the moment of −P w at L about P(s)
    // is (L − s) u × (−P w) = +P (L − s) v, so Mv = P (L − s).
    let p = 80.0;
    let tip_force = one_piece(
        l,
        [z; 3],
        [Vec3::new(0.0, p * l, 0.0), Vec3::new(0.0, -p, 0.0), z, z],
    );
    let d = section_deflection(&tip_force, &k, l);
    close(
        "tip force: deflection along −w",
        d.displacement.z,
        -p * l.powi(3) / (3.0 * k.ei_v),
    );
    // Tip moment M about w: Mw constant.
    let m = 40.0;
    let tip_moment = one_piece(l, [z; 3], [Vec3::new(0.0, 0.0, m), z, z, z]);
    let d = section_deflection(&tip_moment, &k, l);
    close(
        "tip moment: deflection",
        d.displacement.y,
        m * l * l / (2.0 * k.ei_w),
    );
    close("tip moment: rotation", d.rotation.z, m * l / k.ei_w);
    // Axial force and torque.
    let n = 5.0e4;
    let t = 30.0;
    let axial = one_piece(
        l,
        [Vec3::new(n, 0.0, 0.0), z, z],
        [Vec3::new(t, 0.0, 0.0), z, z, z],
    );
    let d = section_deflection(&axial, &k, l);
    close("axial stretch", d.displacement.x, n * l / k.ea);
    close("twist", d.rotation.x, t * l / k.gj);
    // Half way along: the deflection curve of the uniform load,
    // w s² (6L² − 4Ls + s²)/(24 EI).
    let s = 0.4;
    let d = section_deflection(&uniform, &k, s);
    close(
        "uniform: deflection at s",
        d.displacement.y,
        -w * s * s * (6.0 * l * l - 4.0 * l * s + s * s) / (24.0 * k.ei_w),
    );
}

fn horizontal(a: f64, start: f64, end: f64) -> linkload::Link {
    let mut l = link(
        JointType::Revolute,
        dh(0.0, 0.0, a, 0.0),
        Vec3::new(start, 0.0, 0.0),
        Vec3::new(end, 0.0, 0.0),
        Shape::Rectangle { h: 0.06, b: 0.04 },
        VAxis::Frame(Vec3::z()),
    );
    l.body.material = linkload::Material::preset("aluminium_6061_t6").expect("preset");
    l
}

#[test]
fn a_bar_under_its_own_weight_sags_as_the_textbook_says() {
    let l = 0.9;
    let robot = Robot::new(Vec3::new(0.0, 0.0, -G), vec![horizontal(l, -l, 0.0)]).expect("valid");
    let ws = evaluate(&robot, vec![MotionLaw::fixed(0.0).expect("law")], 0.0);
    let k = SectionStiffness::of_link(&robot, 0).expect("E and G");
    let w = robot.props()[0].mass_per_length * G;
    let d = section_deflection(&ws.internal.links[0], &k, l);
    close(
        "own weight: tip deflection",
        d.displacement.y,
        -w * l.powi(4) / (8.0 * k.ei_w),
    );
    let mut arm = ArmDeflection::default();
    arm_deflection(&robot, &ws, &stiffnesses(&robot).expect("stiff"), &mut arm);
    close(
        "gripper drops",
        arm.gripper_displacement.z,
        -w * l.powi(4) / (8.0 * k.ei_w),
    );
}

#[test]
fn two_locked_links_bend_like_one_cantilever_of_the_total_length() {
    let (l1, l2) = (0.7, 0.5);
    // Joint 1 at the origin; link 1 from the axis to O1 = (l1, 0, 0); joint 2 there.
    let two = Robot::new(
        Vec3::new(0.0, 0.0, -G),
        vec![horizontal(l1, -l1, 0.0), horizontal(l2, -l2, 0.0)],
    )
    .expect("valid");
    let one = Robot::new(
        Vec3::new(0.0, 0.0, -G),
        vec![horizontal(l1 + l2, -(l1 + l2), 0.0)],
    )
    .expect("valid");
    let locked = || MotionLaw::fixed(0.0).expect("law");
    let ws_two = evaluate(&two, vec![locked(), locked()], 0.0);
    let ws_one = evaluate(&one, vec![locked()], 0.0);
    let (mut d_two, mut d_one) = (ArmDeflection::default(), ArmDeflection::default());
    arm_deflection(
        &two,
        &ws_two,
        &stiffnesses(&two).expect("stiff"),
        &mut d_two,
    );
    arm_deflection(
        &one,
        &ws_one,
        &stiffnesses(&one).expect("stiff"),
        &mut d_one,
    );
    let k = SectionStiffness::of_link(&one, 0).expect("E");
    let w = one.props()[0].mass_per_length * G;
    let expected = -w * (l1 + l2).powi(4) / (8.0 * k.ei_w);
    close("single cantilever", d_one.gripper_displacement.z, expected);
    close("two locked links", d_two.gripper_displacement.z, expected);
    close(
        "tip rotation",
        d_two.gripper_rotation.y,
        d_one.gripper_rotation.y,
    );
    assert!(
        d_two.gripper_displacement.x.abs() < 1e-15 && d_two.gripper_displacement.y.abs() < 1e-15
    );
}

#[test]
fn a_compliant_joint_adds_its_rotation_to_the_gripper() {
    // A horizontal bar on a joint about y0 (α = 90° makes z1 … use the base joint
    // about z0 with gravity along −y0 instead, so the weight loads the joint).
    let l = 0.8;
    let k_joint = 2.0e3;
    let robot = Robot::new(Vec3::new(0.0, -G, 0.0), vec![horizontal(l, -l, 0.0)])
        .expect("valid")
        .with_joint_stiffness(1, k_joint)
        .expect("stiffness");
    let ws = evaluate(&robot, vec![MotionLaw::fixed(0.0).expect("law")], 0.0);
    let mut arm = ArmDeflection::default();
    arm_deflection(&robot, &ws, &stiffnesses(&robot).expect("stiff"), &mut arm);
    let m = robot.props()[0].mass;
    // The actuator holds m g l/2; the joint yields by −τ/k about z0.
    let tau = m * G * l / 2.0;
    close("effort", ws.internal.joints[0].effort, tau);
    close("joint deflection", arm.joint_deflection[0], -tau / k_joint);
    // The bar bends in its (u, w) plane here (v is z); the joint's share of
    // the gripper drop is l · Δq along y0.
    let k = SectionStiffness::of_link(&robot, 0).expect("E");
    let w = robot.props()[0].mass_per_length * G;
    let bending = w * l.powi(4) / (8.0 * k.ei_v);
    close(
        "gripper drop",
        arm.gripper_displacement.y,
        -(l * tau / k_joint) - bending,
    );
}

#[test]
fn the_deflected_centerline_ends_where_the_gripper_error_says() {
    let (l1, l2) = (0.6, 0.4);
    let robot = Robot::new(
        Vec3::new(0.0, -G, -G),
        vec![horizontal(l1, -l1, 0.0), horizontal(l2, -l2, 0.0)],
    )
    .expect("valid")
    .with_joint_stiffness(2, 5.0e3)
    .expect("stiffness");
    let motion = vec![
        MotionLaw::constant_velocity(0.2, 0.5).expect("law"),
        MotionLaw::fixed(0.4).expect("law"),
    ];
    let ws = evaluate(&robot, motion, 0.0);
    let k = stiffnesses(&robot).expect("stiff");
    let mut arm = ArmDeflection::default();
    arm_deflection(&robot, &ws, &k, &mut arm);
    let mut d = [Vec3::zeros(); 2];
    linkload::deflection::centerline_displacements(&robot, &ws, &k, 1, &[0.0, l2], &mut d);
    // Link 2's centerline ends at O_2, the gripper point.
    let tol = ROUND_OFF * arm.gripper_displacement.norm();
    assert!(
        (d[1] - arm.gripper_displacement).norm() <= tol,
        "{:?} vs {:?}",
        d[1],
        arm.gripper_displacement
    );
    // Its start sits on joint 2 at link 1's tip: it moves with that tip only
    // (rotations about it, of the tip and of the compliant joint, leave it).
    assert!(arm.joint_deflection[1] != 0.0);
    assert!((d[0] - arm.tip_displacement_base[0]).norm() <= tol);
}
