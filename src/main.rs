//! The `snell` binary: the command line on top of `snell-core` (the tracer) and `snell-check`
//! (the checking tools). See `snell --help` and docs/cli.md.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
