//! The paper's Figures 10–12: Swimmers A, B and C in the particle cloud from the same 40 starts
//! (random positions and headings in the 16 m square around the source), 90 s each.
//!
//! `cargo run --release --example cloud_swimmers` (about 15 minutes on 2 cores; `--runs 4
//! --duration 20` for a quick look). Runs go to `out/cloud_swimmers/swimmer_{a,b,c}/` as
//! `shoal run` writes them (an interrupted experiment resumes); the table goes to
//! `table.md` and a trajectory plot per swimmer to `swimmer_{a,b,c}.png`.

use clap::Parser;
use shoal::sets::{outcome, outcome_table, particle_band, plot_set, SetArgs};

#[derive(Parser, Debug)]
struct Args {
    #[command(flatten)]
    set: SetArgs,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let out = args.set.out_or("out/cloud_swimmers");
    let mut rows = Vec::new();
    let mut checks = Vec::new();
    for (x, paper) in [
        (
            "a",
            "positive chemotaxis in almost all runs; overshoots and circles back",
        ),
        (
            "b",
            "positive chemotaxis, halts at the source rotating on the spot",
        ),
        (
            "c",
            "negative chemotaxis; some runs leave far beyond the notional tank",
        ),
    ] {
        let scenario = args.set.scenario(&format!("cloud_swimmer_{x}"))?;
        let dir = out.join(format!("swimmer_{x}"));
        let summary = args.set.run(&scenario, &dir)?;
        let o = outcome(&summary);
        let png = out.join(format!("swimmer_{x}.png"));
        plot_set(
            &dir,
            &summary,
            scenario.source,
            &format!("Swimmer {} in the particle cloud", x.to_uppercase()),
            &png,
        )?;
        // The bar: 38 of 40 (95 %) of the runs, scaled to the runs made.
        let mut check = |what: &str, got: usize| {
            let need = (0.95 * o.runs as f64).ceil() as usize;
            let verdict = if got >= need { "met" } else { "NOT MET" };
            checks.push(format!("{what}: {got}/{} (need {need}): {verdict}", o.runs));
        };
        match x {
            "a" => check("A came within 1.5 m of the source", o.reached),
            "b" => {
                check("B came within 1.5 m of the source", o.reached);
                check("B ended within 1.5 m of the source", o.ended_within);
            }
            _ => check(
                "C ended farther from the source than it started",
                o.ended_farther,
            ),
        }
        println!(
            "Swimmer {}: plot {}; paper: {paper}",
            x.to_uppercase(),
            png.display()
        );
        if let Some(b) = particle_band(&dir, &summary)? {
            checks.push(format!(
                "Swimmer {}: particle count {} to {} over every sample of every run; within a run \
                 {:+.1} % to {:+.1} % of its start",
                x.to_uppercase(),
                b.lowest,
                b.highest,
                100.0 * b.largest_fall,
                100.0 * b.largest_rise
            ));
        }
        rows.push((format!("Swimmer {}, cloud", x.to_uppercase()), o));
    }
    let table = outcome_table(&rows);
    println!("\n{table}");
    for c in &checks {
        println!("{c}");
    }
    std::fs::write(out.join("table.md"), &table)?;
    Ok(())
}
