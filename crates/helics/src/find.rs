//! Where libhelics is: an explicit path, `$MGFMU_HELICS_LIB`, or the
//! library inside the `helics` Python package (the PyPI wheel ships
//! `helics/install/lib64/libhelics.so` on Linux, `lib/libhelics.dylib` on
//! macOS, `bin/helics.dll` on Windows).

use crate::HelicsError;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The environment variable naming libhelics.
pub const LIB_ENV: &str = "MGFMU_HELICS_LIB";
/// The Python whose `helics` package is searched (else `python3`, `python`).
pub const PYTHON_ENV: &str = "MGFMU_PYTHON";

/// Where the wheel keeps the library, relative to the package folder.
const IN_PACKAGE: [&str; 4] =
    ["install/lib64/libhelics.so", "install/lib/libhelics.so", "install/lib/libhelics.dylib", "install/bin/helics.dll"];

/// Find libhelics: `explicit` (an option), then `$MGFMU_HELICS_LIB`, then
/// the installed `helics` Python package. The error lists what was tried.
pub fn locate(explicit: Option<&Path>) -> Result<PathBuf, HelicsError> {
    if let Some(p) = explicit {
        return existing(p, "--helics-lib");
    }
    if let Some(p) = std::env::var_os(LIB_ENV).filter(|v| !v.is_empty()) {
        return existing(Path::new(&p), LIB_ENV);
    }
    let mut tried = Vec::new();
    for python in pythons() {
        match package_dir(&python) {
            Ok(dir) => {
                if let Some(lib) = IN_PACKAGE.iter().map(|rel| dir.join(rel)).find(|p| p.is_file()) {
                    return Ok(lib);
                }
                tried.push(format!("{}: the helics package at {} has no libhelics", python, dir.display()));
            }
            Err(why) => tried.push(format!("{python}: {why}")),
        }
    }
    Err(HelicsError::NotFound(format!(
        "give --helics-lib PATH or set {LIB_ENV}, or install the HELICS wheel (`pip install helics==3.6.1`) \
         into the Python of {PYTHON_ENV}; tried {}",
        tried.join("; ")
    )))
}

fn existing(p: &Path, from: &str) -> Result<PathBuf, HelicsError> {
    if p.is_file() {
        Ok(p.to_path_buf())
    } else {
        Err(HelicsError::NotFound(format!("{} (from {from}) is not a file", p.display())))
    }
}

fn pythons() -> Vec<String> {
    match std::env::var(PYTHON_ENV) {
        Ok(p) if !p.is_empty() => vec![p],
        _ => vec!["python3".into(), "python".into()],
    }
}

/// The folder of the `helics` package, found without importing it (which
/// would load libhelics into that Python).
fn package_dir(python: &str) -> Result<PathBuf, String> {
    const CODE: &str = "import importlib.util as u; s = u.find_spec('helics'); \
                        print(s.submodule_search_locations[0] if s else '')";
    let out = Command::new(python).args(["-c", CODE]).output().map_err(|e| format!("cannot run it: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if !out.status.success() {
        return Err(format!("failed: {}", String::from_utf8_lossy(&out.stderr).trim()));
    }
    if text.is_empty() {
        return Err("no helics package installed".into());
    }
    Ok(PathBuf::from(text))
}

/// `helics_broker` beside the library the wheel installed (its
/// `install/bin`), for tests and scripts that start a broker.
pub fn broker_beside(lib: &Path) -> Option<PathBuf> {
    let install = lib.parent()?.parent()?;
    ["bin/helics_broker", "bin/helics_broker.exe"].iter().map(|rel| install.join(rel)).find(|p| p.is_file())
}
