//! The `snell` binary: the command line on top of `snell-core` (the tracer) and `snell-check`
//! (the checking tools). See `snell --help` and docs/cli.md.

mod cli;

fn main() -> std::process::ExitCode {
    restore_sigpipe();
    cli::main()
}

/// Rust ignores SIGPIPE, so a write to a closed pipe (`snell plan s.json | head -c1`) is an
/// error that `println!` turns into a panic. Restore the default action, as Unix tools have
/// it: the process ends quietly when its reader goes away.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
