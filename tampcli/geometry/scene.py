"""The scene: what a world is built from. Immutable, file-independent, no physics client.

`scene_file.load_scene` reads one from docs/scene-format.md's JSON and fills in every default,
so what is here is complete: world.py builds from it without looking anything else up except
the URDF's own joints. Names are lower case, as PDDL objects are.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..lang.model import Loc, loc_field
from .poses import Pose
from .robots import GripperSpec

Rgba = tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class Box:
    size: tuple[float, float, float]          # full extents along the body's x, y, z (m)

    @property
    def height(self) -> float:
        return self.size[2]


@dataclass(frozen=True, slots=True)
class Cylinder:
    radius: float
    height: float                              # along the body's z axis, centred on its origin


@dataclass(frozen=True, slots=True)
class UrdfShape:
    path: str                                  # resolved, absolute
    scale: float = 1.0


Shape = Box | Cylinder | UrdfShape


@dataclass(frozen=True, slots=True)
class Body:
    name: str
    shape: Shape
    pose: Pose                                 # of the shape's centre (box, cylinder) or the URDF's base
    movable: bool = False
    mass: float = 0.0                          # kg; 0 for fixed bodies
    color: Rgba | None = None
    loc: Loc | None = loc_field()
    keep_upright: float | None = None          # rad: the largest tilt while carried (upright.py); None: any


@dataclass(frozen=True, slots=True)
class Surface:
    """A horizontal rectangle objects are placed on; a region is a part of a surface."""
    name: str
    body: str                                  # the body it lies on; a movable one carries it along
    pose: Pose                                 # world frame: centre of the rectangle, z up
    size: tuple[float, float]                  # extents along the pose's x and y (m)
    within: str | None = None                  # a region: the surface it is part of
    loc: Loc | None = loc_field()

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether a world point (x, y) lies inside, `margin` metres in from the border."""
        lx, ly, _ = self.pose.inverse().apply((x, y, self.pose.position[2]))
        return abs(lx) <= self.size[0] / 2 - margin and abs(ly) <= self.size[1] / 2 - margin


@dataclass(frozen=True, slots=True)
class RobotSpec:
    name: str
    urdf: str                                  # resolved, absolute
    base: Pose
    joints: tuple[str, ...] | None             # planning joints; None: every non-fixed joint not a finger
    end_effector: str | None                   # None: the last link
    tool: Pose                                 # tool frame in the end-effector link, z the approach axis
    gripper: GripperSpec
    start: tuple[float, ...] | None            # one value per planning joint; None: home, else zeros
    start_named: tuple[tuple[str, float], ...] = ()   # or by joint name; a non-planning joint is held there
    home: tuple[float, ...] | None = None
    max_velocity: tuple[float, ...] | float | None = None       # None: by joint name below, else the URDF's
    max_acceleration: tuple[float, ...] | float | None = None   # None: by joint name below, else 2 x velocity
    known_velocity: tuple[tuple[str, float], ...] = ()          # a preset's limits, by joint name
    known_acceleration: tuple[tuple[str, float], ...] = ()
    self_collision: bool = True
    loc: Loc | None = loc_field()
    locs: dict[str, Loc] = field(default_factory=dict, compare=False, hash=False, repr=False)

    def loc_of(self, key: str) -> Loc | None:
        """Where a field was written ("start[2]", "joints"), falling back to its parent, then the robot."""
        while key:
            if key in self.locs:
                return self.locs[key]
            key = key.rpartition("[")[0] if key.endswith("]") else key.rpartition(".")[0]
        return self.loc


@dataclass(frozen=True, slots=True)
class Scene:
    name: str
    robots: tuple[RobotSpec, ...]              # one or more, each with its own name; the first is `robot`
    fixed: tuple[Body, ...] = ()
    movable: tuple[Body, ...] = ()
    surfaces: tuple[Surface, ...] = ()
    regions: tuple[Surface, ...] = ()
    path: str | None = field(default=None, compare=False)
    source: str | None = field(default=None, compare=False, repr=False)   # the file's text, for error lines

    @property
    def robot(self) -> RobotSpec:
        """The first robot: the only one of a one-robot scene."""
        return self.robots[0]

    def robot_named(self, name: str) -> RobotSpec:
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(name)

    @property
    def bodies(self) -> tuple[Body, ...]:
        return self.fixed + self.movable

    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)

    def place(self, name: str) -> Surface:
        """A surface or region by name."""
        for s in self.surfaces + self.regions:
            if s.name == name:
                return s
        raise KeyError(name)

    def names(self) -> dict[str, str]:
        """Every name the problem file may use -> what it is (robot, fixed, movable, surface, region)."""
        out = {r.name: "robot" for r in self.robots}
        out.update((b.name, "fixed") for b in self.fixed)
        out.update((b.name, "movable") for b in self.movable)
        out.update((s.name, "surface") for s in self.surfaces)
        out.update((r.name, "region") for r in self.regions)
        return out
