//! The distributed loads integrated over each link equal the rigid-body
//! Newton–Euler wrench of that link (gravity plus d'Alembert force and moment
//! about its centre of mass), on random arms. This checks eqs. 18–25 against
//! an independent formulation: the rigid body's mass, centre of mass and
//! inertia tensor, computed from the bar's geometry. The slice inertia in
//! that tensor comes from the shapes' textbook radii of gyration written out
//! here, not from the library's `slice_inertia_local`, so a wrong J in the
//! library cannot cancel out.
//!
//! The integrands are polynomials of degree ≤ 2 in s, so two-point
//! Gauss–Legendre quadrature is exact and the two sides agree to round-off:
//! asserted to 1e-9 of the wrench's scale.

mod common;

use common::{random_arm, seeded};
use linkload::{Mat3, Shape, Vec3, Workspace};
use proptest::prelude::*;

const ROUND_OFF: f64 = 1e-9;

/// Nodes and weights of two-point Gauss–Legendre quadrature on [0, L].
fn gauss2(length: f64) -> [(f64, f64); 2] {
    let half = length / 2.0;
    let offset = half / 3f64.sqrt();
    [(half - offset, half), (half + offset, half)]
}

/// Squared radii of gyration `(k_v², k_w²)` of a section, m², from the
/// textbook formulas: `k_v² = ∫ w² dA / A` (extent b along w), `k_w² = ∫ v² dA / A`
/// (extent h along v).
fn gyration_sq(shape: &Shape) -> (f64, f64) {
    match *shape {
        Shape::Rectangle { h, b } => (b * b / 12.0, h * h / 12.0),
        Shape::HollowRectangle { h, b, t } => {
            let (h_i, b_i) = (h - 2.0 * t, b - 2.0 * t);
            let area = h * b - h_i * b_i;
            (
                (h * b.powi(3) - h_i * b_i.powi(3)) / (12.0 * area),
                (b * h.powi(3) - b_i * h_i.powi(3)) / (12.0 * area),
            )
        }
        Shape::Circle { d } => (d * d / 16.0, d * d / 16.0),
        Shape::Tube { d, t } => {
            let d_i = d - 2.0 * t;
            let k2 = (d * d + d_i * d_i) / 16.0;
            (k2, k2)
        }
    }
}

proptest! {
    #![proptest_config(seeded(300, 0x5eed_0002))]

    #[test]
    fn integrated_distributed_loads_equal_the_rigid_body_wrench(arm in random_arm(), t in 0.0..2.0f64) {
        let robot = &arm.robot;
        let mut ws = Workspace::new(robot);
        for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
            *state = law.eval(t);
        }
        linkload::kinematics(robot, &mut ws);
        linkload::distributed_loads(robot, &mut ws);
        for (i, (link, props)) in robot.links().iter().zip(robot.props()).enumerate() {
            let frame = &ws.frames[i];
            let loads = &ws.loads[i];
            let (length, mu) = (props.length, props.mass_per_length);

            // Rigid body: mass, centre of mass and central inertia of the bar.
            let mass = mu * length;
            let centre = props.centerline_point(&link.body, length / 2.0);
            let (u, v, w) = (props.axes.u, props.axes.v, props.axes.w);
            // Slice inertia per unit length, J = diag(J_v + J_w, J_v, J_w) in (u, v, w).
            let (k_v2, k_w2) = gyration_sq(&link.body.shape);
            let (j_v, j_w) = (mu * k_v2, mu * k_w2);
            let slice = u * u.transpose() * (j_v + j_w)
                + v * v.transpose() * j_v
                + w * w.transpose() * j_w;
            let inertia = (Mat3::identity() - u * u.transpose()) * (mass * length * length / 12.0)
                + slice * length;
            let omega = frame.to_local(&frame.omega_base);
            let epsilon = frame.to_local(&frame.epsilon_base);
            let accel_centre = frame.to_local(&frame.point_accel(&centre));
            let gravity = frame.to_local(&robot.gravity());
            let force_rigid = (gravity - accel_centre) * mass;
            let moment_rigid = -(inertia * epsilon + omega.cross(&(inertia * omega)));

            // Distributed loads, integrated along the centerline.
            let mut force_int = Vec3::zeros();
            let mut moment_int = loads.moment_local * length;
            for (s, w) in gauss2(length) {
                let f = loads.force_local(s);
                force_int += f * w;
                moment_int += (props.centerline_point(&link.body, s) - centre).cross(&f) * w;
            }

            let force_scale = mass * (gravity.norm() + accel_centre.norm()) + 1e-300;
            let moment_scale = inertia.norm() * (epsilon.norm() + omega.norm_squared())
                + length * force_scale
                + 1e-300;
            prop_assert!(
                (force_int - force_rigid).norm() <= ROUND_OFF * force_scale,
                "link {}: ∫F ds = {force_int:?}, m(g − a_c) = {force_rigid:?}", i + 1
            );
            prop_assert!(
                (moment_int - moment_rigid).norm() <= ROUND_OFF * moment_scale,
                "link {}: moment {moment_int:?} vs rigid body {moment_rigid:?}", i + 1
            );
        }
    }
}
