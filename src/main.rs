//! Thin binary over the library: parse → [`gbm2d::app::execute`] → print → exit status
//! (0 ok, 1 a failure of the run, 2 bad input).

use clap::Parser;
use gbm2d::app::{self, cli::Cli};
use std::io::Write as _;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match app::execute(cli) {
        Ok(outcome) => {
            let mut out = std::io::stdout().lock();
            if let Err(e) = out
                .write_all(outcome.text.as_bytes())
                .and_then(|()| out.flush())
            {
                // A reader that closed the pipe early (`gbm2d status --json | head -1`) has
                // what it wanted; anything else is a failure to report.
                if e.kind() != std::io::ErrorKind::BrokenPipe {
                    eprintln!("error: writing to stdout: {e}");
                    return ExitCode::from(1);
                }
            }
            if let Some(why) = &outcome.failure {
                eprintln!("error: {why}");
            }
            ExitCode::from(outcome.exit_code())
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(if e.is_user_error() { 2 } else { 1 })
        }
    }
}
