//! The seccomp filter: a classic-BPF program over the system-call number
//! (and, for `clone` and `prlimit64`, an argument).
//!
//! Refused calls go to a supervisor thread (`SECCOMP_RET_USER_NOTIF`,
//! [`supervise`]) that writes each to the denial log and answers `EPERM`,
//! so the FMU sees a failed call and its caller what was refused. `clone3` gets
//! `ENOSYS` without a trap: its flags are behind a pointer the filter
//! cannot read, and libc then falls back to `clone`, which is checked.

use std::sync::atomic::{AtomicI32, AtomicU64, Ordering};

#[cfg(target_arch = "x86_64")]
const AUDIT_ARCH: u32 = 0xC000_003E;
#[cfg(target_arch = "aarch64")]
const AUDIT_ARCH: u32 = 0xC000_00B7;

/// What a refused call would have done, for the log and the report.
const NETWORK: &str = "open a network socket";
const PROGRAM: &str = "start a program";
const PROCESS: &str = "start a process";
const ESCAPE: &str = "reach outside the sandbox";
const LIMIT: &str = "raise a resource limit";

type Entry = (libc::c_long, &'static str, &'static str);

/// (number, name, what) of every call the filter refuses outright. A
/// static table: the supervisor must not allocate (a thread that forks
/// holds libc's malloc locks while the refused call waits).
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
const REFUSED: &[Entry] = {
    use libc::*;
    &[
        (SYS_socket, "socket", NETWORK),
        (SYS_io_uring_setup, "io_uring_setup", NETWORK),
        (SYS_io_uring_enter, "io_uring_enter", NETWORK),
        (SYS_io_uring_register, "io_uring_register", NETWORK),
        (SYS_execve, "execve", PROGRAM),
        (SYS_execveat, "execveat", PROGRAM),
        #[cfg(target_arch = "x86_64")]
        (SYS_fork, "fork", PROCESS),
        #[cfg(target_arch = "x86_64")]
        (SYS_vfork, "vfork", PROCESS),
        (SYS_ptrace, "ptrace", ESCAPE),
        (SYS_process_vm_readv, "process_vm_readv", ESCAPE),
        (SYS_process_vm_writev, "process_vm_writev", ESCAPE),
        (SYS_mount, "mount", ESCAPE),
        (SYS_umount2, "umount2", ESCAPE),
        (SYS_pivot_root, "pivot_root", ESCAPE),
        (SYS_chroot, "chroot", ESCAPE),
        (SYS_unshare, "unshare", ESCAPE),
        (SYS_setns, "setns", ESCAPE),
        (SYS_open_tree, "open_tree", ESCAPE),
        (SYS_move_mount, "move_mount", ESCAPE),
        (SYS_fsopen, "fsopen", ESCAPE),
        (SYS_fsmount, "fsmount", ESCAPE),
        (SYS_fspick, "fspick", ESCAPE),
        (SYS_mount_setattr, "mount_setattr", ESCAPE),
        (SYS_open_by_handle_at, "open_by_handle_at", ESCAPE),
        (SYS_init_module, "init_module", ESCAPE),
        (SYS_finit_module, "finit_module", ESCAPE),
        (SYS_delete_module, "delete_module", ESCAPE),
        (SYS_kexec_load, "kexec_load", ESCAPE),
        (SYS_kexec_file_load, "kexec_file_load", ESCAPE),
        (SYS_reboot, "reboot", ESCAPE),
        (SYS_swapon, "swapon", ESCAPE),
        (SYS_swapoff, "swapoff", ESCAPE),
        (SYS_bpf, "bpf", ESCAPE),
        (SYS_perf_event_open, "perf_event_open", ESCAPE),
        (SYS_keyctl, "keyctl", ESCAPE),
        (SYS_add_key, "add_key", ESCAPE),
        (SYS_request_key, "request_key", ESCAPE),
        #[cfg(target_arch = "x86_64")]
        (SYS_iopl, "iopl", ESCAPE),
        #[cfg(target_arch = "x86_64")]
        (SYS_ioperm, "ioperm", ESCAPE),
        (SYS_setrlimit, "setrlimit", LIMIT),
    ]
};

/// The calls refused by an argument test.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
const BY_ARGUMENT: &[Entry] = &[(libc::SYS_clone, "clone", PROCESS), (libc::SYS_prlimit64, "prlimit64", LIMIT)];

#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
fn named(nr: i64) -> (&'static str, &'static str) {
    REFUSED.iter().chain(BY_ARGUMENT).find(|(n, _, _)| *n == nr).map_or(("syscall", ESCAPE), |e| (e.1, e.2))
}

static LOG_FD: AtomicI32 = AtomicI32::new(-1);
const COUNTED: usize = 512;
static COUNTS: [AtomicU64; COUNTED] = [const { AtomicU64::new(0) }; COUNTED];

pub(crate) fn log_to(fd: i32) {
    LOG_FD.store(fd, Ordering::SeqCst);
}

/// Write `denied <nr> <name> <count> <what>` to the log (one write(2), so
/// lines from several processes sharing the file do not interleave), at
/// the 1st, 2nd, 4th, ... refusal of a call: a loop of refused calls stays
/// a few lines.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
fn log_denial(nr: i64) {
    let slot = usize::try_from(nr).ok().filter(|&n| n < COUNTED);
    let count = slot.map_or(1, |n| COUNTS[n].fetch_add(1, Ordering::SeqCst) + 1);
    let fd = LOG_FD.load(Ordering::SeqCst);
    if fd < 0 || !count.is_power_of_two() {
        return;
    }
    let (name, what) = named(nr);
    // On the stack: no allocation (see REFUSED).
    let mut line = Line { buf: [0; 128], len: 0 };
    line.put(b"denied ");
    line.number(nr.max(0) as u64);
    line.put(b" ");
    line.put(name.as_bytes());
    line.put(b" ");
    line.number(count);
    line.put(b" ");
    line.put(what.as_bytes());
    line.put(b"\n");
    // SAFETY: write(2) of our buffer to a descriptor the process opened.
    unsafe { libc::write(fd, line.buf.as_ptr().cast(), line.len) };
}

/// A fixed buffer a line is written into.
struct Line {
    buf: [u8; 128],
    len: usize,
}

impl Line {
    fn put(&mut self, bytes: &[u8]) {
        let n = bytes.len().min(self.buf.len() - self.len);
        self.buf[self.len..self.len + n].copy_from_slice(&bytes[..n]);
        self.len += n;
    }

    fn number(&mut self, mut v: u64) {
        let mut digits = [0u8; 20];
        let mut k = digits.len();
        loop {
            k -= 1;
            digits[k] = b'0' + (v % 10) as u8;
            v /= 10;
            if v == 0 {
                break;
            }
        }
        self.put(&digits[k..]);
    }
}

/// The supervisor: a thread of the confined process that receives each
/// refused call from the kernel (`SECCOMP_RET_USER_NOTIF`), logs it and
/// answers `EPERM`. Unlike a SIGSYS handler it works while the caller
/// blocks every signal (posix_spawn and system() do). Should it stop, the
/// listener is closed and the kernel answers `ENOSYS` by itself, so no call
/// waits forever.
#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
fn supervise(listener: libc::c_int) {
    loop {
        // SAFETY: zeroed plain data, as NOTIF_RECV requires.
        let mut request: libc::seccomp_notif = unsafe { std::mem::zeroed() };
        // SAFETY: the listener descriptor and a request of its size.
        if unsafe { libc::ioctl(listener, libc::SECCOMP_IOCTL_NOTIF_RECV, &mut request) } != 0 {
            match std::io::Error::last_os_error().raw_os_error() {
                // Interrupted, or the caller died before we read it.
                Some(libc::EINTR) | Some(libc::ENOENT) => continue,
                _ => break,
            }
        }
        log_denial(i64::from(request.data.nr));
        let mut response = libc::seccomp_notif_resp { id: request.id, val: 0, error: -libc::EPERM, flags: 0 };
        // SAFETY: as above; ENOENT (the caller is gone) needs nothing.
        unsafe { libc::ioctl(listener, libc::SECCOMP_IOCTL_NOTIF_SEND, &mut response) };
    }
    // SAFETY: our descriptor, closed once.
    unsafe { libc::close(listener) };
}

/// A classic-BPF assembler with forward labels, enough for this filter.
struct Program {
    code: Vec<libc::sock_filter>,
    /// (instruction, label) of jumps whose true branch goes to a label.
    fixups: Vec<(usize, &'static str)>,
    labels: Vec<(&'static str, usize)>,
}

const LD_W_ABS: u16 = (libc::BPF_LD | libc::BPF_W | libc::BPF_ABS) as u16;
const JEQ_K: u16 = (libc::BPF_JMP | libc::BPF_JEQ | libc::BPF_K) as u16;
const JGE_K: u16 = (libc::BPF_JMP | libc::BPF_JGE | libc::BPF_K) as u16;
const JSET_K: u16 = (libc::BPF_JMP | libc::BPF_JSET | libc::BPF_K) as u16;
const RET_K: u16 = (libc::BPF_RET | libc::BPF_K) as u16;

/// Offsets in `struct seccomp_data`.
const NR: u32 = 0;
const ARCH: u32 = 4;
fn arg_low(i: u32) -> u32 {
    16 + 8 * i
}
fn arg_high(i: u32) -> u32 {
    20 + 8 * i
}

impl Program {
    fn new() -> Program {
        Program { code: Vec::new(), fixups: Vec::new(), labels: Vec::new() }
    }
    fn op(&mut self, code: u16, jt: u8, jf: u8, k: u32) {
        self.code.push(libc::sock_filter { code, jt, jf, k });
    }
    fn load(&mut self, offset: u32) {
        self.op(LD_W_ABS, 0, 0, offset);
    }
    /// If the accumulator == k, go to `label`; else fall through.
    fn jeq(&mut self, k: u32, label: &'static str) {
        self.fixups.push((self.code.len(), label));
        self.op(JEQ_K, 0, 0, k);
    }
    fn jge(&mut self, k: u32, label: &'static str) {
        self.fixups.push((self.code.len(), label));
        self.op(JGE_K, 0, 0, k);
    }
    fn jset(&mut self, k: u32, label: &'static str) {
        self.fixups.push((self.code.len(), label));
        self.op(JSET_K, 0, 0, k);
    }
    fn ret(&mut self, k: u32) {
        self.op(RET_K, 0, 0, k);
    }
    fn label(&mut self, name: &'static str) {
        self.labels.push((name, self.code.len()));
    }
    fn finish(mut self) -> Result<Vec<libc::sock_filter>, String> {
        for (at, label) in &self.fixups {
            let target = self.labels.iter().find(|(n, _)| n == label).ok_or(*label)?.1;
            let offset = target.checked_sub(at + 1).filter(|&o| o <= 255).ok_or("jump out of range")?;
            self.code[*at].jt = offset as u8;
        }
        Ok(self.code)
    }
}

#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
fn program() -> Result<Vec<libc::sock_filter>, String> {
    let trap = libc::SECCOMP_RET_USER_NOTIF;
    let allow = libc::SECCOMP_RET_ALLOW;
    let mut p = Program::new();
    p.load(ARCH);
    p.jeq(AUDIT_ARCH, "arch ok");
    // Another architecture's calling convention (x86's int 0x80): the
    // numbers below would mean other calls.
    p.ret(libc::SECCOMP_RET_KILL_PROCESS);
    p.label("arch ok");
    p.load(NR);
    #[cfg(target_arch = "x86_64")]
    p.jge(0x4000_0000, "eperm"); // the x32 numbering of the same calls
    for (nr, _, _) in REFUSED {
        p.jeq(*nr as u32, "trap");
    }
    p.jeq(libc::SYS_clone3 as u32, "enosys");
    p.jeq(libc::SYS_clone as u32, "clone");
    p.jeq(libc::SYS_prlimit64 as u32, "prlimit");
    p.ret(allow);
    p.label("clone");
    // clone(flags, ...) on both: a thread shares the process; anything else
    // is a new process.
    p.load(arg_low(0));
    p.jset(libc::CLONE_THREAD as u32, "allow");
    p.ret(trap);
    p.label("prlimit");
    // prlimit64(pid, resource, new, old): reading a limit is fine.
    p.load(arg_low(2));
    p.jeq(0, "prlimit low zero");
    p.ret(trap);
    p.label("prlimit low zero");
    p.load(arg_high(2));
    p.jeq(0, "allow");
    p.ret(trap);
    p.label("eperm");
    p.ret(libc::SECCOMP_RET_ERRNO | libc::EPERM as u32);
    p.label("enosys");
    p.ret(libc::SECCOMP_RET_ERRNO | libc::ENOSYS as u32);
    p.label("trap");
    p.ret(trap);
    p.label("allow");
    p.ret(allow);
    p.finish()
}

#[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
pub(crate) fn apply() -> Result<String, String> {
    let code = program()?;
    let prog = libc::sock_fprog { len: code.len() as u16, filter: code.as_ptr() as *mut libc::sock_filter };
    // SAFETY: a filter program that lives across the call; no_new_privs is set.
    let listener = unsafe {
        libc::syscall(
            libc::SYS_seccomp,
            libc::SECCOMP_SET_MODE_FILTER,
            libc::SECCOMP_FILTER_FLAG_NEW_LISTENER,
            &prog as *const libc::sock_fprog,
        )
    };
    if listener < 0 {
        return Err(format!("seccomp(SECCOMP_SET_MODE_FILTER): {}", std::io::Error::last_os_error()));
    }
    let listener = listener as libc::c_int;
    let refused = REFUSED.len() + BY_ARGUMENT.len();
    // A thread of the filtered process: it only reads the listener.
    // It must be waiting before we return: a fork() in the caller holds
    // libc's malloc locks while its refused clone waits for the
    // supervisor, and a supervisor still starting (which allocates) would
    // wait for those locks for ever.
    let (ready, is_ready) = std::sync::mpsc::sync_channel::<()>(1);
    let started = std::thread::Builder::new().name("mgfmu-sandbox".into()).spawn(move || {
        let _ = ready.send(());
        drop(ready);
        supervise(listener)
    });
    if started.is_ok() {
        let _ = is_ready.recv();
    }
    if let Err(e) = started {
        // SAFETY: our descriptor; without a reader the kernel answers ENOSYS.
        unsafe { libc::close(listener) };
        return Ok(format!("{refused} calls refused (not logged: {e})"));
    }
    Ok(format!("{refused} calls refused and logged"))
}

#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
pub(crate) fn apply() -> Result<String, String> {
    Err("the filter is written for x86_64 and aarch64 only".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_program_assembles_and_ends_in_returns() {
        let code = program().unwrap();
        assert!(code.len() < 100, "{} instructions", code.len());
        assert_eq!(code.last().unwrap().code, RET_K);
        // Every jump lands inside the program.
        for (i, ins) in code.iter().enumerate() {
            if ins.code & 0x07 == libc::BPF_JMP as u16 {
                assert!(i + 1 + (ins.jt as usize) < code.len());
            }
        }
    }
}
