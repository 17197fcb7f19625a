"""Reading a scene file (docs/scene-format.md) into a Scene, every mistake a located error.

Errors are collected, not raised one at a time: a file with three bad fields gets three
`file:line:col: error:` lines, each naming the field, as PDDL files do.
"""
from __future__ import annotations

import os
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

from ..lang.errors import Reporter, SourceError, UsageError
from ..lang.model import Loc
from .jsonpos import KIND_WORDS, Fields, Node, checked_number, checked_numbers, parse_json
from .poses import Pose, quat_from_rpy, quat_rotate
from .robots import MODELS, GripperSpec, preset_for, pybullet_data_path, resolve_urdf
from .scene import Body, Box, Cylinder, RobotSpec, Scene, Surface, UrdfShape

FORMAT_VERSION = 1
NAME = re.compile(r"[a-z][a-z0-9_-]*")


# --------------------------------------------------------------------------- poses, shapes, names

def _pose(rep: Reporter, node: Node | None, what: str) -> Pose:
    """`[x, y, z]`, or `{"xyz": [...], "rpy": [...] | "rpy_deg": [...] | "quat": [x, y, z, w]}`."""
    if node is None:
        return Pose()
    if node.kind == "array":
        xyz = checked_numbers(rep, node, what, 3)
        return Pose.translation(*xyz) if xyz else Pose()
    if node.kind != "object":
        rep.error(node.loc, f"{what} must be [x, y, z] or an object with 'xyz' and 'rpy', 'rpy_deg' or 'quat'")
        return Pose()
    f = Fields(node, what, rep, ("xyz", "rpy", "rpy_deg", "quat"))
    xyz = f.numbers("xyz", 3) or (0.0, 0.0, 0.0)
    given = [k for k in ("rpy", "rpy_deg", "quat") if k in f]
    if len(given) > 1:
        rep.error(f.key_loc(given[1]), f"{what} gives both {given[0]!r} and {given[1]!r}", expected="one rotation")
        return Pose.translation(*xyz)
    if "quat" in f:
        q = f.numbers("quat", 4)
        if q is None:
            return Pose.translation(*xyz)
        if math.sqrt(sum(c * c for c in q)) < 1e-9:
            rep.error(f.loc("quat"), f"field 'quat' of {what} is zero, not a rotation")
            return Pose.translation(*xyz)
        return Pose.of(xyz, q)
    rpy = f.numbers("rpy", 3)
    if rpy is None and "rpy_deg" in f:
        deg = f.numbers("rpy_deg", 3)
        rpy = tuple(math.radians(d) for d in deg) if deg else None
    return Pose(xyz, quat_from_rpy(*rpy)) if rpy else Pose.translation(*xyz)


def _color(rep: Reporter, f: Fields, what: str):
    value = f.get("color", ("array",), "[r, g, b] or [r, g, b, a], each 0 to 1")
    if value is None:
        return None
    if len(value.value) not in (3, 4):
        rep.error(value.loc, f"field 'color' of {what} must have 3 or 4 numbers, not {len(value.value)}")
        return None
    c = checked_numbers(rep, value, f"field 'color' of {what}", minimum=0.0)
    if c is None:
        return None
    if any(x > 1 for x in c):
        rep.error(value.loc, f"field 'color' of {what} must have components from 0 to 1")
    return c if len(c) == 4 else (*c, 1.0)


SHAPE_KEYS = ("box", "cylinder", "urdf")


def _shape(rep: Reporter, f: Fields, what: str, files: UrdfFiles, allow_urdf: bool):
    given = [k for k in SHAPE_KEYS if k in f]
    allowed = SHAPE_KEYS if allow_urdf else SHAPE_KEYS[:2]
    if not given:
        rep.error(f.node.loc, f"{what} has no shape", expected=" or ".join(repr(k) for k in allowed))
        return None
    if len(given) > 1:
        rep.error(f.key_loc(given[1]), f"{what} has two shapes, {given[0]!r} and {given[1]!r}", expected="one")
        return None
    key = given[0]
    if key == "box":
        size = f.numbers("box", 3, positive=True)
        return Box(size) if size else None
    if key == "cylinder":
        node = f.get("cylinder", ("object",), '{"radius": r, "height": h}')
        if node is None:
            return None
        c = Fields(node, f"the cylinder of {what}", rep, ("radius", "height"))
        r, h = c.number("radius", required=True, positive=True), c.number("height", required=True, positive=True)
        return Cylinder(r, h) if r and h else None
    if not allow_urdf:
        rep.error(f.loc("urdf"), f"the shape of {what} must be a box or a cylinder, not a URDF",
                  hint="grasps and placements are computed from a box's or cylinder's dimensions")
        return None
    name = f.string("urdf")
    if name is None:
        return None
    path = _find_urdf(rep, f, name, what, files)
    if path is None:
        return None
    return UrdfShape(str(path), f.number("scale", 1.0, positive=True))


@dataclass(frozen=True)
class UrdfFiles:
    """Where a scene's URDF names lead: its folder (None: it has none) and pybullet_data. The
    scene a run file attaches is data from elsewhere: its names may lead nowhere outside those
    two folders (no absolute path, no '..'), so a run cannot make tamp open /etc/... or /proc/...."""
    folder: Path | None = None
    attached: bool = False

    def refusal(self, name: str) -> str | None:
        if not self.attached:
            return None
        if os.path.isabs(name) or name.startswith("~"):
            return f"the URDF {name!r} is an absolute path: an attached scene may only name files in its folder or in pybullet_data"
        if ".." in Path(name).parts:
            return f"the URDF {name!r} climbs out of the scene's folder: an attached scene may only name files in its folder or in pybullet_data"
        return None

    def find(self, name: str) -> Path | None:
        path = resolve_urdf(name, self.folder)
        if path is None or not self.attached:
            return path
        roots = [r.resolve() for r in (self.folder, pybullet_data_path()) if r is not None]
        return path if any(path.is_relative_to(r) for r in roots) else None   # a link out of them


def _find_urdf(rep: Reporter, f: Fields, name: str, what: str, files: UrdfFiles) -> Path | None:
    """The URDF file `name` of `what`, or None after a located error."""
    refusal = files.refusal(name)
    if refusal is not None:
        rep.error(f.loc("urdf"), refusal)
        return None
    path = files.find(name)
    if path is not None:
        return path
    data = pybullet_data_path()
    if data is None:
        # it may well be one of pybullet_data's robots: what is missing is the robot extra
        from ..lang.errors import UnsupportedError
        raise UnsupportedError(f"the URDF {name!r} of {what} is not beside the scene, and pybullet_data, "
                               f"where it may be, comes with the robot extra: pip install 'tamp[robot]'")
    places = ([] if files.attached else ["an absolute path"]) + (
        [f"the scene's folder {files.folder}"] if files.folder else [])
    rep.error(f.loc("urdf"), f"no URDF file {name!r}",
              hint="looked for " + ", ".join([*places, f"pybullet_data ({data})"]))
    return None


class _Names:
    """One namespace for the problem file's objects; a surface may share its body's name."""

    def __init__(self, rep: Reporter):
        self.rep, self.seen, self.failed = rep, {}, set()

    def fail(self, name: str | None) -> None:
        """An entry that had an error: what refers to it is not reported again."""
        if name:
            self.failed.add(name)

    def take(self, node: Node | None, what: str, kind: str, may_share: str | None = None) -> str | None:
        if node is None:
            return None
        if node.kind != "string":
            self.rep.error(node.loc, f"the name of {what} must be a string, not {KIND_WORDS[node.kind]}")
            return None
        name = node.value.lower()
        if not NAME.fullmatch(name):
            self.rep.error(node.loc, f"{node.value!r} is not a usable name",
                           expected="a letter, then letters, digits, '-' or '_' (a PDDL object name)")
            return None
        earlier = self.seen.get(name)
        if earlier is not None and not (kind == "surface" and may_share == name and earlier[0] == "fixed"):
            self.rep.error(node.loc, f"the name {name!r} is already used", hint=f"first used at {earlier[1]}")
            return None
        if earlier is None or kind != "surface":
            self.seen[name] = (kind, node.loc)
        return name


# --------------------------------------------------------------------------- the sections

def _label(node: Node, kind: str, fallback: str) -> str:
    """How messages name an entry: by its name when it has one ("fixed body 'table'")."""
    name = node.value.get("name")
    return f"{kind} {name.value.lower()!r}" if name is not None and name.kind == "string" else fallback


def _items(rep: Reporter, top: Fields, key: str) -> list[Node]:
    node = top.get(key, ("array",), "an array of objects")
    if node is None:
        return []
    out = []
    for i, item in enumerate(node.value):
        if item.kind != "object":
            rep.error(item.loc, f"{key}[{i}] must be an object, not {KIND_WORDS[item.kind]}")
        else:
            out.append(item)
    return out


ROBOT_FIELDS = ("name", "urdf", "model", "base", "start", "joints", "end_effector", "tool", "gripper",
                "max_velocity", "max_acceleration", "self_collision")
GRIPPER_FIELDS = ("joints", "open", "max_opening", "depth", "side_clearance", "pad_offset", "force", "palm", "pad_width")


def _strings(rep: Reporter, node: Node, what: str, locs: dict, key: str) -> tuple[str, ...] | None:
    out = []
    for i, item in enumerate(node.value):
        if item.kind != "string":
            rep.error(item.loc, f"item {i + 1} of {what} must be a joint name (a string)")
            return None
        locs[f"{key}[{i}]"] = item.loc
        out.append(item.value)
    return tuple(out)


def _check_pad_offset(rep: Reporter, g: Fields, gripper: GripperSpec) -> None:
    """A pad offset says where the fingers close: there must be fingers, and it must leave them
    room to close (an offset at or past the open value would keep them open on any object)."""
    if not gripper.joints:
        rep.error(g.loc("pad_offset"), f"{g.what} has no finger joints, so no pads to offset",
                  expected="'joints' given, or no 'pad_offset'")
    elif gripper.pad_offset >= min(gripper.open):
        rep.error(g.loc("pad_offset"), f"field 'pad_offset' of {g.what} is {gripper.pad_offset:g} m, "
                                       f"not less than the fingers' open value {min(gripper.open):g}: "
                                       "the fingers would never close on anything")


def _robot_urdf(rep: Reporter, f: Fields, what: str, files: UrdfFiles) -> Path | None:
    """The robot's URDF, by file (`urdf`) or by the name of a preset (`model`)."""
    if "urdf" in f and "model" in f:
        rep.error(f.key_loc("model"), f"{what} gives both 'urdf' and 'model'", expected="one of them")
        return None
    if "model" in f:
        model = f.string("model")
        if model is None:
            return None
        if model.lower() not in MODELS:
            rep.error(f.loc("model"), f"{what} has the unknown model {model!r}",
                      expected=" or ".join(repr(m) for m in MODELS))
            return None
        path = files.find(MODELS[model.lower()])
        if path is None:
            return _find_urdf(rep, f, MODELS[model.lower()], what, files)   # says pybullet_data is missing
        return path
    urdf_name = f.string("urdf", required=True)
    return _find_urdf(rep, f, urdf_name, what, files) if urdf_name else None


def _limits(rep: Reporter, f: Fields, key: str, what: str):
    value = f.get(key, ("number", "array"), "a number (every joint) or an array (one per joint)")
    if value is None:
        return None
    if value.kind == "number":
        return checked_number(rep, value, f"field {key!r} of {what}", positive=True)
    return checked_numbers(rep, value, f"field {key!r} of {what}", positive=True)


def _robot(rep: Reporter, node: Node, names: _Names, files: UrdfFiles, what: str = "the robot",
           named: bool = False) -> RobotSpec | None:
    """One robot entry: `"robot"`'s (its name defaults to "robot") or one of `"robots"` (`named`:
    each must have its own)."""
    f = Fields(node, what, rep, ROBOT_FIELDS)
    locs = {k: f.loc(k) for k in node.value}
    if named:
        name = names.take(f.get("name", ("string",), "a name", required=True), what, "robot")
    else:
        name = names.take(node.value.get("name"), what, "robot") if "name" in f else names.take(
            Node("string", "robot", node.loc), what, "robot")
    urdf = _robot_urdf(rep, f, what, files)
    preset = preset_for(urdf) if urdf else None

    joints = None
    joints_node = f.get("joints", ("array",), "an array of joint names")
    if joints_node is not None:
        joints = _strings(rep, joints_node, f"field 'joints' of {what}", locs, "joints")
    elif preset:
        joints = preset.arm_joints

    start, start_named = None, ()
    start_node = f.get("start", ("array", "object"), "an array of joint values or an object joint -> value")
    if start_node is not None and start_node.kind == "array":
        start = checked_numbers(rep, start_node, f"field 'start' of {what}")
        for i, item in enumerate(start_node.value):
            locs[f"start[{i}]"] = item.loc
    elif start_node is not None:
        pairs = []
        for joint, value in start_node.value.items():
            locs[f"start.{joint}"] = start_node.key_locs[joint]
            if value.kind != "number":
                rep.error(value.loc, f"the start value of joint {joint!r} must be a number")
            else:
                pairs.append((joint, checked_number(rep, value, f"the start value of joint {joint!r}")))
        start_named = tuple(pairs)

    gripper = preset.gripper if preset and preset.gripper else GripperSpec()
    gripper_node = f.get("gripper", ("object", "null"), "an object or null")
    if gripper_node is not None and gripper_node.kind == "null":
        gripper = GripperSpec()
    elif gripper_node is not None:
        g = Fields(gripper_node, f"the gripper of {what}" if named else "the gripper", rep, GRIPPER_FIELDS)
        gj = g.get("joints", ("array",), "an array of joint names")
        g_joints = _strings(rep, gj, "field 'joints' of the gripper", locs, "gripper.joints") if gj else None
        g_open = g.numbers("open")
        for k in g.node.value:
            locs[f"gripper.{k}"] = g.loc(k)
        # the fields not given keep the preset's (its pad offset and force too)
        gripper = replace(
            gripper,
            joints=g_joints if g_joints is not None else gripper.joints,
            open=g_open if g_open is not None else (gripper.open if g_joints is None else (0.0,) * len(g_joints)),
            max_opening=g.number("max_opening", gripper.max_opening, positive=True),
            depth=g.number("depth", gripper.depth, minimum=0.0),
            side_clearance=g.number("side_clearance", gripper.side_clearance, minimum=0.0),
            pad_offset=g.number("pad_offset", gripper.pad_offset),
            force=g.number("force", gripper.force, positive=True),
            palm=g.number("palm", gripper.palm, minimum=0.0),
            pad_width=g.number("pad_width", gripper.pad_width, minimum=0.0))
        if len(gripper.open) != len(gripper.joints):
            rep.error(g.loc("open"), f"the gripper has {len(gripper.joints)} joints but "
                                     f"{len(gripper.open)} 'open' values")
        elif "pad_offset" in g and gripper.pad_offset is not None:
            _check_pad_offset(rep, g, gripper)

    tool = _pose(rep, node.value.get("tool"), f"field 'tool' of {what}") if "tool" in f else (
        preset.tool if preset else Pose())
    return RobotSpec(
        name=name or "robot",
        urdf=str(urdf) if urdf else "",
        base=_pose(rep, node.value.get("base"), f"field 'base' of {what}"),
        joints=joints,
        end_effector=f.string("end_effector", preset.end_effector if preset else None),
        tool=tool,
        gripper=gripper,
        start=start,
        start_named=start_named,
        home=preset.home if preset else None,
        max_velocity=_limits(rep, f, "max_velocity", what),
        max_acceleration=_limits(rep, f, "max_acceleration", what),
        known_velocity=tuple(zip(preset.arm_joints, preset.max_velocity or ())) if preset else (),
        known_acceleration=tuple(zip(preset.arm_joints, preset.max_acceleration)) if preset else (),
        self_collision=f.boolean("self_collision", True),
        loc=node.loc, locs=locs)


BODY_FIELDS = ("name", "box", "cylinder", "urdf", "scale", "pose", "color")
MOVABLE_FIELDS = ("name", "box", "cylinder", "urdf", "mass", "pose", "color", "keep_upright")


def _body(rep, node: Node, index: int, names: _Names, files: UrdfFiles, movable: bool) -> Body | None:
    section = "movable" if movable else "fixed"
    what = _label(node, f"{section} body", f"{section}[{index}]")
    f = Fields(node, what, rep, MOVABLE_FIELDS if movable else BODY_FIELDS)
    name = names.take(f.get("name", ("string",), "a name", required=True), what, section)
    shape = _shape(rep, f, what, files, allow_urdf=not movable)
    mass = f.number("mass", 0.1, positive=True) if movable else 0.0
    pose = _pose(rep, node.value.get("pose"), f"the pose of {what}")
    color = _color(rep, f, what)
    upright = _keep_upright(rep, f, what) if movable else None
    if name is None or shape is None:
        return names.fail(name)
    return Body(name, shape, pose, movable, mass, color, loc=node.loc, keep_upright=upright)


def _keep_upright(rep: Reporter, f: Fields, what: str) -> float | None:
    """`keep_upright`: degrees from 0 to 180 (180 allows any tilt), read as radians."""
    degrees = f.number("keep_upright", minimum=0)
    if degrees is not None and degrees > 180:
        rep.error(f.loc("keep_upright"), f"field 'keep_upright' of {what} must be at most 180 degrees, not {degrees:g}",
                  expected="the largest tilt from upright while carried, in degrees from 0 to 180")
        return None
    return None if degrees is None else math.radians(degrees)


def _top_face(body: Body) -> tuple[Pose, tuple[float, float]] | None:
    """A box's or cylinder's upper face in the body frame (a cylinder: its inscribed square)."""
    if isinstance(body.shape, Box):
        sx, sy, sz = body.shape.size
        return Pose.translation(0, 0, sz / 2), (sx, sy)
    if isinstance(body.shape, Cylinder):
        side = body.shape.radius * math.sqrt(2)
        return Pose.translation(0, 0, body.shape.height / 2), (side, side)
    return None


SURFACE_FIELDS = ("name", "body", "pose", "size")
REGION_FIELDS = ("name", "surface", "center", "size")


def _surface(rep, node: Node, index: int, names: _Names, bodies: dict[str, Body]) -> Surface | None:
    what = _label(node, "surface", f"surfaces[{index}]")
    f = Fields(node, what, rep, SURFACE_FIELDS)
    name_node = f.get("name", ("string",), "a name", required=True)
    body_name = (f.string("body") or (name_node.value if name_node else "")).lower()
    name = names.take(name_node, what, "surface", may_share=body_name)
    body = bodies.get(body_name)
    if body_name in names.failed:
        return names.fail(name)     # its body's entry had an error, reported already
    if body is None:
        where = f.loc("body") if "body" in f else f.loc("name")
        rep.error(where, f"{what} is on {body_name!r}, which is not a body of the scene",
                  hint=f"bodies: {', '.join(sorted(bodies)) or 'none'}")
        return names.fail(name)
    face = _top_face(body)
    local = _pose(rep, node.value.get("pose"), f"the pose of {what}") if "pose" in f else (face[0] if face else None)
    size = f.numbers("size", 2, positive=True) or (face[1] if face else None)
    if local is None or size is None:
        if face is None:
            rep.error(node.loc, f"{what} is on the URDF body {body_name!r}: give its 'pose' (in the body's frame) "
                                "and 'size'", expected='"pose": {"xyz": [x, y, z]}, "size": [sx, sy]')
        return names.fail(name)
    world = body.pose * local       # a movable body's: at its start pose (placements.surface_at moves it)
    if quat_rotate(world.orientation, (0.0, 0.0, 1.0))[2] < 1 - 1e-6:
        rep.error(f.loc("pose") if "pose" in f else node.loc, f"{what} is not horizontal",
                  hint="a surface's z axis must point up in the world")
        return names.fail(name)
    return Surface(name, body.name, world, size, None, loc=node.loc) if name else None


def _region(rep, node: Node, index: int, names: _Names, surfaces: dict[str, Surface]) -> Surface | None:
    what = _label(node, "region", f"regions[{index}]")
    f = Fields(node, what, rep, REGION_FIELDS)
    name = names.take(f.get("name", ("string",), "a name", required=True), what, "region")
    surface_name = (f.string("surface", required=True) or "").lower()
    surface = surfaces.get(surface_name)
    if surface_name in names.failed:
        return None                 # its surface's entry had an error, reported already
    if surface is None and "surface" in f:
        rep.error(f.loc("surface"), f"{what} is on {surface_name!r}, which is not a surface of the scene",
                  hint=f"surfaces: {', '.join(sorted(surfaces)) or 'none'}")
    center = f.numbers("center", 2) or (0.0, 0.0)
    size = f.numbers("size", 2, required=True, positive=True)
    if surface is None or size is None or name is None:
        return None
    for axis in (0, 1):
        if abs(center[axis]) + size[axis] / 2 > surface.size[axis] / 2 + 1e-9:
            rep.error(f.loc("size"), f"{what} reaches past the edge of surface {surface.name!r}",
                      hint=f"the surface is {surface.size[0]:g} x {surface.size[1]:g} m, centred on its pose")
            return None
    pose = surface.pose * Pose.translation(center[0], center[1], 0.0)
    return Surface(name, surface.body, pose, size, surface.name, loc=node.loc)


TOP_FIELDS = ("version", "name", "robot", "robots", "fixed", "movable", "surfaces", "regions")


def _robots(rep: Reporter, top: Fields, names: _Names, files: UrdfFiles) -> tuple[RobotSpec, ...]:
    """`"robot": {...}` (one robot) or `"robots": [{...}, ...]` (each named), not both."""
    if "robot" in top and "robots" in top:
        rep.error(top.key_loc("robots"), "the scene gives both 'robot' and 'robots'",
                  expected="'robot' for one robot, or 'robots' for several")
        return ()
    if "robots" not in top:
        node = top.get("robot", ("object",), "an object", required=True)
        robot = _robot(rep, node, names, files) if node else None
        return (robot,) if robot else ()
    items = _items(rep, top, "robots")
    if not items and top.get("robots", ("array",), "an array of objects") is not None:
        rep.error(top.loc("robots"), "'robots' is empty", expected="at least one robot")
    robots = [_robot(rep, n, names, files, _label(n, "robot", f"robots[{i}]"), named=True)
              for i, n in enumerate(items)]
    return tuple(r for r in robots if r)


def parse_scene(text: str, file: str = "<string>", scene_dir: Path | None = None, attached: bool = False) -> Scene:
    """A Scene from scene-file text; every problem found is reported in one SourceError.
    `attached`: the text comes from a run file (UrdfFiles: its URDFs stay inside known folders)."""
    files = UrdfFiles(scene_dir, attached)
    root = parse_json(text, file)
    rep = Reporter(sources={file: text})
    if root.kind != "object":
        rep.error(root.loc, "a scene file must be a JSON object", expected='{"robot": {...}, "fixed": [...], ...}')
        rep.raise_if_errors()
    top = Fields(root, "the scene", rep, TOP_FIELDS)
    version = top.number("version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        rep.error(top.loc("version"), f"scene format version {version:g} is not supported",
                  expected=f"version {FORMAT_VERSION}")
    names = _Names(rep)
    robots = _robots(rep, top, names, files)
    fixed = [_body(rep, n, i, names, files, False) for i, n in enumerate(_items(rep, top, "fixed"))]
    movable = [_body(rep, n, i, names, files, True) for i, n in enumerate(_items(rep, top, "movable"))]
    bodies = {b.name: b for b in fixed + movable if b}
    surfaces = [_surface(rep, n, i, names, bodies) for i, n in enumerate(_items(rep, top, "surfaces"))]
    by_name = {s.name: s for s in surfaces if s}
    regions = [_region(rep, n, i, names, by_name) for i, n in enumerate(_items(rep, top, "regions"))]
    rep.raise_if_errors()
    return Scene(
        name=top.string("name", Path(file).stem if file != "<string>" else "scene"),
        robots=robots,
        fixed=tuple(b for b in fixed if b),
        movable=tuple(b for b in movable if b),
        surfaces=tuple(s for s in surfaces if s),
        regions=tuple(r for r in regions if r),
        path=None if file == "<string>" else file,
        source=text)


def load_scene(path: str | Path) -> Scene:
    from ..lang.parser import input_limit, read_capped

    path = Path(path)
    try:
        with open(path, "rb") as f:     # within the input cap, whatever the file is
            text = read_capped(f, str(path), input_limit()).decode("utf-8")
    except FileNotFoundError:
        raise UsageError(f"no scene file {path}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise UsageError(f"cannot read the scene file {path}: {e}") from None
    return parse_scene(text, str(path), path.parent)


def scene_error(scene: Scene, loc: Loc | None, message: str, *, expected=None, hint=None) -> SourceError:
    """A located error about a scene found after reading it (e.g. a joint the URDF lacks)."""
    rep = Reporter(sources={scene.path or "<string>": scene.source or ""})
    rep.error(loc, message, expected=expected, hint=hint)
    return SourceError(rep.diagnostics)
