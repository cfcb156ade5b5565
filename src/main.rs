//! The `impasto` command line. All logic lives in the library; this only parses
//! arguments and maps errors to exit codes.

/// An allocation refused anywhere exits 2 with a message instead of aborting.
#[global_allocator]
static ALLOC: impasto::memory::ExitOnOom = impasto::memory::ExitOnOom;

fn main() {
    std::process::exit(impasto::cli::main());
}
