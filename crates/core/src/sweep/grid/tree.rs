//! A grid given as a tree of keys in their order (a Python dict shaped like
//! the grid file), written as grid-file text: the rule that tells an axis
//! from a level of key path is the grid file's own ([`is_range`]).

use super::is_range;

/// The keys of a table of a [`GridTree`], in their order.
pub type GridTable = Vec<(String, GridTree)>;

/// A node of a grid given as a tree.
#[derive(Debug, Clone, PartialEq)]
pub enum GridTree {
    /// A table: its keys in their order.
    Table(GridTable),
    /// Any other value.
    Value(toml::Value),
}

/// A key, quoted (`"bridge.spans_m[0]"` stays one key: the grid reads a
/// quoted dotted key as the same key path).
fn key(k: &str) -> String {
    toml::Value::String(k.to_string()).to_string()
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

impl GridTree {
    /// As a TOML value (a table's keys then in TOML's order).
    pub fn to_value(&self) -> toml::Value {
        match self {
            GridTree::Value(v) => v.clone(),
            GridTree::Table(entries) => toml::Value::Table(
                entries
                    .iter()
                    .map(|(k, v)| (k.clone(), v.to_value()))
                    .collect(),
            ),
        }
    }

    fn is_range(entries: &[(String, GridTree)]) -> bool {
        is_range(entries.iter().map(|(k, _)| k.as_str()))
    }

    /// The axes under `prefix` as `"key.path" = value` lines, in order: a
    /// table that is not a range is a level of key path, anything else (a
    /// list, a range table) an axis.
    fn axis_lines(entries: &[(String, GridTree)], prefix: &str, out: &mut String) {
        for (k, v) in entries {
            let path = join(prefix, k);
            match v {
                GridTree::Table(inner) if !Self::is_range(inner) => {
                    Self::axis_lines(inner, &path, out)
                }
                other => out.push_str(&format!("{} = {}\n", key(&path), other.to_value())),
            }
        }
    }

    /// The grid-file text of a grid given as a tree: every key but `axes`
    /// as `"key" = value` in order, then `[axes]` with one line per axis in
    /// order.
    pub fn grid_text(entries: &[(String, GridTree)]) -> String {
        let (mut head, mut axes) = (String::new(), String::new());
        for (k, v) in entries {
            match v {
                GridTree::Table(inner) if k == "axes" => {
                    axes = String::from("[axes]\n");
                    Self::axis_lines(inner, "", &mut axes);
                }
                other => head.push_str(&format!("{} = {}\n", key(k), other.to_value())),
            }
        }
        head + &axes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: impl Into<toml::Value>) -> GridTree {
        GridTree::Value(x.into())
    }

    fn t(entries: Vec<(&str, GridTree)>) -> GridTree {
        GridTree::Table(
            entries
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        )
    }

    #[test]
    fn axes_keep_their_order_and_ranges_are_axes() {
        let speeds = toml::Value::Array(vec![40.into(), 60.into()]);
        let GridTree::Table(entries) = t(vec![
            ("base_case", v("base.toml")),
            (
                "axes",
                t(vec![
                    ("train", t(vec![("speed_kmh", GridTree::Value(speeds))])),
                    (
                        "bridge.spans_m[0]",
                        t(vec![("start", v(20.0)), ("count", v(2))]),
                    ),
                ]),
            ),
            ("title", v("t")),
        ]) else {
            unreachable!()
        };
        assert_eq!(
            GridTree::grid_text(&entries),
            "\"base_case\" = \"base.toml\"\n\"title\" = \"t\"\n[axes]\n\"train.speed_kmh\" = [40, 60]\n\"bridge.spans_m[0]\" = { count = 2, start = 20.0 }\n"
        );
    }

    /// Reference: the grid file written by hand with the same axes.
    #[test]
    fn a_tree_gives_the_grid_of_the_file() {
        let d = crate::sweep::testing::Dir::new();
        let entries = vec![
            ("base_case".to_string(), v("base.toml")),
            (
                "axes".to_string(),
                t(vec![
                    (
                        "train",
                        t(vec![(
                            "speed_kmh",
                            GridTree::Value(toml::Value::Array(vec![40.into(), 60.into()])),
                        )]),
                    ),
                    (
                        "bridge",
                        t(vec![(
                            "spans_m[0]",
                            t(vec![("start", v(20.0)), ("count", v(2))]),
                        )]),
                    ),
                ]),
            ),
        ];
        let g = super::super::Grid::from_tree(&entries, "grid.toml", d.path(), None).unwrap();
        let file = d
            .grid("[axes]\ntrain.speed_kmh = [40, 60]\nbridge.\"spans_m[0]\" = { start = 20.0, count = 2 }\n")
            .unwrap();
        assert_eq!(g.axes(), file.axes());
        assert_eq!(g.hash(), file.hash());
        assert_eq!(g.text(), GridTree::grid_text(&entries));
    }
}
