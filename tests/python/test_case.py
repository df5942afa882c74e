"""monorail_vbi.Case: loading, overrides, errors naming the key, the TOML
round trip and pickling. References: the case format (docs/case-format.md)
and the core's own loader, which the CLI uses (every check is exact)."""

import copy
import pickle

import numpy as np
import pytest
from conftest import CASES, SHORT_CASE

import monorail_vbi as mv


def test_from_toml_keeps_the_path_as_label_and_inlines_the_vehicle(short_case):
    assert short_case.label == str(SHORT_CASE)
    assert short_case.base_dir == SHORT_CASE.parent
    assert short_case.title == "Python test case: 22 m span, one car"
    assert short_case.get("train.speed_kmh") == 60.0
    # train.vehicle_file is resolved: the vehicle is inlined, the key gone.
    assert short_case.get("train.vehicle_file") is None
    assert short_case.get("vehicle.name") == "single-axle car, 13 DOF (seed 003)"
    assert short_case.get("bridge.spans_m[0]") == 22.0
    assert len(short_case.input_hash) == 64


def test_get_tells_an_unset_key_from_a_typo(short_case):
    # Known to the format, not set by the case (defaults are not filled in).
    assert short_case.get("train.car_gap_m") is None
    # A typo raises as with_overrides does, with the closest key.
    with pytest.raises(mv.CaseError, match="did you mean `speed_kmh`") as e:
        short_case.get("train.speed_kmhh")
    assert e.value.path == "train.speed_kmhh"
    with pytest.raises(mv.CaseError, match="unknown key `no`"):
        short_case.get("no.such.key")


def test_from_toml_str_equals_the_file_it_came_from(short_case):
    text = SHORT_CASE.read_text()
    c = mv.Case.from_toml_str(text, label=str(SHORT_CASE), base_dir=SHORT_CASE.parent)
    assert c == short_case
    assert c.input_hash == short_case.input_hash
    # Default label and base directory.
    d = mv.Case.from_toml_str(short_case.to_toml())
    assert d.label == "<string>"
    assert d.input_hash == short_case.input_hash
    assert d != short_case  # other label


def test_to_toml_round_trips(short_case):
    again = mv.Case.from_toml_str(short_case.to_toml(), short_case.label, short_case.base_dir)
    assert again == short_case
    assert again.to_toml() == short_case.to_toml()


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_pickle_round_trips(short_case, protocol):
    blob = pickle.dumps(short_case, protocol=protocol)
    c = pickle.loads(blob)
    assert isinstance(c, mv.Case)
    assert c == short_case
    assert c.input_hash == short_case.input_hash
    assert c.label == short_case.label and c.base_dir == short_case.base_dir
    assert hash(c) == hash(short_case)
    # Overridden cases pickle too, with their overrides.
    o = short_case.with_overrides({"train.speed_kmh": 45})
    o2 = pickle.loads(pickle.dumps(o, protocol=protocol))
    assert o2 == o and o2.get("train.speed_kmh") == 45
    assert copy.deepcopy(o) == o


def test_pickled_case_runs_identically(short_case):
    a = mv.run(short_case)
    b = mv.run(pickle.loads(pickle.dumps(short_case)))
    assert a.summary_json == b.summary_json


def test_overrides_set_values_by_key_path(short_case):
    c = short_case.with_overrides({"train.speed_kmh": 80, "solver.tail_s": 0.1})
    assert c.get("train.speed_kmh") == 80
    assert c.get("solver.tail_s") == 0.1
    assert c.label == short_case.label
    assert c.input_hash != short_case.input_hash
    assert short_case.get("train.speed_kmh") == 60.0  # the original is untouched
    # Pairs, numpy scalars and arrays, indexed paths, nested tables.
    d = short_case.with_overrides(
        [
            ("train.speed_kmh", np.float32(50.0)),
            ("train.cars", np.int64(1)),
            ("bridge.spans_m", np.array([24.0])),
            ("solver.convective_terms", np.bool_(False)),
            ("irregularity", {"kind": "aar", "class": 5, "seed": 3}),
        ]
    )
    assert d.get("train.speed_kmh") == 50.0
    assert d.get("train.cars") == 1
    assert d.get("bridge.spans_m") == [24.0]
    assert d.get("solver.convective_terms") is False
    assert d.get("irregularity.class") == 5
    e = short_case.with_overrides({"bridge.spans_m[0]": 20.0})
    assert e.get("bridge.spans_m") == [20.0]
    # No overrides: the same case.
    assert short_case.with_overrides({}) == short_case


@pytest.mark.parametrize(
    "overrides, path, words",
    [
        ({"train.speed_kmhh": 60}, "train.speed_kmhh", ["unknown key", "did you mean `speed_kmh`"]),
        ({"train.speed_kmh": -60}, "train.speed_kmh", ["-60", "greater than 0"]),
        ({"train.speed_kmh": "fast"}, "train.speed_kmh", ["invalid type"]),
        ({"train.speed_kmh": None}, "train.speed_kmh", ["NoneType", "cannot be written"]),
        ({"bridge.spans_m[3]": 20.0}, "bridge.spans_m[3]", ["out of range"]),
        ({"train.speed_kmh": 2**70}, "train.speed_kmh", ["64 bits"]),
        ({"solver.fidelity": "magic"}, "solver.fidelity", ["magic"]),
        (
            {"vehicle.tyres.gude.stiffness_n_per_m": 2e6},
            "vehicle.tyres.gude",
            ["did you mean `guide`?", "guide_front, guide_rear", "groups: running, guide, stabilizing, all"],
        ),
        (
            {"vehicle.connections.air_spring_frnt.stiffness_n_per_m.y": 1.5e5},
            "vehicle.connections.air_spring_frnt",
            ["did you mean `air_spring_front`?"],
        ),
        ({"vehicle.bodies.bdy.mass_kg": 1.0}, "vehicle.bodies.bdy", ["did you mean `body`?"]),
        ({"output.car_window": "bridges"}, "output.car_window", ['did you mean "bridge"?']),
    ],
    ids=[
        "unknown-key",
        "out-of-range",
        "wrong-type",
        "none",
        "bad-index",
        "big-int",
        "bad-variant",
        "bad-tyre-name",
        "bad-connection-name",
        "bad-body-name",
        "bad-car-window",
    ],
)
def test_bad_override_raises_case_error_naming_the_key(short_case, overrides, path, words):
    with pytest.raises(mv.CaseError) as e:
        short_case.with_overrides(overrides)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.path == path, str(err)
    assert path in str(err)
    assert str(SHORT_CASE) in err.file
    for w in words:
        assert w in str(err), str(err)
    assert err.detail in str(err)


def test_overrides_reach_tyres_and_suspension_by_name_and_group(short_case):
    # Issue 11 item 5, through the Python shell: a group sets every entry of
    # its kind, a name holds over its group whatever the order given, and
    # `get` reads a part by name. Reference: the vehicle file's values
    # (cases/vehicles/seed003_single_axle_13dof.toml) for what is not set.
    c = short_case.with_overrides(
        {
            "vehicle.tyres.guide_rear.preload_n": 7000.0,
            "vehicle.tyres.guide.preload_n": 10000.0,
            "vehicle.connections.air_spring.stiffness_n_per_m.y": 1.5e5,
        }
    )
    assert c.get("vehicle.tyres.guide_front.preload_n") == 10000.0
    assert c.get("vehicle.tyres.guide_rear.preload_n") == 7000.0
    assert c.get("vehicle.tyres.stabilizing_front.preload_n") == short_case.get(
        "vehicle.tyres.stabilizing_front.preload_n"
    )
    for name in ("air_spring_front", "air_spring_rear"):
        assert c.get(f"vehicle.connections.{name}.stiffness_n_per_m.y") == 1.5e5
    assert c.get("vehicle.tyres.guide.preload_n") is None  # a group of two entries
    assert c.input_hash != short_case.input_hash
    # The runs differ: the guide tyres' preload is part of the car.
    assert mv.run(c).summary_json != mv.run(short_case).summary_json


def test_case_error_pickles_with_its_attributes(short_case):
    # Dask sends a worker's exceptions back to the client by pickling them.
    with pytest.raises(mv.CaseError) as e:
        short_case.with_overrides({"train.speed_kmh": -1})
    e2 = pickle.loads(pickle.dumps(e.value))
    assert type(e2) is mv.CaseError
    assert (e2.file, e2.path, e2.detail, str(e2)) == (e.value.file, e.value.path, e.value.detail, str(e.value))


def test_malformed_overrides_are_case_errors(short_case):
    with pytest.raises(mv.CaseError):
        short_case.with_overrides(42)
    with pytest.raises(mv.CaseError):
        short_case.with_overrides([("train.speed_kmh",)])
    with pytest.raises(mv.CaseError):
        short_case.with_overrides({"train..speed": 1})


def test_invalid_text_and_files_raise_case_error(tmp_path):
    with pytest.raises(mv.CaseError) as e:
        mv.Case.from_toml_str("[bridge\n", label="inline.toml")
    assert e.value.file == "inline.toml" and e.value.path is None
    with pytest.raises(mv.CaseError) as e:
        mv.Case.from_toml(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value)
    bad = tmp_path / "bad.toml"
    text = SHORT_CASE.read_text().replace("spans_m = [22.0]", "spans_m = []")
    bad.write_text(text.replace("../../../cases/", f"{CASES}/"))
    with pytest.raises(mv.CaseError) as e:
        mv.Case.from_toml(bad)
    assert e.value.path == "bridge.spans_m"


def test_repr_names_the_case(short_case):
    r = repr(short_case)
    assert r.startswith("Case(") and short_case.input_hash[:12] in r
