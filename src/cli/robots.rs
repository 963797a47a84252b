//! `robacc-verify robots`: the built-in robots, listed or shown as design files.

use clap::Subcommand;

use super::args::InputError;
use super::{write_stdout, Failure, Outcome};

#[derive(Subcommand, Debug)]
pub enum RobotsCommand {
    /// List the built-in robots, one line each.
    List,
    /// Print a built-in robot as a design file to copy and edit.
    Show {
        /// A built-in robot name (see `robots list`).
        name: String,
    },
}

/// `robots list` / `robots show NAME`.
pub fn run_robots(what: &RobotsCommand) -> Result<Outcome, Failure> {
    use robacc_verify::design::{builtin, Design, BUILTIN};
    let text = match what {
        RobotsCommand::List => BUILTIN
            .iter()
            .map(|(name, about, _)| format!("{name:<12} {about}\n"))
            .collect(),
        RobotsCommand::Show { name } => {
            let file = match builtin(name.trim()) {
                Some(file) => file,
                // The message (and its "did you mean") of the other robot options; an alias
                // such as `3-rpr` is shown as the built-in it names.
                None => match robacc_verify::Robot::by_name(name, None) {
                    Ok(r) => builtin(r.name()).ok_or_else(|| {
                        Failure::Internal(format!("built-in {name} has no design file"))
                    })?,
                    Err(e) => return Err(InputError::new("NAME", e.to_string()).into()),
                },
            };
            let d = Design::from_toml_str(file)
                .map_err(|e| Failure::Internal(format!("built-in design {name}: {e}")))?;
            d.to_toml_string()
        }
    };
    write_stdout(&text)?;
    Ok(Outcome::Certified)
}
