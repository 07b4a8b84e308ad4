//! The `cableloop` command line: a thin layer over the library, one module per command in
//! [`cli`]. The error of a command decides the exit status in one place
//! ([`cableloop::Error::exit_code`]).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return cli::args::render(e),
    };
    match cli.command.run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("cableloop: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
