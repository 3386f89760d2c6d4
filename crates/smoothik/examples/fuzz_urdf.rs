//! Time-bounded fuzz job for the URDF importer.
//!
//! ```text
//! cargo run -p smoothik --release --example fuzz_urdf -- [SECONDS] [SEED]
//! ```
//!
//! Feeds generated and mutated URDF documents (the generators of
//! `tests/model_urdf_common/fuzz.rs`) to the importer for `SECONDS`
//! (default 60) and checks that every case returns without panicking and
//! that every imported model round-trips through `to_urdf`. A watchdog
//! aborts the run if one case takes longer than 10 s (a hang). On failure
//! the offending document is written to `fuzz_urdf_failure.urdf` in the
//! temp directory and the exit status is 1.

#[allow(missing_docs)]
#[path = "../tests/model_urdf_common/fuzz.rs"]
mod fuzz;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use fuzz::{check_case, generated_case, mutated_case, FuzzCase};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A case longer than this counts as a hang.
const HANG: Duration = Duration::from_secs(10);

/// The case in progress and when it started, for the watchdog.
type Current = Arc<Mutex<Option<(Instant, String)>>>;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let seconds: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let generated = generated_case();
    let mutated = mutated_case(seeds());
    let current: Current = Arc::new(Mutex::new(None));
    start_watchdog(current.clone());

    let deadline = Instant::now() + Duration::from_secs(seconds);
    let (mut cases, mut imported, mut slowest) = (0u64, 0u64, Duration::ZERO);
    while Instant::now() < deadline {
        let drawn = if cases % 2 == 0 {
            generated.new_tree(&mut runner).map(|t| t.current())
        } else {
            mutated.new_tree(&mut runner).map(|t| t.current())
        };
        let Ok(case) = drawn else { continue };
        let started = Instant::now();
        *current.lock().unwrap_or_else(|e| e.into_inner()) = Some((started, case.xml.clone()));
        let outcome = catch_unwind(AssertUnwindSafe(|| check_case(&case)));
        *current.lock().unwrap_or_else(|e| e.into_inner()) = None;
        slowest = slowest.max(started.elapsed());
        cases += 1;
        match outcome {
            Ok(Ok(ok)) => imported += u64::from(ok),
            Ok(Err(broken)) => return fail(&case, &format!("property broken: {broken}")),
            Err(_) => return fail(&case, "the importer panicked"),
        }
    }
    println!(
        "fuzz_urdf: {cases} cases in {seconds} s (seed {seed}), {imported} imported, \
         slowest case {:.3} ms: no panic, no hang",
        slowest.as_secs_f64() * 1e3
    );
    ExitCode::SUCCESS
}

fn seeds() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/urdf");
    let files = [
        "panda/panda.urdf",
        "ur5/ur5_robot.urdf",
        "iiwa/model.urdf",
        "small/mimic.urdf",
        "small/continuous.urdf",
    ];
    files
        .iter()
        .filter_map(|f| std::fs::read_to_string(dir.join(f)).ok())
        .collect()
}

fn fail(case: &FuzzCase, why: &str) -> ExitCode {
    let path = std::env::temp_dir().join("fuzz_urdf_failure.urdf");
    let _ = std::fs::write(&path, &case.xml);
    eprintln!(
        "fuzz_urdf: {why} (base {:?}, tip {:?}); document written to {}",
        case.base,
        case.tip,
        path.display()
    );
    ExitCode::FAILURE
}

/// Aborts the process when one case runs longer than [`HANG`].
fn start_watchdog(current: Current) {
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_millis(500));
        let guard = current.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((started, xml)) = guard.as_ref() {
            if started.elapsed() > HANG {
                let path = std::env::temp_dir().join("fuzz_urdf_failure.urdf");
                let _ = std::fs::write(&path, xml);
                eprintln!(
                    "fuzz_urdf: a case hangs; document written to {}",
                    path.display()
                );
                std::process::exit(2);
            }
        }
    });
}
