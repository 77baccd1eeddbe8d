//! Time-stamped samples of a joint coordinate read from a CSV file, for
//! spline motion laws.

use linkload::ModelError;
use std::path::Path;

/// Samples as read, with the file line of each.
pub struct Samples {
    /// Instants, s.
    pub times: Vec<f64>,
    /// Coordinate values, in the model file's unit.
    pub values: Vec<f64>,
    /// 1-based line of each sample in the file.
    pub lines: Vec<usize>,
}

/// Reads `t,q` samples: two numeric columns, `#` comments, and an optional
/// header row as the first line, with no number in it. Errors are reported at
/// the model's `file` key and name the CSV file and line; `shown` is the file
/// as the model names it.
pub fn read(path: &Path, shown: &str) -> Result<Samples, ModelError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ModelError::new("file", format!("cannot read `{shown}`: {e}")))?;
    let mut samples = Samples {
        times: Vec::new(),
        values: Vec::new(),
        lines: Vec::new(),
    };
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
                samples.times.push(t);
                samples.values.push(q);
                samples.lines.push(n + 1);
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
    Ok(samples)
}

/// Turns a spline error about sample k (`times[k]`, `values[k]`) into one at
/// the model's `file` key naming the CSV line.
pub fn locate(error: ModelError, shown: &str, lines: &[usize]) -> ModelError {
    let sample = error
        .path
        .split_once('[')
        .and_then(|(_, rest)| rest.trim_end_matches(']').parse::<usize>().ok());
    let place = match sample.and_then(|k| lines.get(k.checked_sub(1)?)) {
        Some(line) => format!("`{shown}` line {line}"),
        None => format!("`{shown}`"),
    };
    ModelError::new("file", format!("{place}: {} {}", error.path, error.reason))
}
