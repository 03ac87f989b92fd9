//! The `snell` binary: see `snell --help` and DESIGN.md.

fn main() -> std::process::ExitCode {
    snell::cli::main()
}
