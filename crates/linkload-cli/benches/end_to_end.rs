//! The paper's case end to end, as `linkload run examples/rrrrt.toml` does
//! it (K = 36, N = 21), and the UR5 example (K = 100): read and check the
//! model, sample the cycle, write every CSV, the summary and the report;
//! also without the report, and with `--summary-only`.
//!
//! Run by hand: `cargo bench -p linkload-cli --bench end_to_end`. The output
//! directory is made once, outside the timed closure; each run replaces its
//! files.

use clap::Parser as _;
use criterion::{Criterion, criterion_group, criterion_main};
use linkload_cli::cli::{Cli, Command};
use linkload_cli::run::{Config, run};
use std::io;
use std::path::Path;

fn config(file: &str, args: &[&str]) -> Config {
    let example = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(file);
    let out = std::env::temp_dir().join(format!("linkload-bench-{}", std::process::id()));
    let mut argv = vec![
        "linkload".to_owned(),
        "run".to_owned(),
        example.display().to_string(),
        "-o".to_owned(),
        out.display().to_string(),
    ];
    argv.extend(args.iter().map(|a| (*a).to_owned()));
    match Cli::try_parse_from(argv) {
        Ok(Cli {
            command: Command::Run(args),
        }) => match Config::new(args) {
            Ok(config) => config,
            Err(e) => panic!("{e}"),
        },
        Ok(_) => panic!("not a run"),
        Err(e) => panic!("{e}"),
    }
}

fn end_to_end(c: &mut Criterion) {
    for (group_name, file) in [("rrrrt", "rrrrt.toml"), ("ur5", "ur5.toml")] {
        let mut group = c.benchmark_group(group_name);
        group.sample_size(20);
        for (name, args) in [
            ("run_with_report", &[][..]),
            ("run_without_report", &["--no-report"][..]),
            ("summary_only", &["--summary-only"][..]),
        ] {
            let config = config(file, args);
            group.bench_function(name, |b| {
                b.iter(|| {
                    if let Err(e) = run(&config, &mut io::sink()) {
                        panic!("{e:#}");
                    }
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
