//! `trimetric demo`: the main job on the bundled sample face scan.
//!
//! The sample is `data/facefuns_f26.ply` (MIT, see `data/README.md`), compiled into the
//! binary so the demo runs from any directory. For now the demo validates the scan and shows
//! what `repair` would do; it grows as capabilities land.

use anyhow::Result;
use serde::Serialize;
use trimetric::io::{self, Format};
use trimetric::repair::{self, Action, RepairOptions};
use trimetric::validate::{self, Report};

use crate::cli::DemoArgs;
use crate::output;
use crate::progress::Steps;

const SAMPLE_NAME: &str = "facefuns_f26.ply (bundled sample: average female face, 26-35 years)";
const SAMPLE: &[u8] = include_bytes!("../../../data/facefuns_f26.ply");

#[derive(Serialize)]
struct DemoJson<'a> {
    sample: &'a str,
    validation: &'a Report,
    repair_would: &'a [Action],
}

pub fn run(args: DemoArgs, mut steps: Steps) -> Result<()> {
    let (parsed, _) = steps.run("reading the sample", || io::parse(SAMPLE, Format::Ply));
    let (mesh, _) = parsed?;
    let (report, _) = steps.run("validating", || validate::validate(&mesh));
    let (fixed, _) = steps.run("trying a repair", || {
        repair::repair(&mesh, RepairOptions::default())
    });
    drop(steps);
    if args.json {
        return output::print_json(&DemoJson {
            sample: SAMPLE_NAME,
            validation: &report,
            repair_would: &fixed.actions,
        });
    }
    let mut text = String::from("trimetric demo: validation report of the bundled face scan\n\n");
    text.push_str(&super::info::report_text(SAMPLE_NAME, &report));
    text.push_str("\nrepair would:\n");
    text.push_str(&super::repair::actions_text(&fixed.actions));
    output::print(&text)
}
