//! Finding and reading the FMU's `resources/` at `fmi2Instantiate`.
//!
//! `resources/model.json` holds the model's kind, its GUID and its resolved
//! configuration (every start value computed at export); the model is
//! built from it, and its GUID must equal both the one written beside it
//! and the `fmuGUID` the importer read from the XML.

use mgfmu_model::{Built, SimModel};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const MODEL_FILE: &str = "model.json";

/// The content of `resources/model.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResourceFile<C> {
    /// The model kind (`plant`).
    pub model: String,
    /// The GUID of the model built from `config`.
    pub guid: String,
    pub config: C,
}

/// Turn `fmuResourceLocation` into a directory. FMI 2.0 section 2.1.5
/// requires a URI; `file:///abs`, `file:/abs` and `file://localhost/abs`
/// are accepted, with percent-encoding. A bare absolute path, which some
/// tools pass, is accepted too.
pub(crate) fn resource_dir(location: &str) -> Result<PathBuf, String> {
    let path = if let Some(rest) = location.strip_prefix("file:") {
        let rest = if let Some(r) = rest.strip_prefix("//") {
            // authority: empty or localhost
            let slash = r.find('/').ok_or_else(|| format!("`{location}` has no path after the host"))?;
            let host = &r[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!("`{location}` names a remote host `{host}`; only local files are supported"));
            }
            &r[slash..]
        } else {
            rest
        };
        let decoded = percent_decode(rest)?;
        // file:///C:/dir names C:/dir on Windows.
        match decoded.as_bytes() {
            [b'/', drive, b':', ..] if cfg!(windows) && drive.is_ascii_alphabetic() => decoded[1..].to_string(),
            _ => decoded,
        }
    } else if Path::new(location).is_absolute() || location.starts_with('/') {
        location.to_string()
    } else {
        return Err(format!("fmuResourceLocation `{location}` is not a file: URI"));
    };
    Ok(PathBuf::from(path))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3).ok_or_else(|| format!("truncated percent-escape in `{s}`"))?;
            let v = u8::from_str_radix(hex, 16).map_err(|_| format!("bad percent-escape `%{hex}` in `{s}`"))?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("`{s}` does not decode to UTF-8"))
}

/// Read `model.json` in a resources directory and build the model.
pub(crate) fn load_model<M: SimModel>(dir: &Path) -> Result<(Built<M>, String), String> {
    let path = dir.join(MODEL_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let file: ResourceFile<M::Config> = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if file.model != M::KIND {
        return Err(format!(
            "{} describes a `{}` model, but this binary holds the `{}` model",
            path.display(),
            file.model,
            M::KIND
        ));
    }
    let built = M::build(&file.config).map_err(|e| format!("{} model: {e}", M::KIND))?;
    Ok((built, file.guid))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris() {
        assert_eq!(resource_dir("file:///tmp/a%20b/resources/").unwrap(), PathBuf::from("/tmp/a b/resources/"));
        assert_eq!(resource_dir("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_dir("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_dir("/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert!(resource_dir("file://server/share").unwrap_err().contains("remote host"));
        assert!(resource_dir("http://x/y").is_err());
        assert!(resource_dir("file:///a%2").is_err());
        assert!(resource_dir("file:///a%zz").is_err());
    }
}
