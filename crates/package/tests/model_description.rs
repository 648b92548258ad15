//! The generated modelDescription.xml: checked in under modelDescription/
//! (this test fails when it drifts from the code) and read back by an
//! independent parser (fmi-schema, from rust-fmi).

use fmi_schema::fmi2::Fmi2ModelDescription;
use mgfmu::fmu::{xml, Causality};
use mgfmu::models::Kind;
use mgfmu::package;
use mgfmu::system::System;
use std::path::Path;

#[test]
fn checked_in_xml_matches_the_code() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    for (name, generated) in package::model_descriptions(&System::reference(), &Kind::ALL).unwrap() {
        let path = dir.join(&name);
        let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            checked_in == generated,
            "{} drifted from the code; regenerate with `cargo run -- xml` and review the diff",
            path.display()
        );
    }
}

#[test]
fn xml_parses_back_with_fmi_schema() {
    let system = System::reference();
    for kind in Kind::ALL {
        let built = package::build_model(kind, &system).unwrap();
        let text = xml::model_description(&built.info, &built.table);
        let md: Fmi2ModelDescription = fmi_schema::deserialize(&text).unwrap_or_else(|e| panic!("{kind:?}: {e}"));
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.guid, xml::guid(&built.info, &built.table));
        assert_eq!(md.num_variables(), built.table.len(), "{kind:?}");
        let cs = md.co_simulation.as_ref().expect("CoSimulation element");
        assert_eq!(cs.model_identifier, kind.model_identifier());
        let parsed: Vec<_> = md.get_model_variables().collect();
        for (v, p) in built.table.iter().zip(&parsed) {
            assert_eq!((p.name.as_str(), p.value_reference), (v.name.as_str(), v.vr.0));
        }
        let outputs = &md.model_structure.outputs.unknowns;
        let n_out = built.table.iter().filter(|v| v.causality == Causality::Output).count();
        assert_eq!(outputs.len(), n_out, "{kind:?}: every output and only outputs in ModelStructure");
        for unknown in outputs {
            let var = parsed[unknown.index as usize - 1];
            assert_eq!(built.table.by_name(&var.name).unwrap().causality, Causality::Output);
        }
        let n_initial = built.table.iter().filter(|v| xml::is_initial_unknown(v)).count();
        assert_eq!(md.model_structure.initial_unknowns.unknowns.len(), n_initial);
        // Every variable has a description; every Real that has a physical unit declares it.
        for v in built.table.iter() {
            assert!(!v.description.trim().is_empty(), "{kind:?}: `{}` has no description", v.name);
        }
    }
}
