//! Vehicle parts by name in key paths: `vehicle.tyres.<selector>.<key>`,
//! `vehicle.connections.<selector>.<key>` and `vehicle.bodies.<name>.<key>`
//! (for `--set`, sweep axes, Python overrides and `[vehicle.tyres.<selector>]`
//! tables in a case over an included vehicle file).
//!
//! A selector is the `name` of a `[[tyres]]` or `[[connections]]` entry (its
//! default `<kind>_<index>` if it has none) or a group: the entries of one
//! kind (`running`, `guide`, `stabilizing`; `air_spring`, `traction_link`,
//! `damper`) or `all`. An entry stands for all its copies (`x_offsets_m`,
//! `mirror_y`), which share its parameters. Where a group and a name set the
//! same key, the name holds: groups are applied first.

use crate::case::CaseError;
use crate::case::suggest::closest;

/// A named list of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Collection {
    /// `[[tyres]]`.
    Tyres,
    /// `[[connections]]`.
    Connections,
}

/// The group that selects every entry of a collection.
const ALL: &str = "all";

impl Collection {
    /// The collection at `vehicle.<key>`.
    pub(crate) fn of_key(key: &str) -> Option<Collection> {
        match key {
            "tyres" => Some(Collection::Tyres),
            "connections" => Some(Collection::Connections),
            _ => None,
        }
    }

    pub(crate) fn key(self) -> &'static str {
        match self {
            Collection::Tyres => "tyres",
            Collection::Connections => "connections",
        }
    }

    fn what(self) -> &'static str {
        match self {
            Collection::Tyres => "tyre",
            Collection::Connections => "connection",
        }
    }

    /// The kinds, each also a group name.
    fn kinds(self) -> &'static [&'static str] {
        match self {
            Collection::Tyres => &["running", "guide", "stabilizing"],
            Collection::Connections => &["air_spring", "traction_link", "damper"],
        }
    }

    /// Whether `selector` is a group (a kind or `all`) rather than a name.
    pub(crate) fn is_group(self, selector: &str) -> bool {
        selector == ALL || self.kinds().contains(&selector)
    }
}

/// Whether the dotted key path `path` selects vehicle parts by a group
/// (`vehicle.tyres.guide.…`), by a name (`vehicle.tyres.guide_front.…`), or
/// neither: 0, 1 and 2, the order in which overrides are applied (a name is
/// more specific than a group, a whole value less specific than either).
pub(crate) fn specificity(path: &str) -> u8 {
    let mut parts = path.split('.');
    match (
        parts.next(),
        parts.next().map(Collection::of_key),
        parts.next(),
    ) {
        (Some("vehicle"), Some(Some(c)), Some(sel)) if !sel.contains('[') => {
            if c.is_group(sel) {
                1
            } else {
                2
            }
        }
        _ => 0,
    }
}

/// The name of entry `i` of a collection as the vehicle gives it: its
/// `name`, else `<kind>_<i>`.
fn entry_name(entry: &toml::Value, i: usize) -> Option<String> {
    let t = entry.as_table()?;
    match t.get("name") {
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(_) => None,
        None => Some(format!("{}_{i}", t.get("kind")?.as_str()?)),
    }
}

fn entry_kind(entry: &toml::Value) -> Option<&str> {
    entry.as_table()?.get("kind")?.as_str()
}

/// The entries of `entries` that `selector` picks, in order. The error is
/// the message of a [`CaseError::Type`] at `vehicle.<collection>.<selector>`:
/// what the selector may be, with a "did you mean".
pub(crate) fn select(
    c: Collection,
    entries: &[toml::Value],
    selector: &str,
) -> Result<Vec<usize>, String> {
    let picked: Vec<usize> = entries
        .iter()
        .enumerate()
        .filter(|(i, e)| match selector {
            ALL => true,
            s if c.kinds().contains(&s) => entry_kind(e) == Some(s),
            s => entry_name(e, *i).as_deref() == Some(s),
        })
        .map(|(i, _)| i)
        .collect();
    if !picked.is_empty() {
        return Ok(picked);
    }
    let names: Vec<String> = entries
        .iter()
        .enumerate()
        .filter_map(|(i, e)| entry_name(e, i))
        .collect();
    let (what, key) = (c.what(), c.key());
    if c.is_group(selector) {
        return Err(format!(
            "the vehicle has no {selector} {what} (its [[{key}]] entries: {})",
            list(&names)
        ));
    }
    let candidates = names
        .iter()
        .map(String::as_str)
        .chain(c.kinds().iter().copied())
        .chain([ALL]);
    let mut msg = format!("`{selector}` names no {what} entry or group of the vehicle");
    // A copy's expanded name (`running_front_1_left`) is not an entry.
    if let Some(base) = names
        .iter()
        .filter(|n| selector.starts_with(&format!("{n}_")))
        .max_by_key(|n| n.len())
    {
        msg.push_str(&format!(
            "; `{selector}` is a copy made by `x_offsets_m` or `mirror_y` of the entry `{base}`, whose copies share its parameters: address `{base}`, or split the entry in the vehicle file"
        ));
    } else if let Some(s) = closest(selector, candidates) {
        msg.push_str(&format!(" (did you mean `{s}`?)"));
    }
    msg.push_str(&format!(
        "; {what} entries: {}; groups: {}, {ALL}",
        list(&names),
        c.kinds().join(", ")
    ));
    Err(msg)
}

/// The message for a selector given a value instead of keys below it.
pub(crate) fn needs_a_key(c: Collection, selector: &str) -> String {
    format!(
        "`{selector}` selects {} entries: set a key below it (`vehicle.{}.{selector}.stiffness_n_per_m`), not the selector itself",
        c.what(),
        c.key()
    )
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

/// Applies the patch tables of a case's `[vehicle]` (`tyres.<selector>`,
/// `connections.<selector>` written as tables) to the entries of the
/// included vehicle file `vehicle`, groups first, and removes them from
/// `inline`. A body that `inline` names but the file has not must be
/// complete (a patch of a misspelt body is an error with a suggestion).
/// `file` labels errors.
pub(crate) fn apply_patches(
    vehicle: &mut toml::Table,
    inline: &mut toml::Table,
    file: &str,
) -> Result<(), CaseError> {
    for key in ["tyres", "connections"] {
        let Some(c) = Collection::of_key(key) else {
            continue;
        };
        if !matches!(inline.get(key), Some(toml::Value::Table(_))) {
            continue;
        }
        let Some(toml::Value::Table(patches)) = inline.remove(key) else {
            continue;
        };
        let mut entries = match vehicle.remove(key) {
            Some(toml::Value::Array(a)) => a,
            _ => Vec::new(),
        };
        let (groups, names): (Vec<_>, Vec<_>) =
            patches.into_iter().partition(|(s, _)| c.is_group(s));
        for (selector, patch) in groups.into_iter().chain(names) {
            let path = format!("vehicle.{key}.{selector}");
            let err = |message: String| CaseError::Type {
                file: file.to_string(),
                path: path.clone(),
                message,
            };
            let toml::Value::Table(patch) = patch else {
                return Err(err(needs_a_key(c, &selector)));
            };
            for i in select(c, &entries, &selector).map_err(err)? {
                if let Some(toml::Value::Table(e)) = entries.get_mut(i) {
                    crate::case::load::deep_merge(e, patch.clone());
                }
            }
        }
        vehicle.insert(key.to_string(), toml::Value::Array(entries));
    }
    check_body_patches(vehicle, inline, file)
}

/// The keys a body the vehicle file does not have must give.
const BODY_REQUIRED: [&str; 4] = ["mass_kg", "inertia_kg_m2", "cg_m", "dofs"];

fn check_body_patches(
    vehicle: &toml::Table,
    inline: &toml::Table,
    file: &str,
) -> Result<(), CaseError> {
    let Some(toml::Value::Table(patches)) = inline.get("bodies") else {
        return Ok(());
    };
    let known: Vec<&str> = match vehicle.get("bodies") {
        Some(toml::Value::Table(b)) => b.keys().map(String::as_str).collect(),
        _ => Vec::new(),
    };
    for (name, patch) in patches {
        let complete = patch
            .as_table()
            .is_some_and(|t| BODY_REQUIRED.iter().all(|k| t.contains_key(*k)));
        if known.contains(&name.as_str()) || complete {
            continue;
        }
        return Err(unknown_body(file, name, &known));
    }
    Ok(())
}

/// The error for a key path into a body the vehicle does not have.
pub(crate) fn unknown_body(file: &str, name: &str, known: &[&str]) -> CaseError {
    let mut message = format!("the vehicle has no body `{name}`");
    if let Some(s) = closest(name, known.iter().copied()) {
        message.push_str(&format!(" (did you mean `{s}`?)"));
    }
    message.push_str(&format!(
        "; bodies: {} (a new body needs {})",
        known.join(", "),
        BODY_REQUIRED.join(", ")
    ));
    CaseError::Type {
        file: file.to_string(),
        path: format!("vehicle.bodies.{name}"),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tyres() -> Vec<toml::Value> {
        let t: toml::Table = r#"
            [[tyres]]
            name = "running_front"
            kind = "running"
            [[tyres]]
            kind = "guide"
            [[tyres]]
            name = "guide_rear"
            kind = "guide"
        "#
        .parse()
        .unwrap();
        t["tyres"].as_array().unwrap().clone()
    }

    #[test]
    fn selects_by_name_default_name_kind_and_all() {
        let e = tyres();
        let c = Collection::Tyres;
        assert_eq!(select(c, &e, "running_front").unwrap(), vec![0]);
        assert_eq!(select(c, &e, "guide_1").unwrap(), vec![1]);
        assert_eq!(select(c, &e, "guide").unwrap(), vec![1, 2]);
        assert_eq!(select(c, &e, "all").unwrap(), vec![0, 1, 2]);
        let m = select(c, &e, "stabilizing").unwrap_err();
        assert!(m.contains("no stabilizing tyre"), "{m}");
        let m = select(c, &e, "gude").unwrap_err();
        assert!(m.contains("did you mean `guide`?"), "{m}");
        assert!(m.contains("running_front, guide_1, guide_rear"), "{m}");
        let m = select(c, &e, "running_front_1_left").unwrap_err();
        assert!(m.contains("copy") && m.contains("`running_front`"), "{m}");
    }

    #[test]
    fn names_are_more_specific_than_groups() {
        assert_eq!(specificity("train.speed_kmh"), 0);
        assert_eq!(specificity("vehicle.tyres[0].kind"), 0);
        assert_eq!(specificity("vehicle.tyres.guide.preload_n"), 1);
        assert_eq!(
            specificity("vehicle.connections.all.damping_n_s_per_m.z"),
            1
        );
        assert_eq!(specificity("vehicle.tyres.guide_front.preload_n"), 2);
        assert_eq!(specificity("vehicle.bodies.body.mass_kg"), 0);
    }
}
