//! `acotc`: without a subcommand the window opens; otherwise the headless CLI.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = acotc::cli::Cli::parse();
    let Some(command) = cli.command else {
        use clap::CommandFactory;
        let _ = acotc::cli::Cli::command().print_help();
        return ExitCode::SUCCESS;
    };
    let stdout = std::io::stdout();
    match acotc::cli::execute(command, &mut stdout.lock()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("acotc: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}
