//! A new network namespace: only a loopback interface, and it is down, so
//! nothing on this machine or beyond can be reached.

use std::io::Write;

/// Enter a new user and network namespace (the user namespace also drops
/// every capability the process had in the machine's namespaces), or a
/// network namespace alone where user namespaces are refused but the
/// process may create one (root).
pub(crate) fn enter() -> Result<String, String> {
    // SAFETY: getuid/getgid cannot fail.
    let (uid, gid) = unsafe { (libc::getuid(), libc::getgid()) };
    // SAFETY: unshare with flags only; the caller is single-threaded.
    if unsafe { libc::unshare(libc::CLONE_NEWUSER | libc::CLONE_NEWNET) } == 0 {
        // The same ids inside, so files keep their owner and paths their
        // meaning; setgroups must be denied before an unprivileged gid map.
        let maps = [
            ("/proc/self/setgroups", "deny".to_string()),
            ("/proc/self/uid_map", format!("{uid} {uid} 1")),
            ("/proc/self/gid_map", format!("{gid} {gid} 1")),
        ];
        for (file, text) in maps {
            let written =
                std::fs::OpenOptions::new().write(true).open(file).and_then(|mut f| f.write_all(text.as_bytes()));
            if let Err(e) = written {
                return Ok(format!("user+network, but {file} could not be written: {e}"));
            }
        }
        return Ok("user+network".into());
    }
    let with_user = std::io::Error::last_os_error();
    // SAFETY: as above.
    if unsafe { libc::unshare(libc::CLONE_NEWNET) } == 0 {
        return Ok(format!("network only; a user namespace was refused: {with_user}"));
    }
    let alone = std::io::Error::last_os_error();
    Err(format!("unshare(CLONE_NEWUSER|CLONE_NEWNET): {with_user}; unshare(CLONE_NEWNET): {alone}"))
}
