"""The composited camera gives the full render's pixels, and the receptor the same answers.

Two cells run in lockstep from one seed, one compositing and one rendering every frame in
full, while a scripted picker drives both: the belt changes speed, cubes of 30 and 60 mm ride
into the view (one near the belt's edge), the arm comes over the belt, lifts a cube into the
air and carries it away; the camera adds noise and loses frames. Frame by frame, the two
cameras' images may differ in at most 10 pixels (on the edges of objects, where a window's
single-precision rounding differs from the whole frame's by an ulp), and the red-cube
receptor of the reference agent must say exactly the same thing of both whenever those
pixels are away from red cubes. When one lies on a red cube's edge (it happens: about one
frame in a hundred here, where the lifted cube is close to the camera and large; none in
the 3 100 frames of two default runs), the receptor's answers may differ, by far less than
its own error.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import cv2
import numpy as np
import pybullet as p
import pytest
from cell_scenarios import RED, SpeedSchedule
from scripted import Servo, _go, _grip_yaw, approach, yaw_rotation

from redcube.agents.a1.receptor import measure_red_cube
from redcube.agents.a1.vision import RedRange
from redcube.plant import CellConfig, ConveyorCell, Scenario
from redcube.plant.compositing import TIE_PX, compositing_problem, merge_windows

MAX_DIFFERING_PIXELS = 10

SCENARIO = Scenario.model_validate(
    {
        "seed": 26,
        "duration_s": 2.0,
        "belt": {
            "speed_mps": {
                "profile": "steps",
                "min": 0.06,
                "max": 0.12,
                "period_s": 0.8,
                "accel_mps2": 0.5,
            }
        },
        "cubes": {
            "sizes_m": (0.06, 0.03),
            "spacing_m": (0.09, 0.09),
            "lateral_m": (-0.07, 0.07),
            "yaw_deg": (0.0, 90.0),
            "colors": (RED, {"name": "green", "rgb": (0.1, 0.7, 0.2)}),
        },
        "camera": {"noise_std": 3.0, "dropout": 0.05},
    }
)

SECOND_POSE = {"xyz": (-0.22, 0.36, 0.60), "rpy": (math.pi - 0.2, 0.15, math.pi / 2 + 0.5)}
"""Tilted 11 degrees and turned 29 degrees about the vertical: image rows cross the slats,
so the belt is composited pixel by pixel; the arm at home is in view."""


class Twins:
    """Two cells stepped and commanded together; the scripted picker sees the first."""

    def __init__(self, cells: tuple[ConveyorCell, ConveyorCell], check) -> None:
        self.cells = cells
        self.check = check

    def __getattr__(self, name: str) -> Any:
        return getattr(self.cells[0], name)

    def apply_effector(self, m_dp: np.ndarray, w_e: float, arm: str | None = None) -> None:
        for cell in self.cells:
            cell.apply_effector(m_dp, w_e, arm)

    def step(self) -> None:
        for cell in self.cells:
            cell.step()
        if self.cells[0].tick % 40 == 0:
            self.check(*(cell.read_camera() for cell in self.cells))


def _pick_and_carry_away(cell: Any) -> None:
    """Take cube 0 off the belt, lift it 15 cm, carry it out of the camera's view."""
    servo = Servo(cell)
    while not cell.cubes or cell.cube_pose(0)[0][0] < -0.40:
        servo.hold(1)
    rot = yaw_rotation(_grip_yaw(cell.cube_pose(0)[1]))
    approach(servo, 0, np.zeros(3), rot)
    servo.opening = cell.cubes[0].size_m - 0.01
    feed = cell.belt.direction * cell.belt_speed
    for _ in range(400):
        servo.step_toward(cell.cube_pose(0)[0], rot, feed)
    _go(servo, servo.tcp().translation + np.array([0.0, 0.0, 0.15]), rot)
    _go(servo, np.array([0.30, 0.30, 0.30]), yaw_rotation(0.0))


def _receptor(image: np.ndarray, camera: dict[str, Any]) -> tuple[bool, float, np.ndarray]:
    """Found, width, and the pose (4x4) the reference agent's receptor makes of an image."""
    out = measure_red_cube(
        image,
        width=camera["width"],
        height=camera["height"],
        T_0_C={"xyz": camera["pose"]["xyz"], "rpy": camera["pose"]["rpy"]},
    )
    return out["found"], out["w"], out["T_CG"].homogeneous


def _near_red(image: np.ndarray) -> np.ndarray:
    """Pixels within 10 px of a red one: what the receptor's blurs and boxes look at."""
    red = RedRange().mask(image)
    return cv2.dilate(red, np.ones((21, 21), np.uint8)) > 0


CAMERAS = {
    "default 640x480": {"width": 640, "height": 480},
    "second pose": {"width": 640, "height": 480, "pose": SECOND_POSE},
    "320x240": {"width": 320, "height": 240},
}


@pytest.mark.parametrize("camera", list(CAMERAS.values()), ids=list(CAMERAS))
def test_composited_frames_are_the_full_render_and_the_receptor_agrees(make_cell, camera):
    pose = camera.get("pose", {"xyz": (-0.25, 0.40, 0.55), "rpy": (math.pi, 0.0, math.pi / 2)})
    camera = {**camera, "pose": pose}
    cells = tuple(
        make_cell(
            SCENARIO,
            CellConfig.model_validate(
                {"camera": {**camera, "render": mode}, "belt": {"spawn_margin": 0.16}}
            ),
        )
        for mode in ("composited", "full")
    )
    assert [c.camera.render_mode for c in cells] == ["composited", "full"]
    seen = {"frames": 0, "lost": 0, "found": 0, "differing": [], "in_air": 0, "near_red": 0}

    def check(composited: np.ndarray | None, full: np.ndarray | None) -> None:
        seen["frames"] += 1
        assert (composited is None) == (full is None)  # the same frames are lost
        if composited is None:
            seen["lost"] += 1
            return
        differing = np.any(composited != full, axis=2)
        seen["differing"].append(int(differing.sum()))
        assert differing.sum() <= MAX_DIFFERING_PIXELS
        answer, reference = _receptor(composited, camera), _receptor(full, camera)
        if not np.any(differing & (_near_red(composited) | _near_red(full))):
            assert answer[:2] == reference[:2] and np.array_equal(answer[2], reference[2])
        else:  # an edge pixel of a red cube: the same cube, far within the receptor's error
            seen["near_red"] += 1
            assert answer[0] == reference[0] and abs(answer[1] - reference[1]) < 1e-4  # 0.1 mm
            assert np.abs(answer[2][:3, 3] - reference[2][:3, 3]).max() < 1e-4
            assert np.abs(answer[2][:3, :3] - reference[2][:3, :3]).max() < 2e-3  # 0.1 degree
        seen["found"] += answer[0]
        cube = cells[0].cube_pose(0)
        seen["in_air"] += cube is not None and cube[0][2] > 0.2

    _pick_and_carry_away(Twins(cells, check))
    sizes = sorted(c.size_m for c in cells[0].cubes)
    assert sizes[0] == 0.03 and sizes[-1] == 0.06
    assert cells[0].cubes[0].grasp_s is not None
    assert np.ptp([c.belt_speed for c in cells]) == 0.0
    for i in range(len(cells[0].cubes)):  # the cameras changed nothing in the physics
        poses = [c.cube_pose(i) for c in cells]
        assert poses[0] is None or np.array_equal(poses[0][0], poses[1][0])
    assert seen["lost"] > 0 and seen["found"] >= 8 and seen["in_air"] > 0
    assert seen["near_red"] <= 0.03 * seen["frames"]
    composited = cells[0].camera.stats()
    assert composited["render"] == "composited"
    assert composited["full_frames"] <= 0.05 * composited["frames"]
    print(
        f"{camera['width']}x{camera['height']}: {seen['frames']} frames, "
        f"{sum(x > 0 for x in seen['differing'])} with differing pixels "
        f"({sum(seen['differing'])} in all, at most {max(seen['differing'])}), "
        f"{seen['near_red']} near a red cube; {composited['full_frames']} rendered in full"
    )


def test_the_belt_is_composited_by_rows_for_the_default_camera_else_by_pixels(make_cell):
    quiet = Scenario.model_validate({"duration_s": 0.001})
    default = make_cell(quiet)
    second = make_cell(quiet, CellConfig.model_validate({"camera": {"pose": SECOND_POSE}}))
    assert default.camera._compositor.picture.by_rows
    assert not second.camera._compositor.picture.by_rows


def test_a_slat_edge_on_a_row_renders_the_frame_in_full(make_cell) -> None:
    cell = make_cell(Scenario.model_validate({"duration_s": 0.001}))
    picture = cell.camera._compositor.picture
    row = len(picture._mid) // 2
    belt = cell.belt
    first_edge = float(np.min(belt.slat_offsets())) - belt.pitch / 2
    for off_px, full in ((0.0, True), (0.1 * TIE_PX, True), (3 * TIE_PX, False)):
        per_px = abs(picture._mid[row + 1] - picture._mid[row])
        belt.travel = (
            picture._mid[row] + off_px * per_px - first_edge
        ) % belt.pitch + 2 * belt.pitch
        before = cell.camera.stats()["full_frames"]
        frame = cell.camera.frame()
        assert cell.camera.stats()["full_frames"] - before == int(full)
        assert np.array_equal(frame, cell.camera.full_frame())


def test_windows_hold_every_foreground_pixel_whatever_the_arm_does(make_cell) -> None:
    """Random arm poses, some with links across the camera's near plane or behind it."""
    cell = make_cell(Scenario.model_validate({"duration_s": 0.001}))
    compositor = cell.camera._compositor
    foreground, m = compositor.foreground, compositor.m
    rng = np.random.default_rng(7)
    home = np.array(cell.config.arm.home_q)
    across_near_plane = 0
    for trial in range(40):
        q = home + rng.normal(0.0, 0.5 if trial % 2 else 1.2, 6)
        for joint, angle in zip(cell.arm.joints, q, strict=True):
            p.resetJointState(cell.arm.body, joint, float(angle), physicsClientId=cell.client)
        ((_, _, depth),) = foreground.draw([(0, 0, m.width, m.height)])
        drawn = depth < 1.0
        covered = np.zeros_like(drawn)
        for u0, v0, u1, v1 in foreground.windows():
            covered[v0:v1, u0:u1] = True
        assert not np.any(drawn & ~covered), trial
        tcp_depth = -m.to_eye(cell.tcp_pose()[0])[2]
        across_near_plane += bool(drawn.any()) and tcp_depth < 3 * m.near
    assert across_near_plane >= 1  # the gripper right at the lens, and still covered


def test_merge_windows_joins_overlapping_and_nearby_windows() -> None:
    assert merge_windows([(0, 0, 10, 10), (5, 5, 20, 20)]) == [(0, 0, 20, 20)]
    far = [(0, 0, 10, 10), (500, 400, 520, 420)]
    assert merge_windows(far) == far
    assert merge_windows([(0, 0, 50, 50), (60, 0, 110, 50)]) == [(0, 0, 110, 50)]


@pytest.mark.parametrize(
    ("pose", "reason"),
    [
        ({"xyz": (0.60, 0.40, 0.55), "rpy": (math.pi, -0.6, math.pi / 2)}, "beyond the belt's end"),
        ({"xyz": (-0.25, 0.60, 0.55), "rpy": (math.pi + 0.5, 0.0, math.pi / 2)}, "beside the belt"),
        ({"xyz": (-0.25, 0.40, 0.13), "rpy": (math.pi, 0.0, math.pi / 2)}, "near plane"),
    ],
)
def test_a_pose_that_could_see_a_slat_side_renders_in_full_and_says_so_once(
    make_cell, pose, reason
) -> None:
    config = CellConfig.model_validate({"camera": {"pose": pose, "width": 64, "height": 48}})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cell = make_cell(Scenario.model_validate({"duration_s": 0.001}), config)
        for _ in range(3):
            cell.step()
            cell.read_camera()
    messages = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert len(messages) == 1 and reason in messages[0]
    stats = cell.summary()["camera"]
    assert stats["render"] == "full" and reason in stats["why_full"]
    assert stats["full_frames"] == stats["frames"] == 3


def test_the_default_pose_is_valid_for_compositing(make_cell) -> None:
    cell = make_cell(Scenario.model_validate({"duration_s": 0.001}))
    assert compositing_problem(cell.config.belt, cell.camera.projection) is None
    assert cell.summary()["camera"]["render"] == "composited"


CONTAINER_VIEW = {"xyz": (0.30, 0.40, 0.75), "rpy": (math.pi, 0.45, math.pi / 2)}
"""Above the belt's downstream end, tilted 26 degrees toward the container: the container,
the belt's end (where slats leave and come back) and the arm's base are in view."""


def _in_lockstep(
    cells: list[ConveyorCell], ticks: int, before: Any = None
) -> tuple[list[int], int]:
    """Step the composited and the full cell together for `ticks` ms (calling `before(tick)`
    first, if given), comparing their frames every 40 ms: the pixels that differ in each
    frame, and the red pixels seen in all."""
    differing, red = [], 0
    for tick in range(ticks):
        if before is not None:
            before(tick)
        for cell in cells:
            cell.step()
        if tick % 40 == 0:
            composited, full = (cell.camera.frame() for cell in cells)
            differing.append(int(np.any(composited != full, axis=2).sum()))
            red += int(RedRange().mask(full).sum() // 255)
    return differing, red


def _container_view_twins(make_cell) -> list[ConveyorCell]:
    """A compositing cell and a full-render one, 333 x 250 from `CONTAINER_VIEW`, with one
    red 5 cm cube."""
    camera = {"width": 333, "height": 250, "pose": CONTAINER_VIEW}
    scenario = Scenario.model_validate(
        {"duration_s": 0.001, "cubes": {"sizes_m": (0.05,), "colors": (RED,)}}
    )
    return [
        make_cell(scenario, CellConfig.model_validate({"camera": {**camera, "render": mode}}))
        for mode in ("composited", "full")
    ]


def test_a_cube_falling_into_the_container_on_a_stopping_belt_odd_image_size(make_cell):
    """A pose that sees the container, an image of 333 x 250, a cube dropped into the
    container from above (in the air, then behind its walls), the belt stopping."""
    cells = _container_view_twins(make_cell)
    assert cells[0].camera.render_mode == "composited"
    speeds = [*np.linspace(0.08, 0.0, 200), *[0.0] * 600, *np.linspace(0.0, 0.06, 300)]
    for cell in cells:
        cell.speed = SpeedSchedule(list(speeds))
        for _ in range(100):
            cell.step()
        body = cell.scorer.body_of(0)
        p.resetBasePositionAndOrientation(  # 0.25 m above the container's floor
            body,
            (0.30, -0.12, 0.25),
            p.getQuaternionFromEuler((0.3, 0.2, 0.5)),
            physicsClientId=cell.client,
        )
    differing, cube_pixels = _in_lockstep(cells, 1400)
    assert max(differing) <= MAX_DIFFERING_PIXELS
    assert cube_pixels > 0  # the cube was in view
    assert cells[0].camera._compositor.picture.belt_pixels > 10_000  # and the belt
    assert cells[0].cubes[0].outcome == "binned"  # it came to rest in the container
    assert cells[0].belt.travel == cells[1].belt.travel


def test_the_side_view_is_composited_close_to_the_whole_render(make_cell) -> None:
    scenario = Scenario.model_validate({"cubes": {"spacing_m": (0.15, 0.2)}})
    cells = [
        make_cell(scenario, CellConfig.model_validate({"camera": {"render": mode}}))
        for mode in ("composited", "full")
    ]
    rng = np.random.default_rng(1)
    home = np.array(cells[0].config.arm.home_q)
    previous = None
    for _ in range(4):
        q = home + rng.normal(0.0, 0.3, 6)
        views = []
        for cell in cells:
            for _ in range(700):
                cell.step()
            for joint, angle in zip(cell.arm.joints, q, strict=True):
                p.resetJointState(cell.arm.body, joint, float(angle), physicsClientId=cell.client)
            views.append(cell.render_side_view(240, 180))
        assert views[0].shape == (180, 240, 3)
        assert np.any(views[0] != views[1], axis=2).mean() < 0.01  # for a person's eyes
        if previous is not None:
            assert not np.array_equal(previous, views[0])  # the belt, cubes and arm move
        previous = views[0]


def test_with_a_gui_window_frames_are_whole_and_the_drawn_slats_follow_every_step(make_cell):
    """What ConveyorCell(gui=True) sets up, in a headless client: the camera renders in
    full (saying why, once) and the box carrier's drawn slats are placed at every step."""
    from redcube.plant.belt import Belt
    from redcube.plant.camera import Camera

    cell = make_cell(Scenario.model_validate({"duration_s": 0.001}))
    camera = Camera(cell.client, cell.config.camera, cell.scenario.camera, np.random.default_rng(0))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        camera.composite(cell.belt, cell.config.container, cell._background, cell._hidden, gui=True)
    assert camera.render_mode == "full" and "GUI" in camera.why_full
    assert len([w for w in caught if "GUI" in str(w.message)]) == 1
    belt = Belt(cell.client, cell.config.belt, follow_slats=True)
    belt.set_speed(0.1)
    for _ in range(30):
        belt.advance(0.001)
        drawn = [belt.along(centre) for centre, _ in belt.drawn_slats()]
        assert np.allclose(drawn, np.sort(belt.slat_offsets()), atol=1e-9)


PANDA = {
    "urdf_path": "pybullet_data:franka_panda/panda.urdf",
    "joint_names": tuple(f"panda_joint{i}" for i in range(1, 8)),
    "finger_joint_names": ("panda_finger_joint1", "panda_finger_joint2"),
    "tcp_frame": "panda_grasptarget",
    "gear_ratios": (100.0,) * 7,
    "home_q": (1.795, -0.4306, -0.0947, -2.542, -0.0461, 2.1127, -0.6235),
    "inertia": "shapes",
}
"""pybullet_data's Franka Panda, whose links are drawn as meshes (Wavefront OBJ files)."""


def test_an_arm_drawn_with_meshes_is_windowed_and_its_windows_hold_every_pixel(make_cell):
    """A mesh's windows come from its file's vertices: random poses of the Panda, every
    pixel its links cover lies in a window; the frames are the full render's."""
    from redcube.plant.config import ArmConfig

    cell = make_cell(
        Scenario.model_validate({"duration_s": 0.001}),
        CellConfig(arm=ArmConfig(**PANDA)),
    )
    compositor = cell.camera._compositor
    foreground, m = compositor.foreground, compositor.m
    assert not foreground._shapes_of(cell.arm.body).whole
    at_home = sum((u1 - u0) * (v1 - v0) for u0, v0, u1, v1 in foreground.windows())
    assert at_home < 0.05 * m.width * m.height  # the arm at home, beside the view: little drawn
    rng = np.random.default_rng(11)
    home = np.array(PANDA["home_q"])
    seen = 0
    for trial in range(24):
        q = home + rng.normal(0.0, 0.8, 7)
        if trial % 3:  # the gripper somewhere over the belt in the camera's view
            target = rng.uniform((-0.55, 0.30, 0.14), (-0.10, 0.50, 0.45))
            q = p.calculateInverseKinematics(
                cell.arm.body, cell.arm.tcp_link, target.tolist(), physicsClientId=cell.client
            )[:7]
        for joint, angle in zip(cell.arm.joints, q, strict=True):
            p.resetJointState(cell.arm.body, joint, float(angle), physicsClientId=cell.client)
        ((_, _, depth),) = foreground.draw([(0, 0, m.width, m.height)])
        drawn = depth < 1.0
        covered = np.zeros_like(drawn)
        windows = foreground.windows()
        for u0, v0, u1, v1 in windows:
            covered[v0:v1, u0:u1] = True
        assert not np.any(drawn & ~covered), trial
        seen += bool(drawn.any())
        frame = cell.camera.frame()
        differing = np.count_nonzero(np.any(frame != cell.camera.full_frame(), axis=2))
        assert differing <= MAX_DIFFERING_PIXELS, trial
    assert seen >= 8  # the arm in view in a third of the poses at least


def test_mesh_bounds_read_obj_and_both_kinds_of_stl(tmp_path) -> None:
    from redcube.plant.compositing import mesh_bounds

    obj = tmp_path / "a.obj"
    obj.write_text("# a mesh\nv 0 0 0\nv 1 -2 0.5\nvn 0 0 1\nvt 0 0\nv -1 0 3\nf 1 2 3\n")
    assert [b.tolist() for b in mesh_bounds(str(obj))] == [[-1, -2, 0], [1, 0, 3]]
    ascii_stl = tmp_path / "a.stl"
    ascii_stl.write_text(
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\n"
        "vertex 0 -3 1\nendloop\nendfacet\nendsolid t\n"
    )
    assert [b.tolist() for b in mesh_bounds(str(ascii_stl))] == [[0, -3, 0], [2, 0, 1]]
    triangle = np.array([[0, 0, 1], [0, 0, 0], [4, 0, 0], [0, 5, -1]], "<f4").tobytes()
    binary = tmp_path / "b.stl"
    binary.write_bytes(b"\0" * 80 + (1).to_bytes(4, "little") + triangle + b"\0\0")
    assert [b.tolist() for b in mesh_bounds(str(binary))] == [[0, 0, -1], [4, 5, 0]]
    dae = tmp_path / "c.dae"
    dae.write_text("<COLLADA/>")
    assert mesh_bounds(str(dae)) is None  # unknown: the shape is drawn in any window
    assert mesh_bounds(str(tmp_path / "missing.obj")) is None


ARM_OVER_BELT = (1.9767, -1.4613, 1.8507, -1.9602, -1.5708, 0.4059)
"""Joint angles putting the TCP over the belt in the middle of the camera's view, pointing
down, its wrist 0.2 m under the lens."""


def test_bodies_that_hold_still_are_drawn_once_and_the_frames_stay_exact(make_cell) -> None:
    """The arm goes over the belt and holds still there while cubes ride under it and past
    it; one of its links changes colour while it holds; then it moves away. The still arm's
    pixels are taken from an earlier frame (the cache is used), and every frame is still
    the full render's."""
    scenario = Scenario.model_validate(
        {
            "seed": 5,
            "duration_s": 4.0,
            "cubes": {"sizes_m": (0.06, 0.03), "spacing_m": (0.09, 0.09), "colors": (RED,)},
        }
    )
    cells = [
        make_cell(scenario, CellConfig.model_validate({"camera": {"render": mode}}))
        for mode in ("composited", "full")
    ]
    compositor = cells[0].camera._compositor

    def events(tick: int) -> None:
        if tick == 1800:  # a colour change of a still body is drawn at once
            for cell in cells:
                p.changeVisualShape(
                    cell.arm.body, 6, rgbaColor=(0.9, 0.6, 0.1, 1.0), physicsClientId=cell.client
                )
        if tick == 2400:
            for cell in cells:
                arm = cell.arm
                cell.apply_effector(
                    (np.array(cell.config.arm.home_q) - arm.q_cmd) * arm.gear, arm.max_opening
                )

    for cell in cells:
        arm = cell.arm
        cell.apply_effector((np.array(ARM_OVER_BELT) - arm.q_cmd) * arm.gear, arm.max_opening)
    differing, cube_pixels = _in_lockstep(cells, 3000, events)
    assert max(differing) <= MAX_DIFFERING_PIXELS
    assert cube_pixels > 0  # cubes rode through the view
    assert compositor.still_reused >= 20  # the still arm was drawn once, not every frame


def test_a_still_cube_while_the_arm_of_two_coloured_links_moves(make_cell) -> None:
    """A cube at rest in the container (still) while the arm, whose shoulder links have
    shapes of two colours, swings across the view: every frame is the full render's, and
    the arm's colours read back as they were (PyBullet can read back a colour given to one
    shape of a link as all its shapes': a link of two colours is never hidden)."""
    cells = _container_view_twins(make_cell)

    def colours(cell: ConveyorCell) -> list[tuple[float, ...]]:
        data = p.getVisualShapeData(cell.arm.body, physicsClientId=cell.client)
        return [tuple(shape[7]) for shape in data]

    before = colours(cells[0])
    assert len({c for c in before}) > 1  # the arm has shapes of more than one colour
    for cell in cells:
        for _ in range(100):
            cell.step()
        p.resetBasePositionAndOrientation(
            cell.scorer.body_of(0), (0.35, -0.15, 0.05), (0, 0, 0, 1), physicsClientId=cell.client
        )
        for _ in range(600):  # the cube comes to rest in the container
            cell.step()
        arm = cell.arm
        swing = np.array(arm.cfg.home_q) + np.array([-1.0, 0.3, -0.4, 0.0, 0.0, 0.0])
        cell.apply_effector((swing - arm.q_cmd) * arm.gear, arm.max_opening)
    differing, _ = _in_lockstep(cells, 1500)
    assert max(differing) <= MAX_DIFFERING_PIXELS
    assert colours(cells[0]) == before
    assert cells[0].cubes[0].outcome == "binned"
