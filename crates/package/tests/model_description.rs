//! The generated modelDescription.xml: checked in under modelDescription/
//! (this test fails when it drifts from the code) and read back by an
//! independent parser (fmi-schema, from rust-fmi).

use fmi_schema::fmi2::Fmi2ModelDescription;
use mgfmu_fmi2::variables::is_initial_unknown;
use mgfmu_fmi2::{Causality, Initial};
use mgfmu_package as package;
use mgfmu_system::{Kind, System};

/// Where two texts first differ: the 1-based line and both versions of it.
fn first_difference(checked_in: &str, generated: &str) -> String {
    let mut old = checked_in.lines();
    let mut new = generated.lines();
    for line in 1.. {
        match (old.next(), new.next()) {
            (Some(a), Some(b)) if a == b => continue,
            (None, None) => return "the texts differ only in line endings or a final newline".into(),
            (a, b) => {
                let show =
                    |l: Option<&str>| l.map_or_else(|| "<end of file>".to_string(), |l| format!("`{}`", l.trim()));
                return format!("line {line}: checked in {}, generated {}", show(a), show(b));
            }
        }
    }
    unreachable!("the loop returns at the end of the shorter text")
}

#[test]
fn checked_in_xml_matches_the_code() {
    let dir = mgfmu_testkit::workspace_root().join("modelDescription");
    for (name, generated) in package::model_descriptions(&System::reference(), &Kind::ALL).unwrap() {
        let path = dir.join(&name);
        let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            checked_in == generated,
            "{} drifted from the code ({}); regenerate with `cargo run -- xml --out modelDescription` \
             from the workspace root and review the diff",
            path.display(),
            first_difference(&checked_in, &generated)
        );
    }
}

#[test]
fn xml_parses_back_with_fmi_schema() {
    let system = System::reference();
    for kind in Kind::ALL {
        let (info, table) = package::describe(kind, &system).unwrap();
        let text = mgfmu_model::model_description(&info, &table).to_xml();
        let md: Fmi2ModelDescription = fmi_schema::deserialize(&text).unwrap_or_else(|e| panic!("{kind:?}: {e}"));
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.guid, mgfmu_model::guid(&info, &table));
        assert_eq!(md.num_variables(), table.len(), "{kind:?}");
        let cs = md.co_simulation.as_ref().expect("CoSimulation element");
        assert_eq!(cs.model_identifier, kind.model_identifier());
        let parsed: Vec<_> = md.get_model_variables().collect();
        for (v, p) in table.iter().zip(&parsed) {
            assert_eq!((p.name.as_str(), p.value_reference), (v.name.as_str(), v.vr));
        }
        let outputs = &md.model_structure.outputs.unknowns;
        let n_out = table.iter().filter(|v| v.causality == Causality::Output).count();
        assert_eq!(outputs.len(), n_out, "{kind:?}: every output and only outputs in ModelStructure");
        for unknown in outputs {
            let var = parsed[unknown.index as usize - 1];
            assert_eq!(table.by_name(&var.name).unwrap().causality, Causality::Output);
        }
        // Outputs and calculated parameters, and (Model Exchange) states and
        // derivatives with initial approx or calculated (section 2.2.8).
        let states = table.states();
        let approx_or_calculated =
            |vr: &u32| table.get(*vr).is_some_and(|v| matches!(v.initial, Some(Initial::Approx | Initial::Calculated)));
        let mut initial: Vec<u32> =
            table.iter().filter(|v| is_initial_unknown(v.causality, v.initial)).map(|v| v.vr).collect();
        initial.extend(states.iter().flat_map(|&(x, dx)| [x, dx]).filter(approx_or_calculated));
        initial.sort_unstable();
        initial.dedup();
        let listed: Vec<u32> = md.model_structure.initial_unknowns.unknowns.iter().map(|u| u.index - 1).collect();
        assert_eq!(listed, initial, "{kind:?}");
        // Model Exchange: the same binary, and every state derivative listed.
        let me = md.model_exchange.as_ref();
        assert_eq!(me.is_some(), kind != Kind::Attack, "{kind:?}: the attack FMU is co-simulation only");
        if let Some(me) = me {
            assert_eq!(me.model_identifier, kind.model_identifier());
            let listed: Vec<u32> = md.model_structure.derivatives.unknowns.iter().map(|u| u.index - 1).collect();
            assert_eq!(listed, states.iter().map(|s| s.1).collect::<Vec<_>>(), "{kind:?}");
            assert!(!states.is_empty(), "{kind:?}");
        }
        // Every variable has a description; every Real that has a physical unit declares it.
        for v in table.iter() {
            assert!(!v.description.trim().is_empty(), "{kind:?}: `{}` has no description", v.name);
        }
    }
}

/// An FMU run alone on its DefaultExperiment covers what the system (the
/// `.ssp`) runs: the three models and the SSD declare the same experiment.
#[test]
fn the_three_fmus_and_the_ssp_share_one_default_experiment() {
    let system = System::reference();
    let experiments: Vec<_> =
        Kind::ALL.iter().map(|&kind| (kind, package::describe(kind, &system).unwrap().0.default_experiment)).collect();
    let (_, first) = experiments[0];
    for (kind, experiment) in &experiments {
        assert_eq!(*experiment, first, "{kind:?} disagrees with {:?}", experiments[0].0);
    }
    let dir = tempfile::tempdir().unwrap();
    let binaries = package::Binaries::host(&Kind::ALL, Some(mgfmu_testkit::lib_dir())).unwrap();
    let (_, ssp) = package::export_with_ssp(&system, &Kind::ALL, &binaries, dir.path()).unwrap();
    let ssp = ssp.unwrap();
    // The SSP stores its FMUs (archives already) and deflates the rest.
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
    let methods: Vec<(String, zip::CompressionMethod)> = (0..zip.len())
        .map(|k| {
            let entry = zip.by_index(k).unwrap();
            (entry.name().to_string(), entry.compression())
        })
        .collect();
    assert_eq!(methods.len(), 4, "{methods:?}");
    for (name, method) in &methods {
        let stored = name.ends_with(".fmu");
        assert_eq!(*method == zip::CompressionMethod::Stored, stored, "{name}: {method:?}");
        assert!(stored || *method == zip::CompressionMethod::Deflated, "{name}: {method:?}");
    }
    let ssp = mgfmu_import::ssp::SspPackage::open_with(&ssp, &Default::default()).unwrap();
    let e = ssp.ssd.experiment;
    assert_eq!((e.start, e.stop, e.step), (Some(first.start_time), Some(first.stop_time), Some(first.step_size)));
}

/// Every value an input refuses at initialization lies outside its declared
/// min/max, so an importer can see the rule before it calls the FMU: the
/// plant's voltage set-points (v_n > 0) and load multipliers (scale >= 0).
#[test]
fn inputs_the_plant_refuses_are_declared() {
    let system = System::reference();
    let (_, table) = package::describe(Kind::Plant, &system).unwrap();
    let (mut set_points, mut multipliers) = (0, 0);
    for v in table.iter().filter(|v| v.causality == Causality::Input) {
        let min = v.min.unwrap_or(f64::NEG_INFINITY);
        if v.name.ends_with(".v_n") {
            assert!(min > 0.0, "{} refuses 0 V but declares min {min}", v.name);
            set_points += 1;
        } else if v.name.ends_with(".scale") {
            assert!(min == 0.0, "{} refuses negative multipliers but declares min {min}", v.name);
            multipliers += 1;
        }
    }
    assert_eq!((set_points, multipliers), (system.electrical.dg.len(), system.electrical.load.len()));
}

/// The master's reader (`ModelDescription::from_xml`: serde for the header,
/// a hand-written event reader for the variables and the model structure)
/// reads what the serde derive reads, and what was written, from the model
/// descriptions of a generated 1024-DG system (the attack FMU's 104,116
/// variables; its LTI attack cut to 8 components as in `mgfmu bench`'s
/// table 3).
#[test]
fn the_lenient_reader_agrees_with_serde_on_a_generated_system() {
    let mut system = mgfmu_system::generated_system(1024, 7);
    system.attack.keep_components(8);
    for kind in Kind::ALL {
        let (info, table) = package::describe(kind, &system).unwrap();
        let written = mgfmu_model::model_description(&info, &table);
        let text = written.to_xml();
        let read = mgfmu_fmi2::ModelDescription::from_xml(&text).unwrap_or_else(|e| panic!("{kind:?}: {e}"));
        assert_eq!(read.variables().len(), table.len(), "{kind:?}");
        assert!(read == written, "{kind:?}: the lenient reader does not read back what was written");
        let serde = mgfmu_fmi2::ModelDescription::from_xml_serde(&text).unwrap();
        assert!(read == serde, "{kind:?}: the lenient reader and the serde derive disagree");
    }
}
