//! `mgfmu check` on our exported FMUs, on deliberately broken copies of
//! them (each must be flagged with the right rule), and on a pythonfmu FMU.

use mgfmu_system::Kind;
use mgfmu_testkit as testkit;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

const MGFMU: &str = env!("CARGO_BIN_EXE_mgfmu");

/// Run `mgfmu check --json`; returns (exit code, the report JSON).
fn check(fmu: &Path, extra: &[&str]) -> (i32, serde_json::Value) {
    let out = Command::new(MGFMU).arg("check").arg("--json").args(extra).arg(fmu).output().expect("run mgfmu check");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap_or_else(|e| {
        panic!("mgfmu check did not print JSON ({e}):\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr))
    });
    (out.status.code().expect("exit code"), json)
}

fn findings(json: &serde_json::Value) -> Vec<(String, String, String, String)> {
    json["reports"][0]["findings"]
        .as_array()
        .expect("findings")
        .iter()
        .map(|f| {
            let s = |k: &str| f[k].as_str().unwrap_or_default().to_string();
            (s("severity"), s("rule"), s("where"), s("message"))
        })
        .collect()
}

fn show(json: &serde_json::Value) -> String {
    findings(json).iter().map(|(s, r, w, m)| format!("  {s} [{r}] {w}: {m}\n")).collect()
}

/// A few steps are enough to exercise stepping; the full default run is
/// the CI step's job (`mgfmu check` on every exported FMU).
fn short_run(xml: &str) -> Vec<String> {
    let step: f64 = testkit::xml_attr(xml, "stepSize").parse().expect("stepSize");
    vec!["--stop".into(), format!("{}", 20.0 * step)]
}

struct Fmu {
    entries: Vec<(String, Vec<u8>)>,
}

impl Fmu {
    fn read(path: &Path) -> Fmu {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(path).expect("open")).expect("zip");
        let entries = (0..zip.len())
            .map(|i| {
                let mut e = zip.by_index(i).expect("entry");
                let mut data = Vec::new();
                e.read_to_end(&mut data).expect("read entry");
                (e.name().to_string(), data)
            })
            .collect();
        Fmu { entries }
    }

    fn xml(&self) -> String {
        let (_, data) = self.entries.iter().find(|(n, _)| n == "modelDescription.xml").expect("xml");
        String::from_utf8(data.clone()).expect("utf8")
    }

    fn with_xml(&self, xml: String) -> Fmu {
        let mut f = Fmu { entries: self.entries.clone() };
        for (n, d) in &mut f.entries {
            if n == "modelDescription.xml" {
                *d = xml.clone().into_bytes();
            }
        }
        f
    }

    fn write(&self, path: &Path) -> PathBuf {
        mgfmu_package::write_zip(path, &self.entries).expect("write zip");
        path.to_path_buf()
    }
}

/// `s` with the first `from` replaced, asserting it was there (a broken copy
/// that breaks nothing would make its test vacuous).
fn replace_first(s: &str, from: &str, to: &str) -> String {
    assert!(s.contains(from), "`{from}` not in the XML");
    s.replacen(from, to, 1)
}

/// The text between the first `start` and the end of the first `end` after it.
fn cut(s: &str, start: &str, end: &str) -> String {
    let a = s.find(start).unwrap_or_else(|| panic!("no {start}"));
    let b = s[a..].find(end).unwrap_or_else(|| panic!("no {end}")) + a + end.len();
    format!("{}{}", &s[..a], &s[b..])
}

fn variable_names(xml: &str) -> Vec<String> {
    xml.match_indices("<ScalarVariable name=\"")
        .map(|(i, m)| {
            let rest = &xml[i + m.len()..];
            rest[..rest.find('"').expect("quote")].to_string()
        })
        .collect()
}

/// Rename an exported symbol in a copy of the binary: the NUL-delimited
/// name in the dynamic string table (and the static one) gets its last
/// letter changed, so dlsym no longer finds it while the library still loads.
fn without_symbol(so: &[u8], name: &str) -> Vec<u8> {
    let needle: Vec<u8> = [b"\0", name.as_bytes(), b"\0"].concat();
    let mut out = so.to_vec();
    let mut hits = 0;
    let mut i = 0;
    while let Some(p) = out[i..].windows(needle.len()).position(|w| w == needle.as_slice()) {
        let at = i + p + needle.len() - 2;
        out[at] = if out[at] == b'X' { b'Y' } else { b'X' };
        hits += 1;
        i = at + 2;
    }
    assert!(hits >= 1, "{name} not found in the binary's string tables");
    out
}

/// A legal local variable appended to ModelVariables (so no index moves),
/// with an unused value reference; returns the XML and its 1-based index.
fn append_variable(xml: &str, attrs: &str, ty: &str) -> (String, usize) {
    let n = variable_names(xml).len();
    let vr = 1_000_000 + n;
    let var = format!(
        "  <ScalarVariable name=\"extra_var\" valueReference=\"{vr}\" {attrs}>\n      {ty}\n    \
         </ScalarVariable>\n  </ModelVariables>"
    );
    (replace_first(xml, "</ModelVariables>", &var), n + 1)
}

#[test]
fn our_fmus_pass_with_zero_findings() {
    let (dir, fmus) = testkit::export(&Kind::ALL);
    assert_eq!(fmus.len(), 3);
    // The three checks run side by side: each mostly waits on its probes.
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = fmus
            .iter()
            .map(|f| {
                s.spawn(move || {
                    let args = short_run(&Fmu::read(f).xml());
                    let args: Vec<&str> = args.iter().map(String::as_str).collect();
                    (f.clone(), check(f, &args))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("check thread")).collect()
    });
    for (f, (code, json)) in results {
        assert!(findings(&json).is_empty(), "{}:\n{}", f.display(), show(&json));
        assert_eq!(json["reports"][0]["skipped"], serde_json::json!([]), "{}: nothing may be skipped", f.display());
        assert_eq!(code, 0, "{}", f.display());
        let checks: Vec<&str> =
            json["reports"][0]["checks"].as_array().unwrap().iter().filter_map(|c| c.as_str()).collect();
        for group in [
            "archive",
            "model description",
            "exported functions",
            "instantiation",
            "logger",
            "initialization",
            "reset",
            "FMU state get/set",
            "FMU state serialization",
        ] {
            assert!(checks.contains(&group), "{}: `{group}` did not run: {checks:?}", f.display());
        }
        assert!(checks.iter().any(|c| c.starts_with("run 0 -> ")), "{checks:?}");
        assert_eq!(checks.iter().filter(|c| c.starts_with("illegal:")).count(), 9, "{checks:?}");
        // The plant and the controller also run in Model Exchange, with the
        // checker's own integrator; the attack FMU is co-simulation only.
        let me = checks.iter().find(|c| c.starts_with("Model Exchange: "));
        let offers_me = Fmu::read(&f).xml().contains("<ModelExchange ");
        assert_eq!(me.is_some(), offers_me, "{}: {checks:?}", f.display());
        if let Some(me) = me {
            assert!(me.contains("reached t = "), "{me}");
        }
    }
    drop(dir);
}

/// Model Exchange defects in copies of the controller FMU: a wrong
/// numberOfEventIndicators (the binary refuses the vector length: found by
/// the ME run) and a derivative depending on an output (a model
/// description rule).
#[test]
fn model_exchange_defects_are_flagged() {
    let (dir, fmus) = testkit::export(&[Kind::Controller]);
    let original = Fmu::read(&fmus[0]);
    let xml = original.xml();
    let args = short_run(&xml);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let n: usize = testkit::xml_attr(&xml, "numberOfEventIndicators").parse().expect("a count");
    let wrong_count = replace_first(
        &xml,
        &format!("numberOfEventIndicators=\"{n}\""),
        &format!("numberOfEventIndicators=\"{}\"", n + 1),
    );
    let at = xml.find("<Derivatives>").expect("Derivatives");
    let derivatives = &xml[at..];
    let first = &derivatives[derivatives.find("dependencies=\"").expect("dependencies")..];
    let first = &first[..first[14..].find('"').expect("quote") + 15];
    // An output that is no state (z, zeta and omega_n are outputs and states).
    let output_index = xml
        .split("<ScalarVariable ")
        .skip(1)
        .enumerate()
        .map(|(k, v)| (k + 1, v))
        .find(|(k, v)| v.contains("causality=\"output\"") && !xml.contains(&format!("derivative=\"{k}\"")))
        .expect("an output that is no state")
        .0;
    let on_output =
        format!("{}{}", &xml[..at], replace_first(derivatives, first, &format!("dependencies=\"{output_index}\"")));
    for (name, copy, rule, needle) in [
        ("wrong numberOfEventIndicators", wrong_count, "FMI2 3.2", "fmi2GetEventIndicators"),
        ("a derivative depending on an output", on_output, "FMI2 2.2.8", "neither an input nor"),
    ] {
        let path = original.with_xml(copy).write(&dir.path().join("broken.fmu"));
        let (code, json) = check(&path, &args);
        let hit = findings(&json)
            .iter()
            .any(|(sev, r, w, m)| sev == "error" && r == rule && (m.contains(needle) || w.contains(needle)));
        assert!(hit && code > 0, "{name}: expected error [{rule}] `{needle}`, exit {code}:\n{}", show(&json));
    }
}

/// One deliberately broken copy and the finding it must produce.
struct Case {
    name: &'static str,
    fmu: Fmu,
    rule: &'static str,
    needle: String,
}

fn broken_cases(original: &Fmu) -> Vec<Case> {
    let xml = original.xml();
    let names = variable_names(&xml);
    let id = testkit::xml_attr(&xml, "modelIdentifier");
    let so_name = format!("binaries/linux64/{id}.so");
    let so = original.entries.iter().find(|(n, _)| *n == so_name).expect("binary").1.clone();
    let first_output_index =
        xml.split("<ScalarVariable ").skip(1).position(|v| v.contains("causality=\"output\"")).expect("an output") + 1;
    let first_output = names[first_output_index - 1].clone();
    let outputs_block = &xml[xml.find("<Outputs>").expect("Outputs")..];
    let first_unknown = format!("<Unknown index=\"{first_output_index}\"/>");
    assert!(
        outputs_block.starts_with(&format!("<Outputs>\n      {first_unknown}")),
        "Outputs starts with the first output"
    );
    let with_binary = |bytes: Vec<u8>| Fmu {
        entries: original
            .entries
            .iter()
            .map(|(n, d)| (n.clone(), if *n == so_name { bytes.clone() } else { d.clone() }))
            .collect(),
    };
    let mut cases = Vec::new();
    let mut add = |name, fmu, rule, needle: String| cases.push(Case { name, fmu, rule, needle });

    let guid = testkit::xml_attr(&xml, "guid");
    add(
        "GUID in the XML differs from the binary's",
        original.with_xml(replace_first(&xml, &guid, "{11111111-2222-3333-4444-555555555555}")),
        "FMI2 2.1.5",
        "failed with the modelDescription.xml guid".into(),
    );
    add(
        "Outputs missing an output",
        original.with_xml(replace_first(&xml, &format!("<Outputs>\n      {first_unknown}"), "<Outputs>")),
        "FMI2 2.2.8",
        format!("<Outputs> does not list the output(s) {first_output}"),
    );
    let (with_local, local_index) = append_variable(
        &xml,
        "causality=\"local\" variability=\"continuous\" initial=\"exact\"",
        "<Real start=\"0.0\"/>",
    );
    add(
        "an Outputs index pointing at a local",
        original.with_xml(replace_first(
            &with_local,
            &format!("<Outputs>\n      {first_unknown}"),
            &format!("<Outputs>\n      <Unknown index=\"{local_index}\"/>"),
        )),
        "FMI2 2.2.8",
        format!("index {local_index} points at \"extra_var\", whose causality is local"),
    );
    add(
        "InitialUnknowns missing",
        original.with_xml(cut(&xml, "<InitialUnknowns>", "</InitialUnknowns>")),
        "FMI2 2.2.8",
        "<InitialUnknowns> is missing".into(),
    );
    add(
        "a parameter with initial=\"calculated\"",
        original.with_xml(replace_first(
            &xml,
            "causality=\"parameter\"",
            "causality=\"parameter\" initial=\"calculated\"",
        )),
        "FMI2 2.2.7",
        "initial=\"calculated\" is not allowed for causality=\"parameter\"".into(),
    );
    let output_tag = format!("name=\"{first_output}\"");
    let exact = {
        let at = xml.find(&output_tag).expect("output");
        let c = xml[at..].find("causality=\"output\"").expect("causality") + at;
        format!("{}causality=\"output\" initial=\"exact\"{}", &xml[..c], &xml[c + "causality=\"output\"".len()..])
    };
    add(
        "an exact output without start",
        original.with_xml(exact),
        "FMI2 2.2.7",
        "a start value is required (causality=\"output\", initial=\"exact\")".into(),
    );
    let with_start = {
        let at = xml.find(&output_tag).expect("output");
        let r = xml[at..].find("<Real").expect("Real") + at + "<Real".len();
        format!("{} start=\"1.5\"{}", &xml[..r], &xml[r..])
    };
    add(
        "a calculated variable with a start",
        original.with_xml(with_start),
        "FMI2 2.2.7",
        "start=\"1.5\" is not allowed (causality=\"output\", initial=\"calculated\" (default))".into(),
    );
    let (continuous_parameter, _) =
        append_variable(&xml, "causality=\"parameter\" variability=\"continuous\"", "<Real start=\"0.0\"/>");
    add(
        "a local continuous variable declared as parameter",
        original.with_xml(continuous_parameter),
        "FMI2 2.2.7",
        "causality=\"parameter\" with variability=\"continuous\" is not allowed".into(),
    );
    add(
        "a duplicate name",
        original.with_xml(replace_first(&xml, &format!("name=\"{}\"", names[1]), &format!("name=\"{}\"", names[0]))),
        "FMI2 2.2.7",
        "the name is not unique".into(),
    );
    add(
        "an unknown capability attribute",
        original.with_xml(replace_first(&xml, "<CoSimulation ", "<CoSimulation canTimeTravel=\"true\" ")),
        "FMI2 2.2 (fmi2ModelDescription.xsd)",
        "unknown attribute canTimeTravel".into(),
    );
    add(
        "no ModelStructure",
        original.with_xml(cut(&xml, "<ModelStructure>", "</ModelStructure>")),
        "FMI2 2.2.8",
        "required element <ModelStructure> is missing".into(),
    );
    add(
        "a binary named differently from the modelIdentifier",
        Fmu {
            entries: original
                .entries
                .iter()
                .map(|(n, d)| (if *n == so_name { "binaries/linux64/renamed.so".into() } else { n.clone() }, d.clone()))
                .collect(),
        },
        "FMI2 2.3",
        "the binary must be named after the modelIdentifier".into(),
    );
    add(
        "a missing fmi2GetTypesPlatform",
        with_binary(without_symbol(&so, "fmi2GetTypesPlatform")),
        "FMI2 2.1",
        "fmi2GetTypesPlatform is not exported".into(),
    );
    add(
        "a missing fmi2GetDirectionalDerivative",
        with_binary(without_symbol(&so, "fmi2GetDirectionalDerivative")),
        "FMI2 2.1",
        "fmi2GetDirectionalDerivative is not exported".into(),
    );
    let mut backslash = Fmu { entries: original.entries.clone() };
    backslash.entries.push(("documentation\\notes.txt".into(), b"written on Windows".to_vec()));
    add("a backslash entry name", backslash, "FMI2 2.3", "contains a backslash".into());
    add(
        "a wrong fmiVersion",
        original.with_xml(replace_first(&xml, "fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"")),
        "FMI2 2.2.1",
        "fmiVersion=\"1.0\"".into(),
    );
    cases
}

/// Check every broken copy of the FMU of `kind`; all must be flagged.
fn broken_copies_of(kind: Kind) {
    let (dir, fmus) = testkit::export(&[kind]);
    let original = Fmu::read(&fmus[0]);
    let args = short_run(&original.xml());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let cases = broken_cases(&original);
    assert_eq!(cases.len(), 16);
    let paths: Vec<PathBuf> =
        cases.iter().enumerate().map(|(i, c)| c.fmu.write(&dir.path().join(format!("broken{i}.fmu")))).collect();
    // Side by side in a few threads: each check mostly waits on its probes.
    let results: Vec<(i32, serde_json::Value)> = std::thread::scope(|s| {
        let chunks: Vec<_> = paths
            .chunks(4)
            .map(|chunk| s.spawn(|| chunk.iter().map(|p| check(p, &args)).collect::<Vec<_>>()))
            .collect();
        chunks.into_iter().flat_map(|h| h.join().expect("thread")).collect()
    });
    let mut missed = Vec::new();
    for (case, (code, json)) in cases.iter().zip(&results) {
        eprintln!("{} {} (exit {code}):\n{}", kind.name(), case.name, show(json));
        let hit = findings(json).iter().any(|(sev, rule, w, m)| {
            sev == "error" && rule == case.rule && (m.contains(&case.needle) || w.contains(&case.needle))
        });
        let errors = json["errors"].as_u64().unwrap_or(0) as i32;
        if !hit || *code == 0 || *code != errors.min(255) {
            missed.push(format!(
                "{} (expected error [{}] `{}`, exit {code}):\n{}",
                case.name,
                case.rule,
                case.needle,
                show(json)
            ));
        }
    }
    assert!(missed.is_empty(), "{} FMU: not flagged as expected:\n{}", kind.name(), missed.join("\n"));
}

#[test]
fn every_broken_copy_of_the_attack_fmu_is_flagged() {
    broken_copies_of(Kind::Attack);
}

#[test]
fn every_broken_copy_of_the_controller_fmu_is_flagged() {
    broken_copies_of(Kind::Controller);
}

#[test]
fn every_broken_copy_of_the_plant_fmu_is_flagged() {
    broken_copies_of(Kind::Plant);
}

const ADDER: &str = r#"
from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real, Integer

class Adder(Fmi2Slave):
    author = "mgfmu tests"
    description = "y = a + b, stepped by do_step"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.a = 1.0
        self.b = 2.0
        self.y = 0.0
        self.k = 3
        self.register_variable(Real("a", causality=Fmi2Causality.input))
        self.register_variable(Real("b", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Integer("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))

    def do_step(self, current_time, step_size):
        self.y = self.a + self.b
        return True
"#;

#[test]
fn a_pythonfmu_fmu_is_checked() {
    let python = testkit::python();
    let dir = tempfile::tempdir().expect("temp dir");
    let script = dir.path().join("Adder.py");
    std::fs::write(&script, ADDER).expect("write script");
    let out = Command::new(&python)
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(&script)
        .arg("-d")
        .arg(dir.path())
        .output()
        .expect("run pythonfmu");
    assert!(out.status.success(), "pythonfmu build failed: {}", String::from_utf8_lossy(&out.stderr));
    let fmu = dir.path().join("Adder.fmu");
    // pythonfmu's binary takes libpython's symbols from the host process.
    let (ok, libpython) = testkit::run_python(
        &python,
        "import sysconfig, os; \
         print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY')))",
        &[],
    );
    assert!(ok, "{libpython}");
    let libpython = libpython.trim().to_string();

    let (code, plain) = check(&fmu, &[]);
    eprintln!("pythonfmu FMU, plain process:\n{}", show(&plain));
    let (code_pre, json) =
        if Path::new(&libpython).is_file() { check(&fmu, &["--preload", &libpython]) } else { (code, plain.clone()) };
    eprintln!("pythonfmu FMU with --preload {libpython}:\n{}skipped: {}", show(&json), json["reports"][0]["skipped"]);
    for (c, j) in [(code, &plain), (code_pre, &json)] {
        assert_eq!(c as u64, j["errors"].as_u64().unwrap().min(255), "exit code = number of errors");
    }
    let f = findings(&json);
    // pythonfmu declares y (causality output, initial calculated by default)
    // in Outputs but writes no InitialUnknowns: FMI 2.0 section 2.2.8.
    assert!(
        f.iter().any(|(s, r, _, m)| s == "error"
            && r == "FMI2 2.2.8"
            && m.contains("<InitialUnknowns> is missing")
            && m.contains("y (index 3)")),
        "{}",
        show(&json)
    );
    // Without libpython in the process the binary cannot load; it says it
    // needs its execution tool, so that is a warning, not an error.
    assert!(
        findings(&plain).iter().any(|(s, _, _, m)| s == "warning" && m.contains("needsExecutionTool")),
        "{}",
        show(&plain)
    );
    let checks = json["reports"][0]["checks"].to_string();
    assert!(
        checks.contains("exported functions") && checks.contains("initialization"),
        "the binary checks ran: {checks}"
    );
}

/// One defect, one error: a DefaultExperiment whose startTime is after its
/// stopTime is the 2.2.5 error alone (the probes that would run that
/// experiment are skipped and say why), and a valueReference that is not an
/// unsigned integer is the reader's error alone.
#[test]
fn one_defect_gives_one_error() {
    let (dir, fmus) = testkit::export(&[Kind::Attack]);
    let original = Fmu::read(&fmus[0]);
    let xml = original.xml();
    let de_start = xml.find("<DefaultExperiment").expect("DefaultExperiment");
    let de_end = de_start + xml[de_start..].find("/>").expect("end") + 2;
    let backwards = format!(
        "{}<DefaultExperiment startTime=\"20\" stopTime=\"10\" stepSize=\"0.001\"/>{}",
        &xml[..de_start],
        &xml[de_end..]
    );
    let first_vr = &xml[xml.find("valueReference=\"").expect("a valueReference")..];
    let first_vr = &first_vr[..first_vr[16..].find('"').expect("closing quote") + 17];
    let negative = replace_first(&xml, first_vr, "valueReference=\"-1\"");
    for (name, xml, rule) in [("backwards", backwards, "FMI2 2.2.5"), ("negative-vr", negative, "FMI2")] {
        let path = original.with_xml(xml).write(&dir.path().join(format!("{name}.fmu")));
        let (code, json) = check(&path, &[]);
        let all = findings(&json);
        let errors: Vec<_> = all.iter().filter(|f| f.0 == "error").collect();
        assert_eq!(errors.len(), 1, "{name}: one defect, one error:\n{}", show(&json));
        assert!(errors[0].1.starts_with(rule), "{name}:\n{}", show(&json));
        assert_eq!(code, 1, "{name}");
        if name == "backwards" {
            let skipped = json["reports"][0]["skipped"].as_array().unwrap();
            assert!(
                skipped.iter().any(|s| s.as_str().unwrap_or_default().starts_with("run: not run: no experiment")),
                "{skipped:?}"
            );
        }
    }
}
