"""The run-file layout: version, topics, JSON schemas, metadata and attachment names.

docs/run-format.md describes the same layout for people; keep the two in step (a test
compares the topics and schema names listed there with these).
"""
from __future__ import annotations

import json

FORMAT_VERSION = "1.1"       # major.minor: readers take any minor version of their major
FORMAT_MAJOR = 1

PROFILE = "tamp"             # not a well-known MCAP profile: docs/run-format.md says what it requires
MESSAGE_ENCODING = "json"
SCHEMA_ENCODING = "jsonschema"

PLAN_TOPIC = "/plan"
STATE_TOPIC = "/state"
LOG_TOPIC = "/log"

RUN_METADATA = "tamp.run"                # format_version, tamp_version, created, planner, cost ...
STATISTICS_METADATA = "tamp.statistics"  # the Plan's search statistics
METADATA_PREFIX = "tamp."                # every other record a caller passes: tamp.<key>

PDDL_MEDIA_TYPE = "text/x-pddl"
TEXT_MEDIA_TYPE = "text/plain"

SECOND = 1_000_000_000       # message times are nanoseconds on the run's own clock
CLOCK_ORIGIN = "clock_origin_ns"   # tamp.run key: the wall-clock moment (ns since 1970) of that clock's 0

_STRINGS = {"type": "array", "items": {"type": "string"}}
_NUMBERS = {"type": "array", "items": {"type": "number"}}
_TIME = {"type": "object", "title": "time",
         "properties": {"sec": {"type": "integer", "minimum": 0},
                        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}}

PLAN_STEP = {
    "title": "tamp.PlanStep",
    "description": "One step of the plan, in order; log_time = index seconds.",
    "type": "object",
    "properties": {
        "index": {"type": "integer", "minimum": 1, "description": "1 for the first step"},
        "action": {"type": "string", "description": "action name, lower case"},
        "args": {**_STRINGS, "description": "objects bound to the action's parameters, in order"},
        "cost": {"type": "number", "description": "what this step costs (1 in a task without a metric)"},
        "values": {"type": ["object", "null"],
                   "description": "continuous values bound to the step by streams (null for symbolic plans)"},
    },
    "required": ["index", "action", "args", "cost"],
}

STATE = {
    "title": "tamp.State",
    "description": "The state after a step (step 0: the initial state); log_time = step seconds.",
    "type": "object",
    "properties": {
        "step": {"type": "integer", "minimum": 0},
        "action": {"type": ["string", "null"], "description": "the step just applied, as '(name arg ...)'"},
        "facts": {**_STRINGS, "description": "every true fact, '(pred arg ...)', sorted"},
        "added": {**_STRINGS, "description": "facts that became true in this step"},
        "deleted": {**_STRINGS, "description": "facts that became false in this step"},
        "fluents": {"type": "object", "additionalProperties": {"type": "number"},
                    "description": "numeric fluents, '(f arg ...)' -> value"},
    },
    "required": ["step", "facts"],
}

_LEVELS = ["UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"]

LOG = {
    "title": "foxglove.Log",
    "description": "A log message",
    "type": "object",
    "properties": {
        "timestamp": {**_TIME, "description": "Timestamp of log message"},
        "level": {"title": "foxglove.LogLevel", "description": "Log level",
                  "oneOf": [{"title": name, "const": i} for i, name in enumerate(_LEVELS)]},
        "message": {"type": "string", "description": "Log message"},
        "name": {"type": "string", "description": "Process or node name"},
        "file": {"type": "string", "description": "Filename"},
        "line": {"type": "integer", "minimum": 0, "description": "Line number in the file"},
    },
    "required": ["timestamp", "level", "message", "name", "file", "line"],
}

LEVELS = {name.lower(): i for i, name in enumerate(_LEVELS)}
LEVELS["warn"] = LEVELS["warning"]

# topic -> schema: what a reader expects to find on each topic of a run file
CHANNELS = {PLAN_TOPIC: PLAN_STEP, STATE_TOPIC: STATE, LOG_TOPIC: LOG}


# ----------------------------------------------------------------------------- robot runs
# The motion of a robot plan (tampcli/record/robot.py writes it). Optional channels, so not in
# CHANNELS: a symbolic run has none of them. The foxglove.* schemas carry Foxglove's own titles
# and field names, which is what makes its 3D panel draw them; the tamp.* ones are ours.

TF_TOPIC = "/tf"
JOINT_STATES_TOPIC = "/joint_states"
SCENE_TOPIC = "/scene"
TRAJECTORY_TOPIC = "/trajectory"
ATTACHMENTS_TOPIC = "/attachments"
WORLD_FRAME = "world"        # the fixed frame every transform hangs from


def _object(title: str, description: str, properties: dict, required=None) -> dict:
    """A foxglove-style object schema: every field required unless said otherwise."""
    return {"title": title, "description": description, "type": "object", "properties": properties,
            "required": list(properties) if required is None else list(required)}


def _numbers_named(title: str, description: str, names: str) -> dict:
    return _object(title, description, {n: {"type": "number"} for n in names})


_VECTOR3 = _numbers_named("foxglove.Vector3", "A vector in 3D space", "xyz")
_QUATERNION = _numbers_named("foxglove.Quaternion", "A quaternion (x, y, z, w)", "xyzw")
_COLOR = _numbers_named("foxglove.Color", "A color in RGBA format, each 0 to 1", "rgba")
_POSE = _object("foxglove.Pose", "A position and orientation in 3D space",
                {"position": _VECTOR3, "orientation": _QUATERNION})
_DURATION = {"type": "object", "title": "duration",
             "properties": {"sec": {"type": "integer"},
                            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}}

FRAME_TRANSFORM = _object("foxglove.FrameTransform", "A transform between two reference frames in 3D space", {
    "timestamp": {**_TIME, "description": "Timestamp of transform"},
    "parent_frame_id": {"type": "string", "description": "Name of the parent frame"},
    "child_frame_id": {"type": "string", "description": "Name of the child frame"},
    "translation": {**_VECTOR3, "description": "Translation component of the transform"},
    "rotation": {**_QUATERNION, "description": "Rotation component of the transform"},
})

FRAME_TRANSFORMS = _object("foxglove.FrameTransforms", "An array of FrameTransform messages", {
    "transforms": {"type": "array", "items": FRAME_TRANSFORM, "description": "Array of transforms"},
})

CUBE_PRIMITIVE = _object("foxglove.CubePrimitive", "A primitive representing a cube or rectangular prism", {
    "pose": {**_POSE, "description": "Position of the center of the cube and orientation of the cube"},
    "size": {**_VECTOR3, "description": "Size of the cube along each axis"},
    "color": {**_COLOR, "description": "Color of the cube"},
})

CYLINDER_PRIMITIVE = _object("foxglove.CylinderPrimitive",
                             "A primitive representing a cylinder, elliptic cylinder, or truncated cone", {
    "pose": {**_POSE, "description": "Position of the center of the cylinder; the flat faces are perpendicular "
                                     "to its z axis"},
    "size": {**_VECTOR3, "description": "Size of the cylinder's bounding box"},
    "bottom_scale": {"type": "number", "description": "0-1, bottom face diameter / bounding box width"},
    "top_scale": {"type": "number", "description": "0-1, top face diameter / bounding box width"},
    "color": {**_COLOR, "description": "Color of the cylinder"},
})


MODEL_PRIMITIVE = _object("foxglove.ModelPrimitive",
                          "A primitive representing a 3D model file loaded from an external URL or embedded data", {
    "pose": {**_POSE, "description": "Origin of model relative to reference frame"},
    "scale": {**_VECTOR3, "description": "Scale factor to apply to the model along each axis"},
    "color": {**_COLOR, "description": "Solid color to use for the whole model if `override_color` is true."},
    "override_color": {"type": "boolean", "description": "Whether to use the color specified in `color` instead of "
                                                         "any materials embedded in the original model."},
    "url": {"type": "string", "description": "URL pointing to model file. One of `url` or `data` should be provided."},
    "media_type": {"type": "string", "description": "Media type of embedded model (e.g. `model/gltf-binary`). "
                                                    "Required if `data` is provided instead of `url`."},
    "data": {"type": "string", "contentEncoding": "base64",
             "description": "Embedded model. One of `url` or `data` should be provided."},
})


def _unused_primitives(title: str, description: str) -> dict:
    # Part of Foxglove's SceneEntity, always written empty by tamp: named, not spelled out.
    return {"type": "array", "items": {"title": title, "type": "object"}, "description": description}


SCENE_ENTITY = _object("foxglove.SceneEntity", "A visual element in a 3D scene", {
    "timestamp": {**_TIME, "description": "Timestamp of the entity"},
    "frame_id": {"type": "string", "description": "Frame of reference"},
    "id": {"type": "string", "description": "Identifier for the entity, unique on its topic"},
    "lifetime": {**_DURATION, "description": "How long the entity stays; zero: until replaced or deleted"},
    "frame_locked": {"type": "boolean",
                     "description": "Whether the entity follows frame_id as it moves (true) or keeps its place "
                                    "in the fixed frame (false)"},
    "metadata": {"type": "array", "description": "Additional key-value pairs",
                 "items": _object("foxglove.KeyValuePair", "A key with its associated value",
                                  {"key": {"type": "string"}, "value": {"type": "string"}})},
    "arrows": _unused_primitives("foxglove.ArrowPrimitive", "Arrow primitives"),
    "cubes": {"type": "array", "items": CUBE_PRIMITIVE, "description": "Cube primitives"},
    "spheres": _unused_primitives("foxglove.SpherePrimitive", "Sphere primitives"),
    "cylinders": {"type": "array", "items": CYLINDER_PRIMITIVE, "description": "Cylinder primitives"},
    "lines": _unused_primitives("foxglove.LinePrimitive", "Line primitives"),
    "triangles": _unused_primitives("foxglove.TriangleListPrimitive", "Triangle list primitives"),
    "texts": _unused_primitives("foxglove.TextPrimitive", "Text primitives"),
    "models": {"type": "array", "items": MODEL_PRIMITIVE, "description": "Model primitives"},
})

SCENE_ENTITY_DELETION = _object("foxglove.SceneEntityDeletion", "Command to remove previously published entities", {
    "timestamp": {**_TIME, "description": "Only matching entities earlier than this are deleted"},
    "type": {"title": "foxglove.SceneEntityDeletionType", "description": "Type of deletion action to perform",
             "oneOf": [{"title": "MATCHING_ID", "const": 0}, {"title": "ALL", "const": 1}]},
    "id": {"type": "string", "description": "Identifier which must match if type is MATCHING_ID"},
})

SCENE_UPDATE = _object("foxglove.SceneUpdate", "An update to the entities displayed in a 3D scene", {
    "deletions": {"type": "array", "items": SCENE_ENTITY_DELETION, "description": "Scene entities to delete"},
    "entities": {"type": "array", "items": SCENE_ENTITY, "description": "Scene entities to add or replace"},
})

# Foxglove's own schemas have no joint state that its panels read from JSON: ROS's
# sensor_msgs/JointState fields (name, position), under tamp's title.
JOINT_STATES = {
    "title": "tamp.JointStates",
    "description": "The robot's joint positions at one sampled moment; log_time = the moment.",
    "type": "object",
    "properties": {
        "timestamp": {**_TIME, "description": "the moment, on the run's clock"},
        "name": {**_STRINGS, "description": "joint names, URDF spelling"},
        "position": {**_NUMBERS, "description": "one per name: radians (revolute) or metres (prismatic)"},
        "step": {"type": ["integer", "null"], "description": "the plan step whose motion this is"},
        "holding": {"type": ["string", "null"], "description": "the object in the hand (several robots: "
                                                               "in the first robot's that holds one)"},
        "hands": {"type": "object", "additionalProperties": {"type": ["string", "null"]},
                  "description": "a scene of several robots: robot -> the object in its hand; each name is "
                                 "then '<robot>/<joint>'"},
    },
    "required": ["timestamp", "name", "position"],
}

_TAMP_POSE = {"type": "object", "description": "a pose, as plan values write them",
              "properties": {"xyz": _NUMBERS, "quat": _NUMBERS}, "required": ["xyz", "quat"]}

TRAJECTORY = {
    "title": "tamp.Trajectory",
    "description": "One motion of the plan's timeline (tampcli/geometry/execution.py); log_time = its start.",
    "type": "object",
    "properties": {
        "step": {"type": "integer", "minimum": 1, "description": "the plan step it belongs to"},
        "action": {"type": "string", "description": "the step, '(name arg ...)'"},
        "kind": {"type": "string", "enum": ["move", "pick", "place", "handover"],
                 "description": "move, pick / place for the two halves of an approach, handover for the five motions of one"},
        "joint_names": {**_STRINGS, "description": "the columns of positions"},
        "positions": {"type": "array", "items": _NUMBERS, "description": "one row per sample"},
        "times": {**_NUMBERS, "description": "seconds from the plan's start, one per row"},
        "holding": {"type": ["string", "null"], "description": "the object in the hand during the motion"},
        "robot": {"type": "string", "description": "a scene of several robots: the robot that moves"},
        "robots": {**_STRINGS, "description": "a team motion: the robots that move at once (joint_names "
                                              "'<robot>/<joint>'; holding and attachment: the first that holds)"},
        "hands": {"type": "object", "additionalProperties": {"type": ["string", "null"]},
                  "description": "a team motion: each robot's held object"},
        "attachment": {"type": ["object", "null"], "description": "how the held object hangs from the hand",
                       "properties": {"object": {"type": "string"}, "link": {"type": "string"},
                                      "pose": _TAMP_POSE}},
        "planner": {"type": "string", "description": "the motion planner that found it ('direct': the straight segment)"},
        "optimiser": {"type": ["string", "null"], "description": "the trajectory optimiser that made or smoothed it"},
        "iterations": {"type": "integer", "minimum": 0, "description": "the optimiser's iterations"},
        "costs": {"type": "object", "additionalProperties": {"type": "number"},
                  "description": "the optimiser's final cost terms (smoothness, obstacle, limits)"},
        "min_clearance": {"type": ["number", "null"], "description": "m: the least distance to an obstacle along it, "
                                                                   "capped at the optimiser's look-ahead"},
        "timing": {"type": "string", "enum": ["trapezoid", "topp-ra", "toppra"],
                   "description": "the time parameterisation (toppra: older files, the same TOPP-RA by the toppra library)"},
    },
    "required": ["step", "action", "kind", "joint_names", "positions", "times", "holding"],
}

ATTACHMENT = {
    "title": "tamp.Attachment",
    "description": "The hand grasps or releases an object; log_time = that moment.",
    "type": "object",
    "properties": {
        "timestamp": {**_TIME, "description": "the moment, on the run's clock"},
        "event": {"type": "string", "enum": ["grasp", "release"]},
        "object": {"type": "string", "description": "the object grasped or released"},
        "link": {"type": "string", "description": "the link it hangs from (the end effector)"},
        "grasp": {**_POSE, "description": "the object's pose in the link's frame while held"},
        "pose": {**_POSE, "description": "the object's pose in the world at that moment"},
        "step": {"type": ["integer", "null"], "description": "the plan step it happens in"},
    },
    "required": ["timestamp", "event", "object", "link", "grasp", "pose"],
}

EXECUTION_TOPIC = "/execution"
EXECUTION = {
    "title": "tamp.Execution",
    "description": "What happened as `tamp execute` ran a plan: steps, observations, divergences, replans; "
                   "log_time = its moment on the execution's clock.",
    "type": "object",
    "properties": {
        "timestamp": {**_TIME, "description": "the moment, on the execution's clock"},
        "event": {"type": "string", "enum": ["plan", "step", "observation", "look", "disturbance", "divergence",
                                             "replan", "verdict"]},
        "step": {"type": ["integer", "null"], "description": "executed steps so far (a step: its index, 1-based)"},
        "plan": {"type": ["integer", "null"], "description": "the plan it concerns (0: the first)"},
        "text": {"type": "string", "description": "what happened, in words"},
        "data": {"type": "object", "description": "the event's own fields (docs/execute.md)"},
    },
    "required": ["timestamp", "event", "text", "data"],
}

# topic -> schema of the robot channels, in the order they are written
ROBOT_CHANNELS = {TF_TOPIC: FRAME_TRANSFORMS, JOINT_STATES_TOPIC: JOINT_STATES, SCENE_TOPIC: SCENE_UPDATE,
                  TRAJECTORY_TOPIC: TRAJECTORY, ATTACHMENTS_TOPIC: ATTACHMENT}


def schema_bytes(schema: dict) -> bytes:
    return json.dumps(schema, sort_keys=True, separators=(",", ":")).encode()


def media_type(name: str) -> str:
    return PDDL_MEDIA_TYPE if name.lower().endswith((".pddl", ".hddl")) else TEXT_MEDIA_TYPE


def attachment_name(role: str, file_name: str) -> str:
    """'domain', 'domain.pddl' -> 'domain/domain.pddl': the role first, then the file's own name."""
    return f"{role}/{file_name}"


def split_attachment_name(name: str) -> tuple[str, str]:
    role, _, file_name = name.partition("/")
    return role, file_name or role


def encode_value(value) -> str:
    """Metadata values are strings: a string as it is, anything else as JSON."""
    return value if isinstance(value, str) else json.dumps(value, sort_keys=True, default=str)


def decode_value(text: str):
    """The inverse of encode_value, as far as it can tell: JSON numbers, booleans, null, lists
    and objects come back as values, everything else as the string it is."""
    try:
        value = json.loads(text, parse_constant=_no_constant)
    except (ValueError, RecursionError):     # not JSON (or a hostile nesting): the text it is
        return text
    return text if isinstance(value, str) else value


def _no_constant(name: str):
    raise ValueError(name)
