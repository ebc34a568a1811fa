//! `settle fit --data data/NAME.csv --model MODEL [--out fitting/NAME]`: a correlation fitted to
//! a dataset, written as `NAME.json`, `NAME.md` and the plots `NAME_parity` and `NAME_drag`
//! (SVG and PNG). Bad input (a missing column, a NaN, too few rows, a bad model spec) exits 2.

use super::Failure;
use crate::fit::{
    beside, builtin, correlation, fit, load_spec, markdown, read_dataset, report, write_plots,
    Filter, FitError, Hindered, Loss, Model, Settings, BUILTIN_NAMES,
};
use crate::io::write_atomic;
use clap::Args;
use std::path::{Path, PathBuf};

/// Fit a drag correlation to a dataset, with uncertainties, metrics and plots.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  settle fit --data data/hb_single.csv --model inertial-hb --compare\n  settle fit --data data/hb_single.csv --model creeping-yield --filter 're_star<1' --out fitting/hb_creeping\n  settle fit --data data/suspension.csv --model hindered\n  settle fit --data data/hb_single.csv --model my_law.toml --loss huber\n\nModels: newtonian, creeping-yield, inertial-hb, hindered, or a TOML spec (docs/FIT.md).\nExit status: 0 fitted, 1 the fit failed or could not be written, 2 bad input."
)]
pub struct FitArgs {
    /// The dataset (`settle aggregate`'s CSV).
    #[arg(long)]
    pub data: PathBuf,
    /// A built-in model's name, or a TOML model spec.
    #[arg(long)]
    pub model: String,
    /// Output stem [default: fitting/<dataset stem>]: writes STEM.json, STEM.md, STEM_parity.{svg,png}, STEM_drag.{svg,png}.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Score the published correlations on the same rows, next to the fit.
    #[arg(long)]
    pub compare: bool,
    /// Loss: squared, huber or cauchy (robust, by iterative reweighting).
    #[arg(long, default_value = "squared")]
    pub loss: String,
    /// The robust loss's tuning constant, in robust standard deviations [default: huber 1.345, cauchy 2.385].
    #[arg(long)]
    pub loss_scale: Option<f64>,
    /// Folds of the cross-validation grouped by fluid (0: none).
    #[arg(long, default_value_t = 5)]
    pub folds: usize,
    /// Columns whose values together name a row's fluid, for the cross-validation.
    #[arg(long, value_delimiter = ',', default_value = "y,flow_index")]
    pub group_by: Vec<String>,
    /// Keep only rows with COLUMN OP NUMBER (OP: <, <=, >, >=, =); repeatable. Empty fields pass.
    #[arg(long)]
    pub filter: Vec<String>,
    /// The drag law giving a lone sphere's U_t for `hindered` [default: clift-grace-weber].
    #[arg(long)]
    pub reference: Option<String>,
    /// Write no plots.
    #[arg(long)]
    pub no_plots: bool,
}

fn failure(e: FitError) -> Failure {
    if e.is_bad_input() {
        Failure::bad_input(e.to_string())
    } else {
        Failure::failed(e.to_string())
    }
}

/// The model `name`: a built-in form, `hindered`, or a spec file.
fn model(name: &str, reference: Option<&str>) -> Result<Box<dyn Model>, FitError> {
    if name != "hindered" && reference.is_some() {
        return Err(FitError::BadArgument(
            "--reference goes with --model hindered".into(),
        ));
    }
    if let Some(m) = builtin(name) {
        return Ok(Box::new(m));
    }
    if name == "hindered" {
        let reference = reference.unwrap_or("clift-grace-weber");
        let reference = correlation(reference).ok_or_else(|| {
            FitError::BadArgument(format!(
                "--reference must be a published drag law (schiller-naumann, clift-grace-weber, darby-ansley-smith, atapattu), not {reference:?}"
            ))
        })?;
        return Ok(Box::new(Hindered::new(reference)));
    }
    let path = Path::new(name);
    if path.extension().is_some_and(|e| e == "toml") {
        return Ok(Box::new(load_spec(path)?));
    }
    Err(FitError::BadArgument(format!(
        "--model must be one of {}, hindered, or a model spec ending in .toml; not {name:?}",
        BUILTIN_NAMES.join(", ")
    )))
}

pub fn run(args: FitArgs) -> Result<(), Failure> {
    let filters = args
        .filter
        .iter()
        .map(|f| f.parse::<Filter>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(failure)?;
    let loss = Loss::parse(&args.loss, args.loss_scale).map_err(failure)?;
    let model = model(&args.model, args.reference.as_deref()).map_err(failure)?;
    let dataset = read_dataset(&args.data, &filters).map_err(failure)?;
    if let Some(column) = args.group_by.iter().find(|c| !dataset.columns.contains(c)) {
        return Err(Failure::bad_input(format!(
            "--group-by: {} has no column `{column}`",
            args.data.display()
        )));
    }
    let settings = Settings {
        loss,
        folds: args.folds,
        group_by: args.group_by.clone(),
        compare: args.compare,
    };
    let fitted = fit(&dataset, model.as_ref(), &settings).map_err(failure)?;
    let stem = args.out.clone().unwrap_or_else(|| {
        let name = args
            .data
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "fit".into());
        PathBuf::from("fitting").join(name)
    });
    let plots = if args.no_plots {
        Vec::new()
    } else {
        write_plots(
            &stem,
            model.as_ref(),
            &fitted.rows,
            &fitted.theta,
            args.compare,
        )
        .map_err(failure)?
    };
    let plot_names = plots.iter().map(|p| p.display().to_string()).collect();
    let result = report(
        &dataset,
        model.as_ref(),
        &settings,
        &args.filter,
        &fitted,
        plot_names,
    );
    let json_path = beside(&stem, ".json");
    let json = serde_json::to_string_pretty(&result)
        .map_err(|e| Failure::failed(format!("cannot encode the report: {e}")))?;
    write_atomic(&json_path, format!("{json}\n").as_bytes())
        .map_err(|e| Failure::failed(format!("cannot write {}: {e}", json_path.display())))?;
    let md_path = beside(&stem, ".md");
    write_atomic(&md_path, markdown(&result).as_bytes())
        .map_err(|e| Failure::failed(format!("cannot write {}: {e}", md_path.display())))?;
    println!(
        "{}: {} rows ({} moving, {} arrested) → {}",
        result.model.name,
        result.dataset.rows_fitted,
        result.dataset.data_points,
        result.dataset.arrest_constraints,
        json_path.display()
    );
    for p in &result.parameters {
        println!(
            "  {} = {:.6} ± {:.2e} (95 %: [{:.6}, {:.6}])",
            p.name, p.value, p.standard_error, p.ci95[0], p.ci95[1]
        );
    }
    let m = &result.metrics;
    println!(
        "  MARE U_t {}, RMSE log10 {}, within ±20 % {}",
        m.mare_velocity
            .map_or("–".into(), |v| format!("{:.1} %", 100.0 * v)),
        m.rmse_log10.map_or("–".into(), |v| format!("{v:.4}")),
        m.within_20_percent
            .map_or("–".into(), |v| format!("{:.0} %", 100.0 * v))
    );
    Ok(())
}
