//! `mgfmu`: export the FMUs, run the paper's case studies, check FMUs.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use mgfmu::models::Kind;
use mgfmu::package;
use mgfmu::system::System;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(name = "mgfmu", version, about = "Cyber-resilient microgrid control as FMI 2.0 co-simulation FMUs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the FMUs of a system (default: the embedded reference system) into a folder.
    Export {
        /// System file (TOML); default: the paper's reference system.
        #[arg(long)]
        system: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "fmus")]
        out: PathBuf,
        /// Only these models (attack, controller, plant); default: all.
        #[arg(long = "kind", value_parser = parse_kind)]
        kinds: Vec<Kind>,
        /// The FMU shared library (default: libmgfmu.so beside this program).
        #[arg(long)]
        lib: Option<PathBuf>,
    },
    /// Write the generated modelDescription.xml of each model into a folder.
    Xml {
        #[arg(long)]
        system: Option<PathBuf>,
        #[arg(long, default_value = "modelDescription")]
        out: PathBuf,
        #[arg(long = "kind", value_parser = parse_kind)]
        kinds: Vec<Kind>,
    },
}

fn parse_kind(s: &str) -> Result<Kind, String> {
    Kind::from_name(s).ok_or_else(|| format!("unknown model `{s}` (expected attack, controller or plant)"))
}

fn load_system(path: Option<&Path>) -> Result<System> {
    Ok(match path {
        Some(p) => System::from_file(p)?,
        None => System::reference(),
    })
}

fn kinds_or_all(kinds: Vec<Kind>) -> Vec<Kind> {
    if kinds.is_empty() {
        Kind::ALL.to_vec()
    } else {
        kinds
    }
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Export { system, out, kinds, lib } => {
            let system = load_system(system.as_deref())?;
            let library = package::find_library(lib.as_deref())?;
            let start = Instant::now();
            let written = package::export(&system, &kinds_or_all(kinds), &library, &out)?;
            for path in &written {
                let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
                println!("wrote {} ({:.1} kB)", path.display(), size as f64 / 1e3);
            }
            println!("exported {} FMU(s) of system `{}` in {:.2} s", written.len(), system.name, start.elapsed().as_secs_f64());
        }
        Command::Xml { system, out, kinds } => {
            let system = load_system(system.as_deref())?;
            std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
            for (name, text) in package::model_descriptions(&system, &kinds_or_all(kinds))? {
                let path = out.join(name);
                std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
                println!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}
