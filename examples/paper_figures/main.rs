//! The paper's figures, each from the short simulation it needs, as PNGs.
//!
//! ```sh
//! cargo run --release --example paper_figures -- --figure fig14 --out docs/figures
//! cargo run --release --example paper_figures -- --figure all   --out docs/figures
//! cargo run --release --example paper_figures -- --figure trajectories --runs-dir out/b
//! ```
//!
//! Figures (file names in `--out`; `docs/figures.md` describes each beside the paper's):
//! fig01 (Swimmer B in the 20 m tank), fig02 and fig03 (the particle cloud around a swimming
//! triangle: speeds; injection bands and trails), fig04 (Swimmer B rotating at the source in
//! the cloud), fig05 (the triangular swimmer's scales, nodes and joints), fig07 (the jet
//! swimmer's triangles, chambers and joints), fig08 and fig09 (the jet swimmer straight and
//! turning in a tank), fig14 (particle traces over one stroke at 14.32 Hz and 1 Hz), fig15
//! (the four quarters of a turning stroke), fig16 (the mobile tank and its bands).
//! `trajectories` draws any `shoal run` output folder (DIR/summary.json + run_NNN.csv) as the
//! paper's Figures 10-13.

mod bodies;
mod scenes;
mod stroke;
mod trajectories;

use clap::Parser;
use shoal::env::{EnvResult, Simulation};
use shoal::render::{save_png_indexed, Pixmap};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Result of a figure maker.
pub type FigResult<T> = Result<T, Box<dyn std::error::Error>>;

#[derive(Parser, Debug)]
struct Args {
    /// Which figure: fig01, fig02, fig03, fig04, fig05, fig07, fig08, fig09, fig14, fig15,
    /// fig16, all (every one of those), or trajectories (needs --runs-dir).
    #[arg(long)]
    figure: String,
    /// Output folder of the PNGs.
    #[arg(long, default_value = "docs/figures")]
    out: PathBuf,
    /// A `shoal run` output folder, for `--figure trajectories`.
    #[arg(long)]
    runs_dir: Option<PathBuf>,
    /// Worker threads for the fluid (the pictures do not depend on it).
    #[arg(long, default_value_t = 2)]
    threads: usize,
}

/// A figure maker: writes its PNG(s) into the folder and returns their paths.
type Maker = fn(&Path) -> FigResult<Vec<PathBuf>>;

/// Every figure `all` makes, in the paper's order.
const FIGURES: [(&str, Maker); 11] = [
    ("fig01", scenes::fig01_tank),
    ("fig02", scenes::fig02_cloud),
    ("fig03", scenes::fig03_cloud_bands),
    ("fig04", scenes::fig04_cloud_at_source),
    ("fig05", bodies::fig05_triangle_body),
    ("fig07", bodies::fig07_jet_body),
    ("fig08", scenes::fig08_jet_straight),
    ("fig09", scenes::fig09_jet_turning),
    ("fig14", stroke::fig14_traces),
    ("fig15", stroke::fig15_quarters),
    ("fig16", scenes::fig16_mobile_tank),
];

fn main() -> FigResult<()> {
    let args = Args::parse();
    rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build_global()?;
    std::fs::create_dir_all(&args.out)?;
    let total = Instant::now();
    let chosen: Vec<(&str, Maker)> = match args.figure.as_str() {
        "all" => FIGURES.to_vec(),
        "trajectories" => {
            let dir = args
                .runs_dir
                .as_ref()
                .ok_or("--figure trajectories needs --runs-dir DIR (a `shoal run` output)")?;
            let path = trajectories::draw_runs_dir(dir, &args.out)?;
            println!("{}", path.display());
            return Ok(());
        }
        name => {
            let found = FIGURES.iter().find(|(n, _)| *n == name).ok_or_else(|| {
                let names: Vec<&str> = FIGURES.iter().map(|(n, _)| *n).collect();
                format!(
                    "unknown figure {name:?}: expected one of {}, all, trajectories",
                    names.join(", ")
                )
            })?;
            vec![*found]
        }
    };
    for (name, make) in chosen {
        let t = Instant::now();
        let paths = make(&args.out)?;
        for p in paths {
            let kb = std::fs::metadata(&p)?.len() / 1024;
            println!(
                "{name}: {} ({kb} KB, {:.1} s)",
                p.display(),
                t.elapsed().as_secs_f64()
            );
        }
    }
    println!("total {:.1} s", total.elapsed().as_secs_f64());
    Ok(())
}

/// Steps `sim` until its clock reaches `t` s, calling `each` after every step.
pub fn run_until(sim: &mut Simulation, t: f64, mut each: impl FnMut(&Simulation)) -> EnvResult<()> {
    let steps = (t / sim.settings().dt as f64).round() as u64;
    while sim.steps() < steps {
        sim.step()?;
        each(sim);
    }
    Ok(())
}

/// Saves `image` as `dir/name`, a 256-colour PNG (a few hundred KB at most), and returns
/// the path.
pub fn save(image: &Pixmap, dir: &Path, name: &str) -> FigResult<Vec<PathBuf>> {
    let path = dir.join(name);
    save_png_indexed(image, &path)?;
    Ok(vec![path])
}
