"""The URDF: generated from params/aircraft.yaml (the shipped file is that output), a well-formed
tree, and its kinematics put propellers, wings and surfaces where the fdm's geometry has them,
moving the way the actuator sign conventions say."""

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from tiltwing_description.frames import quat_to_matrix
from tiltwing_description.robot_model import (
    AIRBRAKE_JOINTS,
    ELEVON_JOINTS,
    JOINT_NAMES,
    TILT_JOINTS,
    joint_transform,
    link_names,
    load_geometry,
    moving_joints,
    parse_urdf,
    urdf_from_geometry,
)

ROOT = Path(__file__).resolve().parents[2]
URDF = ROOT / "src" / "tiltwing_description" / "urdf" / "tiltwing.urdf"
TOL = 1e-9  # the URDF prints 12 significant digits; sums of a few of them


@pytest.fixture(scope="module")
def geometry():
    return load_geometry(ROOT / "params" / "aircraft.yaml")


@pytest.fixture(scope="module")
def text():
    return URDF.read_text()


@pytest.fixture(scope="module")
def joints(text):
    return {j.name: j for j in parse_urdf(text)}


def test_shipped_urdf_is_generated_from_the_aircraft_parameters(geometry, text):
    assert text == urdf_from_geometry(geometry), (
        "regenerate: install/tiltwing_description/lib/tiltwing_description/generate_urdf params/aircraft.yaml "
        "-o src/tiltwing_description/urdf/tiltwing.urdf"
    )


def test_urdf_is_one_tree_rooted_at_base_link(text, joints):
    root = ET.fromstring(text)
    assert root.tag == "robot" and root.get("name") == "tiltwing"
    links = link_names(text)
    assert len(links) == len(set(links))
    children = [j.child for j in joints.values()]
    assert len(children) == len(set(children)), "a link with two parents"
    assert all(j.parent in links and j.child in links for j in joints.values())
    assert set(links) - set(children) == {"base_link"}
    # every material used is defined, every joint with motion has limits
    defined = {m.get("name") for m in root.findall("material")}
    assert {m.get("name") for m in root.iter("material") if m.find("color") is None} <= defined
    for j in root.findall("joint"):
        if j.get("type") == "revolute":
            lim = j.find("limit")
            assert lim is not None and float(lim.get("lower")) < float(lim.get("upper")), j.get("name")


def test_moving_joints_are_the_joint_state_names(joints):
    assert sorted(j.name for j in moving_joints(list(joints.values()))) == sorted(JOINT_NAMES)
    assert len(TILT_JOINTS) == 2 and len(ELEVON_JOINTS) == 4 and len(AIRBRAKE_JOINTS) == 2


def _pose(joints, link, q=None):
    """(position (3), rotation (3x3)) of link in base_link with joint positions q {name: rad}."""
    q = q or {}
    by_child = {j.child: j for j in joints.values()}
    chain = []
    while link != "base_link":
        chain.append(by_child[link])
        link = by_child[link].parent
    p, R = np.zeros(3), np.eye(3)
    for j in reversed(chain):
        t, rot = joint_transform(j, q.get(j.name, 0.0))
        p, R = p + R @ np.asarray(t), R @ quat_to_matrix(rot)
    return p, R


def test_propellers_sit_where_the_fdm_puts_them(geometry, joints):
    g = geometry
    for i in range(8):
        front = i < 4
        x_b, z_b = (g.front_x_m, g.front_z_m) if front else (g.rear_x_m, g.rear_z_m)
        y_b = g.prop_y_m[i % 4]
        # cruise (tilt 0): hub ahead of the pivot along body x; FLU y = -y_b, z = -z_b
        p, R = _pose(joints, f"prop_{i + 1}")
        assert p == pytest.approx([x_b + g.hub_offset_m, -y_b, -z_b], abs=TOL)
        # hover (tilt 90 deg): the hub is above the pivot, the thrust line (link x) points up
        tilt = {TILT_JOINTS[0 if front else 1]: math.pi / 2}
        p, R = _pose(joints, f"prop_{i + 1}", tilt)
        assert p == pytest.approx([x_b, -y_b, -z_b + g.hub_offset_m], abs=TOL)
        assert R[:, 0] == pytest.approx([0, 0, 1], abs=TOL)
    # numbering: 1 is the left tip of the front wing (FLU +y), 4 its right tip
    assert _pose(joints, "prop_1")[0][1] > 0 > _pose(joints, "prop_4")[0][1]


def test_surfaces_move_the_way_the_actuator_signs_say(geometry, joints):
    c = geometry.chord_m
    # elevon + = trailing edge down: the trailing edge (elevon link at -x) goes to -z
    for name in ELEVON_JOINTS:
        link = f"{name}_surface"
        te = np.array([-0.25 * c, 0.0, 0.0])
        p0, R0 = _pose(joints, link)
        p1, R1 = _pose(joints, link, {name: 0.3})
        assert (p1 + R1 @ te)[2] < (p0 + R0 @ te)[2] - 0.25 * c * 0.25  # sin(0.3) ~ 0.3 of its chord
    # elevons 1 and 3 on the left (FLU +y), 2 and 4 on the right
    ys = [_pose(joints, f"{n}_surface")[0][1] for n in ELEVON_JOINTS]
    assert ys[0] > 0 > ys[1] and ys[2] > 0 > ys[3]
    # air brake open = trailing edge up
    for name in AIRBRAKE_JOINTS:
        link = name.replace("airbrake", "airbrake_panel")
        te = np.array([-0.5, 0.0, 0.0])
        assert (lambda p, R: (p + R @ te)[2])(*_pose(joints, link, {name: 1.0})) > (lambda p, R: (p + R @ te)[2])(
            *_pose(joints, link)
        ) + 0.3
    # the front wing's leading edge rises when it tilts (0 cruise, pi/2 hover)
    le = np.array([0.25 * c, 0.0, 0.0])
    p, R = _pose(joints, "front_wing", {"front_wing_tilt": math.pi / 2})
    assert (p + R @ le)[2] == pytest.approx(-geometry.front_z_m + 0.25 * c, abs=TOL)


def test_base_link_frd_is_the_body_frame(joints):
    p, R = _pose(joints, "base_link_frd")
    assert p == pytest.approx([0, 0, 0], abs=TOL)
    assert R == pytest.approx(np.diag([1.0, -1.0, -1.0]), abs=TOL)


def test_wing_pivots_spans_and_mass_from_the_parameters(geometry, text, joints):
    g = geometry
    assert joints["front_wing_tilt"].xyz == pytest.approx((g.front_x_m, 0.0, -g.front_z_m), abs=TOL)
    assert joints["rear_wing_tilt"].xyz == pytest.approx((g.rear_x_m, 0.0, -g.rear_z_m), abs=TOL)
    root = ET.fromstring(text)
    wing = root.find("link[@name='front_wing']/visual/geometry/box")
    assert float(wing.get("size").split()[1]) == pytest.approx(g.span_m, abs=TOL)
    disc = root.find("link[@name='prop_1']/visual/geometry/cylinder")
    assert float(disc.get("radius")) == pytest.approx(g.prop_radius_m, abs=TOL)
    assert float(root.find("link[@name='base_link']/inertial/mass").get("value")) == pytest.approx(g.mass_kg)
    lim = root.find("joint[@name='front_wing_tilt']/limit")
    assert float(lim.get("upper")) == pytest.approx(g.tilt_max_rad, abs=TOL)
    assert float(lim.get("velocity")) == pytest.approx(g.tilt_rate_radps, abs=TOL)
