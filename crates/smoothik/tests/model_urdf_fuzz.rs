//! Fuzzing the URDF importer with generated and mutated documents: it never
//! panics, and every model it returns round-trips through `to_urdf`.
//!
//! The quick cases run with the suite; the long job is
//! `cargo test -p smoothik --test model_urdf_fuzz -- --ignored` (or the
//! time-bounded `cargo run -p smoothik --example fuzz_urdf -- SECONDS`).

mod model_urdf_common;

use model_urdf_common::fuzz::{check_case, generated_case, mutated_case, FuzzCase};
use model_urdf_common::read_data;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use smoothik::model::urdf::from_urdf_str;

fn seeds() -> Vec<String> {
    [
        "panda/panda.urdf",
        "ur5/ur5_robot.urdf",
        "iiwa/model.urdf",
        "small/mimic.urdf",
        "small/continuous.urdf",
    ]
    .iter()
    .map(|f| read_data(f))
    .collect()
}

fn run(case: &FuzzCase) -> Result<(), TestCaseError> {
    check_case(case)
        .map(|_| ())
        .map_err(|e| TestCaseError::fail(format!("{e}\n{}", case.xml)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Generated documents (mostly trees, with bad numbers, types, limits
    /// and mimic references mixed in) never panic the importer.
    #[test]
    fn generated_documents_never_panic(case in generated_case()) {
        run(&case)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Real documents with characters deleted, duplicated or inserted never
    /// panic the importer.
    #[test]
    fn mutated_documents_never_panic(case in mutated_case(seeds())) {
        run(&case)?;
    }
}

/// Enough generated documents import for the round-trip property to be tested.
#[test]
fn generated_documents_often_import() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = generated_case();
    let imported = (0..300)
        .filter(|_| {
            let case = strategy.new_tree(&mut runner).unwrap().current();
            check_case(&case).unwrap_or(false)
        })
        .count();
    assert!(
        imported >= 15,
        "only {imported} of 300 generated documents imported"
    );
}

/// Deeply nested and very long documents return (an error or a model)
/// without overflowing the stack.
#[test]
fn deep_and_long_documents_return() {
    let depth = 5_000;
    let nested = format!(
        "<robot name=\"deep\"><link name=\"a\">{}{}</link></robot>",
        "<x>".repeat(depth),
        "</x>".repeat(depth)
    );
    let _ = from_urdf_str(&nested, None, None);
    let n = 2_000;
    let links: String = (0..=n).map(|i| format!("<link name=\"l{i}\"/>")).collect();
    let joints: String = (0..n)
        .map(|i| {
            format!(
                "<joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{i}\"/>\
                 <child link=\"l{}\"/><origin xyz=\"0 0 0.001\"/></joint>",
                i + 1
            )
        })
        .collect();
    let long = format!("<robot name=\"long\">{links}{joints}</robot>");
    assert_eq!(from_urdf_str(&long, None, None).unwrap().dof(), n);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// The long fuzz job: many more generated and mutated documents.
    #[test]
    #[ignore = "long fuzz job, run with --ignored"]
    fn long_fuzz_generated(case in generated_case()) {
        run(&case)?;
    }

    /// The long fuzz job on mutated real documents.
    #[test]
    #[ignore = "long fuzz job, run with --ignored"]
    fn long_fuzz_mutated(case in mutated_case(seeds())) {
        run(&case)?;
    }
}
