//! Grid expansion: product order, zip groups, ranges, and every kind of bad
//! grid reported with the grid file, the key path and the axis.

use super::*;

use crate::sweep::testing::Dir;

#[test]
fn product_in_written_order_last_axis_fastest() {
    let d = Dir::new();
    // Written order differs from alphabetical order (bridge < train).
    let g = d
        .grid(
            "[axes]\ntrain.speed_kmh = [20, 40, 60, 80]\ntrain.passenger_load = [\"empty\", \"standard\", \"overload\"]\nbridge.\"spans_m[0]\" = [20.0, 24.0]\n",
        )
        .unwrap();
    let keys: Vec<&str> = g.axes().iter().map(|a| a.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "train.speed_kmh",
            "train.passenger_load",
            "bridge.spans_m[0]"
        ]
    );
    assert_eq!(g.len(), 24);
    let p = g.point(0);
    assert_eq!(
        (p[0].as_integer(), p[1].as_str(), p[2].as_float()),
        (Some(20), Some("empty"), Some(20.0))
    );
    let p = g.point(1);
    assert_eq!(
        (p[0].as_integer(), p[1].as_str(), p[2].as_float()),
        (Some(20), Some("empty"), Some(24.0))
    );
    let p = g.point(2);
    assert_eq!(
        (p[0].as_integer(), p[1].as_str(), p[2].as_float()),
        (Some(20), Some("standard"), Some(20.0))
    );
    let p = g.point(23);
    assert_eq!(
        (p[0].as_integer(), p[1].as_str(), p[2].as_float()),
        (Some(80), Some("overload"), Some(24.0))
    );
    // Every combination exactly once.
    let mut all: Vec<String> = (0..g.len())
        .map(|k| {
            g.point(k)
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join("|")
        })
        .collect();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), 24);
    // The overrides reach the case.
    let c = g.case(23).unwrap();
    let train = c.spec().train.as_ref().unwrap();
    assert_eq!(train.speed_kmh, 80.0);
    assert_eq!(train.passenger_load.name(), "overload");
    assert_eq!(c.spec().bridge.as_ref().unwrap().spans_m, [24.0, 22.0]);
    assert_eq!(c.spec().title, "base");
    // Header-style tables give the same axes in the same order.
    let h = d
        .grid(
            "[axes.train]\nspeed_kmh = [20, 40, 60, 80]\npassenger_load = [\"empty\", \"standard\", \"overload\"]\n[axes.bridge]\n\"spans_m[0]\" = [20.0, 24.0]\n",
        )
        .unwrap();
    assert_eq!(h.axes(), g.axes());
    assert_eq!(h.hash(), g.hash());
}

#[test]
fn zip_groups_vary_together() {
    let d = Dir::new();
    let g = d
        .grid(
            "zip = [[\"train.speed_kmh\", \"irregularity.seed\"]]\n[axes]\ntrain.passenger_load = [\"empty\", \"overload\"]\ntrain.speed_kmh = [20, 40, 60]\nirregularity.kind = [\"lee-kim\"]\nirregularity.seed = { start = 7, count = 3 }\n",
        )
        .unwrap();
    assert_eq!(g.len(), 2 * 3);
    assert_eq!(g.groups(), [vec![0], vec![1, 3], vec![2]]);
    let pairs: Vec<(i64, i64)> = (0..g.len())
        .map(|k| {
            let p = g.point(k);
            (p[1].as_integer().unwrap(), p[3].as_integer().unwrap())
        })
        .collect();
    assert_eq!(
        pairs,
        [(20, 7), (40, 8), (60, 9), (20, 7), (40, 8), (60, 9)]
    );
    assert_eq!(g.point(3)[0].as_str(), Some("overload"));
    let c = g.case(5).unwrap();
    assert_eq!(get_seed(&c), Some(9));
}

fn get_seed(c: &Case) -> Option<i64> {
    crate::case::overrides::get_path(c.tree(), "irregularity.seed")
        .and_then(toml::Value::as_integer)
}

#[test]
fn ranges_with_step_and_count_and_monte_carlo_seeds() {
    let d = Dir::new();
    let g = d
        .grid(
            "[axes]\ntrain.speed_kmh = { start = 20, stop = 80, step = 20 }\nbridge.\"spans_m[1]\" = { start = 20.0, stop = 30.0, count = 3 }\nirregularity.kind = [\"lee-kim\"]\nirregularity.seed = { start = 1, count = 50 }\n",
        )
        .unwrap();
    assert_eq!(g.len(), 4 * 3 * 50);
    assert_eq!(
        g.axes()[0].values,
        [20, 40, 60, 80].map(toml::Value::Integer)
    );
    assert_eq!(
        g.axes()[1].values,
        [20.0, 25.0, 30.0].map(toml::Value::Float)
    );
    assert_eq!(g.axes()[3].values.len(), 50);
    let p = g.point(49);
    assert_eq!(
        (
            p[0].as_integer(),
            p[1].as_float(),
            p[2].as_str(),
            p[3].as_integer()
        ),
        (Some(20), Some(20.0), Some("lee-kim"), Some(50))
    );
    let p = g.point(50);
    assert_eq!((p[1].as_float(), p[3].as_integer()), (Some(25.0), Some(1)));
    // Seeds are integers, so the u64 key accepts them.
    let c = g.case(g.len() - 1).unwrap();
    assert_eq!(get_seed(&c), Some(50));
    assert_eq!(c.spec().bridge.as_ref().unwrap().spans_m, [22.0, 30.0]);
}

#[test]
fn case_ids_are_padded_index_and_short_hash() {
    let d = Dir::new();
    let g = d.grid("[axes]\ntrain.speed_kmh = [20, 40]\n").unwrap();
    let h = g.case(1).unwrap().input_hash();
    assert_eq!(g.case_id(1, &h), format!("0001-{}", &h[..8]));
    assert_ne!(g.case(0).unwrap().input_hash(), h);
    let big = d.grid("[axes]\nirregularity.seed = { start = 0, count = 12000 }\nirregularity.kind = [\"lee-kim\"]\n").unwrap();
    assert_eq!(big.case_id(7, "abcdef0123"), "00007-abcdef01");
    // The hash of the resolved grid follows the values.
    let g2 = d.grid("[axes]\ntrain.speed_kmh = [20, 41]\n").unwrap();
    assert_ne!(g.hash(), g2.hash());
    assert_eq!(
        g.hash(),
        d.grid("[axes]\ntrain.speed_kmh = [20, 40]\n")
            .unwrap()
            .hash()
    );
}

/// The error of a grid, with its displayed text.
fn err(d: &Dir, body: &str) -> (SweepError, String) {
    let e = d.grid(body).unwrap_err();
    let s = e.to_string();
    (e, s)
}

#[test]
fn bad_key_paths_and_values_name_the_axis() {
    let d = Dir::new();
    // A key that does not exist in the case format: "did you mean".
    let (e, s) = err(&d, "[axes]\ntrain.sped_kmh = [20, 40]\n");
    assert!(e.is_input_error());
    match &e {
        SweepError::Point(p) => {
            assert_eq!(p.axis.as_deref(), Some("train.sped_kmh"));
            assert_eq!(p.index, 0);
            assert!(
                matches!(&p.error, CaseError::UnknownKey { path, suggestion: Some(s), .. } if path == "train.sped_kmh" && s == "speed_kmh")
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(
        s.starts_with("grid.toml: axis `train.sped_kmh` = 20 (grid point 1 of 2)"),
        "{s}"
    );
    assert!(s.contains("did you mean `speed_kmh`"), "{s}");
    assert!(s.contains("2 of the 2 grid points are invalid"), "{s}");
    // A value of the wrong type.
    let (e, s) = err(&d, "[axes]\ntrain.speed_kmh = [40, \"fast\"]\n");
    assert!(
        matches!(&e, SweepError::Point(p) if p.axis.as_deref() == Some("train.speed_kmh") && p.value.as_deref() == Some("\"fast\"") && p.index == 1),
        "{s}"
    );
    assert!(s.contains("key `train.speed_kmh`"), "{s}");
    // Out of range, with the other axes of the point.
    let (e, s) = err(
        &d,
        "[axes]\ntrain.speed_kmh = [40, -20]\ntrain.cars = [1, 2]\n",
    );
    assert!(
        matches!(&e, SweepError::Point(p) if p.index == 2 && p.invalid_points == 2),
        "{s}"
    );
    assert!(
        s.contains("axis `train.speed_kmh` = -20 (grid point 3 of 4, with train.cars = 1)"),
        "{s}"
    );
    assert!(s.contains("greater than 0"), "{s}");
    // An index beyond the array.
    let (_, s) = err(&d, "[axes]\nbridge.\"spans_m[5]\" = [20.0]\n");
    assert!(
        s.contains("axis `bridge.spans_m[5]`") && s.contains("out of range"),
        "{s}"
    );
    // A combination the case rejects at another key: every axis is named.
    let (e, s) = err(
        &d,
        "[axes]\ntrain.passenger_load = [\"standard\", \"custom\"]\ntrain.speed_kmh = [40]\n",
    );
    assert!(
        matches!(&e, SweepError::Point(p) if p.axis.is_none() && p.index == 1),
        "{s}"
    );
    assert!(
        s.contains("grid point 2 of 2 (train.passenger_load = \"custom\", train.speed_kmh = 40)"),
        "{s}"
    );
    assert!(s.contains("passenger_mass_kg"), "{s}");
}

#[test]
fn bad_grids_name_the_grid_key() {
    let d = Dir::new();
    let cases: &[(&str, &str, &str)] = &[
        (
            "[axis]\ntrain.speed_kmh = [20]\n",
            "axis",
            "did you mean `axes`",
        ),
        (
            "[axes]\ntrain.speed_kmh = 20\n",
            "axes.train.speed_kmh",
            "a list of values",
        ),
        (
            "[axes]\ntrain.speed_kmh = []\n",
            "axes.train.speed_kmh",
            "at least one value",
        ),
        ("[axes]\n", "axes", "at least one axis"),
        (
            "[axes]\ntrain.speed_kmh = { start = 20, stop = 80 }\n",
            "axes.train.speed_kmh",
            "step or count",
        ),
        (
            "[axes]\ntrain.speed_kmh = { start = 20, stop = 80, stpe = 20 }\n",
            "axes.train.speed_kmh.stpe",
            "did you mean `step`",
        ),
        (
            "[axes]\n\"train..speed\" = [1]\n",
            "axes.train..speed",
            "empty key name",
        ),
        (
            "zip = [[\"train.speed_kmh\", \"train.cars\"]]\n[axes]\ntrain.speed_kmh = [20, 40]\ntrain.cars = [1, 2, 3]\n",
            "zip[0]",
            "same number of values",
        ),
        (
            "zip = [[\"train.sped_kmh\"]]\n[axes]\ntrain.speed_kmh = [20, 40]\n",
            "zip[0][0]",
            "did you mean \"train.speed_kmh\"",
        ),
        (
            "zip = [[\"train.speed_kmh\"], [\"train.speed_kmh\"]]\n[axes]\ntrain.speed_kmh = [20, 40]\n",
            "zip[1][0]",
            "already in zip[0]",
        ),
        (
            "zip = [[]]\n[axes]\ntrain.speed_kmh = [20, 40]\n",
            "zip[0]",
            "zip group",
        ),
        (
            "[axes]\nbridge.spans_m = [[20.0, 20.0]]\nbridge.\"spans_m[0]\" = [22.0]\n",
            "axes.bridge.spans_m[0]",
            "overlaps axis `bridge.spans_m`",
        ),
        (
            "[axes]\ntrain.speed_kmh = [20]\n\"train.speed_kmh\" = [30]\n",
            "axes.train.speed_kmh",
            "given twice",
        ),
        (
            "[axes]\na = { start = 1, count = 1000 }\nb = { start = 1, count = 1001 }\n",
            "axes",
            "at most 1000000 points",
        ),
        (
            "schema_version = 2\n[axes]\ntrain.speed_kmh = [20]\n",
            "schema_version",
            "grid schema_version = 1",
        ),
        ("[axes]\ntrain.speed_kmh = [20\n", "", "syntax error"),
    ];
    for (body, path, text) in cases {
        let (e, s) = err(&d, body);
        assert!(e.is_input_error(), "{body}");
        let SweepError::Grid(ce) = &e else {
            panic!("{body}: {e:?}")
        };
        assert_eq!(ce.file(), "grid.toml", "{body}");
        assert_eq!(ce.path().unwrap_or(""), *path, "{body}: {s}");
        assert!(s.contains(text), "{body}: {s}");
    }
    // The base case path is relative to the grid file.
    let e = Grid::from_toml_str(
        "base_case = \"nope.toml\"\n[axes]\ntrain.speed_kmh = [20]\n",
        "grid.toml",
        d.path(),
    )
    .unwrap_err();
    let s = e.to_string();
    assert!(
        matches!(&e, SweepError::Grid(ce) if ce.path() == Some("base_case")),
        "{s}"
    );
    assert!(
        s.contains("cannot read the base case") && s.contains("nope.toml"),
        "{s}"
    );
    // from_file reads the grid beside its base case.
    std::fs::write(
        d.path().join("g.toml"),
        "base_case = \"base.toml\"\n[axes]\ntrain.speed_kmh = [20, 30]\n",
    )
    .unwrap();
    let g = Grid::from_file(d.path().join("g.toml")).unwrap();
    assert_eq!(g.len(), 2);
    assert!(g.label().ends_with("g.toml"));
}

#[test]
fn a_grid_with_its_base_case_given_is_the_grid_that_reads_it() {
    // Reference: the same grid text reading base.toml; exact (hash, ids).
    let d = Dir::new();
    let text = "base_case = \"base.toml\"\n[axes]\ntrain.speed_kmh = [20, 30]\n";
    let read = Grid::from_toml_str(text, "grid.toml", d.path()).unwrap();
    // The base case shipped as its resolved TOML, as to another machine.
    let shipped =
        Case::from_toml_str(&read.base().to_toml(), read.base().label(), "/nowhere").unwrap();
    let given = Grid::with_base_case(text, "grid.toml", d.path(), Some(shipped.clone())).unwrap();
    assert_eq!(given.hash(), read.hash());
    for k in 0..read.len() {
        let (a, b) = (read.case(k).unwrap(), given.case(k).unwrap());
        assert_eq!(a.input_hash(), b.input_hash());
        assert_eq!(
            read.case_id(k, &a.input_hash()),
            given.case_id(k, &b.input_hash())
        );
    }
    // Without `base_case`, the given case names itself.
    let bare = "[axes]\ntrain.speed_kmh = [20, 30]\n";
    let g = Grid::with_base_case(bare, "<dict>", d.path(), Some(shipped)).unwrap();
    assert_eq!(g.len(), 2);
    // Neither: the missing key is named.
    let e = Grid::from_toml_str(bare, "grid.toml", d.path()).unwrap_err();
    assert!(
        matches!(&e, SweepError::Grid(ce) if ce.path() == Some("base_case")),
        "{e}"
    );
}

/// A sweep axis over a group of vehicle parts varies every entry of the
/// group (issue 11 item 5); a misspelt group stops the sweep naming the
/// axis, with a suggestion.
#[test]
fn an_axis_over_a_group_of_tyres_varies_the_whole_group() {
    let d = Dir::new();
    let base =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/chongqing-pc-22m.toml");
    let text = format!(
        "base_case = {:?}\n[axes.vehicle.tyres.running]\nstiffness_n_per_m = [1.18e6, 2.36e6]\n",
        base.display().to_string()
    );
    let g = Grid::from_toml_str(&text, "grid.toml", d.path()).unwrap();
    g.validate().unwrap();
    let c = g.case(1).unwrap();
    let v = c.spec().vehicle.as_ref().unwrap();
    for t in &v.tyres {
        let want = if t.kind == crate::vehicle::TyreKind::Running {
            2.36e6
        } else {
            980000.0
        };
        assert_eq!(t.stiffness_n_per_m, want, "{:?}", t.name);
    }
    let bad = text.replace("tyres.running]", "tyres.runing]");
    let g = Grid::from_toml_str(&bad, "grid.toml", d.path()).unwrap();
    let e = g.validate().unwrap_err();
    assert!(
        matches!(&e, SweepError::Point(p) if p.axis.as_deref() == Some("vehicle.tyres.runing.stiffness_n_per_m")),
        "{e}"
    );
    assert!(e.to_string().contains("did you mean `running`?"), "{e}");
}

#[test]
fn hash_and_case_label_do_not_depend_on_how_the_grid_path_is_spelled() {
    // `grid.toml` against `/abs/grid.toml` changed the grid hash and the
    // MCAP's `case_label` (issue 16).
    let d = crate::sweep::testing::Dir::new();
    std::fs::create_dir(d.path().join("sub")).unwrap();
    std::fs::write(
        d.path().join("grid.toml"),
        "base_case = \"base.toml\"\n[axes]\ntrain.speed_kmh = [20, 40]\n",
    )
    .unwrap();
    let plain = Grid::from_file(d.path().join("grid.toml")).unwrap();
    let roundabout = Grid::from_file(d.path().join("sub/../grid.toml")).unwrap();
    assert_eq!(plain.hash(), roundabout.hash());
    assert_eq!(
        plain.case(0).unwrap().label(),
        roundabout.case(0).unwrap().label()
    );
    assert_eq!(
        plain.case(1).unwrap().input_hash(),
        roundabout.case(1).unwrap().input_hash()
    );
}
