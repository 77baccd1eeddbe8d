//! The output directory, written atomically: every file goes to a hidden
//! temporary name first and is renamed to its final name only when the whole
//! run has succeeded. A failed run leaves no file under a final name, and
//! removes the directory if it created it. A run killed outright (Ctrl-C)
//! cannot clean up: its hidden `.NAME.partial-PID` files stay until the next
//! run into the same directory removes them.

use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

/// Files being written into one output directory.
pub struct OutputDir {
    dir: PathBuf,
    created_dir: bool,
    pending: Vec<(PathBuf, PathBuf)>,
    committed: bool,
}

impl OutputDir {
    /// Opens `dir`, creating it (and its parents) if needed.
    pub fn create(dir: &Path) -> io::Result<OutputDir> {
        let created_dir = !dir.exists();
        fs::create_dir_all(dir)?;
        remove_stale_partials(dir)?;
        Ok(OutputDir {
            dir: dir.to_owned(),
            created_dir,
            pending: Vec::new(),
            committed: false,
        })
    }

    /// A buffered writer to the temporary file that becomes `name` on commit.
    pub fn file(&mut self, name: &str) -> io::Result<BufWriter<File>> {
        let final_path = self.dir.join(name);
        let temp_path = self
            .dir
            .join(format!(".{name}.partial-{}", std::process::id()));
        let file = File::create(&temp_path)?;
        self.pending.push((temp_path, final_path));
        Ok(BufWriter::with_capacity(1 << 16, file))
    }

    /// Moves every file to its final name. Every final name is checked
    /// first, so that a name taken by a directory fails the commit before
    /// any file has moved.
    pub fn commit(mut self) -> io::Result<Vec<PathBuf>> {
        for (_, final_path) in &self.pending {
            if final_path.is_dir() {
                return Err(io::Error::other(format!(
                    "{} is a directory; remove it or choose another output directory",
                    final_path.display()
                )));
            }
        }
        let mut done = Vec::with_capacity(self.pending.len());
        for (temp, final_path) in &self.pending {
            fs::rename(temp, final_path)?;
            done.push(final_path.clone());
        }
        self.committed = true;
        Ok(done)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for (temp, _) in &self.pending {
            let _ = fs::remove_file(temp);
        }
        if self.created_dir {
            // Only succeeds when empty: nothing of the user's is removed.
            let _ = fs::remove_dir(&self.dir);
        }
    }
}

/// Removes the hidden files that an interrupted run left in `dir`.
fn remove_stale_partials(dir: &Path) -> io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.contains(".partial-") && entry.file_type()?.is_file() {
            fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}
