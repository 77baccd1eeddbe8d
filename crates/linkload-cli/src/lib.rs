//! The `linkload` command-line tool as a library: reading model files
//! ([`input`]), writing outputs ([`output`], [`report`]) and the commands
//! ([`run`]). The binary (`main.rs`) only parses arguments and sets the exit
//! code; the computation is the `linkload` crate's.

pub mod cli;
pub mod input;
pub mod limits;
pub mod output;
pub mod report;
pub mod run;
pub mod sweep;

/// Reads and checks a model file, with its diagnostic as the error.
pub fn load(path: &std::path::Path) -> anyhow::Result<input::LoadedModel> {
    input::load(path).map_err(|d| anyhow::anyhow!("{d}"))
}
