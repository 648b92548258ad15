//! Every platform's binary, read as a file and never loaded (FMI 2.0
//! section 2.3): the container format the folder implies (ELF, PE, Mach-O
//! or a universal Mach-O), 32 or 64 bits as the folder says, the processor
//! importers of that folder expect, a shared library, and every function
//! the model description's interfaces require in its export table. Parsed
//! with the `object` crate, so a win64 or darwin64 binary is checked on
//! Linux as thoroughly as a file can be without its operating system.
//!
//! For linux64 the newest GLIBC symbol version the binary needs is part of
//! the checked line: it says on which distributions the binary loads.
//!
//! The host platform's exports are left to the binary probe, which looks
//! them up through the loader and also sees where each one resolves.

use super::report::Report;
use mgfmu_fmi2::{Call, ModelDescription};
use object::read::elf::{ElfFile64, FileHeader};
use object::read::macho::{FatArch, MachOFatFile32, MachOFatFile64};
use object::{Architecture, BinaryFormat, FileKind, Object, ObjectKind};
use std::path::Path;

const RULE: &str = "FMI2 2.3";

/// An FMI 2.0 platform folder and what its binaries are.
struct Folder {
    name: &'static str,
    extension: &'static str,
    format: BinaryFormat,
    bits64: bool,
    /// The processors importers of this folder run on.
    architectures: &'static [Architecture],
}

const FOLDERS: [Folder; 6] = [
    Folder {
        name: "linux64",
        extension: "so",
        format: BinaryFormat::Elf,
        bits64: true,
        architectures: &[Architecture::X86_64],
    },
    Folder {
        name: "win64",
        extension: "dll",
        format: BinaryFormat::Pe,
        bits64: true,
        architectures: &[Architecture::X86_64],
    },
    // Since Apple silicon, darwin64 holds x86-64, arm64, or both in one
    // universal binary.
    Folder {
        name: "darwin64",
        extension: "dylib",
        format: BinaryFormat::MachO,
        bits64: true,
        architectures: &[Architecture::X86_64, Architecture::Aarch64],
    },
    Folder {
        name: "linux32",
        extension: "so",
        format: BinaryFormat::Elf,
        bits64: false,
        architectures: &[Architecture::I386],
    },
    Folder {
        name: "win32",
        extension: "dll",
        format: BinaryFormat::Pe,
        bits64: false,
        architectures: &[Architecture::I386],
    },
    Folder {
        name: "darwin32",
        extension: "dylib",
        format: BinaryFormat::MachO,
        bits64: false,
        architectures: &[Architecture::I386],
    },
];

/// Check the binary of each declared modelIdentifier in every platform
/// folder present. `host` is the folder whose exports the probes check.
pub(crate) fn check(root: &Path, entries: &[String], md: &ModelDescription, host: Option<&str>, report: &mut Report) {
    let (me, cs) = (md.model_exchange.is_some(), md.co_simulation.is_some());
    let required: Vec<&'static str> = Call::ALL.iter().filter(|c| c.required(me, cs)).map(|c| c.name()).collect();
    let mut ids: Vec<&str> = [
        md.co_simulation.as_ref().map(|k| k.model_identifier.as_str()),
        md.model_exchange.as_ref().map(|k| k.model_identifier.as_str()),
    ]
    .into_iter()
    .flatten()
    .filter(|id| !id.is_empty())
    .collect();
    ids.dedup();
    for folder in &FOLDERS {
        for id in &ids {
            let entry = format!("binaries/{}/{id}.{}", folder.name, folder.extension);
            if !entries.contains(&entry) {
                continue;
            }
            let data = match std::fs::read(root.join(&entry)) {
                Ok(d) => d,
                Err(e) => {
                    report.error("mgfmu", &entry, format!("cannot read the unpacked binary: {e}"));
                    continue;
                }
            };
            let exports_by_loader = host == Some(folder.name);
            let inspected = inspect(folder, &data, if exports_by_loader { &[] } else { &required });
            for problem in &inspected.errors {
                report.error(RULE, &entry, problem.clone());
            }
            for problem in &inspected.warnings {
                report.warning(RULE, &entry, problem.clone());
            }
            if inspected.errors.is_empty() {
                let exports = if exports_by_loader {
                    "exports checked by the loader".to_string()
                } else {
                    format!("all {} required functions exported", required.len())
                };
                report.checked(format!("{}: {}, {exports}", folder.name, inspected.summary));
            }
        }
    }
}

/// What reading one binary found.
#[derive(Debug, Default)]
struct Inspected {
    errors: Vec<String>,
    warnings: Vec<String>,
    /// "ELF x86_64 shared library, needs GLIBC_2.14", for the checked line.
    summary: String,
}

fn inspect(folder: &Folder, data: &[u8], required: &[&str]) -> Inspected {
    let mut out = Inspected::default();
    let kind = match FileKind::parse(data) {
        Ok(k) => k,
        Err(_) => {
            let expected = format_label(folder.format);
            out.errors.push(format!("not a shared library of any known format (expected {expected})"));
            return out;
        }
    };
    let slices: Vec<&[u8]> = match kind {
        FileKind::MachOFat32 | FileKind::MachOFat64 if folder.format == BinaryFormat::MachO => {
            match fat_slices(data, kind) {
                Ok(s) => s,
                Err(e) => {
                    out.errors.push(format!("unreadable universal Mach-O: {e}"));
                    return out;
                }
            }
        }
        _ => vec![data],
    };
    let mut described = Vec::new();
    for slice in slices {
        let file = match object::File::parse(slice) {
            Ok(f) => f,
            Err(e) => {
                out.errors.push(format!("not a readable object file: {e}"));
                continue;
            }
        };
        described.push(inspect_one(folder, slice, &file, required, &mut out));
    }
    let universal = if described.len() > 1 { "universal " } else { "" };
    out.summary = format!("{universal}{}", described.join(" + "));
    out
}

/// One image: format, bits, processor, kind, exports. Returns its summary.
fn inspect_one(
    folder: &Folder,
    data: &[u8],
    file: &object::File<'_>,
    required: &[&str],
    out: &mut Inspected,
) -> String {
    let format = file.format();
    let arch = file.architecture();
    if format != folder.format {
        let (is, expected) = (format_label(format), format_label(folder.format));
        out.errors.push(format!("a file of format {is}, but {} holds {expected} binaries", folder.name));
        return is.to_string();
    }
    if file.is_64() != folder.bits64 {
        let bits = if file.is_64() { 64 } else { 32 };
        out.errors.push(format!("a {bits}-bit binary in {}", folder.name));
    }
    if !folder.architectures.contains(&arch) {
        out.warnings.push(format!(
            "built for {arch:?}; importers of {} run on {:?}, so they cannot load it",
            folder.name, folder.architectures
        ));
    }
    if !is_shared_library(format, data, file.kind()) {
        out.errors.push(format!("a {:?} file, not a shared library", file.kind()));
    }
    match file.exports() {
        Ok(exports) => {
            let exports: Vec<object::Export<'_>> = match exports.collect() {
                Ok(e) => e,
                Err(e) => {
                    out.errors.push(format!("the export table cannot be read: {e}"));
                    Vec::new()
                }
            };
            let names: Vec<&[u8]> = exports
                .iter()
                .filter_map(|e| match e.name() {
                    object::NameOrOrdinal::Name(n) => Some(n),
                    object::NameOrOrdinal::Ordinal(_) => None,
                })
                .map(|n| if format == BinaryFormat::MachO { n.strip_prefix(b"_").unwrap_or(n) } else { n })
                .collect();
            for name in required {
                if !names.contains(&name.as_bytes()) {
                    out.errors.push(format!("{name} is not exported ({arch:?})"));
                }
            }
        }
        Err(e) => out.errors.push(format!("the export table cannot be read: {e}")),
    }
    let mut summary = format!("{} {arch:?} {}", format_name(format, file.is_64()), kind_name(format));
    if format == BinaryFormat::Elf && file.is_64() {
        if let Some(glibc) = newest_glibc(data) {
            summary.push_str(&format!(", needs {glibc}"));
        }
    }
    summary
}

fn format_label(format: BinaryFormat) -> &'static str {
    match format {
        BinaryFormat::Elf => "ELF",
        BinaryFormat::Pe => "PE",
        BinaryFormat::MachO => "Mach-O",
        BinaryFormat::Coff => "COFF",
        BinaryFormat::Wasm => "Wasm",
        BinaryFormat::Xcoff => "XCOFF",
        _ => "another",
    }
}

fn format_name(format: BinaryFormat, bits64: bool) -> &'static str {
    match (format, bits64) {
        (BinaryFormat::Elf, true) => "ELF64",
        (BinaryFormat::Elf, false) => "ELF32",
        (BinaryFormat::Pe, true) => "PE32+",
        (BinaryFormat::Pe, false) => "PE32",
        (BinaryFormat::MachO, true) => "Mach-O 64",
        (BinaryFormat::MachO, false) => "Mach-O 32",
        _ => "object",
    }
}

fn kind_name(format: BinaryFormat) -> &'static str {
    match format {
        BinaryFormat::Pe => "DLL",
        BinaryFormat::MachO => "dylib",
        _ => "shared object",
    }
}

/// ELF ET_DYN, a PE with IMAGE_FILE_DLL, a Mach-O dylib or bundle (both
/// load with dlopen).
fn is_shared_library(format: BinaryFormat, data: &[u8], kind: ObjectKind) -> bool {
    if kind == ObjectKind::Dynamic {
        return true;
    }
    const MH_BUNDLE: u32 = 8;
    format == BinaryFormat::MachO
        && data.get(12..16).is_some_and(|b| {
            let little = data.starts_with(&[0xcf, 0xfa, 0xed, 0xfe]) || data.starts_with(&[0xce, 0xfa, 0xed, 0xfe]);
            let filetype = if little {
                u32::from_le_bytes([b[0], b[1], b[2], b[3]])
            } else {
                u32::from_be_bytes([b[0], b[1], b[2], b[3]])
            };
            filetype == MH_BUNDLE
        })
}

/// The images of a universal (fat) Mach-O.
fn fat_slices(data: &[u8], kind: FileKind) -> Result<Vec<&[u8]>, object::Error> {
    fn slices<'d, A: FatArch>(arches: &'d [A], data: &'d [u8]) -> Result<Vec<&'d [u8]>, object::Error> {
        arches.iter().map(|a| a.data(data)).collect()
    }
    if kind == FileKind::MachOFat64 {
        slices(MachOFatFile64::parse(data)?.arches(), data)
    } else {
        slices(MachOFatFile32::parse(data)?.arches(), data)
    }
}

/// The newest `GLIBC_x.y` version a 64-bit ELF file needs, if any.
fn newest_glibc(data: &[u8]) -> Option<String> {
    let file = ElfFile64::<object::Endianness>::parse(data).ok()?;
    let endian = file.endian();
    let sections = file.elf_header().sections(endian, data).ok()?;
    let (mut needs, link) = sections.gnu_verneed(endian, data).ok()??;
    let strings = sections.strings(endian, data, link).ok()?;
    let mut newest: Option<(Vec<u32>, String)> = None;
    while let Ok(Some((_, mut aux))) = needs.next() {
        while let Ok(Some(vernaux)) = aux.next() {
            let Ok(name) = vernaux.name(endian, strings) else { continue };
            let name = String::from_utf8_lossy(name);
            let Some(version) = name.strip_prefix("GLIBC_") else { continue };
            let Ok(parts) = version.split('.').map(str::parse).collect::<Result<Vec<u32>, _>>() else { continue };
            if newest.as_ref().is_none_or(|(n, _)| parts > *n) {
                newest = Some((parts, name.into_owned()));
            }
        }
    }
    newest.map(|(_, name)| name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> &'static Folder {
        FOLDERS.iter().find(|f| f.name == name).expect("folder")
    }

    #[test]
    fn a_file_that_is_no_binary_is_an_error() {
        let found = inspect(folder("win64"), b"MZ but nothing else", &[]);
        assert_eq!(found.errors.len(), 1, "{found:?}");
        let found = inspect(folder("linux64"), b"#!/bin/sh\n", &["fmi2DoStep"]);
        assert!(found.errors[0].contains("not a shared library"), "{found:?}");
    }

    #[test]
    fn this_test_binary_is_an_elf_executable_without_fmi2_functions() {
        if !cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            return;
        }
        let exe = std::fs::read(std::env::current_exe().expect("exe")).expect("read exe");
        let found = inspect(folder("linux64"), &exe, &["fmi2DoStep"]);
        assert!(found.errors.iter().any(|e| e == "fmi2DoStep is not exported (X86_64)"), "{found:?}");
        assert!(found.summary.starts_with("ELF64 X86_64 shared object, needs GLIBC_2."), "{found:?}");
        let found = inspect(folder("win64"), &exe, &[]);
        assert!(found.errors.iter().any(|e| e == "a file of format ELF, but win64 holds PE binaries"), "{found:?}");
    }
}
