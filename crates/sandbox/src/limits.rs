//! Resource limits and no_new_privs.

use super::Limits;

fn set(resource: libc::__rlimit_resource_t, soft: u64, hard: u64) -> Result<(), String> {
    let mut current = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
    // SAFETY: getrlimit fills the struct.
    if unsafe { libc::getrlimit(resource, &mut current) } != 0 {
        return Err(std::io::Error::last_os_error().to_string());
    }
    // Never above what is already allowed: lowering needs no privilege.
    let hard = hard.min(current.rlim_max);
    let limit = libc::rlimit { rlim_cur: soft.min(hard), rlim_max: hard };
    // SAFETY: setrlimit reads the struct.
    if unsafe { libc::setrlimit(resource, &limit) } != 0 {
        return Err(std::io::Error::last_os_error().to_string());
    }
    Ok(())
}

pub(crate) fn apply(limits: &Limits) -> Result<String, String> {
    let mut set_ = Vec::new();
    // No core files: a crashing FMU would write one where we did not allow.
    set(libc::RLIMIT_CORE, 0, 0).map_err(|e| format!("RLIMIT_CORE: {e}"))?;
    if let Some(bytes) = limits.address_space {
        set(libc::RLIMIT_AS, bytes, bytes).map_err(|e| format!("RLIMIT_AS: {e}"))?;
        set_.push(format!("address space {} MiB", bytes >> 20));
    }
    if let Some(s) = limits.cpu_seconds {
        // SIGXCPU at the soft limit (reported with where it happened), SIGKILL
        // a second later if the process ignores it.
        set(libc::RLIMIT_CPU, s.max(1), s.max(1) + 1).map_err(|e| format!("RLIMIT_CPU: {e}"))?;
        set_.push(format!("CPU {} s", s.max(1)));
    }
    if let Some(bytes) = limits.file_size {
        set(libc::RLIMIT_FSIZE, bytes, bytes).map_err(|e| format!("RLIMIT_FSIZE: {e}"))?;
        // A write past the limit fails with EFBIG (the writer reports it)
        // instead of SIGXFSZ ending the process.
        // SAFETY: ignoring a signal.
        unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
        set_.push(format!("file size {} MiB", bytes >> 20));
    }
    set_.push("no core files".into());
    Ok(set_.join(", "))
}

/// PR_SET_NO_NEW_PRIVS: needed by Landlock and seccomp without privilege,
/// and no set-uid program could regain what they take anyway.
pub(crate) fn no_new_privileges() -> Result<(), String> {
    // SAFETY: prctl with integer arguments.
    if unsafe { libc::prctl(libc::PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) } != 0 {
        return Err(format!("PR_SET_NO_NEW_PRIVS: {}", std::io::Error::last_os_error()));
    }
    Ok(())
}
