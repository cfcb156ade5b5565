//! The `impasto` command line. All logic lives in the library; this only parses
//! arguments and maps errors to exit codes.

fn main() {
    std::process::exit(impasto::cli::main());
}
