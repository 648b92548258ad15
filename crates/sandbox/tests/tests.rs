//! The sandbox applied in a child process (this test binary again, one
//! test selected, `SANDBOX_CHILD` set): what it refuses, what it lets
//! through, and that each refused system call reaches the denial log.

use mgfmu_sandbox::{apply, log_denials_to, read_denials, Limits, Policy};
use std::os::fd::AsRawFd;
use std::path::Path;
use std::process::Command;

const CHILD: &str = "SANDBOX_CHILD";

/// Run `test` of this binary in a child with `dirs` (scratch, outside, log).
fn in_child(test: &str, scratch: &Path, outside: &Path, log: &Path) -> String {
    let out = Command::new(std::env::current_exe().unwrap())
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(CHILD, format!("{}\n{}\n{}", scratch.display(), outside.display(), log.display()))
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "child failed:\n{text}");
    text
}

fn errno_of<T>(r: std::io::Result<T>) -> Option<i32> {
    r.err().and_then(|e| e.raw_os_error())
}

/// The child side: confine, then try each thing; prints `name=result` lines.
fn child(dirs: &str) {
    let mut it = dirs.lines();
    let (scratch, outside, log) = (it.next().unwrap(), it.next().unwrap(), it.next().unwrap());
    let log = std::fs::OpenOptions::new().create(true).append(true).open(log).unwrap();
    log_denials_to(log.as_raw_fd());
    let limits = Limits { address_space: Some(2 << 30), cpu_seconds: Some(30), file_size: Some(1 << 20) };
    let mut policy = Policy::new(limits);
    policy.write.push(scratch.into());
    let applied = apply(&policy);
    println!("in force: {}", applied.summary());
    for line in applied.missing_lines() {
        println!("{line}");
    }
    let outside = Path::new(outside);
    let scratch = Path::new(scratch);
    let show = |name: &str, v: Option<i32>| println!("{name}={}", v.map_or("ok".to_string(), |e| e.to_string()));
    show("write-outside", errno_of(std::fs::write(outside.join("new.txt"), "x")));
    show("read-outside", errno_of(std::fs::read(outside.join("secret.txt"))));
    show("write-scratch", errno_of(std::fs::write(scratch.join("a.txt"), "x")));
    show("read-system", errno_of(std::fs::read("/etc/ld.so.cache").or_else(|_| std::fs::read("/usr/lib/os-release"))));
    show("big-file", errno_of(std::fs::write(scratch.join("big"), vec![0u8; 2 << 20])));
    show("connect", errno_of(std::net::TcpStream::connect("127.0.0.1:9")));
    show("exec", errno_of(Command::new("/bin/true").status()));
    show("thread", std::thread::spawn(|| 1).join().ok().filter(|&x| x == 1).map_or(Some(-1), |_| None));
    // SAFETY: fork in a child test process; the child exits at once.
    let pid = unsafe { libc::fork() };
    if pid == 0 {
        // SAFETY: exit the forked child without running destructors.
        unsafe { libc::_exit(0) };
    }
    show("fork", (pid < 0).then(|| std::io::Error::last_os_error().raw_os_error().unwrap_or(-1)));
    let mut big: Vec<u8> = Vec::new();
    show("alloc-4GiB", big.try_reserve_exact(4 << 30).err().map(|_| libc::ENOMEM));
}

#[test]
fn a_confined_child_is_refused_what_it_must_not_do_and_keeps_the_rest() {
    if let Ok(dirs) = std::env::var(CHILD) {
        return child(&dirs);
    }
    let root = tempfile::tempdir().unwrap();
    let (scratch, outside) = (root.path().join("scratch"), root.path().join("outside"));
    std::fs::create_dir_all(&scratch).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("secret.txt"), "secret").unwrap();
    let log = root.path().join("denials.log");
    let text = in_child("a_confined_child_is_refused_what_it_must_not_do_and_keeps_the_rest", &scratch, &outside, &log);
    eprintln!("{text}");
    let result = |name: &str| -> String {
        let key = format!("{name}=");
        let line = text.lines().find(|l| l.starts_with(&key)).unwrap_or_else(|| panic!("no {name} in {text}"));
        line[key.len()..].to_string()
    };
    let eacces = libc::EACCES.to_string();
    let eperm = libc::EPERM.to_string();
    assert_eq!(result("write-outside"), eacces);
    assert_eq!(result("read-outside"), eacces);
    assert_eq!(result("write-scratch"), "ok");
    assert_eq!(result("read-system"), "ok");
    assert_eq!(result("big-file"), libc::EFBIG.to_string());
    assert_eq!(result("connect"), eperm, "socket(2) is refused by the filter");
    assert_eq!(result("thread"), "ok");
    assert_eq!(result("fork"), eperm);
    assert_ne!(result("exec"), "ok");
    assert_eq!(result("alloc-4GiB"), libc::ENOMEM.to_string());
    assert!(!outside.join("new.txt").exists());
    let denials = read_denials(&std::fs::read_to_string(&log).unwrap_or_default());
    let calls: Vec<&str> = denials.iter().map(|d| d.call.as_str()).collect();
    for call in ["socket", "clone"] {
        assert!(calls.contains(&call), "{call} not in the denial log: {denials:?}");
    }
    // On these machines every protection is in force (say what is not);
    // the user namespace needs a single-threaded process, and the test
    // harness runs this test on a thread of its own.
    assert!(!text.contains("sandbox: no "), "{text}");
    assert!(text.contains("network namespace ("), "{text}");
}
