//! Command-line arguments.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Dynamic self-weight loads in the links of a moving serial manipulator.
///
/// linkload reads a model file (a DH table, link bodies, materials and joint
/// motion laws; see docs/model.md), moves the arm through its working cycle
/// and computes, at every section of every link and every instant, the
/// distributed loads that the links' own mass induces.
#[derive(Debug, Parser)]
#[command(name = "linkload", version, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a model file and print its overview: DH table, link lengths,
    /// sections, masses, section axes and warnings.
    ///
    /// Exits with 0 when the model is valid, 1 (with the file, line, column
    /// and key of the mistake) when it is not.
    ///
    /// Example: linkload check examples/rrrrt.toml
    Check {
        /// The model file (TOML).
        model: PathBuf,
    },
    /// Sample the working cycle and write the results.
    ///
    /// Prints the extremes of the distributed loads F_u, F_v, F_w, M_u, M_v,
    /// M_w and of the internal forces N, Qv, Qw, T, Mv, Mw on every link with
    /// where (s) and when (t) they occur, the largest stresses and smallest
    /// safety factors, the actuator efforts and the gripper's error. Writes
    /// summary.json, kinematics.csv, loads.csv, internal.csv, joints.csv,
    /// deflection.csv, gripper.csv and the interactive report.html into the
    /// output directory (docs/outputs.md describes every file). Files appear
    /// only when the run succeeds. Exit codes: 0 ok, 1 bad input or output,
    /// 2 bad arguments, 3 below --min-safety, 4 above --max-deflection.
    ///
    /// Example: linkload run examples/rrrrt.toml -o out/rrrrt --steps 72
    Run(RunArgs),
    /// Find the largest payload and the fastest cycle the design survives.
    ///
    /// Keeps the smallest safety factor against yield ≥ X (--min-safety)
    /// and/or the gripper's position error ≤ D (--max-deflection) over the
    /// whole cycle, and answers (1) the largest payload mass at the gripper
    /// and (2) the largest speed-up k of the cycle (t → t/k), each with the
    /// link, section, quantity and instant that govern it. docs/capacity.md
    /// explains the method.
    ///
    /// Example: linkload limits examples/rrrrt.toml --min-safety 2 --max-deflection 5mm
    Limits(LimitsArgs),
}

/// Arguments of `linkload limits`.
#[derive(Debug, clap::Args)]
pub struct LimitsArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Smallest safety factor against yield to keep.
    #[arg(long, value_name = "X", value_parser = positive_number)]
    pub min_safety: Option<f64>,
    /// Largest gripper position error to keep: metres, or with a unit (`5mm`).
    #[arg(long, value_name = "D", value_parser = length)]
    pub max_deflection: Option<f64>,
    /// Number of steps K of the cycle, instead of the file's.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: Option<u64>,
}

/// Arguments of `linkload run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// Number of steps K of the cycle (K + 1 positions), instead of the file's.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
    pub steps: Option<u64>,
    /// Sections N per link (both ends included, N ≥ 2), instead of the file's.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..))]
    pub sections: Option<u64>,
    /// Duration T of the cycle in seconds, instead of the file's.
    #[arg(long, value_name = "T", value_parser = positive_seconds, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Fail (exit code 3) when the smallest safety factor against yield of
    /// the cycle is below X. The outputs are written all the same.
    #[arg(long, value_name = "X", value_parser = positive_number)]
    pub min_safety: Option<f64>,
    /// Fail (exit code 4) when the gripper's position error exceeds D over
    /// the cycle: a length in metres, or with a unit (`0.5mm`, `2e-4m`).
    /// The outputs are written all the same.
    #[arg(long, value_name = "D", value_parser = length)]
    pub max_deflection: Option<f64>,
    /// Report and figure options.
    #[command(flatten)]
    pub report: ReportArgs,
}

/// Options of the report and the static figures.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Do not write report.html.
    #[arg(long)]
    pub no_report: bool,
    /// Open report.html in the default browser when the run is done.
    #[arg(long, conflicts_with = "no_report")]
    pub open: bool,
    /// Factor on the automatic scale of the load diagrams (1: the largest
    /// ordinate of the cycle is 15 % of the arm's reach).
    #[arg(long, value_name = "F", default_value_t = 1.0, value_parser = positive_factor)]
    pub diagram_scale: f64,
    /// Factor on the elastic displacements in the report's deflected shape
    /// (default: the cycle's largest one drawn as 10 % of the reach).
    #[arg(long, value_name = "F", value_parser = positive_factor)]
    pub exaggeration: Option<f64>,
    /// Plane of the F_u and M_u diagrams, which have no transverse direction:
    /// `diagonal` (clear of F_v and F_w), `v` or `w`.
    #[arg(long, value_name = "PLANE", default_value = "diagonal")]
    pub axial_plane: AxialPlaneArg,
    /// Also write static figures (arm with diagrams, loads along the links,
    /// heat maps) for printed reports, as SVG or PNG.
    #[arg(long, value_name = "FORMAT")]
    pub figures: Option<FigureFormat>,
    /// Step k whose instant the static figures show (default: the step of
    /// the largest distributed force of the cycle, or the nearest kept one
    /// when a cycle of more than 360 steps is thinned).
    #[arg(long, value_name = "K", requires = "figures")]
    pub at_step: Option<usize>,
    /// View of the arm in the static figures.
    #[arg(long, value_name = "VIEW", default_value = "iso", requires = "figures")]
    pub view: ViewArg,
}

/// Plane of the axial diagrams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AxialPlaneArg {
    /// Along (v + w)/√2 for F_u, (v − w)/√2 for M_u.
    Diagonal,
    /// Along the section's v axis.
    V,
    /// Along the section's w axis.
    W,
}

/// Format of the static figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FigureFormat {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics (raster).
    Png,
}

/// A preset view of the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewArg {
    /// From the front: looking along +y₀.
    Front,
    /// From the side: looking along −x₀.
    Side,
    /// From above: looking down −z₀.
    Top,
    /// Isometric.
    Iso,
}

impl ViewArg {
    /// The name used in the report's URL and camera presets.
    pub fn name(self) -> &'static str {
        match self {
            ViewArg::Front => "front",
            ViewArg::Side => "side",
            ViewArg::Top => "top",
            ViewArg::Iso => "iso",
        }
    }
}

/// A positive length: metres, or with an `mm`/`m` suffix.
pub fn length(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, factor) = if let Some(n) = t.strip_suffix("mm") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix('m') {
        (n, 1.0)
    } else {
        (t, 1.0)
    };
    let x: f64 = number
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a length (give metres, or a number with mm or m)"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x * factor)
    } else {
        Err(format!(
            "the length must be positive and finite, got {text}"
        ))
    }
}

fn positive_number(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("must be positive and finite, got {s}"))
    }
}

fn positive_factor(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!(
            "the scale factor must be positive and finite, got {s}"
        ))
    }
}

fn positive_seconds(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if t.is_finite() && t > 0.0 {
        Ok(t)
    } else {
        Err(format!(
            "the duration must be a positive, finite number of seconds, got {s}"
        ))
    }
}
