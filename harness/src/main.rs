//! smolpbd host harness: the binary. Everything is in the library
//! (`src/lib.rs`); see `--help` for the subcommands.

fn main() -> std::process::ExitCode {
    smolpbd_harness::main()
}
