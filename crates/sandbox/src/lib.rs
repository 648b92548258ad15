//! Confinement of the process that loads a foreign FMU binary.
//!
//! An FMU is native code from someone else. Before `mgfmu` loads one (a
//! checker probe, the guarded child of `mgfmu run`, the child that runs a
//! sweep), that process calls [`apply`] once, while it is still
//! single-threaded, and from then on:
//!
//! * **no network**: a new network namespace (only a downed loopback) where
//!   the kernel allows it (`unshare(CLONE_NEWUSER | CLONE_NEWNET)`, or
//!   `CLONE_NEWNET` alone), and in any case a seccomp filter that refuses
//!   `socket(2)` for every family and io_uring (which could do socket
//!   operations past the filter); Landlock's TCP rules where its ABI has them;
//! * **file system** (Landlock): writes only below [`Policy::write`] (the
//!   scratch and output folders), reads only of the system's libraries and
//!   configuration ([`SYSTEM_READ`]), the process's own `/proc` entry and
//!   [`Policy::read`]; no file may be executed;
//! * **no new programs or processes** (seccomp): `execve`, `execveat`,
//!   `fork`, `vfork` and a `clone` without `CLONE_THREAD` are refused
//!   (threads stay allowed), as are the calls that reach past the
//!   confinement (`ptrace`, `mount`, `unshare`, module loading, raising a
//!   resource limit, ...);
//! * **resource limits** ([`Limits`]): address space, CPU time, file size,
//!   no core files.
//!
//! A refused system call does not kill the process: the filter hands it to a supervisor thread
//! that notes it in the denial log (see [`log_denials_to`],
//! [`read_denials`]) and makes the call return `EPERM`, so the FMU sees a
//! failed call and the caller sees what was refused. A Landlock refusal is
//! an `EACCES` the FMU sees (and may log); the kernel does not tell us.
//!
//! What the kernel lacks is not fatal: [`apply`] applies what it can and
//! says in [`Applied::missing`] which protection is not in force.

#[cfg(target_os = "linux")]
mod landlock;
#[cfg(target_os = "linux")]
mod limits;
#[cfg(target_os = "linux")]
mod netns;
#[cfg(target_os = "linux")]
mod seccomp;

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What the system itself needs readable for a dynamically linked program
/// (and an embedded Python) to run: the libraries, the loader's cache, and
/// the few configuration files libc reads. `/etc` as a whole is not here
/// (it holds secrets on some machines); missing entries are skipped.
pub const SYSTEM_READ: &[&str] = &[
    "/usr",
    "/lib",
    "/lib64",
    "/lib32",
    "/libx32",
    "/etc/ld.so.cache",
    "/etc/ld.so.conf",
    "/etc/ld.so.conf.d",
    "/etc/localtime",
    "/etc/timezone",
    "/etc/nsswitch.conf",
    "/etc/passwd",
    "/etc/group",
    "/etc/host.conf",
    "/etc/hosts",
    "/etc/gai.conf",
    "/etc/locale.alias",
    "/etc/locale.conf",
    "/etc/mime.types",
    "/etc/ssl/certs",
    "/etc/alternatives",
    "/proc/cpuinfo",
    "/proc/meminfo",
    "/proc/stat",
    "/proc/filesystems",
    "/proc/sys/kernel",
    "/proc/sys/vm",
    "/sys/devices/system/cpu",
    "/sys/fs/cgroup",
    "/dev/urandom",
    "/dev/random",
    "/dev/zero",
];

/// Devices that may be opened for writing (output thrown away).
pub const SYSTEM_WRITE: &[&str] = &["/dev/null"];

/// Resource limits of a confined process; `None` leaves that limit as it was.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limits {
    /// RLIMIT_AS, bytes of address space.
    pub address_space: Option<u64>,
    /// RLIMIT_CPU, seconds of CPU time (SIGXCPU at the limit, SIGKILL a
    /// second later).
    pub cpu_seconds: Option<u64>,
    /// RLIMIT_FSIZE, the largest file the process may write, bytes.
    pub file_size: Option<u64>,
}

impl Limits {
    /// 8 GiB: a third of these machines' memory; our FMUs and an embedded
    /// Python need well under 1 GiB of address space.
    pub const DEFAULT_ADDRESS_SPACE: u64 = 8 << 30;
    /// 8 GiB: a results CSV of a long run of a large system stays below.
    pub const DEFAULT_FILE_SIZE: u64 = 8 << 30;

    /// The defaults, with this CPU time.
    pub fn with_cpu(cpu_seconds: Option<u64>) -> Limits {
        Limits {
            address_space: Some(Self::DEFAULT_ADDRESS_SPACE),
            cpu_seconds,
            file_size: Some(Self::DEFAULT_FILE_SIZE),
        }
    }
}

/// What a confined process may do beyond the system's defaults.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Policy {
    /// Readable paths (files or folders, with everything below).
    pub read: Vec<PathBuf>,
    /// Readable and writable folders: the scratch and output folders.
    pub write: Vec<PathBuf>,
    pub limits: Limits,
}

impl Policy {
    pub fn new(limits: Limits) -> Policy {
        Policy { read: Vec::new(), write: Vec::new(), limits }
    }

    /// Also readable: `PYTHONHOME`, each `PYTHONPATH` entry and
    /// `VIRTUAL_ENV`, so an FMU that embeds Python (pythonfmu) finds its
    /// packages as it would outside.
    pub fn with_python_environment(mut self) -> Policy {
        for var in ["PYTHONHOME", "VIRTUAL_ENV"] {
            if let Some(v) = std::env::var_os(var).filter(|v| !v.is_empty()) {
                self.read.push(PathBuf::from(v));
            }
        }
        if let Some(p) = std::env::var_os("PYTHONPATH") {
            self.read.extend(std::env::split_paths(&p).filter(|p| !p.as_os_str().is_empty()));
        }
        // A libpython the host process preloads for pythonfmu: its
        // installation (the standard library beside it).
        if let Some(p) = std::env::var("LD_PRELOAD").ok().filter(|p| !p.is_empty()) {
            let libraries: Vec<PathBuf> = p.split([':', ' ']).filter(|l| !l.is_empty()).map(PathBuf::from).collect();
            self = self.with_libraries(&libraries);
        }
        self
    }

    /// Also readable: each library a host process loads before the FMU
    /// (`--preload`, `LD_PRELOAD`) and the installation it belongs to, the
    /// parent of its folder (`/opt/python3.11/lib/libpython3.11.so` ->
    /// `/opt/python3.11`, which holds libpython's standard library).
    pub fn with_libraries(mut self, libraries: &[PathBuf]) -> Policy {
        for library in libraries {
            let library = std::fs::canonicalize(library).unwrap_or_else(|_| library.clone());
            if let Some(prefix) = library.parent().and_then(Path::parent).filter(|p| p.parent().is_some()) {
                self.read.push(prefix.to_path_buf());
            }
            self.read.push(library);
        }
        self
    }
}

/// One of the protections [`apply`] puts in place.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Protection {
    /// A new network namespace.
    NetworkNamespace,
    /// Landlock rules on the file system (and TCP, and signals, by ABI).
    FileSystem,
    /// The seccomp filter: no sockets, programs, processes, escapes.
    SystemCallFilter,
    /// The resource limits.
    ResourceLimits,
}

impl Protection {
    pub fn name(self) -> &'static str {
        match self {
            Protection::NetworkNamespace => "network namespace",
            Protection::FileSystem => "Landlock file-system rules",
            Protection::SystemCallFilter => "seccomp system-call filter",
            Protection::ResourceLimits => "resource limits",
        }
    }

    /// What is lost without it (the other protections stay).
    pub fn consequence(self) -> &'static str {
        match self {
            Protection::NetworkNamespace => {
                "the FMU shares the machine's network stack (the seccomp filter still refuses sockets)"
            }
            Protection::FileSystem => "the FMU may read and write any file the user may",
            Protection::SystemCallFilter => {
                "the FMU may open sockets, start programs and processes (Landlock still refuses executing files)"
            }
            Protection::ResourceLimits => "the FMU's memory, CPU time and file sizes are not limited",
        }
    }
}

/// What [`apply`] achieved.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Applied {
    /// In force, each with how (`"Landlock ABI 7"`).
    pub in_force: Vec<(Protection, String)>,
    /// Not in force, each with the kernel's reason.
    pub missing: Vec<(Protection, String)>,
}

impl Applied {
    /// One line per protection not in force, for the user; empty when all are.
    pub fn missing_lines(&self) -> Vec<String> {
        self.missing.iter().map(|(p, why)| format!("sandbox: no {} ({why}): {}", p.name(), p.consequence())).collect()
    }

    /// `network namespace (user+net), Landlock ABI 7, ...`.
    pub fn summary(&self) -> String {
        self.in_force.iter().map(|(p, how)| format!("{} ({how})", p.name())).collect::<Vec<_>>().join(", ")
    }
}

/// Confine the calling process. Call it once, before any thread is started
/// (a new user namespace needs a single-threaded process) and before the
/// FMU binary is loaded, so its initialisers run confined too. Cannot be
/// undone.
pub fn apply(policy: &Policy) -> Applied {
    let mut applied = Applied::default();
    imp::apply(policy, &mut applied);
    applied
}

/// The SIGSYS handler writes each refused call to this descriptor (lines
/// `denied <nr> <name> <count> <what>`, at the 1st, 2nd, 4th, 8th, ...
/// refusal of that call). Set it before [`apply`]; -1 turns logging off.
pub fn log_denials_to(fd: i32) {
    imp::log_denials_to(fd)
}

/// One refused system call, read back from a denial log.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Denial {
    /// The system call, as in its manual page (`socket`, `execve`, `clone`).
    pub call: String,
    /// What it would have done (`open a network socket`, `start a program`).
    pub what: String,
    /// How many times it was refused (at least).
    pub count: u64,
}

/// The denials in a log's text, one per call (largest count), in the order
/// each call was first refused. Lines that are not denials are ignored (the
/// guard's record shares the file).
pub fn read_denials(text: &str) -> Vec<Denial> {
    let mut out: Vec<Denial> = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("denied ") else { continue };
        let mut f = rest.splitn(4, ' ');
        let (Some(_nr), Some(call), Some(count), Some(what)) = (f.next(), f.next(), f.next(), f.next()) else {
            continue;
        };
        let Ok(count) = count.parse::<u64>() else { continue };
        match out.iter_mut().find(|d| d.call == call) {
            Some(d) => d.count = d.count.max(count),
            None => out.push(Denial { call: call.to_string(), what: what.to_string(), count }),
        }
    }
    out
}

/// `socket (open a network socket, 3 times)` for a message.
pub fn describe(denials: &[Denial]) -> String {
    denials
        .iter()
        .map(|d| {
            let times = if d.count > 1 { format!(", {} times", d.count) } else { String::new() };
            format!("{} ({}{times})", d.call, d.what)
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The environment variable through which a parent hands the policy to a
/// child it starts (JSON), so both sides agree without more arguments.
pub const POLICY_ENV: &str = "MGFMU_SANDBOX_POLICY";

/// The policy a parent put in [`POLICY_ENV`], if any (an unreadable one is
/// an error: running unconfined by mistake must not be silent).
pub fn policy_from_env() -> Result<Option<Policy>, String> {
    match std::env::var(POLICY_ENV) {
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(e) => Err(format!("{POLICY_ENV}: {e}")),
        Ok(text) => serde_json::from_str(&text).map(Some).map_err(|e| format!("{POLICY_ENV}: {e}")),
    }
}

/// The child side of [`POLICY_ENV`]: when the parent put a policy there,
/// log refused calls to `log_fd` and [`apply`] it. `Ok(None)`: no policy
/// (the parent ran without a sandbox).
pub fn apply_from_env(log_fd: i32) -> Result<Option<Applied>, String> {
    let Some(policy) = policy_from_env()? else { return Ok(None) };
    log_denials_to(log_fd);
    Ok(Some(apply(&policy)))
}

/// The policy as the value of [`POLICY_ENV`].
pub fn policy_to_env(policy: &Policy) -> String {
    serde_json::to_string(policy).unwrap_or_default()
}

/// Whether `path` exists, for callers that add optional paths.
pub fn exists(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

#[cfg(target_os = "linux")]
mod imp {
    use super::*;

    pub(super) fn apply(policy: &Policy, applied: &mut Applied) {
        let mut note = |p: Protection, r: Result<String, String>| match r {
            Ok(how) => applied.in_force.push((p, how)),
            Err(why) => applied.missing.push((p, why)),
        };
        // Order matters: limits first (lowering needs no privilege); the
        // namespaces before the filter, which refuses unshare; Landlock
        // after writing the namespace's id maps under /proc/self.
        note(Protection::ResourceLimits, limits::apply(&policy.limits));
        note(Protection::NetworkNamespace, netns::enter());
        let nnp = limits::no_new_privileges();
        note(Protection::FileSystem, nnp.clone().and_then(|()| landlock::apply(policy)));
        note(Protection::SystemCallFilter, nnp.and_then(|()| seccomp::apply()));
    }

    pub(super) fn log_denials_to(fd: i32) {
        seccomp::log_to(fd)
    }
}

#[cfg(not(target_os = "linux"))]
mod imp {
    use super::*;

    pub(super) fn apply(_policy: &Policy, applied: &mut Applied) {
        for p in [
            Protection::ResourceLimits,
            Protection::NetworkNamespace,
            Protection::FileSystem,
            Protection::SystemCallFilter,
        ] {
            applied.missing.push((p, "not implemented on this operating system".into()));
        }
    }

    pub(super) fn log_denials_to(_fd: i32) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn denials_are_read_back_with_their_largest_count() {
        let text = "instance 1 0 x\ndenied 41 socket 1 open a network socket\ndenied 56 clone 1 start a process\n\
                    denied 41 socket 4 open a network socket\ndenied x\n";
        let d = read_denials(text);
        assert_eq!(d.len(), 2);
        assert_eq!((d[0].call.as_str(), d[0].count), ("socket", 4));
        assert_eq!(describe(&d), "socket (open a network socket, 4 times); clone (start a process)");
    }

    #[test]
    fn a_policy_goes_through_the_environment_unchanged() {
        let mut p = Policy::new(Limits::with_cpu(Some(3)));
        p.read.push("/a b".into());
        p.write.push("/tmp/x".into());
        let back: Policy = serde_json::from_str(&policy_to_env(&p)).unwrap();
        assert_eq!(back, p);
    }
}
