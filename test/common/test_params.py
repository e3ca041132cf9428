"""Parameter files: ROS layout, nested keys, type/range checks and messages naming file and key."""
import math

import pytest
from tiltwing_common.params import (Param, ParamError, Schema, load_params_file, load_params_files,
                                    read_params_section)

SCHEMA = Schema("fdm", [
    Param("mass_kg", 750.0, 100.0, 5000.0, "kg", "vehicle mass"),
    Param("rate_hz", 100, 10, 1000, "Hz"),
    Param("mode", "lockstep", choices=("lockstep", "realtime")),
    Param("gear.k_npm", [1.0, 2.0, 3.0], 0.0, 1e7, "N/m", length=3),
    Param("aligned_tilt", True),
])


def write(tmp_path, text, name="p.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_nested_keys_flatten_to_dotted_names_and_override_defaults(tmp_path):
    path = write(tmp_path, "fdm:\n  ros__parameters:\n    mass_kg: 800\n    gear:\n      k_npm: [4, 5, 6]\n")
    values = load_params_file(path, SCHEMA)
    assert values["mass_kg"] == 800.0 and isinstance(values["mass_kg"], float)
    assert values["gear.k_npm"] == [4.0, 5.0, 6.0]
    assert values["rate_hz"] == 100 and values["mode"] == "lockstep"


def test_wildcard_and_slash_sections_apply(tmp_path):
    path = write(tmp_path, "/**:\n  ros__parameters:\n    rate_hz: 200\n/fdm:\n  ros__parameters:\n    mode: realtime\n")
    assert read_params_section(path, "fdm") == {"rate_hz": 200, "mode": "realtime"}


def test_later_files_override_earlier(tmp_path):
    a = write(tmp_path, "fdm:\n  ros__parameters:\n    mass_kg: 800\n    rate_hz: 50\n", "a.yaml")
    b = write(tmp_path, "fdm:\n  ros__parameters:\n    mass_kg: 900\n", "b.yaml")
    values = load_params_files([a, b], SCHEMA)
    assert values["mass_kg"] == 900.0 and values["rate_hz"] == 50


@pytest.mark.parametrize("body, words", [
    ("mass_kg: -5", ["mass_kg", "-5", "[100, 5000] kg", "out of range"]),
    ("mass_kg: .nan", ["mass_kg", "not finite"]),
    ("mass_kg: heavy", ["mass_kg", "not a number"]),
    ("rate_hz: 100.5", ["rate_hz", "whole number"]),
    ("mode: fast", ["mode", "'lockstep', 'realtime'"]),
    ("gear:\n      k_npm: [1, 2]", ["gear.k_npm", "2 elements, not 3"]),
    ("aligned_tilt: 1", ["aligned_tilt", "not a boolean"]),
    ("mas_kg: 800", ["unknown parameter 'mas_kg'", "did you mean 'mass_kg'"]),
])
def test_bad_values_name_file_key_and_allowed_range(tmp_path, body, words):
    path = write(tmp_path, "fdm:\n  ros__parameters:\n    " + body + "\n", "aircraft.yaml")
    with pytest.raises(ParamError) as err:
        load_params_file(path, SCHEMA)
    msg = str(err.value)
    assert msg.startswith(str(path))
    for w in words:
        assert w in msg


@pytest.mark.parametrize("text, words", [
    ("fdm: [1, 2", ["not valid YAML"]),
    ("- 1\n- 2\n", ["maps node names"]),
    ("fdm:\n  mass_kg: 3\n", ["fdm", "ros__parameters"]),
    ("fdm:\n  ros__parameters: 3\n", ["fdm.ros__parameters"]),
])
def test_malformed_files_are_named(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(ParamError) as err:
        load_params_file(path, SCHEMA)
    assert str(path) in str(err.value)
    for w in words:
        assert w in str(err.value)


def test_missing_file_is_a_param_error(tmp_path):
    with pytest.raises(ParamError, match="cannot read"):
        load_params_file(tmp_path / "nope.yaml", SCHEMA)


def test_use_sim_time_is_accepted_and_other_nodes_ignored(tmp_path):
    path = write(tmp_path, "fdm:\n  ros__parameters:\n    use_sim_time: true\ncontroller:\n  ros__parameters:\n    x: 1\n")
    assert load_params_file(path, SCHEMA) == SCHEMA.defaults()


def test_resolve_checks_overrides():
    assert math.isclose(SCHEMA.resolve({"mass_kg": 1000})["mass_kg"], 1000.0)
    with pytest.raises(ParamError, match="out of range"):
        SCHEMA.resolve({"rate_hz": 5})
