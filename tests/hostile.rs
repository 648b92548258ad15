//! Hostile archives for the master (`mgfmu run`): entries that climb out
//! with `..` or are absolute, symbolic links, a zip bomb, XML entity bombs
//! in modelDescription.xml and SystemStructure.ssd, a missing or
//! wrong-platform binary, a mismatched GUID, a model description that is
//! not FMI 2.0. Each is run through the real CLI in a fresh TMPDIR inside a
//! fresh work folder; each must fail with its own clear message, write
//! nothing outside the master's temporary folders (the work folder holds
//! only the inputs afterwards, and absolute targets do not exist), and
//! leave TMPDIR empty.

use mgfmu_import::ssp;
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

type Entries = Vec<(String, Vec<u8>)>;

/// The reference FMUs, exported once for the whole file.
fn exported() -> &'static (tempfile::TempDir, Entries) {
    static E: OnceLock<(tempfile::TempDir, Entries)> = OnceLock::new();
    E.get_or_init(|| {
        let (dir, fmus) = testkit::export(&Kind::ALL);
        let files = fmus
            .iter()
            .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(p).unwrap()))
            .collect();
        (dir, files)
    })
}

fn fmu_bytes(kind: Kind) -> Vec<u8> {
    let name = reference::fmu_file(kind);
    exported().1.iter().find(|(n, _)| *n == name).unwrap().1.clone()
}

fn entries_of(zip_bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(zip_bytes)).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut e = zip.by_index(i).unwrap();
            let mut d = Vec::new();
            e.read_to_end(&mut d).unwrap();
            (e.name().to_string(), d)
        })
        .collect()
}

fn zip_of(entries: &[(String, Vec<u8>)]) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.zip");
    mgfmu_package::write_zip(&p, entries).unwrap();
    std::fs::read(p).unwrap()
}

/// The attack FMU with its entries edited.
fn attack_fmu_edited(edit: impl FnOnce(&mut Vec<(String, Vec<u8>)>)) -> Vec<u8> {
    let mut e = entries_of(&fmu_bytes(Kind::Attack));
    edit(&mut e);
    zip_of(&e)
}

fn edit_md(entries: &mut [(String, Vec<u8>)], f: impl FnOnce(&str) -> String) {
    let md = entries.iter_mut().find(|(n, _)| n == "modelDescription.xml").unwrap();
    md.1 = f(std::str::from_utf8(&md.1).unwrap()).into_bytes();
}

/// A work folder: `input/` holds the system, `tmp/` is the run's TMPDIR.
struct Work {
    dir: tempfile::TempDir,
}

impl Work {
    fn new() -> Work {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("input/resources")).unwrap();
        std::fs::create_dir_all(dir.path().join("tmp")).unwrap();
        Work { dir }
    }
    fn input(&self) -> PathBuf {
        self.dir.path().join("input")
    }
    /// A folder system: the reference SSD and FMUs, the attack FMU replaced.
    fn folder_system(&self, attack: Option<Vec<u8>>, ssd_text: Option<String>) -> PathBuf {
        for kind in Kind::ALL {
            let bytes =
                if kind == Kind::Attack { attack.clone().unwrap_or_else(|| fmu_bytes(kind)) } else { fmu_bytes(kind) };
            std::fs::write(self.input().join("resources").join(reference::fmu_file(kind)), bytes).unwrap();
        }
        let ssd =
            ssd_text.unwrap_or_else(|| ssp::write_ssd(&reference::reference_ssd(&System::reference(), 0.05).unwrap()));
        std::fs::write(self.input().join(ssp::SSD_FILE), ssd).unwrap();
        self.input()
    }
    /// A `.ssp` archive holding these entries.
    fn ssp(&self, entries: &[(String, Vec<u8>)]) -> PathBuf {
        let p = self.input().join("system.ssp");
        std::fs::write(&p, zip_of(entries)).unwrap();
        p
    }
    /// `mgfmu run SYSTEM` with TMPDIR = tmp/: (exit code, stderr).
    fn run(&self, system: &Path, env: &[(&str, &str)]) -> (Option<i32>, String) {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu"));
        cmd.arg("run").arg(system).arg("--out").arg(self.dir.path().join("out")).args([
            "--stop",
            "0.02",
            "--quiet",
            "--no-plots",
        ]);
        cmd.env("TMPDIR", self.dir.path().join("tmp")).env_remove("MGFMU_NO_GUARD");
        for (k, v) in env {
            cmd.env(k, v);
        }
        let out = cmd.output().expect("run mgfmu");
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    }
    /// Every file under the work folder except the inputs.
    fn strays(&self) -> Vec<PathBuf> {
        fn walk(p: &Path, out: &mut Vec<PathBuf>) {
            for e in std::fs::read_dir(p).unwrap().flatten() {
                let path = e.path();
                if e.file_type().unwrap().is_dir() {
                    walk(&path, out);
                }
                out.push(path);
            }
        }
        let mut all = Vec::new();
        walk(self.dir.path(), &mut all);
        // The inputs, TMPDIR (checked separately), and the results folder
        // the run was told to write (a run that fails at instantiation
        // leaves its CSV header there, and nothing else).
        let (keep, out) = ([self.input(), self.dir.path().join("tmp")], self.dir.path().join("out"));
        all.into_iter()
            .filter(|p| !keep.iter().any(|k| p.starts_with(k)) && *p != out && *p != out.join("results.csv"))
            .collect()
    }
    fn tmp_is_empty(&self) -> bool {
        std::fs::read_dir(self.dir.path().join("tmp")).unwrap().next().is_none()
    }
}

/// Run, and check the error, the exit code, TMPDIR and strays.
fn refused(work: &Work, system: &Path, env: &[(&str, &str)], expect: &[&str]) -> String {
    let (code, err) = work.run(system, env);
    assert_eq!(code, Some(1), "exit code; stderr: {err}");
    for e in expect {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
    assert!(
        work.tmp_is_empty(),
        "TMPDIR not empty after the run: {:?}",
        std::fs::read_dir(work.dir.path().join("tmp")).unwrap().collect::<Vec<_>>()
    );
    assert_eq!(work.strays(), Vec::<PathBuf>::new(), "files written outside the master's temporary folder");
    err
}

fn marker(case: &str) -> String {
    format!("mgfmu-hostile-{}-{case}", std::process::id())
}

#[test]
fn a_clean_run_leaves_tmpdir_empty() {
    // The control case: the checks below would mean nothing if a good run
    // left files behind too, or failed.
    let w = Work::new();
    let sys = w.folder_system(None, None);
    let (code, err) = w.run(&sys, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(w.tmp_is_empty());
    assert!(w.dir.path().join("out/results.csv").is_file());
}

#[test]
fn climbing_absolute_and_symlink_entries_are_refused() {
    let ssd = ssp::write_ssd(&reference::reference_ssd(&System::reference(), 0.05).unwrap()).into_bytes();
    let abs_target = std::env::temp_dir().join(marker("abs"));
    let cases: Vec<(String, &str)> = vec![
        (format!("../../{}", marker("up")), "contains a `..` component"),
        (format!("resources/../../../{}", marker("mid")), "contains a `..` component"),
        (abs_target.display().to_string(), "is an absolute path"),
        (format!("..\\..\\{}", marker("bs")), "contains a backslash"),
    ];
    for (name, why) in &cases {
        // In the .ssp itself.
        let w = Work::new();
        let sys = w.ssp(&[(ssp::SSD_FILE.into(), ssd.clone()), (name.clone(), b"gotcha".to_vec())]);
        refused(&w, &sys, &[], &["system.ssp", why, "refusing to unpack"]);
        // In an FMU of a folder system.
        let w = Work::new();
        let fmu = attack_fmu_edited(|e| e.push((name.clone(), b"gotcha".to_vec())));
        let sys = w.folder_system(Some(fmu), None);
        refused(&w, &sys, &[], &["component `attack`", "mgfmu_attack.fmu", why, "refusing to unpack"]);
    }
    assert!(!abs_target.exists(), "the absolute entry was written");

    // Symbolic links: one pointing outside, in an FMU and in the .ssp.
    let link_zip = |base: Vec<(String, Vec<u8>)>| {
        let mut buf = std::io::Cursor::new(Vec::new());
        {
            let mut z = zip::ZipWriter::new(&mut buf);
            let opts = zip::write::SimpleFileOptions::default();
            for (n, d) in &base {
                z.start_file(n, opts).unwrap();
                z.write_all(d).unwrap();
            }
            z.add_symlink("resources/escape", "/etc", opts).unwrap();
            z.finish().unwrap();
        }
        buf.into_inner()
    };
    let w = Work::new();
    let fmu = link_zip(entries_of(&fmu_bytes(Kind::Attack)));
    let sys = w.folder_system(Some(fmu), None);
    refused(&w, &sys, &[], &["resources/escape", "is a symbolic link", "refusing to unpack"]);
    let w = Work::new();
    std::fs::write(w.input().join("system.ssp"), link_zip(vec![(ssp::SSD_FILE.into(), ssd)])).unwrap();
    refused(&w, &w.input().join("system.ssp"), &[], &["is a symbolic link"]);
}

/// Make the zip headers of `entry` declare 1000 bytes unpacked.
fn lie_about_size(zip: &mut [u8], entry: &str) {
    let name = entry.as_bytes();
    let mut i = 0;
    while i + 46 < zip.len() {
        let sig = &zip[i..i + 4];
        let (name_at, size_at) = if sig == b"PK\x03\x04" {
            (30, 22)
        } else if sig == b"PK\x01\x02" {
            (46, 24)
        } else {
            (0, 0)
        };
        if name_at > 0 && zip[i + name_at..].starts_with(name) {
            zip[i + size_at..i + size_at + 4].copy_from_slice(&1000u32.to_le_bytes());
        }
        i += 1;
    }
}

#[test]
fn a_zip_bomb_is_stopped_at_the_size_limit() {
    // 64 MiB of zeros deflate to ~64 kB; the limit is lowered to 8 MiB so the
    // test stays fast (the default is 2 GiB in all, 1 GiB per entry).
    let zeros = vec![0u8; 64 << 20];
    let limit = (8u64 << 20).to_string();
    let env = [("MGFMU_MAX_UNPACK_BYTES", limit.as_str())];
    // Honest headers: refused from the declared size, before inflating.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| e.push(("resources/bomb.bin".into(), zeros.clone())));
    assert!(fmu.len() < 2 << 20, "the bomb compresses ({} bytes)", fmu.len());
    let sys = w.folder_system(Some(fmu.clone()), None);
    refused(
        &w,
        &sys,
        &env,
        &["resources/bomb.bin", "declares 67108864 bytes unpacked (limit 8388608)", "refusing to unpack"],
    );
    // Headers that lie (1000 bytes): counted while inflating and stopped.
    let w = Work::new();
    let mut lying = fmu;
    lie_about_size(&mut lying, "resources/bomb.bin");
    let sys = w.folder_system(Some(lying), None);
    refused(&w, &sys, &env, &["resources/bomb.bin", "unpacks to more than the size limit", "zip bomb"]);
    // The same in the .ssp itself.
    let w = Work::new();
    let ssd = ssp::write_ssd(&reference::reference_ssd(&System::reference(), 0.05).unwrap()).into_bytes();
    let mut bytes = zip_of(&[(ssp::SSD_FILE.into(), ssd), ("resources/bomb.bin".into(), zeros)]);
    lie_about_size(&mut bytes, "resources/bomb.bin");
    std::fs::write(w.input().join("system.ssp"), bytes).unwrap();
    refused(&w, &w.input().join("system.ssp"), &env, &["system.ssp", "unpacks to more than the size limit"]);
}

const LAUGHS: &str = "<!DOCTYPE lolz [\n \
    <!ENTITY lol \"lol\">\n \
    <!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n \
    <!ENTITY lol3 \"&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;\">\n \
    <!ENTITY lol4 \"&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;\">\n \
    <!ENTITY lol5 \"&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;\">\n \
    <!ENTITY lol6 \"&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;\">\n \
    <!ENTITY lol7 \"&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;\">\n \
    <!ENTITY lol8 \"&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;\">\n \
    <!ENTITY lol9 \"&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;\">\n]>\n";

/// Insert the billion laughs after the XML declaration and use `&lol9;` in
/// the first `description` / `name` attribute.
fn with_laughs(xml: &str, attr: &str) -> String {
    let decl_end = xml.find("?>").map(|p| p + 2).unwrap_or(0);
    let body = xml[decl_end..].replacen(&format!("{attr}=\""), &format!("{attr}=\"&lol9;"), 1);
    format!("{}\n{LAUGHS}{}", &xml[..decl_end], body)
}

#[test]
fn xml_entity_bombs_are_refused_before_parsing() {
    // modelDescription.xml of an FMU.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| edit_md(e, |x| with_laughs(x, "description")));
    let sys = w.folder_system(Some(fmu), None);
    refused(
        &w,
        &sys,
        &[],
        &["component `attack`", "modelDescription.xml line 2", "document type declaration", "entity bomb"],
    );
    // SystemStructure.ssd in a folder and in a .ssp.
    let ssd = ssp::write_ssd(&reference::reference_ssd(&System::reference(), 0.05).unwrap());
    let w = Work::new();
    let sys = w.folder_system(None, Some(with_laughs(&ssd, "name")));
    refused(&w, &sys, &[], &["SystemStructure.ssd", "line 2", "entity bomb"]);
    let w = Work::new();
    let sys = w.ssp(&[(ssp::SSD_FILE.into(), with_laughs(&ssd, "name").into_bytes())]);
    refused(&w, &sys, &[], &["system.ssp:SystemStructure.ssd", "line 2", "entity bomb"]);
}

/// The folder an opened FMU was unpacked into (the parent of its resources).
fn unpacked_root(fmu: &mgfmu_import::Fmu) -> PathBuf {
    let uri = fmu.resource_uri();
    let path = uri.strip_prefix("file://").expect("a file URI");
    assert!(!path.contains('%'), "{uri}: the test reads the path as is");
    Path::new(path).parent().expect("resources has a parent").to_path_buf()
}

/// mgfmu's own FMUs never read modelDescription.xml (their binaries build the
/// model from resources/ and check it against the GUID), so loading leaves
/// it unwritten; an FMU another tool made finds it beside resources/ as in
/// its archive, byte for byte.
#[test]
fn only_other_tools_fmus_are_unpacked_with_their_model_description() {
    let dir = tempfile::tempdir().unwrap();
    let ours = dir.path().join("ours.fmu");
    std::fs::write(&ours, fmu_bytes(Kind::Controller)).unwrap();
    let mut entries = entries_of(&fmu_bytes(Kind::Controller));
    edit_md(&mut entries, |md| {
        let tool = md.split("generationTool=\"").nth(1).and_then(|r| r.split('"').next()).expect("generationTool");
        assert!(tool.starts_with("mgfmu "), "{tool}");
        md.replacen(&format!("generationTool=\"{tool}\""), "generationTool=\"another tool 1.0\"", 1)
    });
    let md = entries.iter().find(|(n, _)| n == "modelDescription.xml").unwrap().1.clone();
    let theirs = dir.path().join("theirs.fmu");
    std::fs::write(&theirs, zip_of(&entries)).unwrap();
    let limits = mgfmu_import::Limits::default();

    let fmu = mgfmu_import::Fmu::open_with(&ours, &limits).unwrap();
    let root = unpacked_root(&fmu);
    assert!(root.join("resources").is_dir() && root.join("binaries").is_dir(), "{}", root.display());
    assert!(!root.join("modelDescription.xml").exists(), "ours: {}", root.display());

    let fmu = mgfmu_import::Fmu::open_with(&theirs, &limits).unwrap();
    assert_eq!(fmu.model_description().generation_tool.as_deref(), Some("another tool 1.0"));
    assert_eq!(std::fs::read(unpacked_root(&fmu).join("modelDescription.xml")).unwrap(), md);
}

#[test]
fn missing_and_foreign_binaries_guid_and_fmi_version() {
    let so = "binaries/linux64/mgfmu_attack.so";
    // No binary at all.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| e.retain(|(n, _)| !n.starts_with("binaries/")));
    refused(
        &w,
        &w.folder_system(Some(fmu), None),
        &[],
        &["component `attack`", "no binary for this platform", so, "no binaries/ folder"],
    );
    // Only a Windows binary.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| {
        e.retain(|(n, _)| !n.starts_with("binaries/"));
        e.push(("binaries/win64/mgfmu_attack.dll".into(), b"MZ\x90\0 a PE file".to_vec()));
    });
    refused(
        &w,
        &w.folder_system(Some(fmu), None),
        &[],
        &["no binary for this platform", "binaries/win64/{mgfmu_attack.dll}"],
    );
    // A Windows DLL renamed into linux64, and a 32-bit ELF.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| {
        e.iter_mut()
            .filter(|(n, _)| n == so)
            .for_each(|(_, d)| *d = b"MZ\x90\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0".to_vec())
    });
    refused(&w, &w.folder_system(Some(fmu), None), &[], &[so, "cannot be loaded here", "Windows PE"]);
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| {
        e.iter_mut().filter(|(n, _)| n == so).for_each(|(_, d)| d[4] = 1);
    });
    refused(&w, &w.folder_system(Some(fmu), None), &[], &[so, "not a 64-bit ELF"]);
    // The XML's GUID is not the one the binary was built for: our binary
    // refuses to instantiate, and the master says so with the FMU's message.
    let w = Work::new();
    let fmu = attack_fmu_edited(|e| {
        edit_md(e, |x| {
            let g = testkit::xml_attr(x, "guid");
            x.replacen(&format!("guid=\"{g}\""), "guid=\"{00000000-0000-0000-0000-000000000000}\"", 1)
        })
    });
    refused(
        &w,
        &w.folder_system(Some(fmu), None),
        &[],
        &["cannot instantiate `attack`", "fmi2Instantiate returned NULL", "does not match"],
    );
    // FMI 3.0 and 1.0 model descriptions.
    for v in ["3.0", "1.0"] {
        let w = Work::new();
        let fmu =
            attack_fmu_edited(|e| edit_md(e, |x| x.replacen("fmiVersion=\"2.0\"", &format!("fmiVersion=\"{v}\""), 1)));
        refused(
            &w,
            &w.folder_system(Some(fmu), None),
            &[],
            &["component `attack`", &format!("fmiVersion=\"{v}\""), "not an FMI 2.0 FMU"],
        );
    }
}

/// The checker unpacks with the same code: it reports the same entries
/// and refuses the same DTD (as findings, with a non-zero exit code).
#[test]
fn the_checker_refuses_the_same_archives() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "climb.fmu",
            attack_fmu_edited(|e| e.push(("../../evil.txt".into(), b"x".to_vec()))),
            "contains a `..` component",
        ),
        ("laughs.fmu", attack_fmu_edited(|e| edit_md(e, |x| with_laughs(x, "description"))), "entity bomb"),
    ];
    for (name, bytes, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu"))
            .arg("check")
            .arg(&p)
            .env("TMPDIR", dir.path())
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.code().is_some_and(|c| c >= 1), "{name}: {text}");
        assert!(text.contains(expect), "{name}: {text}");
    }
    assert!(!dir.path().parent().unwrap().join("evil.txt").exists());
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(left.len(), 2, "the checker left files in TMPDIR: {left:?}");
}
