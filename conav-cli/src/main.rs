//! `conav` — command-line front end: argument parsing, I/O, progress and exit codes.
//! Everything numerical lives in the `conav` library.

mod atlas_out;
mod csv;
mod demo_cmd;
mod eval_cmd;
mod failures;
mod figures_out;
mod map_cmd;
mod output;
mod paths_json;
mod progress;
mod simulate_cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use failures::Status;

/// Provably correct robot navigation in 2-D workspaces by conformal maps onto sphere worlds.
///
/// conav builds the conformal map T from a scene's workspace (a TOML file: an outer boundary,
/// obstacles of any smooth shape or an occupancy-grid map, a goal and robots) onto a sphere
/// world, pulls a Koditschek–Rimon navigation function back through T and drives the robots
/// to the goal without touching an obstacle.
#[derive(Parser, Debug)]
#[command(name = "conav", version, about, long_about, after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Examples and exit codes, after the command list of `conav --help`.
const AFTER_HELP: &str = "\
Examples:
  conav map scenes/paper-fig2.toml                       build the map, print a summary
  conav eval scenes/paper-fig2.toml --points scenes/points/pts.csv   T and T' at points (CSV)
  conav simulate scenes/paper-fig2.toml --out out/fig2   trajectories, summary.json, figures
  conav demo                                             the paper's simulations in out/demo

Exit status:
  0  success (simulate, demo: every robot reached its goal)
  1  error (bad scene or input, map did not converge, cannot write); the message says where
  2  usage error (unknown option, missing argument)
  3  simulate, demo: ran and wrote every output, but some robot did not reach its goal
     (stderr names the robot, how it ended and what to change)";

#[derive(Subcommand, Debug)]
enum Command {
    /// Build the conformal map of a scene and report on it.
    Map(map_cmd::MapArgs),
    /// Evaluate T and T′ at the points of a CSV file (x,y rows), writing CSV to stdout.
    Eval(eval_cmd::EvalArgs),
    /// Drive the scene's robots to its goal; write trajectories, a summary and figures.
    ///
    /// Every output is written also when a robot does not reach the goal; the exit status is
    /// then 3, and stderr names the robot, how its run ended and what to change in the scene.
    Simulate(simulate_cmd::SimulateArgs),
    /// Reproduce the paper's simulations: figures, trajectories and report.md (default out/demo).
    ///
    /// Exit status 3 if some robot of a shipped scene does not reach its goal (see stderr).
    Demo(demo_cmd::DemoArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Map(args) => map_cmd::run(&args).map(|()| Status::Done),
        Command::Eval(args) => eval_cmd::run(&args).map(|()| Status::Done),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Demo(args) => demo_cmd::run(&args),
    };
    match result {
        Ok(Status::Done) => ExitCode::SUCCESS,
        Ok(Status::NotAllArrived) => ExitCode::from(failures::EXIT_NOT_ARRIVED),
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes joined by ": ", leaving out a cause whose text the message already
/// holds (library errors often quote their source, e.g. an I/O error).
fn error_chain(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.contains(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
