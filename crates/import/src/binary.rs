//! FMU binaries: the platform folders of FMI 2.0 section 2.3, which one
//! this process can load, and whether a file is a shared library for it.

use std::io::Read;
use std::path::Path;

/// A platform folder under `binaries/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The shared-library extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    /// The platform of this process, if it is one FMI 2.0 names.
    pub fn host() -> Option<Platform> {
        if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
            Some(Platform::Linux64)
        } else if cfg!(all(windows, target_pointer_width = "64")) {
            Some(Platform::Win64)
        } else if cfg!(all(target_os = "macos", target_pointer_width = "64")) {
            Some(Platform::Darwin64)
        } else {
            None
        }
    }

    /// `binaries/<folder>/<id>.<ext>`.
    pub fn binary_path(self, model_identifier: &str) -> String {
        format!("binaries/{}/{model_identifier}.{}", self.folder(), self.extension())
    }
}

impl std::fmt::Display for Platform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.folder())
    }
}

/// Why a binary is not a 64-bit ELF shared object for this machine
/// (empty: it is one).
pub fn elf_problems(path: &Path) -> Vec<String> {
    let mut head = [0u8; 20];
    let ok = std::fs::File::open(path).and_then(|mut f| f.read_exact(&mut head)).is_ok();
    if !ok || &head[..4] != b"\x7fELF" {
        let what = if ok && &head[..2] == b"MZ" {
            " (it is a Windows PE file)"
        } else if ok && head[..4] == [0xcf, 0xfa, 0xed, 0xfe] {
            " (it is a macOS Mach-O file)"
        } else {
            ""
        };
        return vec![format!("not an ELF file{what}")];
    }
    if head[4] != 2 {
        return vec!["not a 64-bit ELF file (linux64 holds 64-bit binaries)".into()];
    }
    let le = head[5] == 1;
    let u16_at = |i: usize| {
        if le {
            u16::from_le_bytes([head[i], head[i + 1]])
        } else {
            u16::from_be_bytes([head[i], head[i + 1]])
        }
    };
    let mut out = Vec::new();
    if u16_at(16) != 3 {
        out.push(format!("ELF type {} is not a shared object (ET_DYN)", u16_at(16)));
    }
    let host: u16 = if cfg!(target_arch = "x86_64") {
        62
    } else if cfg!(target_arch = "aarch64") {
        183
    } else {
        0
    };
    if host != 0 && u16_at(18) != host {
        out.push(format!("ELF machine {} is not this machine's ({host})", u16_at(18)));
    }
    out
}

/// Why `path` cannot be loaded into this process (empty: it looks loadable).
pub(crate) fn host_problems(path: &Path) -> Vec<String> {
    match Platform::host() {
        Some(Platform::Linux64) => elf_problems(path),
        _ => Vec::new(),
    }
}
