//! The `rmures` command line: parse, call the library, print.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rmures::config::{self, Override};
use rmures::runner::{self, CellResult, RunObserver, RunOptions};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Resilient multirobot efficient search experiments, declarative and deterministic.
///
/// An experiment is one YAML file: a graph, the robots, the target, the
/// failure model, an algorithm and how to evaluate it, optionally with a
/// sweep over any field. The same file and seed always give the same
/// results.json. See docs/yaml.md for every field.
#[derive(Parser)]
#[command(name = "rmures", version, about, long_about, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXAMPLES: &str = "Examples:
  rmures run experiments/quickstart.yaml
  rmures run experiments/quickstart.yaml --set robots.count=5 --set failure.predeployment=0.2
  rmures validate experiments/quickstart.yaml
  rmures graph museum
  rmures graph office --dot > office.dot
  rmures eval runs/fig4_toy_learners/cell000-weights.json experiments/quickstart.yaml
  rmures bench --what all
  rmures compare docs/results/planners/table2_planners_*
  rmures report docs/results/planners/table2_planners_* --out report";

#[derive(Subcommand)]
enum Command {
    /// Run an experiment: evaluate every cell, print a table, write DIR/results.json.
    ///
    /// Writes results.json (deterministic: a rerun gives the same bytes),
    /// results.csv, config.yaml (the resolved experiment, rerunnable) and
    /// timings.json into the output directory.
    Run {
        /// The experiment YAML file.
        file: PathBuf,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Evaluate a learner's trained weights (a run's `cellNNN-weights.json`) on another experiment.
    ///
    /// The experiment's algorithm is replaced by the weights' greedy paths, so
    /// a policy trained under one failure model can be scored under another
    /// (same graph and team size). Writes the same files as `run`.
    Eval {
        /// The weights file written by a learner's cell (v2dn, vdn, ...).
        policy: PathBuf,
        /// The experiment YAML file to evaluate it on.
        file: PathBuf,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Check an experiment file; print the resolved config and the number of cells.
    Validate {
        /// The experiment YAML file.
        file: PathBuf,
        /// Override any field, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<Override>,
    },
    /// Describe a graph (a built-in name or a file), or write it as Graphviz DOT.
    Graph {
        /// `museum`, `office`, `fig4_toy`, `fig3_corridor`, or a path to a .yaml/.csv graph.
        graph: String,
        /// Write Graphviz DOT to standard output instead.
        #[arg(long)]
        dot: bool,
    },
    /// Compare runs with the R-FAC paper's published figures (Tables II-V), as markdown.
    ///
    /// Each cell is matched to the paper's table by what it ran (pre-deployment
    /// failures: Table II; per-step in-execution failures: Table III; the
    /// authors' failure schedules: Table III as their code ran it; 20 targets:
    /// Table IV; a reactive target: Table V). One column per algorithm of
    /// ours (exact RS where the run has it, else Monte Carlo ± its 95 %
    /// half-width; several files with the same cells, e.g. seeds, give
    /// `mean (min-max)`), then the paper's figures and whether we beat its best.
    Compare {
        /// results.json files, or run directories holding one.
        #[arg(required = true)]
        results: Vec<PathBuf>,
        /// A failure-free run of k = 1..N robots (experiments/team_size_no_failures.yaml):
        /// adds Table II's alive-set floor, the least RS any policy could reach
        /// if those plans were optimal.
        #[arg(long, value_name = "RESULTS")]
        floor: Option<PathBuf>,
        /// Write the tables into this markdown file instead of printing them,
        /// between its `<!-- rmures compare: begin -->` and
        /// `<!-- rmures compare: end -->` lines (e.g. docs/results.md).
        #[arg(long, value_name = "FILE")]
        into: Option<PathBuf>,
    },
    /// Draw a run's figures (SVG) and a page that shows them: DIR/index.html.
    ///
    /// From run directories (or their results.json files), one cell or whole
    /// tables with several seeds; several runs are drawn side by side (cells
    /// of one algorithm and setting with different seeds are averaged, bars
    /// giving min-max). Figures: RS against rho and against team size N (with
    /// the paper's published points where it has them), learning curves of
    /// v2dn/vdn runs (their cellNNN-learning_curve.csv), each robot's greedy
    /// path on the search graph; the page adds the `rmures compare` tables.
    /// It opens from disk with no network; the same inputs give the same bytes.
    /// See docs/report.md.
    #[command(after_help = "Example:
  rmures run experiments/quickstart.yaml --out runs/quickstart
  rmures report runs/quickstart --out runs/quickstart/report
  # then open runs/quickstart/report/index.html in a browser

  # every Table II planner beside the three learner seeds:
  rmures report docs/results/planners/table2_planners_* docs/results/learners/table2_learners*.json --out report")]
    Report {
        /// Run directories written by `rmures run`, or results.json files.
        #[arg(required = true, value_name = "RUN")]
        runs: Vec<PathBuf>,
        /// Where to write index.html and the SVGs (created if needed; figures
        /// of an earlier report there that this one does not make are removed).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// A failure-free run of k = 1..N robots: adds the alive-set floor to
        /// the Table II comparison (as `compare --floor`).
        #[arg(long, value_name = "RESULTS")]
        floor: Option<PathBuf>,
        /// Which settings get a path drawing: `auto` (every setting on graphs of
        /// at most 30 nodes, else one per graph and failure model: most robots,
        /// least rho), `all`, or `none`.
        #[arg(long, value_name = "WHICH", default_value = "auto")]
        paths: rmures::figures::PathSelection,
    },
    /// Measure speed and print figures: the engine (Monte Carlo and exact
    /// evaluation on MUSEUM), the planners, and learner training.
    Bench {
        /// What to measure.
        #[arg(long, value_enum, default_value_t = BenchWhat::Engine)]
        what: BenchWhat,
        /// Training epochs for `--what training` (30000 = paper scale).
        #[arg(long, default_value_t = 30_000)]
        epochs: u64,
        /// Monte Carlo episodes to time.
        #[arg(long, default_value_t = 400_000)]
        runs: u64,
        /// Worker threads [default: one per core].
        #[arg(long)]
        threads: Option<usize>,
    },
}

/// Options shared by `run` and `eval`.
#[derive(clap::Args)]
struct RunArgs {
    /// Override any field: `--set robots.count=4`, `--set failure.in_execution=[0.1,0]`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<Override>,
    /// Output directory [default: runs/<experiment name>, or <name>-eval for eval].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads [default: one per core]. Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
    /// Print no table and no progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl RunArgs {
    fn options(&self) -> RunOptions {
        RunOptions {
            threads: self.threads.map(usize::from),
            ..Default::default()
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum BenchWhat {
    /// Monte Carlo throughput and exact-evaluation time.
    Engine,
    /// resilient_planner planning time and FHPE time per decision (5 robots).
    Planners,
    /// One v2dn training on MUSEUM, 5 robots.
    Training,
    /// Everything.
    All,
}

struct Progress {
    bar: ProgressBar,
}

impl RunObserver for Progress {
    fn cell_started(&self, cell: &config::Cell, episodes: u64) {
        self.bar
            .set_message(format!("cell {} {}", cell.index, cell.label()));
        self.bar.set_length(
            self.bar
                .length()
                .unwrap_or(0)
                .max(self.bar.position() + episodes),
        );
    }
    fn episodes_done(&self, n: u64) {
        self.bar.inc(n);
    }
    fn cell_finished(&self, _cell: &config::Cell, _r: &CellResult) {}
}

fn init_logging() {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("warn"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
}

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Writes a run's files (to `--out`, or `runs/<default_dir>`) and prints its table.
fn write_and_print(
    args: &RunArgs,
    exp: &config::Experiment,
    output: &runner::RunOutput,
    default_dir: &str,
) -> anyhow::Result<()> {
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(default_dir));
    rmures::report::write_run(&dir, exp, output)?;
    if !args.quiet {
        print!("{}", rmures::report::table(output));
        println!("wrote {}", dir.join("results.json").display());
    }
    Ok(())
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run { file, args } => {
            let exp = config::load(&file, &args.sets)?;
            let total: u64 = exp.cells.iter().map(|c| c.raw.evaluation.runs).sum();
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if args.quiet || !std::io::stderr().is_terminal() {
                bar.set_draw_target(ProgressDrawTarget::hidden());
            }
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} episodes {msg}",
                )
                .expect("valid template"),
            );
            let output = runner::run(&exp, &args.options(), &Progress { bar: bar.clone() })?;
            bar.finish_and_clear();
            write_and_print(&args, &exp, &output, &exp.name)
        }
        Command::Eval { policy, file, args } => {
            let weights = rmures::algo::LearnerWeights::load(&policy)?;
            let exp = config::load(&file, &args.sets)?;
            let output = runner::eval_weights(&exp, &weights, &args.options(), &())?;
            write_and_print(&args, &exp, &output, &format!("{}-eval", exp.name))
        }
        Command::Validate { file, sets } => {
            let exp = config::load(&file, &sets)?;
            print!("{}", rmures::report::resolved_yaml(&exp));
            println!(
                "# {}: valid, {} cell{}",
                exp.file,
                exp.cells.len(),
                if exp.cells.len() == 1 { "" } else { "s" }
            );
            Ok(())
        }
        Command::Graph { graph, dot } => {
            let g = rmures::config::graphs::load_named(&graph)?;
            if dot {
                print!("{}", g.to_dot());
            } else {
                print!("{}", g.describe());
            }
            Ok(())
        }
        Command::Compare {
            results,
            floor,
            into,
        } => {
            let tables = rmures::paper::compare(&results, floor.as_deref())?;
            match into {
                Some(f) => {
                    rmures::paper::write_into(&f, &tables)?;
                    eprintln!("wrote the tables into {}", f.display());
                }
                None => print!("{tables}"),
            }
            Ok(())
        }
        Command::Report {
            runs,
            out,
            floor,
            paths,
        } => {
            let opts = rmures::figures::Options { out, floor, paths };
            let files = rmures::figures::report(&runs, &opts)?;
            eprintln!(
                "wrote {} files; open {}",
                files.len(),
                opts.out.join("index.html").display()
            );
            Ok(())
        }
        Command::Bench {
            what,
            epochs,
            runs,
            threads,
        } => {
            if matches!(what, BenchWhat::Engine | BenchWhat::All) {
                print!("{}", rmures::bench::engine::run(runs, threads)?);
            }
            if matches!(what, BenchWhat::Planners | BenchWhat::All) {
                println!();
                print!("{}", rmures::bench::planners::report(5)?);
            }
            if matches!(what, BenchWhat::Training | BenchWhat::All) {
                println!();
                print!("{}", rmures::bench::training::report(epochs)?);
            }
            Ok(())
        }
    }
}
