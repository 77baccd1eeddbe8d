//! From the file's tables to the library's validated [`Model`]: units become
//! SI here, once, and every key that does not fit its table is named.

use super::raw::{
    AngleUnit, AxisName, FORMAT_VERSION, JointKind, LawKind, RawLink, RawMaterial, RawModel,
    RawMotion, RawSection, ShapeKind, SplineEndsName,
};
use linkload::model::PRESETS;
use linkload::{
    Body, Cycle, Dh, Joint, JointLimits, JointType, Link, MassDensity, Material, Model, ModelError,
    MotionLaw, Robot, Shape, SplineEnds, VAxis, Vec3,
};
use std::collections::BTreeMap;
use std::path::Path;

/// Standard gravity used when a model gives none, m/s² (SPEC §2).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Builds the model; `base_dir` resolves relative spline file names.
pub fn to_model(raw: RawModel, base_dir: &Path) -> Result<Model, ModelError> {
    if raw.linkload != FORMAT_VERSION {
        return Err(ModelError::new(
            "linkload",
            format!(
                "this build reads model format {FORMAT_VERSION}, the file declares {}",
                raw.linkload
            ),
        ));
    }
    let angle = match raw.angle_unit.unwrap_or(AngleUnit::Radian) {
        AngleUnit::Radian => 1.0,
        AngleUnit::Degree => std::f64::consts::PI / 180.0,
    };
    let materials = build_materials(&raw.materials)?;
    let mut links = Vec::with_capacity(raw.link.len());
    let mut motion = Vec::with_capacity(raw.link.len());
    for (k, link) in raw.link.iter().enumerate() {
        let prefix = format!("link[{}]", k + 1);
        let (l, law) =
            build_link(link, k + 1, angle, &materials, base_dir).map_err(|e| e.within(&prefix))?;
        links.push(l);
        motion.push(law);
    }
    let gravity = Vec3::from(raw.gravity.unwrap_or(DEFAULT_GRAVITY));
    let robot = Robot::new(gravity, links)?;
    let cycle = Cycle {
        duration: raw.cycle.duration,
        steps: raw.cycle.steps,
        sections: raw.cycle.sections,
    };
    Model::new(robot, motion, cycle)
}

fn build_materials(
    raw: &BTreeMap<String, RawMaterial>,
) -> Result<BTreeMap<String, Material>, ModelError> {
    let mut out = BTreeMap::new();
    for (name, m) in raw {
        let prefix = format!("materials.{name}");
        if Material::preset(name).is_some() {
            return Err(ModelError::new(
                &prefix,
                format!(
                    "`{name}` is the name of a preset; give your material another name, \
                     or use `preset = \"{name}\"` in it to start from the preset"
                ),
            ));
        }
        let mut material = match &m.preset {
            Some(p) => Material::preset(p)
                .ok_or_else(|| ModelError::new(format!("{prefix}.preset"), unknown_preset(p)))?,
            None => Material {
                name: String::new(),
                mass: MassDensity::Density(f64::NAN),
                youngs_modulus: None,
                shear_modulus: None,
                yield_strength: None,
            },
        };
        material.name = name.clone();
        material.mass = match (m.density, m.specific_weight) {
            (Some(_), Some(_)) => {
                return Err(ModelError::new(
                    format!("{prefix}.specific_weight"),
                    "give either density (kg/m³) or specific_weight (N/m³), not both",
                ));
            }
            (Some(rho), None) => MassDensity::Density(rho),
            (None, Some(gamma)) => MassDensity::SpecificWeight(gamma),
            (None, None) if m.preset.is_some() => material.mass,
            (None, None) => {
                return Err(ModelError::new(
                    &prefix,
                    "a material needs `density` (kg/m³) or `specific_weight` (N/m³), \
                     or a `preset` to start from",
                ));
            }
        };
        material.youngs_modulus = m.youngs_modulus.or(material.youngs_modulus);
        material.shear_modulus = m.shear_modulus.or(material.shear_modulus);
        material.yield_strength = m.yield_strength.or(material.yield_strength);
        material.validate().map_err(|e| e.within(&prefix))?;
        out.insert(name.clone(), material);
    }
    Ok(out)
}

fn unknown_preset(name: &str) -> String {
    let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
    format!(
        "unknown material preset `{name}`; the presets are {}",
        names.join(", ")
    )
}

fn build_link(
    raw: &RawLink,
    number: usize,
    angle: f64,
    materials: &BTreeMap<String, Material>,
    base_dir: &Path,
) -> Result<(Link, MotionLaw), ModelError> {
    let kind = match raw.joint {
        JointKind::Revolute => JointType::Revolute,
        JointKind::Prismatic => JointType::Prismatic,
    };
    // The coordinate of a revolute joint is an angle; of a prismatic one, a length.
    let q_scale = match kind {
        JointType::Revolute => angle,
        JointType::Prismatic => 1.0,
    };
    let (theta, d) = match kind {
        JointType::Revolute => (
            raw.theta.unwrap_or(0.0),
            raw.d
                .ok_or_else(|| missing("d", "a revolute joint needs its constant `d` (m)"))?,
        ),
        JointType::Prismatic => (
            raw.theta
                .ok_or_else(|| missing("theta", "a prismatic joint needs its constant `theta`"))?,
            raw.d.unwrap_or(0.0),
        ),
    };
    let limits = raw
        .limits
        .as_ref()
        .map_or(JointLimits::default(), |l| JointLimits {
            q: l.q.map(|[lo, hi]| (lo * q_scale, hi * q_scale)),
            qd: l.qd.map(|v| v * q_scale),
            qdd: l.qdd.map(|a| a * q_scale),
        });
    let joint = Joint {
        kind,
        dh: Dh {
            theta: theta * angle,
            d,
            a: raw.a,
            alpha: raw.alpha * angle,
        },
        limits,
    };
    let material = materials
        .get(&raw.material)
        .cloned()
        .or_else(|| Material::preset(&raw.material))
        .ok_or_else(|| {
            let mut known: Vec<&str> = materials.keys().map(String::as_str).collect();
            known.extend(PRESETS.iter().map(|p| p.name));
            ModelError::new(
                "material",
                format!(
                    "unknown material `{}`; define it under [materials.{}] or use one of: {}",
                    raw.material,
                    raw.material,
                    known.join(", ")
                ),
            )
        })?;
    let body = Body {
        start: Vec3::from(raw.centerline.start),
        end: Vec3::from(raw.centerline.end),
        shape: build_shape(&raw.section).map_err(|e| e.within("section"))?,
        v_axis: raw
            .section
            .v_axis
            .map_or(VAxis::Default, |a| VAxis::Frame(axis(a))),
        area_override: raw.area,
        material,
    };
    let law = build_law(&raw.motion, q_scale, angle, base_dir).map_err(|e| e.within("motion"))?;
    let name = raw.name.clone().unwrap_or_else(|| format!("link {number}"));
    Ok((Link { name, joint, body }, law))
}

fn missing(key: &str, reason: &str) -> ModelError {
    ModelError::new(key, reason)
}

fn axis(a: AxisName) -> Vec3 {
    match a {
        AxisName::X => Vec3::x(),
        AxisName::Y => Vec3::y(),
        AxisName::Z => Vec3::z(),
        AxisName::NegX => -Vec3::x(),
        AxisName::NegY => -Vec3::y(),
        AxisName::NegZ => -Vec3::z(),
    }
}

/// Checks that exactly the keys a variant takes are present. `given` lists
/// every optional key of the table with whether it is set; `takes` the keys
/// of this variant, required ones first (`required` of them).
fn check_keys(
    what: &str,
    given: &[(&str, bool)],
    takes: &[&str],
    required: usize,
) -> Result<(), ModelError> {
    let list = || {
        takes
            .iter()
            .enumerate()
            .map(|(i, k)| {
                if i < required {
                    format!("`{k}`")
                } else {
                    format!("`{k}` (optional)")
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    for &(key, present) in given {
        if present && !takes.contains(&key) {
            return Err(ModelError::new(
                key,
                format!("`{key}` does not apply to {what}, which takes {}", list()),
            ));
        }
    }
    for key in &takes[..required] {
        if !given.iter().any(|&(k, present)| k == *key && present) {
            return Err(ModelError::new(
                "",
                format!("{what} needs `{key}`; it takes {}", list()),
            ));
        }
    }
    Ok(())
}

fn build_shape(s: &RawSection) -> Result<Shape, ModelError> {
    let given = [
        ("h", s.h.is_some()),
        ("b", s.b.is_some()),
        ("t", s.t.is_some()),
        ("d", s.d.is_some()),
    ];
    let get = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let shape = match s.shape {
        ShapeKind::Rectangle => {
            check_keys("shape `rectangle`", &given, &["h", "b"], 2)?;
            Shape::Rectangle {
                h: get(s.h),
                b: get(s.b),
            }
        }
        ShapeKind::HollowRectangle => {
            check_keys("shape `hollow_rectangle`", &given, &["h", "b", "t"], 3)?;
            Shape::HollowRectangle {
                h: get(s.h),
                b: get(s.b),
                t: get(s.t),
            }
        }
        ShapeKind::Circle => {
            check_keys("shape `circle`", &given, &["d"], 1)?;
            Shape::Circle { d: get(s.d) }
        }
        ShapeKind::Tube => {
            check_keys("shape `tube`", &given, &["d", "t"], 2)?;
            Shape::Tube {
                d: get(s.d),
                t: get(s.t),
            }
        }
    };
    Ok(shape)
}

fn build_law(m: &RawMotion, q: f64, angle: f64, base_dir: &Path) -> Result<MotionLaw, ModelError> {
    let given = [
        ("q", m.q.is_some()),
        ("q0", m.q0.is_some()),
        ("q1", m.q1.is_some()),
        ("v", m.v.is_some()),
        ("v0", m.v0.is_some()),
        ("acc", m.acc.is_some()),
        ("t0", m.t0.is_some()),
        ("t1", m.t1.is_some()),
        ("v_max", m.v_max.is_some()),
        ("a_max", m.a_max.is_some()),
        ("mean", m.mean.is_some()),
        ("amplitude", m.amplitude.is_some()),
        ("frequency", m.frequency.is_some()),
        ("phase", m.phase.is_some()),
        ("times", m.times.is_some()),
        ("values", m.values.is_some()),
        ("file", m.file.is_some()),
        ("ends", m.ends.is_some()),
    ];
    // Every key a law requires has been checked present before it is read.
    let val = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let what = |name: &str| format!("law `{name}`");
    match m.law {
        LawKind::Fixed => {
            check_keys(&what("fixed"), &given, &["q"], 1)?;
            MotionLaw::fixed(val(m.q) * q)
        }
        LawKind::ConstantVelocity => {
            check_keys(&what("constant_velocity"), &given, &["q0", "v"], 2)?;
            MotionLaw::constant_velocity(val(m.q0) * q, val(m.v) * q)
        }
        LawKind::ConstantAcceleration => {
            check_keys(
                &what("constant_acceleration"),
                &given,
                &["q0", "acc", "v0"],
                2,
            )?;
            MotionLaw::constant_acceleration(val(m.q0) * q, m.v0.unwrap_or(0.0) * q, val(m.acc) * q)
        }
        LawKind::Cubic | LawKind::Quintic => {
            let name = if m.law == LawKind::Cubic {
                "cubic"
            } else {
                "quintic"
            };
            check_keys(&what(name), &given, &["q0", "q1", "t1", "t0"], 3)?;
            let args = (val(m.q0) * q, val(m.q1) * q, m.t0.unwrap_or(0.0), val(m.t1));
            if m.law == LawKind::Cubic {
                MotionLaw::cubic(args.0, args.1, args.2, args.3)
            } else {
                MotionLaw::quintic(args.0, args.1, args.2, args.3)
            }
        }
        LawKind::Trapezoidal => {
            check_keys(
                &what("trapezoidal"),
                &given,
                &["q0", "q1", "v_max", "a_max", "t0"],
                4,
            )?;
            MotionLaw::trapezoidal(
                val(m.q0) * q,
                val(m.q1) * q,
                val(m.v_max) * q,
                val(m.a_max) * q,
                m.t0.unwrap_or(0.0),
            )
        }
        LawKind::Harmonic => {
            check_keys(
                &what("harmonic"),
                &given,
                &["amplitude", "frequency", "mean", "phase"],
                2,
            )?;
            MotionLaw::harmonic(
                m.mean.unwrap_or(0.0) * q,
                val(m.amplitude) * q,
                val(m.frequency),
                m.phase.unwrap_or(0.0) * angle,
            )
        }
        LawKind::Spline => {
            let (times, values) = match &m.file {
                Some(file) => {
                    check_keys(&what("spline"), &given, &["file", "ends"], 1)?;
                    read_samples(&base_dir.join(file), file)?
                }
                None => {
                    check_keys(&what("spline"), &given, &["times", "values", "ends"], 2)?;
                    (
                        m.times.clone().unwrap_or_default(),
                        m.values.clone().unwrap_or_default(),
                    )
                }
            };
            let ends = match m.ends {
                None | Some(SplineEndsName::Natural) => SplineEnds::Natural,
                Some(SplineEndsName::Clamped) => SplineEnds::Clamped,
            };
            let values = values.into_iter().map(|v| v * q).collect();
            MotionLaw::spline(times, values, ends).map_err(|e| {
                if m.file.is_some() {
                    ModelError::new("file", format!("in the samples of the file: {e}"))
                } else {
                    e
                }
            })
        }
    }
}

/// Reads `t,q` samples from a CSV file: two numeric columns, `#` comments,
/// and an optional header row as the first line, with no number in it.
fn read_samples(path: &Path, shown: &str) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ModelError::new("file", format!("cannot read `{shown}`: {e}")))?;
    let (mut times, mut values) = (Vec::new(), Vec::new());
    let mut first = true;
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let numbers: Vec<Option<f64>> = fields.iter().map(|f| f.parse().ok()).collect();
        let is_header = first && fields.len() == 2 && numbers.iter().all(Option::is_none);
        first = false;
        match numbers[..] {
            _ if is_header => {}
            [Some(t), Some(q)] => {
                times.push(t);
                values.push(q);
            }
            _ => {
                return Err(ModelError::new(
                    "file",
                    format!(
                        "`{shown}` line {}: expected two numbers `t, q`, found `{line}`",
                        n + 1
                    ),
                ));
            }
        }
    }
    Ok((times, values))
}
