//! `acotc`: without a subcommand the window opens; otherwise the headless CLI.
//!
//! Exit codes: see [`acotc::cli::exit_code`] and README.md.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = acotc::cli::Cli::parse();
    let Some(command) = cli.command else {
        return match acotc::app::run_native() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("acotc: cannot open a window: {e}");
                ExitCode::from(acotc::cli::EXIT_NO_WINDOW)
            }
        };
    };
    let stdout = std::io::stdout();
    match acotc::cli::execute(command, &mut stdout.lock()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("acotc: {:#}", f.error);
            ExitCode::from(f.code())
        }
    }
}
