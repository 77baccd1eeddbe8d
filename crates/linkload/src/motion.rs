//! Motion laws of one generalized coordinate: q(t) with exact q̇ and q̈.
//!
//! A [`MotionLaw`] is built once by a checked constructor, which validates the
//! parameters and precomputes whatever the law needs (durations of the
//! trapezoid phases, second derivatives of a spline). Evaluation with
//! [`MotionLaw::eval`] is then infallible, allocation-free and uses closed
//! forms, so q̇ and q̈ are exact up to rounding (no numerical differentiation).
//!
//! q is in rad for a revolute joint and in m for a prismatic one; time is in s.
//! Error paths are keys relative to the motion table (`t1`, `times[3]`, entries counted from 1).

use crate::error::{ModelError, finite, positive};

/// Unit of q, for messages (the joint type is not known here).
const Q_UNIT: &str = "rad or m";
/// Unit of q̇.
const V_UNIT: &str = "rad/s or m/s";
/// Unit of q̈.
const A_UNIT: &str = "rad/s² or m/s²";
/// Unit of time.
const T_UNIT: &str = "s";

/// State of one generalized coordinate at an instant: q (rad or m), q̇
/// (rad/s or m/s) and q̈ (rad/s² or m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointState {
    /// Position q, in rad (revolute) or m (prismatic).
    pub q: f64,
    /// Velocity q̇, in rad/s or m/s.
    pub qd: f64,
    /// Acceleration q̈, in rad/s² or m/s².
    pub qdd: f64,
}

impl JointState {
    /// At rest at `q`: q̇ = q̈ = 0.
    fn rest(q: f64) -> Self {
        Self {
            q,
            qd: 0.0,
            qdd: 0.0,
        }
    }
}

/// End conditions of a cubic spline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SplineEnds {
    /// q̈ = 0 at both ends.
    #[default]
    Natural,
    /// q̇ = 0 at both ends (the motion starts and ends at rest).
    Clamped,
}

/// A motion law q(t) of one generalized coordinate, t in s.
///
/// Construct with the checked constructors; evaluation never fails.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionLaw {
    law: Law,
    /// Time scaling: the law runs `speed` times as fast as given.
    speed: f64,
}

/// The laws with their precomputed data.
#[derive(Debug, Clone, PartialEq)]
enum Law {
    Fixed {
        q: f64,
    },
    ConstantVelocity {
        q0: f64,
        v: f64,
    },
    ConstantAcceleration {
        q0: f64,
        v0: f64,
        acc: f64,
    },
    /// Rest-to-rest polynomial blend from q0 at t0 to q1 at t1.
    Blend {
        shape: Shape,
        q0: f64,
        q1: f64,
        t0: f64,
        t1: f64,
    },
    Trapezoidal(Trapezoid),
    Harmonic {
        mean: f64,
        amplitude: f64,
        /// Angular frequency ω = 2π·frequency, in rad/s.
        omega: f64,
        phase: f64,
    },
    Spline(Spline),
}

/// Normalized rest-to-rest profile p(s) on s ∈ [0, 1], p(0) = 0, p(1) = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// p = 3s² − 2s³: p'(0) = p'(1) = 0.
    Cubic,
    /// p = 10s³ − 15s⁴ + 6s⁵: p' and p'' vanish at s = 0 and s = 1.
    Quintic,
}

impl Shape {
    /// (p, p', p'') at `s`.
    fn profile(self, s: f64) -> (f64, f64, f64) {
        let r = 1.0 - s;
        match self {
            Shape::Cubic => (s * s * (3.0 - 2.0 * s), 6.0 * s * r, 6.0 - 12.0 * s),
            // p' = 30 s² (1 − s)², p'' = 60 s (1 − s)(1 − 2s).
            Shape::Quintic => (
                s * s * s * (10.0 + s * (6.0 * s - 15.0)),
                30.0 * s * s * r * r,
                60.0 * s * r * (1.0 - 2.0 * s),
            ),
        }
    }
}

/// Trapezoidal velocity profile, times relative to its start `t0`.
#[derive(Debug, Clone, PartialEq)]
struct Trapezoid {
    t0: f64,
    q0: f64,
    q1: f64,
    /// Signed acceleration of the first phase, ±a_max.
    acc: f64,
    /// Signed peak velocity (v_max, or √(|Δq|·a_max) if triangular).
    v_peak: f64,
    /// Duration of the acceleration (and of the deceleration) phase, in s.
    t_acc: f64,
    /// Duration of the cruise phase (0 if triangular), in s.
    t_cruise: f64,
    /// Total duration 2·t_acc + t_cruise, in s.
    duration: f64,
}

impl Trapezoid {
    fn eval(&self, t: f64) -> JointState {
        let tau = t - self.t0;
        let (a, v) = (self.acc, self.v_peak);
        if tau <= 0.0 {
            JointState::rest(self.q0)
        } else if tau < self.t_acc {
            JointState {
                q: self.q0 + 0.5 * a * tau * tau,
                qd: a * tau,
                qdd: a,
            }
        } else if tau < self.t_acc + self.t_cruise {
            JointState {
                q: self.q0 + 0.5 * a * self.t_acc * self.t_acc + v * (tau - self.t_acc),
                qd: v,
                qdd: 0.0,
            }
        } else if tau < self.duration {
            // Deceleration written from the end, so that q reaches q1 exactly.
            let r = self.duration - tau;
            JointState {
                q: self.q1 - 0.5 * a * r * r,
                qd: a * r,
                qdd: -a,
            }
        } else {
            JointState::rest(self.q1)
        }
    }
}

/// C² cubic spline through (times[k], values[k]) with second derivatives `m`
/// at the knots.
#[derive(Debug, Clone, PartialEq)]
struct Spline {
    times: Vec<f64>,
    values: Vec<f64>,
    m: Vec<f64>,
}

impl Spline {
    fn eval(&self, t: f64) -> JointState {
        let n = self.times.len();
        if t < self.times[0] {
            return JointState::rest(self.values[0]);
        }
        if t > self.times[n - 1] {
            return JointState::rest(self.values[n - 1]);
        }
        // Piece k covers [times[k], times[k+1]]; the last knot belongs to the last piece.
        let k = self
            .times
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(n - 2);
        let (y0, y1) = (self.values[k], self.values[k + 1]);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let h = self.times[k + 1] - self.times[k];
        // Weights a = (t₁ − t)/h, b = (t − t₀)/h; q̈ is linear in between:
        //   q  = a y₀ + b y₁ + h²/6 [(a³ − a) m₀ + (b³ − b) m₁]
        //   q̇  = (y₁ − y₀)/h + h/6 [−(3a² − 1) m₀ + (3b² − 1) m₁]
        //   q̈  = a m₀ + b m₁
        let a = (self.times[k + 1] - t) / h;
        let b = (t - self.times[k]) / h;
        JointState {
            q: a * y0 + b * y1 + h * h / 6.0 * ((a * a * a - a) * m0 + (b * b * b - b) * m1),
            qd: (y1 - y0) / h + h / 6.0 * ((3.0 * b * b - 1.0) * m1 - (3.0 * a * a - 1.0) * m0),
            qdd: a * m0 + b * m1,
        }
    }
}

/// Second derivatives at the knots of the C² cubic spline through (t, y),
/// n = t.len() ≥ 2, t strictly increasing.
///
/// Continuity of q̇ at interior knot i (h₋ = tᵢ − tᵢ₋₁, h₊ = tᵢ₊₁ − tᵢ) gives
///   h₋ mᵢ₋₁ + 2(h₋ + h₊) mᵢ + h₊ mᵢ₊₁ = 6[(yᵢ₊₁ − yᵢ)/h₊ − (yᵢ − yᵢ₋₁)/h₋];
/// the end rows are m = 0 (natural) or q̇ = 0 (clamped):
///   2h m₀ + h m₁ = 6(y₁ − y₀)/h,   h mₙ₋₂ + 2h mₙ₋₁ = −6(yₙ₋₁ − yₙ₋₂)/h.
/// The system is strictly diagonally dominant, so the Thomas algorithm is stable.
fn second_derivatives(t: &[f64], y: &[f64], ends: SplineEnds) -> Vec<f64> {
    let n = t.len();
    let (mut sub, mut diag, mut sup, mut rhs) =
        (vec![0.0; n], vec![1.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 1..n - 1 {
        let (hl, hr) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        sub[i] = hl;
        diag[i] = 2.0 * (hl + hr);
        sup[i] = hr;
        rhs[i] = 6.0 * ((y[i + 1] - y[i]) / hr - (y[i] - y[i - 1]) / hl);
    }
    if ends == SplineEnds::Clamped {
        let h = t[1] - t[0];
        diag[0] = 2.0 * h;
        sup[0] = h;
        rhs[0] = 6.0 * (y[1] - y[0]) / h;
        let h = t[n - 1] - t[n - 2];
        sub[n - 1] = h;
        diag[n - 1] = 2.0 * h;
        rhs[n - 1] = -6.0 * (y[n - 1] - y[n - 2]) / h;
    }
    // Thomas algorithm: forward elimination (sup and rhs overwritten), back substitution.
    sup[0] /= diag[0];
    rhs[0] /= diag[0];
    for i in 1..n {
        let pivot = diag[i] - sub[i] * sup[i - 1];
        sup[i] /= pivot;
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / pivot;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= sup[i] * rhs[i + 1];
    }
    rhs
}

/// Checks that `t1` is later than `t0`.
fn later(t0: f64, t1: f64) -> Result<(), ModelError> {
    if t1 > t0 {
        Ok(())
    } else {
        Err(ModelError::new(
            "t1",
            format!("must be later than t0 = {t0} s, got {t1} s"),
        ))
    }
}

impl MotionLaw {
    fn new(law: Law) -> Self {
        Self { law, speed: 1.0 }
    }

    /// The same law run `k` times as fast: q_k(t) = q(k t), so q̇ scales by k
    /// and q̈ by k² (a cycle of duration T becomes one of T/k).
    ///
    /// # Errors
    /// `speed` for a factor that is not positive and finite.
    pub fn time_scaled(&self, k: f64) -> Result<MotionLaw, ModelError> {
        let k = crate::error::positive("speed", k, "")?;
        Ok(MotionLaw {
            law: self.law.clone(),
            speed: self.speed * k,
        })
    }

    /// The coordinate stays at `q` (rad or m).
    pub fn fixed(q: f64) -> Result<Self, ModelError> {
        let q = finite("q", q, Q_UNIT)?;
        Ok(Self::new(Law::Fixed { q }))
    }

    /// q = q0 + v·t, with `q0` in rad or m and `v` in rad/s or m/s.
    pub fn constant_velocity(q0: f64, v: f64) -> Result<Self, ModelError> {
        let q0 = finite("q0", q0, Q_UNIT)?;
        let v = finite("v", v, V_UNIT)?;
        Ok(Self::new(Law::ConstantVelocity { q0, v }))
    }

    /// q = q0 + v0·t + acc·t²/2, with `q0` in rad or m, `v0` in rad/s or m/s
    /// and `acc` in rad/s² or m/s².
    pub fn constant_acceleration(q0: f64, v0: f64, acc: f64) -> Result<Self, ModelError> {
        let q0 = finite("q0", q0, Q_UNIT)?;
        let v0 = finite("v0", v0, V_UNIT)?;
        let acc = finite("acc", acc, A_UNIT)?;
        Ok(Self::new(Law::ConstantAcceleration { q0, v0, acc }))
    }

    /// Rest-to-rest cubic from `q0` at `t0` to `q1` at `t1` (q in rad or m,
    /// t in s): q = q0 + (q1 − q0)(3s² − 2s³), s = (t − t0)/(t1 − t0), zero
    /// velocity at both ends. Holds q0 before t0 and q1 after t1; q̈ jumps at
    /// t0 and t1.
    pub fn cubic(q0: f64, q1: f64, t0: f64, t1: f64) -> Result<Self, ModelError> {
        Self::blend(Shape::Cubic, q0, q1, t0, t1)
    }

    /// Rest-to-rest quintic from `q0` at `t0` to `q1` at `t1` (q in rad or m,
    /// t in s): q = q0 + (q1 − q0)(10s³ − 15s⁴ + 6s⁵), zero velocity and
    /// acceleration at both ends. Holds q0 before t0 and q1 after t1.
    pub fn quintic(q0: f64, q1: f64, t0: f64, t1: f64) -> Result<Self, ModelError> {
        Self::blend(Shape::Quintic, q0, q1, t0, t1)
    }

    fn blend(shape: Shape, q0: f64, q1: f64, t0: f64, t1: f64) -> Result<Self, ModelError> {
        let q0 = finite("q0", q0, Q_UNIT)?;
        let q1 = finite("q1", q1, Q_UNIT)?;
        let t0 = finite("t0", t0, T_UNIT)?;
        let t1 = finite("t1", t1, T_UNIT)?;
        later(t0, t1)?;
        Ok(Self::new(Law::Blend {
            shape,
            q0,
            q1,
            t0,
            t1,
        }))
    }

    /// Trapezoidal velocity profile from `q0` at rest at `t0` (s) to `q1` at
    /// rest: accelerate at `a_max` (rad/s² or m/s², > 0), cruise at `v_max`
    /// (rad/s or m/s, > 0), decelerate at `a_max`.
    ///
    /// If |q1 − q0| < v_max²/a_max the cruise speed is never reached and the
    /// profile is triangular with peak speed √(|q1 − q0|·a_max). Works in
    /// either direction and for q1 = q0 (no motion). Holds q0 before t0 and
    /// q1 after the end of the motion (the last of [`breakpoints`](Self::breakpoints)).
    pub fn trapezoidal(
        q0: f64,
        q1: f64,
        v_max: f64,
        a_max: f64,
        t0: f64,
    ) -> Result<Self, ModelError> {
        let q0 = finite("q0", q0, Q_UNIT)?;
        let q1 = finite("q1", q1, Q_UNIT)?;
        let v_max = positive("v_max", v_max, V_UNIT)?;
        let a_max = positive("a_max", a_max, A_UNIT)?;
        let t0 = finite("t0", t0, T_UNIT)?;
        let dist = (q1 - q0).abs();
        let sign = if q1 < q0 { -1.0 } else { 1.0 };
        // Accelerating to v_max and back covers v_max²/a_max.
        let (t_acc, t_cruise, v_peak) = if dist < v_max * v_max / a_max {
            let t_acc = (dist / a_max).sqrt();
            (t_acc, 0.0, a_max * t_acc)
        } else {
            (v_max / a_max, (dist - v_max * v_max / a_max) / v_max, v_max)
        };
        Ok(Self::new(Law::Trapezoidal(Trapezoid {
            t0,
            q0,
            q1,
            acc: sign * a_max,
            v_peak: sign * v_peak,
            t_acc,
            t_cruise,
            duration: 2.0 * t_acc + t_cruise,
        })))
    }

    /// q = mean + amplitude·sin(2π·frequency·t + phase), with `mean` and
    /// `amplitude` in rad or m, `frequency` in Hz (> 0) and `phase` in rad.
    pub fn harmonic(
        mean: f64,
        amplitude: f64,
        frequency: f64,
        phase: f64,
    ) -> Result<Self, ModelError> {
        let mean = finite("mean", mean, Q_UNIT)?;
        let amplitude = finite("amplitude", amplitude, Q_UNIT)?;
        let frequency = positive("frequency", frequency, "Hz")?;
        let phase = finite("phase", phase, "rad")?;
        Ok(Self::new(Law::Harmonic {
            mean,
            amplitude,
            omega: std::f64::consts::TAU * frequency,
            phase,
        }))
    }

    /// C² cubic spline through the points (`times[k]` in s, `values[k]` in
    /// rad or m), with the given end conditions.
    ///
    /// Needs at least 2 points, as many values as times, finite values and
    /// finite, strictly increasing times. Outside `[times[0], times[last]]` the
    /// end value is held (q̇ = q̈ = 0). A two-point natural spline is a
    /// straight line; a two-point clamped spline is the rest-to-rest cubic.
    pub fn spline(times: Vec<f64>, values: Vec<f64>, ends: SplineEnds) -> Result<Self, ModelError> {
        if values.len() != times.len() {
            return Err(ModelError::new(
                "values",
                format!(
                    "has {} entries but times has {}; every time needs exactly one value",
                    values.len(),
                    times.len()
                ),
            ));
        }
        if times.len() < 2 {
            return Err(ModelError::new(
                "times",
                format!("needs at least 2 points, got {}", times.len()),
            ));
        }
        // Paths count entries from 1, like every index in model-file messages.
        for (k, (&t, &y)) in times.iter().zip(&values).enumerate() {
            let entry = k + 1;
            finite(&format!("times[{entry}]"), t, T_UNIT)?;
            finite(&format!("values[{entry}]"), y, Q_UNIT)?;
            if k > 0 && t <= times[k - 1] {
                return Err(ModelError::new(
                    format!("times[{entry}]"),
                    format!(
                        "is {t} s, which is not after times[{k}] = {} s; times must be strictly increasing",
                        times[k - 1]
                    ),
                ));
            }
        }
        let m = second_derivatives(&times, &values, ends);
        Ok(Self::new(Law::Spline(Spline { times, values, m })))
    }

    /// State at time `t` (s), from the exact closed form of the law.
    ///
    /// At a breakpoint itself the value of a discontinuous derivative is one
    /// of its one-sided limits. A non-finite `t` gives an unspecified
    /// (possibly NaN) state; this never panics.
    pub fn eval(&self, t: f64) -> JointState {
        if self.speed == 1.0 {
            return self.eval_unscaled(t);
        }
        let k = self.speed;
        let s = self.eval_unscaled(k * t);
        JointState {
            q: s.q,
            qd: s.qd * k,
            qdd: s.qdd * k * k,
        }
    }

    fn eval_unscaled(&self, t: f64) -> JointState {
        match &self.law {
            Law::Fixed { q } => JointState::rest(*q),
            Law::ConstantVelocity { q0, v } => JointState {
                q: q0 + v * t,
                qd: *v,
                qdd: 0.0,
            },
            Law::ConstantAcceleration { q0, v0, acc } => JointState {
                q: q0 + t * (v0 + 0.5 * acc * t),
                qd: v0 + acc * t,
                qdd: *acc,
            },
            &Law::Blend {
                shape,
                q0,
                q1,
                t0,
                t1,
            } => {
                if t < t0 {
                    return JointState::rest(q0);
                }
                if t > t1 {
                    return JointState::rest(q1);
                }
                let (dq, dt) = (q1 - q0, t1 - t0);
                let s = (t - t0) / dt;
                let (p, dp, ddp) = shape.profile(s);
                // p(s) + p(1 − s) = 1: the second half is written from q1,
                // so that q(t1) = q1 exactly.
                let q = if s <= 0.5 {
                    q0 + dq * p
                } else {
                    q1 - dq * shape.profile((t1 - t) / dt).0
                };
                JointState {
                    q,
                    qd: dq * dp / dt,
                    qdd: dq * ddp / (dt * dt),
                }
            }
            Law::Trapezoidal(trap) => trap.eval(t),
            Law::Harmonic {
                mean,
                amplitude,
                omega,
                phase,
            } => {
                let (sin, cos) = (omega * t + phase).sin_cos();
                JointState {
                    q: mean + amplitude * sin,
                    qd: amplitude * omega * cos,
                    qdd: -amplitude * omega * omega * sin,
                }
            }
            Law::Spline(spline) => spline.eval(t),
        }
    }

    /// Instants (s, increasing) where q̈ or a higher derivative may be
    /// discontinuous: t0 and t1 of a cubic or quintic, the distinct corner
    /// instants of a trapezoid (start, end of acceleration, start of
    /// deceleration, end; a single t0 if q1 = q0), the knots of a spline.
    /// Empty for smooth laws.
    pub fn breakpoints(&self) -> Vec<f64> {
        let k = self.speed;
        let mut out = self.breakpoints_unscaled();
        out.iter_mut().for_each(|t| *t /= k);
        out
    }

    fn breakpoints_unscaled(&self) -> Vec<f64> {
        match &self.law {
            Law::Fixed { .. }
            | Law::ConstantVelocity { .. }
            | Law::ConstantAcceleration { .. }
            | Law::Harmonic { .. } => Vec::new(),
            Law::Blend { t0, t1, .. } => vec![*t0, *t1],
            Law::Trapezoidal(trap) => {
                let mut corners: Vec<f64> =
                    [0.0, trap.t_acc, trap.t_acc + trap.t_cruise, trap.duration]
                        .iter()
                        .map(|tau| trap.t0 + tau)
                        .collect();
                corners.dedup();
                corners
            }
            Law::Spline(spline) => spline.times.clone(),
        }
    }

    /// The interval `(start, end)` (s) outside which the law holds q still,
    /// for laws that move only for a while (cubic, quintic, trapezoidal,
    /// spline); `None` for laws that move, or rest, for all time.
    pub fn moving_span(&self) -> Option<(f64, f64)> {
        let span = match &self.law {
            Law::Fixed { .. }
            | Law::ConstantVelocity { .. }
            | Law::ConstantAcceleration { .. }
            | Law::Harmonic { .. } => None,
            Law::Blend { t0, t1, .. } => Some((*t0, *t1)),
            Law::Trapezoidal(trap) => Some((trap.t0, trap.t0 + trap.duration)),
            Law::Spline(spline) => Some((spline.times[0], spline.times[spline.times.len() - 1])),
        };
        span.map(|(a, b)| (a / self.speed, b / self.speed))
    }

    /// Name of the law as in the model file: `fixed`, `constant_velocity`,
    /// `constant_acceleration`, `cubic`, `quintic`, `trapezoidal`,
    /// `harmonic` or `spline`.
    pub fn name(&self) -> &'static str {
        match &self.law {
            Law::Fixed { .. } => "fixed",
            Law::ConstantVelocity { .. } => "constant_velocity",
            Law::ConstantAcceleration { .. } => "constant_acceleration",
            Law::Blend {
                shape: Shape::Cubic,
                ..
            } => "cubic",
            Law::Blend {
                shape: Shape::Quintic,
                ..
            } => "quintic",
            Law::Trapezoidal(_) => "trapezoidal",
            Law::Harmonic { .. } => "harmonic",
            Law::Spline(_) => "spline",
        }
    }
}

#[cfg(test)]
mod time_scaling_tests {
    use super::*;

    #[test]
    fn a_time_scaled_law_runs_faster_with_scaled_derivatives() {
        let law = MotionLaw::quintic(0.2, 1.4, 0.1, 0.9).expect("valid");
        let k = 2.5;
        let fast = law.time_scaled(k).expect("positive");
        for t in [0.0, 0.1, 0.2, 0.3, 0.5] {
            let (a, b) = (law.eval(k * t), fast.eval(t));
            assert_eq!(b.q, a.q);
            assert!((b.qd - k * a.qd).abs() <= 1e-15 * (1.0 + a.qd.abs()) * k);
            assert!((b.qdd - k * k * a.qdd).abs() <= 1e-15 * (1.0 + a.qdd.abs()) * k * k);
        }
        assert_eq!(fast.moving_span(), Some((0.1 / k, 0.9 / k)));
        assert!(law.time_scaled(0.0).is_err() && law.time_scaled(f64::NAN).is_err());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type R = Result<(), ModelError>;

    /// Step of the first-derivative stencil (q(t+h) − q(t−h))/2h; its error is
    /// about h²|q'''|/6 + ε|q|/h ≈ 1e-10 scale for the laws below.
    const H1: f64 = 1e-5;
    /// Step of the second-derivative stencil (q(t+h) − 2q(t) + q(t−h))/h²; its
    /// error is about h²|q''''|/12 + 4ε|q|/h² ≈ 1e-7 scale (a larger step than
    /// H1, because rounding is amplified by 1/h²).
    const H2: f64 = 1e-4;
    /// Tolerance of the finite-difference checks, relative to the largest
    /// |q̇| (resp. |q̈|) of the law over the sampled times, floored at 1.
    const FD_TOL: f64 = 1e-6;

    fn max_abs(law: &MotionLaw, ts: &[f64], f: impl Fn(JointState) -> f64) -> f64 {
        ts.iter().map(|&t| f(law.eval(t)).abs()).fold(1.0, f64::max)
    }

    /// Checks q̇ and q̈ of `law` against central differences of q (and q̈
    /// against differences of q̇) at ~1000 times spread over [a, b], skipping
    /// times within 2·H2 of a breakpoint.
    fn check_derivatives(law: &MotionLaw, a: f64, b: f64) {
        let n = 1000;
        // The irrational offset keeps the samples off round breakpoints.
        let ts: Vec<f64> = (0..n)
            .map(|i| a + (b - a) * (i as f64 + std::f64::consts::FRAC_1_SQRT_2) / n as f64)
            .collect();
        let tol_qd = FD_TOL * max_abs(law, &ts, |s| s.qd);
        let tol_qdd = FD_TOL * max_abs(law, &ts, |s| s.qdd);
        let bps = law.breakpoints();
        let q = |t: f64| law.eval(t).q;
        let mut checked = 0;
        for &t in &ts {
            if bps.iter().any(|&bp| (t - bp).abs() <= 2.0 * H2) {
                continue;
            }
            checked += 1;
            let s = law.eval(t);
            let qd_fd = (q(t + H1) - q(t - H1)) / (2.0 * H1);
            let qdd_fd = (q(t + H2) - 2.0 * q(t) + q(t - H2)) / (H2 * H2);
            let qdd_fd1 = (law.eval(t + H1).qd - law.eval(t - H1).qd) / (2.0 * H1);
            let name = law.name();
            assert!(
                (s.qd - qd_fd).abs() <= tol_qd,
                "{name} at t = {t}: q̇ = {}, finite difference {qd_fd}",
                s.qd
            );
            assert!(
                (s.qdd - qdd_fd).abs() <= tol_qdd,
                "{name} at t = {t}: q̈ = {}, second difference of q {qdd_fd}",
                s.qdd
            );
            assert!(
                (s.qdd - qdd_fd1).abs() <= tol_qdd,
                "{name} at t = {t}: q̈ = {}, difference of q̇ {qdd_fd1}",
                s.qdd
            );
        }
        assert!(checked > n / 2, "only {checked} of {n} samples checked");
    }

    fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
        assert!(
            (actual - expected).abs() <= tol,
            "{what}: got {actual}, expected {expected} (tolerance {tol})"
        );
    }

    fn assert_rest(s: JointState, q: f64, what: &str) {
        assert_eq!(s, JointState::rest(q), "{what}");
    }

    /// Non-uniform knots and wiggly values for the spline tests.
    const KNOTS: [f64; 6] = [0.0, 0.4, 1.1, 1.5, 2.6, 3.0];
    const SAMPLES: [f64; 6] = [0.0, 0.8, -0.3, 0.5, 1.2, 0.9];

    fn sample_spline(ends: SplineEnds) -> Result<MotionLaw, ModelError> {
        MotionLaw::spline(KNOTS.to_vec(), SAMPLES.to_vec(), ends)
    }

    #[test]
    fn derivatives_match_finite_differences() -> R {
        let cases = [
            (MotionLaw::fixed(0.7)?, -1.0, 1.0),
            (MotionLaw::constant_velocity(0.3, -1.2)?, -3.0, 3.0),
            (MotionLaw::constant_acceleration(0.1, 0.5, -2.0)?, -3.0, 3.0),
            (MotionLaw::cubic(0.2, 1.4, 0.5, 2.0)?, -0.5, 3.0),
            (MotionLaw::quintic(-0.3, 0.9, 1.0, 1.8)?, 0.0, 3.0),
            (MotionLaw::trapezoidal(0.0, 2.0, 1.0, 2.0, 0.3)?, -0.5, 3.5),
            (MotionLaw::trapezoidal(0.0, 0.32, 1.0, 2.0, 0.0)?, -0.5, 1.5),
            (
                MotionLaw::trapezoidal(1.0, -2.0, 1.5, 3.0, -1.0)?,
                -2.0,
                2.5,
            ),
            (MotionLaw::harmonic(0.1, 0.5, 2.0, 0.3)?, -1.0, 1.0),
            (sample_spline(SplineEnds::Natural)?, -0.5, 3.5),
            (sample_spline(SplineEnds::Clamped)?, -0.5, 3.5),
        ];
        for (law, a, b) in &cases {
            check_derivatives(law, *a, *b);
        }
        Ok(())
    }

    #[test]
    fn simple_laws_have_closed_forms() -> R {
        assert_rest(MotionLaw::fixed(0.7)?.eval(12.0), 0.7, "fixed");
        let s = MotionLaw::constant_velocity(0.3, -1.2)?.eval(2.0);
        assert_close(s.q, 0.3 - 2.4, 1e-15, "constant velocity q");
        assert_eq!((s.qd, s.qdd), (-1.2, 0.0));
        let s = MotionLaw::constant_acceleration(0.1, 0.5, -2.0)?.eval(3.0);
        assert_close(s.q, 0.1 + 1.5 - 9.0, 1e-14, "constant acceleration q");
        assert_close(s.qd, 0.5 - 6.0, 1e-15, "constant acceleration q̇");
        assert_eq!(s.qdd, -2.0);
        let h = MotionLaw::harmonic(0.1, 0.5, 2.0, 0.3)?;
        assert_close(
            h.eval(0.0).q,
            0.1 + 0.5 * 0.3_f64.sin(),
            1e-15,
            "harmonic q(0)",
        );
        // A quarter period after q = mean (phase 0): the maximum, q̈ = −A ω².
        let s = MotionLaw::harmonic(0.1, 0.5, 2.0, 0.0)?.eval(0.125);
        let omega = 4.0 * std::f64::consts::PI;
        assert_close(s.q, 0.6, 1e-15, "harmonic peak q");
        assert_close(s.qd, 0.0, 1e-14, "harmonic peak q̇");
        assert_close(s.qdd, -0.5 * omega * omega, 1e-12, "harmonic peak q̈");
        Ok(())
    }

    #[test]
    fn cubic_and_quintic_boundaries() -> R {
        // In floating point 0.7 + (0.1 − 0.7) ≠ 0.1: q(t1) = q1 exactly is not automatic.
        let (q0, q1, t0, t1) = (0.7, 0.1, 0.5, 2.0);
        for law in [
            MotionLaw::cubic(q0, q1, t0, t1)?,
            MotionLaw::quintic(q0, q1, t0, t1)?,
        ] {
            let name = law.name();
            let (start, end) = (law.eval(t0), law.eval(t1));
            assert_eq!(start.q, q0, "{name}: q(t0)");
            assert_eq!(end.q, q1, "{name}: q(t1)");
            assert_eq!(start.qd, 0.0, "{name}: q̇(t0)");
            assert_close(end.qd, 0.0, 1e-15, &format!("{name}: q̇(t1)"));
            // Midpoint: half way, by symmetry of the profile.
            assert_close(law.eval(1.25).q, 0.4, 1e-15, &format!("{name}: q(mid)"));
            assert_rest(law.eval(t0 - 1.0), q0, "hold before t0");
            assert_rest(law.eval(t0 - 1e-12), q0, "hold just before t0");
            assert_rest(law.eval(t1 + 1e-12), q1, "hold just after t1");
            assert_rest(law.eval(t1 + 5.0), q1, "hold after t1");
            assert_eq!(law.breakpoints(), vec![t0, t1]);
        }
        // Cubic: q̈ jumps to ±6Δq/T² at the ends; quintic: zero acceleration there.
        let dt = t1 - t0;
        let cubic = MotionLaw::cubic(q0, q1, t0, t1)?;
        assert_close(
            cubic.eval(t0).qdd,
            6.0 * (q1 - q0) / (dt * dt),
            1e-14,
            "cubic q̈(t0)",
        );
        assert_close(
            cubic.eval(t1).qdd,
            -6.0 * (q1 - q0) / (dt * dt),
            1e-14,
            "cubic q̈(t1)",
        );
        assert_close(
            cubic.eval(1.25).qd,
            1.5 * (q1 - q0) / dt,
            1e-15,
            "cubic peak q̇",
        );
        let quintic = MotionLaw::quintic(q0, q1, t0, t1)?;
        assert_eq!(quintic.eval(t0).qdd, 0.0, "quintic q̈(t0)");
        assert_close(quintic.eval(t1).qdd, 0.0, 1e-15, "quintic q̈(t1)");
        assert_close(
            quintic.eval(1.25).qd,
            1.875 * (q1 - q0) / dt,
            1e-15,
            "quintic peak q̇",
        );
        Ok(())
    }

    /// Dense samples over the motion, checking the speed and acceleration limits.
    fn assert_within_limits(law: &MotionLaw, v_max: f64, a_max: f64, end: f64) {
        for i in 0..=4000 {
            let s = law.eval(end * f64::from(i) / 4000.0);
            assert!(
                s.qd.abs() <= v_max * (1.0 + 1e-12),
                "|q̇| = {} > v_max",
                s.qd
            );
            assert!(s.qdd.abs() <= a_max, "|q̈| = {} > a_max", s.qdd);
        }
    }

    #[test]
    fn trapezoid_with_cruise() -> R {
        // Δq = 2, v_max = 1, a_max = 2: 0.5 s accelerating over 0.25,
        // 1.5 s cruising over 1.5, 0.5 s decelerating over 0.25.
        let t0 = 0.3;
        let law = MotionLaw::trapezoidal(0.0, 2.0, 1.0, 2.0, t0)?;
        let bps = law.breakpoints();
        let expected = [t0, t0 + 0.5, t0 + 2.0, t0 + 2.5];
        assert_eq!(bps.len(), 4);
        for (bp, ex) in bps.iter().zip(expected) {
            assert_close(*bp, ex, 1e-15, "trapezoid corner");
        }
        let end = bps[3];
        assert_rest(law.eval(t0), 0.0, "start");
        assert_close(law.eval(end).q, 2.0, 1e-15, "q at the end");
        assert_close(law.eval(end).qd, 0.0, 1e-14, "q̇ at the end");
        assert_rest(law.eval(t0 - 1.0), 0.0, "hold before");
        assert_rest(law.eval(end + 1e-9), 2.0, "hold just after");
        assert_rest(law.eval(end + 10.0), 2.0, "hold after");
        assert_close(law.eval(t0 + 0.5).q, 0.25, 1e-15, "end of acceleration");
        assert_close(law.eval(t0 + 0.25).qdd, 2.0, 0.0, "accelerating");
        let cruise = law.eval(t0 + 1.0);
        assert_close(cruise.q, 0.75, 1e-15, "cruise q");
        assert_eq!((cruise.qd, cruise.qdd), (1.0, 0.0), "cruise");
        assert_close(law.eval(t0 + 2.25).qdd, -2.0, 0.0, "decelerating");
        assert_within_limits(&law, 1.0, 2.0, end + 1.0);
        Ok(())
    }

    #[test]
    fn triangular_trapezoid() -> R {
        // Δq = 0.32 < v_max²/a_max = 0.5: peak speed √(0.32·2) = 0.8 at 0.4 s.
        let law = MotionLaw::trapezoidal(0.0, 0.32, 1.0, 2.0, 0.0)?;
        let bps = law.breakpoints();
        assert_eq!(bps.len(), 3, "{bps:?}");
        assert_close(bps[1], 0.4, 1e-15, "peak instant");
        assert_close(bps[2], 0.8, 1e-15, "end");
        let peak = law.eval(0.4);
        assert_close(peak.q, 0.16, 1e-15, "q at the peak");
        assert_close(peak.qd, 0.8, 1e-15, "peak speed");
        assert_close(law.eval(0.8).q, 0.32, 1e-16, "q at the end");
        assert_rest(law.eval(0.8 + 1e-12), 0.32, "hold after");
        assert_within_limits(&law, 0.8, 2.0, 1.0);
        Ok(())
    }

    #[test]
    fn trapezoid_backwards_and_still() -> R {
        // Δq = −3, v_max = 1.5, a_max = 3: 0.5 s, 1.5 s, 0.5 s.
        let t0 = -1.0;
        let law = MotionLaw::trapezoidal(1.0, -2.0, 1.5, 3.0, t0)?;
        let end = t0 + 2.5;
        assert_close(law.breakpoints()[3], end, 1e-15, "end");
        assert_close(law.eval(end).q, -2.0, 1e-15, "q at the end");
        assert_eq!(law.eval(t0 + 0.2).qdd, -3.0, "accelerating downwards");
        assert_eq!(law.eval(t0 + 1.0).qd, -1.5, "cruising downwards");
        assert_eq!(law.eval(t0 + 2.2).qdd, 3.0, "braking");
        let mut prev = f64::INFINITY;
        for i in 0..=1000 {
            let s = law.eval(t0 - 0.5 + 3.5 * f64::from(i) / 1000.0);
            assert!(s.qd <= 0.0 && s.q <= prev, "not monotone at sample {i}");
            prev = s.q;
        }
        assert_within_limits(&law, 1.5, 3.0, end + 1.0);
        assert_rest(law.eval(end + 1.0), -2.0, "hold after");

        let still = MotionLaw::trapezoidal(0.4, 0.4, 1.0, 1.0, 2.0)?;
        for t in [0.0, 2.0, 2.1, 5.0] {
            assert_rest(still.eval(t), 0.4, "no motion");
        }
        assert_eq!(still.breakpoints(), vec![2.0]);
        Ok(())
    }

    #[test]
    fn spline_reproduces_samples() -> R {
        for ends in [SplineEnds::Natural, SplineEnds::Clamped] {
            let law = sample_spline(ends)?;
            assert_eq!(law.breakpoints(), KNOTS.to_vec());
            for (&t, &y) in KNOTS.iter().zip(&SAMPLES) {
                assert_close(law.eval(t).q, y, 1e-12 * y.abs().max(1.0), "sample");
            }
            assert_rest(law.eval(-0.1), SAMPLES[0], "hold before");
            assert_rest(law.eval(3.1), SAMPLES[5], "hold after");
        }
        Ok(())
    }

    #[test]
    fn spline_is_c2_at_interior_knots() -> R {
        const D: f64 = 1e-9;
        for ends in [SplineEnds::Natural, SplineEnds::Clamped] {
            let law = sample_spline(ends)?;
            // q''' is constant on each piece: from q̈ at two inner points.
            let jerk = |k: usize| {
                let (a, b) = (KNOTS[k], KNOTS[k + 1]);
                let (ta, tb) = (a + 0.25 * (b - a), a + 0.75 * (b - a));
                (law.eval(tb).qdd - law.eval(ta).qdd) / (tb - ta)
            };
            // Interior knot k + 1 joins pieces k and k + 1.
            for (k, &knot) in KNOTS[1..KNOTS.len() - 1].iter().enumerate() {
                let (l, r) = (law.eval(knot - D), law.eval(knot + D));
                // f(t + D) − f(t − D) ≈ 2D f'(t); a factor 2 of margin plus rounding.
                let jump = |f: fn(JointState) -> f64, df: f64, what: &str| {
                    let bound = 4.0 * D * df + 1e-13 * (1.0 + f(l).abs());
                    assert!(
                        (f(r) - f(l)).abs() <= bound,
                        "{ends:?} knot {knot}: {what} jumps by {} > {bound}",
                        f(r) - f(l)
                    );
                };
                jump(|s| s.q, l.qd.abs().max(r.qd.abs()), "q");
                jump(|s| s.qd, l.qdd.abs().max(r.qdd.abs()), "q̇");
                jump(|s| s.qdd, jerk(k).abs().max(jerk(k + 1).abs()), "q̈");
            }
        }
        Ok(())
    }

    #[test]
    fn spline_end_conditions() -> R {
        let (first, last) = (KNOTS[0], KNOTS[5]);
        let natural = sample_spline(SplineEnds::Natural)?;
        assert_close(natural.eval(first).qdd, 0.0, 1e-12, "natural q̈ at start");
        assert_close(natural.eval(last).qdd, 0.0, 1e-12, "natural q̈ at end");
        assert!(
            natural.eval(first).qd.abs() > 0.1,
            "natural start slope is free"
        );
        let clamped = sample_spline(SplineEnds::Clamped)?;
        assert_close(clamped.eval(first).qd, 0.0, 1e-12, "clamped q̇ at start");
        assert_close(clamped.eval(last).qd, 0.0, 1e-12, "clamped q̇ at end");
        assert!(
            clamped.eval(first).qdd.abs() > 0.1,
            "clamped start q̈ is free"
        );
        Ok(())
    }

    #[test]
    fn natural_spline_through_a_line_is_the_line() -> R {
        let line = |t: f64| 2.0 - 0.5 * t;
        let times = vec![-1.0, 0.2, 0.5, 2.0, 2.1, 4.0];
        let values = times.iter().map(|&t| line(t)).collect();
        let law = MotionLaw::spline(times, values, SplineEnds::Natural)?;
        for i in 0..=500 {
            let t = -1.0 + 5.0 * f64::from(i) / 500.0;
            let s = law.eval(t);
            assert_close(s.q, line(t), 1e-12, "q");
            assert_close(s.qd, -0.5, 1e-12, "q̇");
            assert_close(s.qdd, 0.0, 1e-12, "q̈");
        }
        // Two points: a straight line too.
        let two = MotionLaw::spline(vec![1.0, 3.0], vec![0.0, 1.0], SplineEnds::Natural)?;
        let s = two.eval(2.5);
        assert_close(s.q, 0.75, 1e-15, "two-point q");
        assert_close(s.qd, 0.5, 1e-15, "two-point q̇");
        assert_eq!(s.qdd, 0.0, "two-point q̈");
        Ok(())
    }

    #[test]
    fn clamped_spline_reproduces_a_rest_to_rest_cubic() -> R {
        // The cubic 3s² − 2s³ is C², has zero end slopes and passes through
        // its samples, so the clamped spline must coincide with it.
        let cubic = MotionLaw::cubic(0.2, 1.4, 0.0, 2.0)?;
        let times = vec![0.0, 0.3, 0.7, 1.2, 2.0];
        let values = times.iter().map(|&t| cubic.eval(t).q).collect();
        let spline = MotionLaw::spline(times, values, SplineEnds::Clamped)?;
        let two = MotionLaw::spline(vec![0.0, 2.0], vec![0.2, 1.4], SplineEnds::Clamped)?;
        for law in [spline, two] {
            for i in 0..=400 {
                let t = -0.5 + 3.0 * f64::from(i) / 400.0;
                let (s, c) = (law.eval(t), cubic.eval(t));
                assert_close(s.q, c.q, 1e-12, "q");
                assert_close(s.qd, c.qd, 1e-12, "q̇");
                assert_close(s.qdd, c.qdd, 1e-11, "q̈");
            }
        }
        Ok(())
    }

    #[test]
    fn names() -> R {
        let spline = MotionLaw::spline(vec![0.0, 1.0], vec![0.0, 1.0], SplineEnds::default())?;
        let laws = [
            (MotionLaw::fixed(0.0)?, "fixed"),
            (MotionLaw::constant_velocity(0.0, 1.0)?, "constant_velocity"),
            (
                MotionLaw::constant_acceleration(0.0, 1.0, 1.0)?,
                "constant_acceleration",
            ),
            (MotionLaw::cubic(0.0, 1.0, 0.0, 1.0)?, "cubic"),
            (MotionLaw::quintic(0.0, 1.0, 0.0, 1.0)?, "quintic"),
            (
                MotionLaw::trapezoidal(0.0, 1.0, 1.0, 1.0, 0.0)?,
                "trapezoidal",
            ),
            (MotionLaw::harmonic(0.0, 1.0, 1.0, 0.0)?, "harmonic"),
            (spline, "spline"),
        ];
        for (law, name) in &laws {
            assert_eq!(law.name(), *name);
        }
        for (law, _) in &laws[..2] {
            assert!(law.breakpoints().is_empty());
        }
        assert!(laws[6].0.breakpoints().is_empty());
        Ok(())
    }

    fn path_of(result: Result<MotionLaw, ModelError>) -> String {
        match result {
            Ok(law) => panic!("accepted an invalid {} law", law.name()),
            Err(e) => {
                assert!(!e.reason.is_empty());
                e.path
            }
        }
    }

    #[test]
    fn invalid_inputs_name_the_offending_key() {
        let (nan, inf) = (f64::NAN, f64::INFINITY);
        let spline =
            |t: &[f64], y: &[f64]| MotionLaw::spline(t.to_vec(), y.to_vec(), SplineEnds::Natural);
        let cases = [
            (MotionLaw::fixed(nan), "q"),
            (MotionLaw::constant_velocity(inf, 1.0), "q0"),
            (MotionLaw::constant_velocity(0.0, nan), "v"),
            (MotionLaw::constant_acceleration(nan, 0.0, 0.0), "q0"),
            (MotionLaw::constant_acceleration(0.0, -inf, 0.0), "v0"),
            (MotionLaw::constant_acceleration(0.0, 0.0, nan), "acc"),
            (MotionLaw::cubic(nan, 1.0, 0.0, 1.0), "q0"),
            (MotionLaw::cubic(0.0, inf, 0.0, 1.0), "q1"),
            (MotionLaw::cubic(0.0, 1.0, nan, 1.0), "t0"),
            (MotionLaw::cubic(0.0, 1.0, 0.0, inf), "t1"),
            (MotionLaw::cubic(0.0, 1.0, 1.0, 1.0), "t1"),
            (MotionLaw::cubic(0.0, 1.0, 2.0, 1.0), "t1"),
            (MotionLaw::quintic(0.0, nan, 0.0, 1.0), "q1"),
            (MotionLaw::quintic(0.0, 1.0, 3.0, -1.0), "t1"),
            (MotionLaw::trapezoidal(nan, 1.0, 1.0, 1.0, 0.0), "q0"),
            (MotionLaw::trapezoidal(0.0, nan, 1.0, 1.0, 0.0), "q1"),
            (MotionLaw::trapezoidal(0.0, 1.0, 0.0, 1.0, 0.0), "v_max"),
            (MotionLaw::trapezoidal(0.0, 1.0, -1.0, 1.0, 0.0), "v_max"),
            (MotionLaw::trapezoidal(0.0, 1.0, inf, 1.0, 0.0), "v_max"),
            (MotionLaw::trapezoidal(0.0, 1.0, 1.0, 0.0, 0.0), "a_max"),
            (MotionLaw::trapezoidal(0.0, 1.0, 1.0, nan, 0.0), "a_max"),
            (MotionLaw::trapezoidal(0.0, 1.0, 1.0, 1.0, inf), "t0"),
            (MotionLaw::harmonic(nan, 1.0, 1.0, 0.0), "mean"),
            (MotionLaw::harmonic(0.0, inf, 1.0, 0.0), "amplitude"),
            (MotionLaw::harmonic(0.0, 1.0, 0.0, 0.0), "frequency"),
            (MotionLaw::harmonic(0.0, 1.0, -2.0, 0.0), "frequency"),
            (MotionLaw::harmonic(0.0, 1.0, 1.0, nan), "phase"),
            (spline(&[0.0, 1.0, 2.0], &[0.0, 1.0]), "values"),
            (spline(&[0.0], &[0.0, 1.0]), "values"),
            (spline(&[0.0], &[1.0]), "times"),
            (spline(&[], &[]), "times"),
            (spline(&[0.0, nan, 2.0], &[0.0, 1.0, 2.0]), "times[2]"),
            (spline(&[0.0, 1.0, 2.0], &[0.0, 1.0, inf]), "values[3]"),
            (spline(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]), "times[3]"),
            (spline(&[0.0, 2.0, 3.0, 1.0], &[0.0; 4]), "times[4]"),
        ];
        for (i, (result, path)) in cases.into_iter().enumerate() {
            assert_eq!(path_of(result), path, "case {i}");
        }
    }

    #[test]
    fn error_messages_give_the_reason() {
        let e = MotionLaw::cubic(0.0, 1.0, 2.0, 1.5).err();
        assert_eq!(
            e.map(|e| e.to_string()).as_deref(),
            Some("t1: must be later than t0 = 2 s, got 1.5 s")
        );
        let e = MotionLaw::spline(vec![0.0, 2.0, 1.0], vec![0.0; 3], SplineEnds::Clamped).err();
        let reason = e.map(|e| e.reason).unwrap_or_default();
        assert!(
            reason.contains("is 1 s") && reason.contains("times[2] = 2 s"),
            "{reason}"
        );
        let e = MotionLaw::trapezoidal(0.0, 1.0, 1.0, -2.0, 0.0).err();
        let reason = e.map(|e| e.reason).unwrap_or_default();
        assert!(
            reason.contains("positive") && reason.contains("-2"),
            "{reason}"
        );
    }
}
