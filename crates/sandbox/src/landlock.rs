//! Landlock (Linux 5.13+): path-based access rules that an unprivileged
//! process puts on itself, inherited by every thread and child it starts
//! afterwards.
//!
//! Every access right the kernel's ABI knows is "handled" (refused unless a
//! rule grants it); the rules grant reading below the system's paths and
//! [`Policy::read`], and reading and writing below [`Policy::write`].
//! Execution is granted nowhere. Where the ABI has them, TCP bind and
//! connect are handled with no rule (refused), and so are signals to and
//! abstract Unix sockets of processes outside the sandbox.

use super::{Policy, SYSTEM_READ, SYSTEM_WRITE};
use std::ffi::CString;
use std::os::unix::ffi::OsStrExt;
use std::path::Path;

const EXECUTE: u64 = 1 << 0;
const WRITE_FILE: u64 = 1 << 1;
const READ_FILE: u64 = 1 << 2;
const READ_DIR: u64 = 1 << 3;
const REMOVE_DIR: u64 = 1 << 4;
const REMOVE_FILE: u64 = 1 << 5;
const MAKE_DIR: u64 = 1 << 7;
const MAKE_REG: u64 = 1 << 8;
const MAKE_SYM: u64 = 1 << 12;
/// ABI 2.
const REFER: u64 = 1 << 13;
/// ABI 3.
const TRUNCATE: u64 = 1 << 14;
/// ABI 5.
const IOCTL_DEV: u64 = 1 << 15;
/// The rights that apply to a file (the others only to folders).
const FILE_RIGHTS: u64 = EXECUTE | WRITE_FILE | READ_FILE | TRUNCATE | IOCTL_DEV;

/// ABI 4: TCP.
const NET_BIND_TCP: u64 = 1 << 0;
const NET_CONNECT_TCP: u64 = 1 << 1;
/// ABI 6: scopes.
const SCOPE_ABSTRACT_UNIX_SOCKET: u64 = 1 << 0;
const SCOPE_SIGNAL: u64 = 1 << 1;

const CREATE_RULESET_VERSION: u32 = 1 << 0;
const RULE_PATH_BENEATH: libc::c_int = 1;

#[repr(C)]
struct RulesetAttr {
    handled_access_fs: u64,
    handled_access_net: u64,
    scoped: u64,
}

#[repr(C, packed)]
struct PathBeneathAttr {
    allowed_access: u64,
    parent_fd: i32,
}

fn abi() -> Result<i64, String> {
    // SAFETY: the version query takes no attribute.
    let v = unsafe {
        libc::syscall(
            libc::SYS_landlock_create_ruleset,
            std::ptr::null::<RulesetAttr>(),
            0usize,
            CREATE_RULESET_VERSION,
        )
    };
    if v < 0 {
        return Err(format!("the kernel has no Landlock: {}", std::io::Error::last_os_error()));
    }
    Ok(v)
}

/// Every file-system right of this ABI.
fn handled_fs(abi: i64) -> u64 {
    let mut all = (1 << 13) - 1;
    if abi >= 2 {
        all |= REFER;
    }
    if abi >= 3 {
        all |= TRUNCATE;
    }
    if abi >= 5 {
        all |= IOCTL_DEV;
    }
    all
}

struct Fd(libc::c_int);

impl Drop for Fd {
    fn drop(&mut self) {
        // SAFETY: our own descriptor, closed once.
        unsafe { libc::close(self.0) };
    }
}

/// Grant `access` below `path` (a file gets the file rights of it only).
/// A path that does not exist is skipped: the defaults name paths some
/// systems lack.
fn allow(ruleset: &Fd, path: &Path, access: u64) -> Result<(), String> {
    let Ok(c) = CString::new(path.as_os_str().as_bytes()) else { return Ok(()) };
    // SAFETY: a NUL-terminated path; O_PATH opens without reading.
    let fd = unsafe { libc::open(c.as_ptr(), libc::O_PATH | libc::O_CLOEXEC) };
    if fd < 0 {
        return Ok(());
    }
    let fd = Fd(fd);
    let is_dir = std::fs::metadata(path).map(|m| m.is_dir()).unwrap_or(false);
    let allowed_access = if is_dir { access } else { access & FILE_RIGHTS };
    let attr = PathBeneathAttr { allowed_access, parent_fd: fd.0 };
    // SAFETY: a rule attribute of the documented layout, a ruleset we created.
    let r = unsafe {
        libc::syscall(libc::SYS_landlock_add_rule, ruleset.0, RULE_PATH_BENEATH, &attr as *const PathBeneathAttr, 0u32)
    };
    if r != 0 {
        return Err(format!("landlock_add_rule {}: {}", path.display(), std::io::Error::last_os_error()));
    }
    Ok(())
}

pub(crate) fn apply(policy: &Policy) -> Result<String, String> {
    let abi = abi()?;
    let fs = handled_fs(abi);
    let attr = RulesetAttr {
        handled_access_fs: fs,
        handled_access_net: if abi >= 4 { NET_BIND_TCP | NET_CONNECT_TCP } else { 0 },
        scoped: if abi >= 6 { SCOPE_ABSTRACT_UNIX_SOCKET | SCOPE_SIGNAL } else { 0 },
    };
    // The attribute's size tells the kernel which fields we know of.
    let size = match abi {
        ..=3 => 8usize,
        4 | 5 => 16,
        _ => std::mem::size_of::<RulesetAttr>(),
    };
    // SAFETY: a ruleset attribute of `size` valid bytes.
    let fd = unsafe { libc::syscall(libc::SYS_landlock_create_ruleset, &attr as *const RulesetAttr, size, 0u32) };
    if fd < 0 {
        return Err(format!("landlock_create_ruleset: {}", std::io::Error::last_os_error()));
    }
    let ruleset = Fd(fd as libc::c_int);
    let read = READ_FILE | READ_DIR;
    let write = read | WRITE_FILE | TRUNCATE | REMOVE_DIR | REMOVE_FILE | MAKE_DIR | MAKE_REG | MAKE_SYM | REFER;
    for p in SYSTEM_READ {
        allow(&ruleset, Path::new(p), read & fs)?;
    }
    // The process's own /proc entry (what /proc/self and /proc/thread-self
    // resolve to), not the other processes' (their environments hold
    // secrets).
    allow(&ruleset, Path::new("/proc/self"), read & fs)?;
    for p in SYSTEM_WRITE {
        allow(&ruleset, Path::new(p), (read | WRITE_FILE | TRUNCATE | IOCTL_DEV) & fs)?;
    }
    for p in &policy.read {
        allow(&ruleset, p, read & fs)?;
    }
    for p in &policy.write {
        allow(&ruleset, p, write & fs)?;
    }
    // SAFETY: a ruleset descriptor; no_new_privs is set by the caller.
    if unsafe { libc::syscall(libc::SYS_landlock_restrict_self, ruleset.0, 0u32) } != 0 {
        return Err(format!("landlock_restrict_self: {}", std::io::Error::last_os_error()));
    }
    let mut how = format!("Landlock ABI {abi}");
    if abi >= 4 {
        how.push_str(", TCP bind/connect refused");
    }
    if abi >= 6 {
        how.push_str(", signals and abstract sockets scoped");
    }
    Ok(how)
}
