"""Parameter files: ROS layout, nested keys, type/range checks and messages naming file and key."""

import math

import pytest

from tiltwing_common.params import Param, ParamError, Schema, load_params_file, load_params_files, read_params_section

SCHEMA = Schema(
    "fdm",
    [
        Param("mass_kg", 750.0, 100.0, 5000.0, "kg", "vehicle mass"),
        Param("rate_hz", 100, 10, 1000, "Hz"),
        Param("mode", "lockstep", choices=("lockstep", "realtime")),
        Param("gear.k_npm", [1.0, 2.0, 3.0], 0.0, 1e7, "N/m", length=3),
        Param("aligned_tilt", True),
    ],
)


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
    path = write(
        tmp_path, "/**:\n  ros__parameters:\n    rate_hz: 200\n/fdm:\n  ros__parameters:\n    mode: realtime\n"
    )
    assert read_params_section(path, "fdm") == {"rate_hz": 200, "mode": "realtime"}


def test_later_files_override_earlier(tmp_path):
    a = write(tmp_path, "fdm:\n  ros__parameters:\n    mass_kg: 800\n    rate_hz: 50\n", "a.yaml")
    b = write(tmp_path, "fdm:\n  ros__parameters:\n    mass_kg: 900\n", "b.yaml")
    values = load_params_files([a, b], SCHEMA)
    assert values["mass_kg"] == 900.0 and values["rate_hz"] == 50


@pytest.mark.parametrize(
    "body, words",
    [
        ("mass_kg: -5", ["mass_kg", "-5", "[100, 5000] kg", "out of range"]),
        ("mass_kg: .nan", ["mass_kg", "not finite"]),
        ("mass_kg: heavy", ["mass_kg", "not a number"]),
        ("rate_hz: 100.5", ["rate_hz", "whole number"]),
        ("mode: fast", ["mode", "'lockstep', 'realtime'"]),
        ("gear:\n      k_npm: [1, 2]", ["gear.k_npm", "2 elements, not 3"]),
        ("aligned_tilt: 1", ["aligned_tilt", "not a boolean"]),
        ("mas_kg: 800", ["unknown parameter 'mas_kg'", "did you mean 'mass_kg'"]),
    ],
)
def test_bad_values_name_file_key_and_allowed_range(tmp_path, body, words):
    path = write(tmp_path, "fdm:\n  ros__parameters:\n    " + body + "\n", "aircraft.yaml")
    with pytest.raises(ParamError) as err:
        load_params_file(path, SCHEMA)
    msg = str(err.value)
    assert msg.startswith(str(path))
    for w in words:
        assert w in msg


@pytest.mark.parametrize(
    "text, words",
    [
        ("fdm: [1, 2", ["not valid YAML"]),
        ("- 1\n- 2\n", ["maps node names"]),
        ("fdm:\n  mass_kg: 3\n", ["fdm", "ros__parameters"]),
        ("fdm:\n  ros__parameters: 3\n", ["fdm.ros__parameters"]),
    ],
)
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
    path = write(
        tmp_path, "fdm:\n  ros__parameters:\n    use_sim_time: true\ncontroller:\n  ros__parameters:\n    x: 1\n"
    )
    assert load_params_file(path, SCHEMA) == SCHEMA.defaults()


def test_resolve_checks_overrides():
    assert math.isclose(SCHEMA.resolve({"mass_kg": 1000})["mass_kg"], 1000.0)
    with pytest.raises(ParamError, match="out of range"):
        SCHEMA.resolve({"rate_hz": 5})


def test_a_dump_loads_back_by_the_node_name_with_rclpy_built_ins(tmp_path):
    """ros2 param dump writes the fully qualified node name and rclpy's own parameters."""
    path = write(
        tmp_path,
        "/fdm:\n  ros__parameters:\n    mass_kg: 800.0\n    start_type_description_service: true\n"
        "    use_sim_time: false\n    qos_overrides:\n      /clock:\n        subscription:\n"
        "          depth: 1\n/other:\n  ros__parameters:\n    mass_kg: 1.0\n",
    )
    assert load_params_file(path, SCHEMA)["mass_kg"] == 800.0
    ns = write(tmp_path, "/sim/fdm:\n  ros__parameters:\n    mass_kg: 900.0\n", "ns.yaml")
    assert load_params_file(ns, SCHEMA)["mass_kg"] == 900.0  # the plain name finds /sim/fdm
    renamed = write(tmp_path, "/fdm_b:\n  ros__parameters:\n    mass_kg: 700.0\n", "renamed.yaml")
    assert load_params_file(renamed, SCHEMA)["mass_kg"] == 750.0  # not this node's section
    assert load_params_file(renamed, SCHEMA, node="fdm_b")["mass_kg"] == 700.0


def test_section_matching_follows_ros_names():
    from tiltwing_common.params import section_matches

    assert section_matches("/**", "fdm") and section_matches("fdm", "fdm") and section_matches("/fdm", "fdm")
    assert section_matches("/a/b/fdm", "fdm") and section_matches("/**/fdm", "/a/fdm")
    assert not section_matches("/a/fdm", "/b/fdm") and not section_matches("/fdm2", "fdm")


def test_installed_config_is_found_through_the_ament_index(monkeypatch):
    """Without the workspace's params/ (an installed workspace), each file comes from the
    share/<pkg>/config of the package that installs it."""
    import os

    from tiltwing_common import params

    if not os.environ.get("AMENT_PREFIX_PATH"):
        pytest.skip("no sourced workspace (source scripts/env.sh)")
    monkeypatch.setattr(params, "_source_params_dir", lambda: None)
    for name, owner in [("controller.yaml", "tiltwing_fcs"), ("missions/paper_mission.yaml", "pilot_interface")]:
        path = params.find_params_file(name)
        assert path.endswith(os.path.join("share", owner, "config", name)) and os.path.isfile(path)
    assert os.path.isfile(os.path.join(params.find_params_dir(), "aircraft.yaml"))
    with pytest.raises(FileNotFoundError, match="nope.yaml"):
        params.find_params_file("nope.yaml")


def test_descriptors_carry_type_range_unit_and_read_only():
    from rcl_interfaces.msg import ParameterType

    from tiltwing_common.ros import parameter_descriptor

    d = parameter_descriptor(SCHEMA.get("mass_kg"), live=True)
    assert d.type == ParameterType.PARAMETER_DOUBLE and not d.read_only and not d.dynamic_typing
    assert (d.floating_point_range[0].from_value, d.floating_point_range[0].to_value) == (100.0, 5000.0)
    assert "vehicle mass" in d.description and "[100, 5000] kg" in d.description
    d = parameter_descriptor(SCHEMA.get("rate_hz"), live=False)
    assert d.type == ParameterType.PARAMETER_INTEGER and d.read_only
    assert (d.integer_range[0].from_value, d.integer_range[0].to_value) == (10, 1000)
    d = parameter_descriptor(SCHEMA.get("gear.k_npm"), live=False)
    assert d.type == ParameterType.PARAMETER_DOUBLE_ARRAY and not d.floating_point_range
    assert "[0, 1e+07]" in d.additional_constraints
    assert parameter_descriptor(SCHEMA.get("mode"), live=False).type == ParameterType.PARAMETER_STRING
