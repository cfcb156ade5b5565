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

#[test]
fn cli_reference_is_current() {
    let generated = impasto::cli::cli_reference();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/cli.md");
    if std::env::var("IMPASTO_BLESS").is_ok() {
        std::fs::write(path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == generated,
        "docs/cli.md is stale: run `impasto reference cli > docs/cli.md`"
    );
    for cmd in [
        "impasto render`",
        "impasto demo`",
        "impasto replay`",
        "impasto compare`",
        "impasto bench`",
        "--frames",
        "--resume",
    ] {
        assert!(
            generated.contains(cmd),
            "{cmd} missing from the CLI reference"
        );
    }
}
