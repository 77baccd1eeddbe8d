//! `linkload sweep`: the cycle for every combination of design parameters
//! on a grid, in parallel, one CSV row per combination.

use crate::cli::SweepArgs;
use crate::load;
use crate::output::table::num;
use crate::run::{UsageError, thread_pool};
use anyhow::Context as _;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use linkload::variant::Variation;
use linkload::{CycleSummary, Material, Model, summarize_cycle};
use rayon::prelude::*;
use serde::Serialize;
use std::io::{self, IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Most combinations one sweep may run.
pub const MAX_COMBINATIONS: usize = 1_000_000;

/// Runs to sample per block in each combination's cycle.
const BLOCK: usize = 8192;

/// One swept parameter: its CSV column and its levels (the value as
/// written, and the change it makes).
struct Axis {
    column: String,
    levels: Vec<(Field, Variation)>,
}

/// A CSV field: a number, a count, a name, or nothing (a quantity the model
/// cannot give, such as a safety factor without a yield strength).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
enum Field {
    Number(f64),
    Count(usize),
    Text(String),
    Empty(Option<()>),
}

const NONE: Field = Field::Empty(None);

/// Runs the sweep and writes the CSV.
pub fn sweep(args: &SweepArgs) -> anyhow::Result<()> {
    let loaded = load(&args.model)?;
    let mut model = loaded.model;
    if let Some(k) = args.steps {
        let mut cycle = *model.cycle();
        cycle.steps = usize::try_from(k).context("count too large for this machine")?;
        model = model.with_cycle(cycle)?;
    }
    let axes = axes(args, &model)?;
    if axes.is_empty() {
        return Err(UsageError(
            "give at least one parameter to sweep: --payload, --speed, --section or --material"
                .into(),
        )
        .into());
    }
    let count = axes.iter().try_fold(1usize, |n, a| {
        n.checked_mul(a.levels.len())
            .filter(|&n| n <= MAX_COMBINATIONS)
    });
    let Some(count) = count else {
        return Err(UsageError(format!(
            "the grid has more than {MAX_COMBINATIONS} combinations; sweep fewer values"
        ))
        .into());
    };

    let pool = thread_pool(args.jobs.map(|j| j as usize))?;
    let progress = Progress::new(count);
    let rows: Vec<Result<Vec<Field>, String>> = pool.install(|| {
        (0..count)
            .into_par_iter()
            .map(|k| {
                let levels = combination(&axes, k);
                let row = evaluate(&model, &levels);
                progress.tick();
                row.map(|metrics| {
                    levels
                        .iter()
                        .map(|(field, _)| field.clone())
                        .chain(metrics)
                        .collect()
                })
                .map_err(|e| format!("combination {} ({}): {e}", k + 1, describe(&axes, &levels)))
            })
            .collect()
    });
    progress.finish();
    let mut table = Vec::with_capacity(count);
    for row in rows {
        table.push(row.map_err(|e| anyhow::anyhow!("{}: {e}", args.model.display()))?);
    }
    let header = header(&axes, model.robot().dof());
    write_atomically(&args.output, &header, &table)
        .with_context(|| format!("cannot write {}", args.output.display()))?;

    let mut out = io::stdout().lock();
    writeln!(
        out,
        "Swept {count} combinations of {} (K = {} steps each).",
        loaded.name,
        model.cycle().steps
    )?;
    if let Some((k, safety)) = table
        .iter()
        .enumerate()
        .filter_map(|(k, row)| match row[axes.len() + 1] {
            Field::Number(x) => Some((k, x)),
            _ => None,
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
    {
        writeln!(
            out,
            "Smallest safety factor: {} with {}.",
            num(safety, 6),
            describe(&axes, &combination(&axes, k))
        )?;
    }
    writeln!(out, "wrote {}", args.output.display())?;
    Ok(())
}

/// The swept parameters, in the order payload, speed, sections, materials.
fn axes(args: &SweepArgs, model: &Model) -> anyhow::Result<Vec<Axis>> {
    let numeric = |values: &[f64], variation: &dyn Fn(f64) -> Variation| {
        values
            .iter()
            .map(|&v| (Field::Number(v), variation(v)))
            .collect()
    };
    let mut axes = Vec::new();
    if let Some(values) = &args.payload {
        axes.push(Axis {
            column: "payload_kg".into(),
            levels: numeric(&values.0, &Variation::Payload),
        });
    }
    if let Some(values) = &args.speed {
        axes.push(Axis {
            column: "speed_factor".into(),
            levels: numeric(&values.0, &Variation::Speed),
        });
    }
    let links = model.robot().dof();
    let check_link = |link: usize, option: &str| {
        if link > links {
            Err(UsageError(format!(
                "{option} names link {link}, but the model has links 1 to {links}"
            )))
        } else {
            Ok(())
        }
    };
    for axis in &args.section {
        check_link(axis.link, "--section")?;
        if let Some(area) = model.robot().links()[axis.link - 1].body.area_override {
            eprintln!(
                "warning: link {} has an area override ({area} m²): its mass per length stays \
                 the override's, while its stresses use each swept section",
                axis.link
            );
        }
        let (link, dimension) = (axis.link, axis.dimension);
        axes.push(Axis {
            column: format!("link{link}_{dimension}_m"),
            levels: numeric(&axis.values, &|value| Variation::Section {
                link,
                dimension,
                value,
            }),
        });
    }
    for axis in &args.material {
        check_link(axis.link, "--material")?;
        let levels = axis
            .names
            .iter()
            .map(|name| {
                let material = material_named(model, name)?;
                Ok((
                    Field::Text(name.clone()),
                    Variation::Material {
                        link: axis.link,
                        material,
                    },
                ))
            })
            .collect::<Result<_, UsageError>>()?;
        axes.push(Axis {
            column: format!("link{}_material", axis.link),
            levels,
        });
    }
    Ok(axes)
}

/// A preset, or a material some link of the model is made of.
fn material_named(model: &Model, name: &str) -> Result<Material, UsageError> {
    if let Some(m) = Material::preset(name) {
        return Ok(m);
    }
    if let Some(l) = model
        .robot()
        .links()
        .iter()
        .find(|l| l.body.material.name == name)
    {
        return Ok(l.body.material.clone());
    }
    let mut known: Vec<&str> = linkload::model::PRESETS.iter().map(|p| p.name).collect();
    for l in model.robot().links() {
        if !known.contains(&l.body.material.name.as_str()) {
            known.push(&l.body.material.name);
        }
    }
    Err(UsageError(format!(
        "no material named `{name}`: use a preset or a material of the model ({})",
        known.join(", ")
    )))
}

/// The levels of combination `k` (from 0); the first axis varies slowest.
fn combination(axes: &[Axis], mut k: usize) -> Vec<(Field, Variation)> {
    let mut levels = vec![(NONE, Variation::Speed(1.0)); axes.len()];
    for (slot, axis) in levels.iter_mut().zip(axes).rev() {
        let n = axis.levels.len();
        *slot = axis.levels[k % n].clone();
        k /= n;
    }
    levels
}

/// `payload_kg = 2, link2_h_m = 0.06`, for messages.
fn describe(axes: &[Axis], levels: &[(Field, Variation)]) -> String {
    axes.iter()
        .zip(levels)
        .map(|(axis, (field, _))| {
            let value = match field {
                Field::Number(x) => x.to_string(),
                Field::Text(s) => s.clone(),
                Field::Count(n) => n.to_string(),
                Field::Empty(_) => String::new(),
            };
            format!("{} = {value}", axis.column)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The CSV header: the swept parameters, then the results.
fn header(axes: &[Axis], joints: usize) -> Vec<String> {
    let mut header: Vec<String> = axes.iter().map(|a| a.column.clone()).collect();
    for name in [
        "arm_mass_kg",
        "min_safety",
        "min_safety_link",
        "min_safety_s",
        "min_safety_t",
        "sigma_eq_max",
        "sigma_eq_max_link",
        "sigma_eq_max_s",
        "sigma_eq_max_t",
        "gripper_error",
        "gripper_error_t",
    ] {
        header.push(name.into());
    }
    for j in 1..=joints {
        header.push(format!("effort_{j}"));
        header.push(format!("effort_{j}_t"));
    }
    header
}

/// The results of one combination, in [`header`]'s order after the
/// parameters.
fn evaluate(model: &Model, levels: &[(Field, Variation)]) -> Result<Vec<Field>, String> {
    let variations: Vec<Variation> = levels.iter().map(|(_, v)| v.clone()).collect();
    let model = model.varied(&variations).map_err(|e| e.to_string())?;
    let summary = summarize_cycle(&model, BLOCK).map_err(|e| e.to_string())?;
    Ok(metrics(&model, &summary))
}

fn metrics(model: &Model, summary: &CycleSummary) -> Vec<Field> {
    let robot = model.robot();
    let strength = &summary.strength;
    let mut row = vec![Field::Number(
        robot.total_mass() + robot.concentrated_mass(),
    )];
    match strength.min_safety() {
        Some((link, peak)) => row.extend([
            Field::Number(peak.value),
            Field::Count(link + 1),
            Field::Number(peak.s),
            Field::Number(peak.t),
        ]),
        None => row.extend([NONE, NONE, NONE, NONE]),
    }
    let (link, peak) = (0..robot.dof())
        .map(|i| (i, strength.link(i).sigma_eq))
        .fold(
            (0, None::<linkload::strength::Peak>),
            |best, (i, p)| match best.1 {
                Some(b) if b.value >= p.value => best,
                _ => (i, Some(p)),
            },
        );
    match peak {
        Some(p) => row.extend([
            Field::Number(p.value),
            Field::Count(link + 1),
            Field::Number(p.s),
            Field::Number(p.t),
        ]),
        None => row.extend([NONE, NONE, NONE, NONE]),
    }
    match &summary.gripper {
        Ok(g) => row.extend([Field::Number(g.position.0), Field::Number(g.position.2)]),
        Err(_) => row.extend([NONE, NONE]),
    }
    for j in 0..robot.dof() {
        let range = strength.effort(j);
        let peak = if range.max.value.abs() >= range.min.value.abs() {
            range.max
        } else {
            range.min
        };
        row.extend([Field::Number(peak.value), Field::Number(peak.t)]);
    }
    row
}

/// Writes the table to a hidden file beside `path`, then renames it: a
/// failed sweep leaves no file, and never half a file.
fn write_atomically(path: &Path, header: &[String], rows: &[Vec<Field>]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .context("the output must name a file")?
        .to_string_lossy();
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let temp: PathBuf = dir
        .unwrap_or(Path::new("."))
        .join(format!(".{name}.partial-{}", std::process::id()));
    let result = (|| -> anyhow::Result<()> {
        let file = std::fs::File::create(&temp)?;
        let mut out = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(io::BufWriter::new(file));
        out.write_record(header)?;
        for row in rows {
            out.serialize(row)?;
        }
        out.into_inner()
            .map_err(|e| e.into_error())?
            .into_inner()
            .map_err(|e| e.into_error())?
            .sync_all()?;
        if path.is_dir() {
            anyhow::bail!("{} is a directory", path.display());
        }
        std::fs::rename(&temp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// A progress bar on stderr for sweeps that last more than a second, and
/// none when stderr is not a terminal.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    terminal: bool,
    shown: AtomicBool,
}

impl Progress {
    fn new(count: usize) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} combinations, {elapsed} (ETA {eta})")
        {
            bar.set_style(style);
        }
        Progress {
            bar,
            started: Instant::now(),
            terminal: io::stderr().is_terminal(),
            shown: AtomicBool::new(false),
        }
    }

    fn tick(&self) {
        self.bar.inc(1);
        if self.terminal
            && self.started.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
