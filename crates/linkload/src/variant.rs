//! Design variants of a model: the same arm and cycle with another payload
//! mass, a faster or slower cycle, another section dimension or another
//! material on one link. Every variant is validated like a model file, so an
//! impossible one (a tube wall thicker than its radius, say) is an error, not
//! a wrong answer. `linkload sweep` runs grids of them.

use crate::cycle::{Cycle, Model};
use crate::error::ModelError;
use crate::model::{Body, Material, PointMass, Robot, Shape};
use crate::{Mat3, Vec3};
use std::fmt;

/// A dimension of a section shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// Extent along v of a rectangle or box, m.
    H,
    /// Extent along w of a rectangle or box, m.
    B,
    /// Wall thickness of a box or tube, m.
    T,
    /// Diameter of a circle or tube, m.
    D,
}

impl Dimension {
    /// All of them, in the order of their names' listing.
    pub const ALL: [Dimension; 4] = [Dimension::H, Dimension::B, Dimension::T, Dimension::D];

    /// The key used in model files (`h`, `b`, `t`, `d`).
    pub fn key(self) -> &'static str {
        match self {
            Dimension::H => "h",
            Dimension::B => "b",
            Dimension::T => "t",
            Dimension::D => "d",
        }
    }

    /// The dimension whose key is `key`.
    pub fn from_key(key: &str) -> Option<Dimension> {
        Dimension::ALL.into_iter().find(|d| d.key() == key)
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

impl Shape {
    /// The same shape with dimension `dimension` set to `value` (m), checked.
    ///
    /// # Errors
    /// `section.KEY` when the shape has no such dimension, or when the new
    /// value makes the section impossible.
    pub fn with_dimension(self, dimension: Dimension, value: f64) -> Result<Shape, ModelError> {
        let mut shape = self;
        let slot = match (&mut shape, dimension) {
            (Shape::Rectangle { h, .. } | Shape::HollowRectangle { h, .. }, Dimension::H) => h,
            (Shape::Rectangle { b, .. } | Shape::HollowRectangle { b, .. }, Dimension::B) => b,
            (Shape::HollowRectangle { t, .. } | Shape::Tube { t, .. }, Dimension::T) => t,
            (Shape::Circle { d } | Shape::Tube { d, .. }, Dimension::D) => d,
            _ => {
                return Err(ModelError::new(
                    format!("section.{dimension}"),
                    format!("a {} section has no dimension `{dimension}`", self.name()),
                ));
            }
        };
        *slot = value;
        shape.validate().map_err(|e| e.within("section"))?;
        Ok(shape)
    }
}

impl Robot {
    /// The same robot with link `link` (numbered from 1) given another body;
    /// its derived properties are recomputed, and its concentrated masses,
    /// the payload and the joint stiffnesses are kept.
    ///
    /// # Errors
    /// `link[i]…` as [`Robot::new`] for a body that cannot be physical, or
    /// `link[i]` for a link that does not exist.
    pub fn with_body(&self, link: usize, body: Body) -> Result<Robot, ModelError> {
        if link == 0 || link > self.dof() {
            return Err(ModelError::new(
                format!("link[{link}]"),
                format!("the robot has links 1 to {}", self.dof()),
            ));
        }
        let mut links = self.links().to_vec();
        links[link - 1].body = body;
        let mut robot = Robot::new(self.gravity(), links)?;
        for i in 0..self.dof() {
            for mass in self.point_masses(i) {
                robot = robot.with_point_mass(i + 1, mass.clone())?;
            }
            if let Some(k) = self.joint_stiffness(i) {
                robot = robot.with_joint_stiffness(i + 1, k)?;
            }
        }
        robot.with_payload(self.payload().cloned())
    }
}

/// One change to a model.
#[derive(Debug, Clone, PartialEq)]
pub enum Variation {
    /// Payload mass m at the gripper, kg (m ≥ 0): the model's payload with
    /// its mass set to m and its inertia scaled in proportion (the same body
    /// made denser), or, when the model has none, a point mass m at the
    /// origin of frame n. m = 0 removes the payload.
    Payload(f64),
    /// Speed factor k > 0: every motion law runs k times as fast,
    /// q_k(t) = q(k t), and the cycle lasts T/k. Velocities scale by k,
    /// accelerations by k².
    Speed(f64),
    /// Dimension `dimension` of link `link`'s section (numbered from 1) set
    /// to `value`, m. The mass per length follows the new area unless the
    /// link has an area override.
    Section {
        /// Link, from 1.
        link: usize,
        /// Which dimension.
        dimension: Dimension,
        /// New value, m.
        value: f64,
    },
    /// Link `link` (numbered from 1) made of `material`.
    Material {
        /// Link, from 1.
        link: usize,
        /// The new material.
        material: Material,
    },
}

impl Model {
    /// The same case with `variations` applied in order.
    ///
    /// # Errors
    /// A [`ModelError`] naming the first variation that makes the model
    /// impossible: a negative or non-finite payload, a speed factor that is
    /// not positive, a dimension the link's shape lacks or that leaves no
    /// section, a link that does not exist.
    pub fn varied(&self, variations: &[Variation]) -> Result<Model, ModelError> {
        let mut robot = self.robot().clone();
        let mut motion = self.motion().to_vec();
        let mut cycle: Cycle = *self.cycle();
        for variation in variations {
            match variation {
                Variation::Payload(mass) => robot = with_payload_mass(robot, *mass)?,
                Variation::Speed(k) => {
                    for law in &mut motion {
                        *law = law.time_scaled(*k)?;
                    }
                    cycle.duration /= k;
                }
                Variation::Section {
                    link,
                    dimension,
                    value,
                } => {
                    let body = body_of(&robot, *link)?;
                    let shape = body
                        .shape
                        .with_dimension(*dimension, *value)
                        .map_err(|e| e.within(&format!("link[{link}]")))?;
                    robot = robot.with_body(*link, Body { shape, ..body })?;
                }
                Variation::Material { link, material } => {
                    let body = body_of(&robot, *link)?;
                    material
                        .validate()
                        .map_err(|e| e.within(&format!("link[{link}].material")))?;
                    robot = robot.with_body(
                        *link,
                        Body {
                            material: material.clone(),
                            ..body
                        },
                    )?;
                }
            }
        }
        Model::new(robot, motion, cycle)
    }
}

fn body_of(robot: &Robot, link: usize) -> Result<Body, ModelError> {
    match link.checked_sub(1).and_then(|i| robot.links().get(i)) {
        Some(l) => Ok(l.body.clone()),
        None => Err(ModelError::new(
            format!("link[{link}]"),
            format!("the robot has links 1 to {}", robot.dof()),
        )),
    }
}

fn with_payload_mass(robot: Robot, mass: f64) -> Result<Robot, ModelError> {
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(ModelError::new(
            "payload.mass",
            format!("a payload mass must be zero or positive and finite, got {mass} kg"),
        ));
    }
    if mass == 0.0 {
        return robot.with_payload(None);
    }
    let payload = match robot.payload() {
        Some(p) if p.mass > 0.0 => PointMass {
            mass,
            inertia_local: p.inertia_local * (mass / p.mass),
            ..p.clone()
        },
        Some(p) => PointMass {
            mass,
            inertia_local: Mat3::zeros(),
            ..p.clone()
        },
        None => PointMass::new("payload", mass, Vec3::zeros()),
    };
    robot.with_payload(Some(payload))
}
