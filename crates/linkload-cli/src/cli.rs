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
    #[command(subcommand)]
    pub command: Command,
}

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
    /// Prints the extremes of F_u, F_v, F_w, M_u, M_v, M_w on every link with
    /// where (s) and when (t) they occur, and writes summary.json,
    /// kinematics.csv and loads.csv into the output directory (docs/outputs.md
    /// describes every column). Files appear only when the run succeeds.
    ///
    /// Example: linkload run examples/rrrrt.toml -o out/rrrrt --steps 72
    Run {
        /// The model file (TOML).
        model: PathBuf,
        /// Output directory (created if missing).
        #[arg(short, long, value_name = "DIR")]
        output: PathBuf,
        /// Number of steps K of the cycle (K + 1 positions), instead of the file's.
        #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..))]
        steps: Option<u64>,
        /// Sections N per link (both ends included, N ≥ 2), instead of the file's.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..))]
        sections: Option<u64>,
        /// Duration T of the cycle in seconds, instead of the file's.
        #[arg(long, value_name = "T", value_parser = positive_seconds, allow_hyphen_values = true)]
        duration: Option<f64>,
    },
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
