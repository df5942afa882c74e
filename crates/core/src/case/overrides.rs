//! Dotted key paths (`train.speed_kmh`, `bridge.spans_m[1]`) that set values
//! in a case tree: shared by `run --set`, sweep axes and Python overrides.

use super::CaseError;
use super::vehicle::select::{Collection, needs_a_key, select, specificity, unknown_body};

/// One segment of a dotted key path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Parses `a.b[2].c` into segments.
pub fn parse_path(path: &str) -> Result<Vec<Segment>, String> {
    if path.trim().is_empty() {
        return Err("the key path is empty".into());
    }
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(format!(
                "`{path}`: empty key name (each `.` must be followed by a key)"
            ));
        }
        {
            if !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(format!(
                    "`{path}`: key `{name}` may only contain letters, digits, `_` and `-`"
                ));
            }
            out.push(Segment::Key(name.to_string()));
        }
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("`{path}`: unclosed `[`"))?;
            let idx: usize = rest[1..close]
                .parse()
                .map_err(|_| format!("`{path}`: `{}` is not an array index", &rest[1..close]))?;
            out.push(Segment::Index(idx));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(format!("`{path}`: unexpected `{rest}` after `]`"));
            }
        }
    }
    Ok(out)
}

/// Parses the text of a `--set key=value` value: a TOML value (`60`, `1.5e8`,
/// `"empty"`, `[20, 40]`, `true`), or, when it is not one, a bare string.
pub fn parse_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// Splits one `--set KEY=VALUE` argument at its first `=` into the key path
/// (trimmed) and the value ([`parse_value`] of the trimmed text). The error,
/// for an argument without `=`, says what is expected; the key path itself is
/// checked when it is applied ([`set_path`]).
pub fn parse_set(arg: &str) -> Result<(String, toml::Value), String> {
    let (k, v) = arg.split_once('=').ok_or_else(|| {
        format!("--set {arg}: expected KEY=VALUE (e.g. --set train.speed_kmh=60)")
    })?;
    Ok((k.trim().to_string(), parse_value(v.trim())))
}

/// Sets `value` at `path` in `root`, creating intermediate tables. Whether
/// the key exists in the format is checked afterwards, when the tree is
/// deserialized.
///
/// Vehicle parts are addressed by name (see [`super::vehicle`]'s
/// `select`): in an inline `[[vehicle.tyres]]` or `[[vehicle.connections]]`
/// list a key after the list (`vehicle.tyres.guide_front.preload_n`) picks
/// the entries of that name or group and sets the rest of the path in each;
/// over an included vehicle file the path is kept as a patch table that
/// the loader applies to the file's entries. A path into a body that an
/// inline vehicle does not have is an error with a suggestion.
pub fn set_path(
    root: &mut toml::Table,
    path: &str,
    value: toml::Value,
    file: &str,
) -> Result<(), CaseError> {
    let segs = parse_path(path).map_err(|m| CaseError::Type {
        file: file.to_string(),
        path: path.to_string(),
        message: m,
    })?;
    let Segment::Key(first) = &segs[0] else {
        return Err(CaseError::Type {
            file: file.to_string(),
            path: path.to_string(),
            message: "a key path starts with a key name".into(),
        });
    };
    if segs.len() == 1 {
        root.insert(first.clone(), value);
        return Ok(());
    }
    let inline_vehicle = root
        .get("train")
        .and_then(toml::Value::as_table)
        .is_none_or(|t| !t.contains_key("vehicle_file"));
    let walk = Walk {
        segs: &segs,
        path,
        file,
        inline_vehicle,
    };
    let cur = root
        .entry(first.clone())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    walk.set(cur, 1, value)
}

/// One override being applied: its segments and what errors name.
struct Walk<'a> {
    segs: &'a [Segment],
    path: &'a str,
    file: &'a str,
    /// Whether the case writes its vehicle inline (no `train.vehicle_file`).
    inline_vehicle: bool,
}

impl Walk<'_> {
    fn fail(&self, message: String) -> CaseError {
        CaseError::Type {
            file: self.file.to_string(),
            path: self.path.to_string(),
            message,
        }
    }

    /// The keys before segment `i`, if they are all keys.
    fn keys_before(&self, i: usize) -> Vec<&str> {
        self.segs[..i]
            .iter()
            .map_while(|s| match s {
                Segment::Key(k) => Some(k.as_str()),
                Segment::Index(_) => None,
            })
            .collect()
    }

    /// Sets `value` at segments `i..` below `cur`.
    fn set(&self, cur: &mut toml::Value, i: usize, value: toml::Value) -> Result<(), CaseError> {
        let last = i + 1 == self.segs.len();
        match &self.segs[i] {
            Segment::Key(k) => {
                let before = self.keys_before(i);
                if let toml::Value::Array(entries) = cur
                    && let ["vehicle", list] = before.as_slice()
                    && let Some(c) = Collection::of_key(list)
                {
                    let picked = select(c, entries, k).map_err(|m| CaseError::Type {
                        file: self.file.to_string(),
                        path: format!("vehicle.{list}.{k}"),
                        message: m,
                    })?;
                    if last {
                        return Err(self.fail(needs_a_key(c, k)));
                    }
                    for e in picked {
                        self.set(&mut entries[e], i + 1, value.clone())?;
                    }
                    return Ok(());
                }
                let kind = cur.type_str();
                let Some(t) = cur.as_table_mut() else {
                    return Err(self.fail(format!("cannot set `{k}` inside a {kind} value")));
                };
                if last {
                    t.insert(k.clone(), value);
                    return Ok(());
                }
                // A --set cannot create a body: it names one the vehicle has.
                if self.inline_vehicle && before == ["vehicle", "bodies"] && !t.contains_key(k) {
                    let known: Vec<&str> = t.keys().map(String::as_str).collect();
                    return Err(unknown_body(self.file, k, &known));
                }
                let next = t
                    .entry(k.clone())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                self.set(next, i + 1, value)
            }
            Segment::Index(idx) => {
                let kind = cur.type_str();
                let Some(a) = cur.as_array_mut() else {
                    return Err(self.fail(format!("cannot index [{idx}] into a {kind} value")));
                };
                let n = a.len();
                let Some(slot) = a.get_mut(*idx) else {
                    return Err(self.fail(format!(
                        "index [{idx}] is out of range: the array has {n} elements"
                    )));
                };
                if last {
                    *slot = value;
                    return Ok(());
                }
                self.set(slot, i + 1, value)
            }
        }
    }
}

/// Applies `overrides` to `root` in order of specificity — whole values
/// first, then vehicle groups (`vehicle.tyres.guide.…`), then vehicle
/// names (`vehicle.tyres.guide_front.…`), each class in the order given —
/// and returns the paths applied, in the order given.
pub fn set_paths<'a>(
    root: &mut toml::Table,
    overrides: impl IntoIterator<Item = (&'a str, toml::Value)>,
    file: &str,
) -> Result<Vec<String>, CaseError> {
    let mut all: Vec<(&str, toml::Value)> = overrides.into_iter().collect();
    let given = all.iter().map(|(p, _)| p.to_string()).collect();
    all.sort_by_key(|(p, _)| specificity(p));
    for (path, value) in all {
        set_path(root, path, value, file)?;
    }
    Ok(given)
}

/// Reads the value at `path`, if present. A vehicle part may be named
/// (`vehicle.tyres.guide_front.preload_n`); a selector that picks more than
/// one entry (a group of several) reads nothing.
pub fn get_path<'a>(root: &'a toml::Table, path: &str) -> Option<&'a toml::Value> {
    let segs = parse_path(path).ok()?;
    let Segment::Key(first) = &segs[0] else {
        return None;
    };
    let mut cur = root.get(first)?;
    for (i, seg) in segs.iter().enumerate().skip(1) {
        cur = match (seg, cur) {
            (Segment::Key(k), toml::Value::Array(entries)) => {
                let list = match (&segs[0], &segs[1]) {
                    (Segment::Key(v), Segment::Key(l)) if v == "vehicle" && i == 2 => l,
                    _ => return None,
                };
                match select(Collection::of_key(list)?, entries, k)
                    .ok()?
                    .as_slice()
                {
                    [one] => entries.get(*one)?,
                    _ => return None,
                }
            }
            (Segment::Key(k), _) => cur.as_table()?.get(k)?,
            (Segment::Index(i), _) => cur.as_array()?.get(*i)?,
        };
    }
    Some(cur)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_paths_and_values() {
        assert_eq!(
            parse_path("a.b[2].c").unwrap(),
            vec![
                Segment::Key("a".into()),
                Segment::Key("b".into()),
                Segment::Index(2),
                Segment::Key("c".into())
            ]
        );
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[x]").is_err());
        assert_eq!(parse_value("60"), toml::Value::Integer(60));
        assert_eq!(parse_value("empty"), toml::Value::String("empty".into()));
        assert_eq!(parse_value("\"A\""), toml::Value::String("A".into()));
    }

    #[test]
    fn sets_nested_and_indexed_values() {
        let mut t: toml::Table = "[bridge]\nspans_m = [22.0, 22.0]\n".parse().unwrap();
        set_path(&mut t, "bridge.spans_m[1]", toml::Value::Float(24.0), "f").unwrap();
        set_path(&mut t, "train.speed_kmh", toml::Value::Integer(60), "f").unwrap();
        assert_eq!(
            get_path(&t, "bridge.spans_m[1]"),
            Some(&toml::Value::Float(24.0))
        );
        assert_eq!(
            get_path(&t, "train.speed_kmh"),
            Some(&toml::Value::Integer(60))
        );
        let e = set_path(&mut t, "bridge.spans_m[5]", toml::Value::Float(1.0), "f").unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
    }
}
