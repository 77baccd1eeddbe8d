//! `linkload run`: sample the cycle, stream the per-sample files, then write
//! the summary, the report and the figures, all atomically.

use crate::cli::{AxialPlaneArg, FigureFormat, ReportArgs, ViewArg};
use crate::output::csv::{KinematicsWriter, LoadsWriter};
use crate::output::files::OutputDir;
use crate::report::{Recording, figure};
use crate::{load, output, report};

use anyhow::Context as _;
use linkload::scene::AxialPlane;
use linkload::{Cycle, CycleError, run_cycle};
use std::io::{self, Write as _};
use std::path::PathBuf;

/// A checked `run` invocation.
#[derive(Debug)]
pub struct Config {
    model: PathBuf,
    output: PathBuf,
    steps: Option<usize>,
    sections: Option<usize>,
    duration: Option<f64>,
    report: Option<figure::Options>,
    open: bool,
    figures: Option<(FigureFormat, Option<usize>, ViewArg)>,
}

impl Config {
    /// Checks the arguments that clap could not check alone.
    pub fn new(
        model: PathBuf,
        output: PathBuf,
        steps: Option<u64>,
        sections: Option<u64>,
        duration: Option<f64>,
        report: ReportArgs,
    ) -> anyhow::Result<Config> {
        let to_usize = |n: u64| usize::try_from(n).context("count too large for this machine");
        let axial_plane = match report.axial_plane {
            AxialPlaneArg::Diagonal => AxialPlane::Diagonal,
            AxialPlaneArg::V => AxialPlane::V,
            AxialPlaneArg::W => AxialPlane::W,
        };
        Ok(Config {
            model,
            output,
            steps: steps.map(to_usize).transpose()?,
            sections: sections.map(to_usize).transpose()?,
            duration,
            report: (!report.no_report).then_some(figure::Options {
                diagram_scale: report.diagram_scale,
                axial_plane,
            }),
            open: report.open,
            figures: report
                .figures
                .map(|format| (format, report.at_step, report.view)),
        })
    }
}

/// Runs the cycle and writes every output.
pub fn run(config: &Config) -> anyhow::Result<()> {
    let loaded = load(&config.model)?;
    let file_cycle = *loaded.model.cycle();
    let cycle = Cycle {
        duration: config.duration.unwrap_or(file_cycle.duration),
        steps: config.steps.unwrap_or(file_cycle.steps),
        sections: config.sections.unwrap_or(file_cycle.sections),
    };
    let model = loaded.model.with_cycle(cycle)?;
    if let Some((_, Some(step), _)) = config.figures
        && step > cycle.steps
    {
        anyhow::bail!(
            "--at-step {step} is past the last step of the cycle ({})",
            cycle.steps
        );
    }
    let robot = model.robot();
    let dir = &config.output;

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
    let keep = config.report.is_some() || config.figures.is_some();
    let mut recording = Recording::new(&model);
    let summary = run_cycle(&model, |sample| -> io::Result<()> {
        kinematics.write(sample)?;
        loads.write(robot, sample)?;
        if keep {
            recording.record(sample);
        }
        Ok(())
    })
    .map_err(|e| cycle_error(e, &config.model))?;
    kinematics.finish()?.flush()?;
    loads.finish()?.flush()?;
    let mut json = outputs
        .file("summary.json")
        .with_context(|| in_dir("summary.json"))?;
    output::json::write_summary(&mut json, &model, &loaded.name, &summary)?;
    json.flush()?;
    drop(json);
    if let Some(options) = &config.report {
        let mut html = outputs
            .file("report.html")
            .with_context(|| in_dir("report.html"))?;
        report::page::write(
            &mut html,
            &model,
            &loaded.name,
            &summary,
            &recording,
            options,
        )?;
        html.flush()?;
    }
    let written = outputs
        .commit()
        .context("moving the outputs to their final names")?;

    let mut out = io::stdout().lock();
    output::table::overview(
        &mut out,
        &model,
        &loaded.name,
        &config.model.display().to_string(),
    )?;
    output::table::extremes(&mut out, &model, &summary)?;
    output::table::warnings(&mut out, &summary.warnings)?;
    writeln!(out)?;
    for f in &written {
        writeln!(out, "wrote {}", f.display())?;
    }
    if config.open
        && let Some(report) = written.iter().find(|f| f.ends_with("report.html"))
    {
        open_in_browser(report, &mut out)?;
    }
    Ok(())
}

/// A failed cycle as the user should read it: a writer's failure, or the
/// model's numbers, named by its file.
pub fn cycle_error(e: CycleError<io::Error>, model: &std::path::Path) -> anyhow::Error {
    match e {
        CycleError::Sample(e) => anyhow::Error::new(e).context("writing the per-sample files"),
        other => anyhow::anyhow!("{}: {other}", model.display()),
    }
}

/// Opens `file` with the desktop's opener; failing to is not an error of the run.
fn open_in_browser(file: &std::path::Path, out: &mut impl io::Write) -> io::Result<()> {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(target_os = "windows") {
        "explorer"
    } else {
        "xdg-open"
    };
    match std::process::Command::new(opener).arg(file).spawn() {
        Ok(_) => Ok(()),
        Err(e) => writeln!(
            out,
            "could not open the report with {opener} ({e}); open {} in a browser",
            file.display()
        ),
    }
}
