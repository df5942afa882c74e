//! Reading TOML files, resolving includes and hashing resolved trees.

use super::CaseError;
use sha2::{Digest, Sha256};
use std::path::Path;

/// Parses TOML text into a table, reporting syntax errors against `label`.
pub(crate) fn parse_toml(text: &str, label: &str) -> Result<toml::Table, CaseError> {
    text.parse::<toml::Table>()
        .map_err(|e| CaseError::syntax(label, e))
}

/// Reads and parses a TOML file.
pub fn read_toml_file(path: &Path, label: &str) -> Result<toml::Table, CaseError> {
    let text = crate::table::input::read_input_text(path, crate::table::input::MAX_TOML_BYTES)
        .map_err(|e| CaseError::io(label, e))?;
    parse_toml(&text, label)
}

/// Deep-merges `over` onto `base`: tables merge key by key, any other value
/// in `over` replaces the one in `base`.
pub(crate) fn deep_merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => deep_merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// Resolves a path written in a case relative to the case's directory.
pub(crate) fn resolve_relative(base_dir: &Path, written: &str) -> std::path::PathBuf {
    let p = Path::new(written);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base_dir.join(p)
    }
}

/// Inlines `train.vehicle_file` as the `[vehicle]` table (keys written under
/// `[vehicle]` in the case override single keys of the file) and makes the
/// other file paths of the case absolute, so the resolved tree stands alone.
pub(crate) fn resolve_includes(
    mut tree: toml::Table,
    label: &str,
    base_dir: &Path,
) -> Result<toml::Table, CaseError> {
    let file_key = tree
        .get_mut("train")
        .and_then(toml::Value::as_table_mut)
        .and_then(|t| t.remove("vehicle_file"));
    if let Some(v) = file_key {
        let toml::Value::String(written) = v else {
            return Err(CaseError::Type {
                file: label.to_string(),
                path: "train.vehicle_file".into(),
                message: format!(
                    "invalid type: {} `{v}`, expected a string (path of a vehicle TOML file, relative to the case file)",
                    v.type_str()
                ),
            });
        };
        let path = resolve_relative(base_dir, &written);
        let mut vehicle =
            read_toml_file(&path, &path.display().to_string()).map_err(|e| match e {
                CaseError::Io { source, .. } => CaseError::invalid(
                    label,
                    "train.vehicle_file",
                    format!("\"{written}\""),
                    format!("cannot read the vehicle file {}: {source}", path.display()),
                ),
                other => other,
            })?;
        if vehicle.is_empty() {
            // Else the first missing key would be reported against the case.
            return Err(CaseError::invalid(
                label,
                "train.vehicle_file",
                format!("\"{written}\""),
                format!(
                    "the vehicle file {} is empty: it must describe a car (name, length_m, [bodies.<name>], ...; see docs/case-format.md)",
                    path.display()
                ),
            ));
        }
        if let Some(toml::Value::Table(mut inline)) = tree.remove("vehicle") {
            // `[vehicle.tyres.<name or group>]` patch the file's entries.
            super::vehicle::select::apply_patches(&mut vehicle, &mut inline, label)?;
            deep_merge(&mut vehicle, inline);
        }
        tree.insert("vehicle".into(), toml::Value::Table(vehicle));
    } else if let Some(toml::Value::Table(inline)) = tree.get("vehicle") {
        // Patches by name need entries to patch.
        for key in ["tyres", "connections"] {
            if let Some(toml::Value::Table(patches)) = inline.get(key) {
                let selector = patches.keys().next().cloned().unwrap_or_default();
                return Err(CaseError::Type {
                    file: label.to_string(),
                    path: format!("vehicle.{key}.{selector}"),
                    message: format!(
                        "selects [[{key}]] entries by name or group, but the case includes no vehicle file (train.vehicle_file) and its [vehicle] lists no [[vehicle.{key}]]"
                    ),
                });
            }
        }
    }
    // Data files (measured profiles) are kept as absolute paths.
    if let Some(irr) = tree
        .get_mut("irregularity")
        .and_then(toml::Value::as_table_mut)
        && let Some(toml::Value::String(written)) = irr.get("file").cloned()
    {
        // Canonical where it exists, so that the input hash does not depend
        // on how the case's directory was spelled (relative or absolute).
        let abs = resolve_relative(base_dir, &written);
        let abs = std::fs::canonicalize(&abs).unwrap_or(abs);
        irr.insert(
            "file".into(),
            toml::Value::String(abs.display().to_string()),
        );
    }
    Ok(tree)
}

/// Writes a canonical, order-independent encoding of a TOML value.
fn canonical(v: &toml::Value, out: &mut String) {
    use std::fmt::Write;
    match v {
        toml::Value::String(s) => {
            let _ = write!(out, "{s:?}");
        }
        toml::Value::Integer(i) => {
            let _ = write!(out, "i{i}");
        }
        // Integers and floats that are equal hash the same: `60` and `60.0`
        // mean the same speed.
        toml::Value::Float(f) => {
            if f.fract() == 0.0 && f.abs() < 9.0e15 {
                let _ = write!(out, "i{}", *f as i64);
            } else {
                let _ = write!(out, "f{:?}", f);
            }
        }
        toml::Value::Boolean(b) => {
            let _ = write!(out, "b{b}");
        }
        toml::Value::Datetime(d) => {
            let _ = write!(out, "d{d}");
        }
        toml::Value::Array(a) => {
            out.push('[');
            for x in a {
                canonical(x, out);
                out.push(',');
            }
            out.push(']');
        }
        toml::Value::Table(t) => {
            out.push('{');
            let mut keys: Vec<&String> = t.keys().collect();
            keys.sort();
            for k in keys {
                let _ = write!(out, "{k:?}=");
                canonical(&t[k], out);
                out.push(',');
            }
            out.push('}');
        }
    }
}

/// SHA-256 (hex) of the canonical encoding of a table.
pub fn hash_table(t: &toml::Table) -> String {
    let mut s = String::new();
    canonical(&toml::Value::Table(t.clone()), &mut s);
    let digest = Sha256::digest(s.as_bytes());
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_ignores_order_and_int_float_spelling() {
        let a: toml::Table = "x = 60\n[t]\na = 1\nb = \"s\"\n".parse().unwrap();
        let b: toml::Table = "[t]\nb = \"s\"\na = 1.0\n[u]\n".parse().unwrap();
        let c: toml::Table = "x = 60.0\n[t]\nb = \"s\"\na = 1.0\n".parse().unwrap();
        assert_ne!(hash_table(&a), hash_table(&b));
        assert_eq!(hash_table(&a), hash_table(&c));
    }

    fn case_with_vehicle(dir: &Path, vehicle_file: &str) -> Result<crate::case::Case, CaseError> {
        crate::case::Case::from_toml_str(
            &format!(
                "{}\n[train]\nvehicle_file = {vehicle_file}\nspeed_kmh = 60\n",
                crate::case::bridge::MINIMAL_BRIDGE_TOML
            ),
            "c.toml",
            dir,
        )
    }

    #[test]
    fn bad_vehicle_files_are_named_with_their_value() {
        let dir = tempfile::tempdir().unwrap();
        // An empty vehicle file was reported as `vehicle.name` missing in
        // the case; `vehicle_file = 42` named no value.
        std::fs::write(dir.path().join("empty.toml"), "").unwrap();
        let e = case_with_vehicle(dir.path(), "\"empty.toml\"").unwrap_err();
        assert_eq!(e.path(), Some("train.vehicle_file"), "{e}");
        assert!(e.to_string().contains("empty.toml is empty"), "{e}");
        let e = case_with_vehicle(dir.path(), "42").unwrap_err();
        assert_eq!(e.path(), Some("train.vehicle_file"), "{e}");
        assert!(e.to_string().contains("integer `42`"), "{e}");
        // A FIFO is refused at once (reading it blocked forever).
        let fifo = dir.path().join("fifo.toml");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        if made {
            let e = case_with_vehicle(dir.path(), "\"fifo.toml\"").unwrap_err();
            assert_eq!(e.path(), Some("train.vehicle_file"), "{e}");
            assert!(e.to_string().contains("not a regular file"), "{e}");
        }
    }

    #[test]
    fn deep_merge_overrides_single_keys() {
        let mut base: toml::Table = "[b]\nm = 1\nn = 2\n".parse().unwrap();
        deep_merge(&mut base, "[b]\nn = 3\n".parse().unwrap());
        assert_eq!(base["b"]["m"].as_integer(), Some(1));
        assert_eq!(base["b"]["n"].as_integer(), Some(3));
    }
}
