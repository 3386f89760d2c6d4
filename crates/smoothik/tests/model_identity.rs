//! `Model::identity`: shared by a model and its clones, new for every model built or derived.

#[test]
fn identity_is_shared_by_clones_only() {
    let a = smoothik::model::robots::load("panda").expect("built-in");
    let b = smoothik::model::robots::load("panda").expect("built-in");
    assert_eq!(a, b, "equal content compares equal");
    assert_ne!(a.identity(), b.identity(), "separately built models differ");
    assert_eq!(a.clone().identity(), a.identity());
    let tooled = a.with_tool(smoothik::model::transform::translation(0.0, 0.0, 0.1));
    assert_ne!(tooled.identity(), a.identity());
    assert_ne!(a.with_name("other").identity(), a.identity());
}
