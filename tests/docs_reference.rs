//! Generated references stay in step with the code they describe.

#[test]
fn scene_reference_is_current() {
    let generated = impasto::scene::reference::markdown();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene.md");
    if std::env::var("IMPASTO_BLESS").is_ok() {
        std::fs::write(path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == generated,
        "docs/scene.md is stale: run `impasto reference scene > docs/scene.md` (or IMPASTO_BLESS=1 cargo test --release --test docs_reference)"
    );
    // Every table the parser accepts is documented, with its keys.
    for key in [
        "`canvas`",
        "`frames`",
        "`camera`",
        "`orbit`",
        "`lights`",
        "`objects`",
        "`density`",
        "`color_source`",
        "`transform`",
        "`impasto`",
        "`grain`",
    ] {
        assert!(
            generated.contains(key),
            "{key} missing from the scene reference"
        );
    }
}
