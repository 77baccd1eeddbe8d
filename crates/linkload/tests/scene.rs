//! The 3D model's geometry against the kinematics: every link mesh has its
//! section's true dimensions and lies along its centerline at every instant,
//! and every diagram ordinate is the computed load times the scale, along
//! the documented direction. Checked on random arms at random instants, to
//! round-off (1e-12 of the arm's size).

mod common;

use common::{random_arm, seeded};
use linkload::scene::{self, AxialPlane, section_outline};
use linkload::{LoadComponent, Workspace, section_s};
use proptest::prelude::*;

const ROUND_OFF: f64 = 1e-12;

proptest! {
    #![proptest_config(seeded(100, 0x5eed_0003))]

    #[test]
    fn link_meshes_have_the_true_section_along_the_centerline(arm in random_arm(), t in 0.0..2.0f64) {
        let robot = &arm.robot;
        let mut ws = Workspace::new(robot);
        for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
            *state = law.eval(t);
        }
        linkload::kinematics(robot, &mut ws);
        for (i, (link, props)) in robot.links().iter().zip(robot.props()).enumerate() {
            let mesh = scene::link_mesh(robot, &ws, i, 16);
            let frame = &ws.frames[i];
            let start = frame.point_position(&link.body.start);
            let [u, v, w] = scene::axes_base(robot, frame, i);
            let outline = section_outline(&link.body.shape, 16);
            let mut expected: Vec<(f64, f64)> = outline.outer.clone();
            expected.extend(outline.inner.clone().unwrap_or_default());
            let size = props.length + start.norm() + 1.0;
            prop_assert_eq!(mesh.vertices.len(), 2 * expected.len());
            for (k, p) in mesh.vertices.iter().enumerate() {
                let r = p - start;
                let along = r.dot(&u);
                // Vertices come as a ring at s = 0 then one at s = L, per outline.
                let ring = k / outline.outer.len();
                let s = if ring.is_multiple_of(2) { 0.0 } else { props.length };
                let (a, b) = expected[(k % outline.outer.len()) + if ring >= 2 { outline.outer.len() } else { 0 }];
                prop_assert!((along - s).abs() <= ROUND_OFF * size, "link {}: vertex {k} at s = {along}, expected {s}", i + 1);
                prop_assert!((r.dot(&v) - a).abs() <= ROUND_OFF * size && (r.dot(&w) - b).abs() <= ROUND_OFF * size,
                    "link {}: vertex {k} off the outline", i + 1);
            }
            // The true section: the outline's extents are the shape's.
            let (h, b) = link.body.shape.extents();
            let span = |f: fn(&(f64, f64)) -> f64| {
                let values: Vec<f64> = outline.outer.iter().map(f).collect();
                values.iter().copied().fold(f64::NEG_INFINITY, f64::max) - values.iter().copied().fold(f64::INFINITY, f64::min)
            };
            match link.body.shape {
                linkload::Shape::Rectangle { .. } | linkload::Shape::HollowRectangle { .. } => {
                    prop_assert!((span(|p| p.0) - h).abs() <= ROUND_OFF && (span(|p| p.1) - b).abs() <= ROUND_OFF);
                }
                _ => {
                    // A 16-gon inscribed in the circle: vertex 0 on the v axis.
                    prop_assert!((outline.outer[0].0 - h / 2.0).abs() <= ROUND_OFF);
                    for p in &outline.outer {
                        prop_assert!(((p.0 * p.0 + p.1 * p.1).sqrt() - h / 2.0).abs() <= ROUND_OFF);
                    }
                }
            }
        }
    }

    #[test]
    fn diagram_ordinates_are_the_loads_times_the_scale(
        arm in random_arm(),
        t in 0.0..2.0f64,
        scale in 1e-4..1e-1f64,
        plane in prop_oneof![Just(AxialPlane::Diagonal), Just(AxialPlane::V), Just(AxialPlane::W)],
    ) {
        let robot = &arm.robot;
        let mut ws = Workspace::new(robot);
        for (state, law) in ws.joints.iter_mut().zip(&arm.motion) {
            *state = law.eval(t);
        }
        linkload::kinematics(robot, &mut ws);
        linkload::distributed_loads(robot, &mut ws);
        let sections = 7;
        for (i, (link, props)) in robot.links().iter().zip(robot.props()).enumerate() {
            let frame = &ws.frames[i];
            for c in LoadComponent::ALL {
                let d = scene::diagram(robot, &ws, i, c, sections, scale, plane);
                let direction = frame.rotation_base * scene::diagram_direction(&props.axes, c, plane);
                prop_assert!((direction.norm() - 1.0).abs() < 1e-12);
                // The ordinate is across the link: perpendicular to u.
                prop_assert!(direction.dot(&(frame.rotation_base * props.axes.u)).abs() < 1e-12);
                for j in 0..sections {
                    let s = section_s(props.length, sections, j);
                    let value = c.value(&ws.loads[i], s);
                    let base = frame.point_position(&props.centerline_point(&link.body, s));
                    prop_assert_eq!(d.values[j], value);
                    prop_assert!((d.base[j] - base).norm() <= ROUND_OFF * (1.0 + base.norm()));
                    let ordinate = d.tips[j] - d.base[j];
                    let expected = direction * (value * scale);
                    prop_assert!((ordinate - expected).norm() <= ROUND_OFF * (1.0 + expected.norm() + base.norm()),
                        "link {} {c} section {j}: ordinate {ordinate:?}, expected {expected:?}", i + 1);
                }
            }
        }
    }
}
