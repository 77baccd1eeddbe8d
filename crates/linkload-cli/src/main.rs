//! The `linkload` command: parse arguments, load the model, call the library,
//! write the outputs, return an exit code.

mod cli;
mod input;
mod output;

use anyhow::Context as _;
use clap::Parser as _;
use cli::{Cli, Command};
use linkload::{Cycle, run_cycle};
use output::csv::{KinematicsWriter, LoadsWriter};
use output::files::OutputDir;
use std::io::{self, Write as _};
use std::path::Path;
use std::process::ExitCode;

/// Exit code of a run that failed on its input or its outputs.
const EXIT_FAILURE: u8 = 1;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check { model } => check(&model),
        Command::Run {
            model,
            output,
            steps,
            sections,
            duration,
        } => run(&model, &output, steps, sections, duration),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_FAILURE)
        }
    }
}

fn load(path: &Path) -> anyhow::Result<input::LoadedModel> {
    input::load(path).map_err(|d| anyhow::anyhow!("{d}"))
}

fn check(path: &Path) -> anyhow::Result<()> {
    let loaded = load(path)?;
    // Sampling the cycle, without writing anything, finds the joint limits passed.
    let summary = run_cycle(&loaded.model, |_| Ok::<(), io::Error>(()))?;
    let mut out = io::stdout().lock();
    output::table::overview(
        &mut out,
        &loaded.model,
        &loaded.name,
        &path.display().to_string(),
    )?;
    output::table::warnings(&mut out, &summary.warnings)?;
    writeln!(out, "\nmodel is valid")?;
    Ok(())
}

fn run(
    path: &Path,
    dir: &Path,
    steps: Option<u64>,
    sections: Option<u64>,
    duration: Option<f64>,
) -> anyhow::Result<()> {
    let loaded = load(path)?;
    let file_cycle = *loaded.model.cycle();
    let to_usize = |n: u64| usize::try_from(n).context("count too large for this machine");
    let cycle = Cycle {
        duration: duration.unwrap_or(file_cycle.duration),
        steps: steps.map(to_usize).transpose()?.unwrap_or(file_cycle.steps),
        sections: sections
            .map(to_usize)
            .transpose()?
            .unwrap_or(file_cycle.sections),
    };
    let model = loaded.model.with_cycle(cycle)?;
    let robot = model.robot();

    let mut outputs = OutputDir::create(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
    let in_dir = |name: &str| format!("cannot write {}", dir.join(name).display());
    let mut kinematics = KinematicsWriter::new(
        outputs
            .file("kinematics.csv")
            .with_context(|| in_dir("kinematics.csv"))?,
    )?;
    let mut loads = LoadsWriter::new(
        outputs
            .file("loads.csv")
            .with_context(|| in_dir("loads.csv"))?,
        cycle.sections,
    )?;
    let summary = run_cycle(&model, |sample| -> io::Result<()> {
        kinematics.write(sample)?;
        loads.write(robot, sample)
    })
    .context("writing the per-sample files")?;
    kinematics.finish()?.flush()?;
    loads.finish()?.flush()?;
    let mut json = outputs
        .file("summary.json")
        .with_context(|| in_dir("summary.json"))?;
    output::json::write_summary(&mut json, &model, &loaded.name, &summary)?;
    json.flush()?;
    drop(json);
    let written = outputs
        .commit()
        .context("moving the outputs to their final names")?;

    let mut out = io::stdout().lock();
    output::table::overview(&mut out, &model, &loaded.name, &path.display().to_string())?;
    output::table::extremes(&mut out, &model, &summary)?;
    output::table::warnings(&mut out, &summary.warnings)?;
    writeln!(out)?;
    for f in written {
        writeln!(out, "wrote {}", f.display())?;
    }
    Ok(())
}
