//! Capacity: the payload and speed limits found are tight (at the limit the
//! governing constraint equals its bound to 1e-6; slightly beyond it is
//! violated), and a coarse brute-force scan never finds a larger feasible
//! value.

mod common;

use common::{G, dh, link};
use linkload::capacity::{Capacity, Limits, Parameter, capacity};
use linkload::{
    Cycle, JointType, Material, Model, MotionLaw, PointMass, Robot, Shape, VAxis, Vec3, run_cycle,
};

fn arm(payload: Option<f64>) -> Robot {
    let mut l1 = link(
        JointType::Revolute,
        dh(0.0, 0.3, 0.6, std::f64::consts::FRAC_PI_2),
        Vec3::new(-0.6, 0.0, 0.0),
        Vec3::zeros(),
        Shape::Tube { d: 0.05, t: 0.004 },
        VAxis::Default,
    );
    let mut l2 = link(
        JointType::Revolute,
        dh(0.0, 0.0, 0.5, 0.0),
        Vec3::new(-0.5, 0.0, 0.0),
        Vec3::zeros(),
        Shape::HollowRectangle {
            h: 0.04,
            b: 0.03,
            t: 0.003,
        },
        VAxis::Default,
    );
    for l in [&mut l1, &mut l2] {
        l.body.material = Material::preset("aluminium_6061_t6").expect("preset");
    }
    let robot = Robot::new(Vec3::new(0.0, 0.0, -G), vec![l1, l2])
        .expect("valid")
        .with_point_mass(2, PointMass::new("motor", 1.2, Vec3::new(-0.45, 0.0, 0.02)))
        .expect("mass");
    match payload {
        Some(m) => robot
            .with_payload(Some(PointMass::new(
                "payload",
                m,
                Vec3::new(0.05, 0.0, 0.0),
            )))
            .expect("payload"),
        None => robot,
    }
}

fn motion(speed: f64) -> Vec<MotionLaw> {
    [
        MotionLaw::quintic(0.0, 1.2, 0.0, 1.0).expect("law"),
        MotionLaw::harmonic(0.3, 0.6, 1.0, 0.2).expect("law"),
    ]
    .into_iter()
    .map(|l| l.time_scaled(speed).expect("positive"))
    .collect()
}

fn model(payload: Option<f64>, speed: f64) -> Model {
    Model::new(
        arm(payload),
        motion(speed),
        Cycle {
            duration: 1.0 / speed,
            steps: 40,
            sections: 9,
        },
    )
    .expect("valid")
}

/// (smallest safety factor, largest gripper error in m) over the cycle.
fn worst(model: &Model) -> (f64, f64) {
    let summary = run_cycle(model, |_| Ok::<(), ()>(())).expect("runs");
    let safety = summary
        .strength
        .min_safety()
        .map(|(_, p)| p.value)
        .expect("yield given");
    let gripper = summary.gripper.expect("E and G given").position.0;
    (safety, gripper)
}

fn found(c: &Capacity) -> f64 {
    c.value.expect("a binding limit")
}

#[test]
fn the_payload_limit_for_a_safety_factor_is_tight_and_no_scan_beats_it() {
    let limits = Limits {
        min_safety: Some(4.0),
        max_deflection: None,
    };
    // The model's payload (1 kg) gives the point and inertia per kilogram.
    let c = capacity(&model(Some(1.0), 1.0), Parameter::Payload, &limits).expect("capacity");
    let m = found(&c);
    assert!(m > 0.1, "a sensible payload: {m}");
    let (safety, _) = worst(&model(Some(m), 1.0));
    assert!(
        (safety - 4.0).abs() <= 1e-6 * 4.0,
        "at the limit: safety {safety}"
    );
    let (beyond, _) = worst(&model(Some(m * (1.0 + 1e-4)), 1.0));
    assert!(beyond < 4.0, "beyond the limit: safety {beyond}");
    for k in 1..=30 {
        let trial = m * 2.0 * k as f64 / 30.0;
        let (s, _) = worst(&model(Some(trial), 1.0));
        if s >= 4.0 {
            assert!(
                trial <= m * (1.0 + 1e-9),
                "the scan found {trial} kg feasible, above {m}"
            );
        }
    }
}

#[test]
fn the_speed_limit_for_a_gripper_error_is_tight_and_no_scan_beats_it() {
    let base = model(Some(0.5), 1.0);
    let (_, at_one) = worst(&base);
    let limit = 3.0 * at_one;
    let limits = Limits {
        min_safety: None,
        max_deflection: Some(limit),
    };
    let c = capacity(&base, Parameter::Speed, &limits).expect("capacity");
    let k = found(&c);
    assert!(
        k > 1.0,
        "three times the error allows a faster cycle: k = {k}"
    );
    let (_, error) = worst(&model(Some(0.5), k));
    assert!(
        (error - limit).abs() <= 1e-6 * limit,
        "at the limit: {error} vs {limit}"
    );
    let (_, beyond) = worst(&model(Some(0.5), k * (1.0 + 1e-4)));
    assert!(beyond > limit);
    for j in 1..=20 {
        let trial = k * 2.0 * j as f64 / 20.0;
        let (_, e) = worst(&model(Some(0.5), trial));
        if e <= limit {
            assert!(
                trial <= k * (1.0 + 1e-9),
                "the scan found k = {trial} feasible, above {k}"
            );
        }
    }
}

#[test]
fn the_speed_limit_for_a_safety_factor_is_tight() {
    let base = model(Some(0.5), 1.0);
    let (s1, _) = worst(&base);
    let x = s1 * 0.5;
    let c = capacity(
        &base,
        Parameter::Speed,
        &Limits {
            min_safety: Some(x),
            max_deflection: None,
        },
    )
    .expect("capacity");
    let k = found(&c);
    let (safety, _) = worst(&model(Some(0.5), k));
    assert!(
        (safety - x).abs() <= 1e-6 * x,
        "at the limit: {safety} vs {x}"
    );
    let (beyond, _) = worst(&model(Some(0.5), k * (1.0 + 1e-4)));
    assert!(beyond < x);
}

#[test]
fn a_design_that_fails_without_payload_is_reported() {
    let (s0, _) = worst(&model(None, 1.0));
    let err = capacity(
        &model(Some(1.0), 1.0),
        Parameter::Payload,
        &Limits {
            min_safety: Some(s0 * 2.0),
            max_deflection: None,
        },
    )
    .expect_err("infeasible");
    assert!(err.to_string().contains("already at zero"), "{err}");
}
