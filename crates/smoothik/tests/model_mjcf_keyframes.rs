//! Keyframes of composed MJCF models (`model/mjcf/keyframes.rs`): an
//! attached model's keys follow the attaching model's own, prefixed, and
//! give the attached joints their values over the attached model's own
//! `qpos` (a ball joint off the chain ahead of them, joints outside the
//! attached subtree dropped, short keys filled with `ref`); a replicated
//! attach's keys give its first replica; a model attached by an attached
//! model brings its keys prefixed by both. The values are MuJoCo 4.0's
//! `key_qpos` (`tests/test_mjcf_compose.py` checks them against MuJoCo).

use std::path::{Path, PathBuf};

use smoothik::model::mjcf::{self, MjcfImport, MjcfOptions};

fn import_file(name: &str, tip: &str) -> MjcfImport {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/mjcf/compose")
        .join(name);
    mjcf::import_mjcf_file(path, &MjcfOptions::chain(None, Some(tip)))
        .unwrap_or_else(|e| panic!("{name} -> {tip} imports: {e}"))
}

/// The keys of the chain to `tip` as (name, q).
fn keys(name: &str, tip: &str) -> Vec<(String, Vec<f64>)> {
    let import = import_file(name, tip);
    import
        .model
        .keyframes()
        .iter()
        .map(|k| (k.name.clone(), k.q.clone()))
        .collect()
}

/// k1's ref, 10 degrees.
const K1_REF: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// The arm's three keys on its chain (k1, k2, k3) as it writes them.
const ARM_KEYS: [[f64; 3]; 3] = [[0.4, -0.3, 0.02], [0.25, 0.0, 0.05], [-0.5, 0.6, 0.01]];

/// The arm at rest: its refs.
const AT_REST: [f64; 3] = [K1_REF, 0.0, 0.05];

fn assert_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < 1e-12, "{what}: {a:?} != {b:?}");
    }
}

#[test]
fn attached_keys_follow_the_models_own_in_attach_order() {
    let names: Vec<String> = keys("keys_scene.xml", "site:x_tcp")
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let mut want = vec!["scene_home".to_string(), "key1".into()];
    for prefix in ["x_", "y_", "z_"] {
        for key in ["full", "short", "key2"] {
            want.push(format!("{prefix}{key}"));
        }
    }
    assert_eq!(names, want);
}

#[test]
fn each_attach_gives_its_own_joints_the_attached_models_values() {
    // (tip, the chain's joints before the arm's: the scene's lift)
    for (tip, prefix, lift) in [
        ("site:x_tcp", "x_", true),
        ("site:y_tcp", "y_", false),
        ("site:z_tcp0", "z_", false),
    ] {
        let all = keys("keys_scene.xml", tip);
        for (name, q) in &all {
            let arm = &q[q.len() - 3..];
            let written = ["full", "short", "key2"]
                .iter()
                .position(|k| *name == format!("{prefix}{k}"));
            match written {
                Some(k) => assert_close(arm, &ARM_KEYS[k], name),
                None => assert_close(arm, &AT_REST, name),
            }
            if lift {
                let want = if name == "scene_home" { 0.1 } else { 0.0 };
                assert_eq!(q[0], want, "{name}: lift");
            }
        }
    }
}

#[test]
fn a_replicated_attachs_keys_give_its_first_replica_only() {
    let import = import_file("keys_scene.xml", "site:z_tcp1");
    for key in import.model.keyframes() {
        assert_close(&key.q, &AT_REST, &key.name);
    }
    assert!(
        import
            .warnings
            .iter()
            .any(|w| w.contains("\"z_\" are replicated")),
        "{:?}",
        import.warnings
    );
}

#[test]
fn keys_of_a_model_attached_by_an_attached_model_carry_both_prefixes() {
    let all = keys("keys_nested.xml", "site:o_a_tcp");
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["o_outer", "o_a_full", "o_a_short", "o_a_key2"]);
    // turn, o_slide, then the arm's three.
    assert_close(&all[0].1, &[0.0, 0.3, 0.2, 0.1, 0.04], "o_outer");
    for (k, (name, q)) in all[1..].iter().enumerate() {
        assert_close(&q[..2], &[0.0, 0.0], name);
        assert_close(&q[2..], &ARM_KEYS[k], name);
    }
}
