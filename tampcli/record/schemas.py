"""The run-file layout: version, topics, JSON schemas, metadata and attachment names.

docs/run-format.md describes the same layout for people; keep the two in step (a test
compares the topics and schema names listed there with these).
"""
from __future__ import annotations

import json

FORMAT_VERSION = "1.0"       # major.minor: readers take any minor version of their major
FORMAT_MAJOR = 1

PROFILE = ""                 # no MCAP well-known profile applies: messages are plain JSON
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

_STRINGS = {"type": "array", "items": {"type": "string"}}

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
        "timestamp": {
            "type": "object", "title": "time",
            "properties": {"sec": {"type": "integer", "minimum": 0},
                           "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}},
            "description": "Timestamp of log message",
        },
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
        value = json.loads(text)
    except ValueError:
        return text
    return text if isinstance(value, str) else value
