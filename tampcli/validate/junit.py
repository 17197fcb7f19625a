"""JUnit XML for CI: each checked plan is a test case, an invalid plan a failure, an
unreadable input an error (the distinction CI systems draw between the two)."""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_atomically
from .report import ValidationReport


@dataclass(frozen=True)
class Outcome:
    """One plan checked: a report, or the error that kept it from being checked."""
    name: str
    report: ValidationReport | None = None
    error: str | None = None
    seconds: float = 0.0
    suite: str = ""                 # e.g. the domain's name


# characters XML 1.0 cannot hold at all, even escaped: an input's control characters would make
# the report ill-formed, so each is written as its Python escape instead
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def _text(value: str | None) -> str | None:
    return None if value is None else _NOT_XML.sub(lambda m: repr(m[0])[1:-1], value)


def junit_xml(outcomes: list[Outcome], suite_name: str = "tamp validate") -> bytes:
    failures = sum(1 for o in outcomes if o.report is not None and not o.report.valid)
    errors = sum(1 for o in outcomes if o.report is None)
    total = f"{sum(o.seconds for o in outcomes):.3f}"
    counts = {"tests": str(len(outcomes)), "failures": str(failures), "errors": str(errors), "time": total}
    root = ET.Element("testsuites", name=suite_name, **counts)
    suite = ET.SubElement(root, "testsuite", name=suite_name, skipped="0", **counts)
    for o in outcomes:
        case = ET.SubElement(suite, "testcase", name=_text(o.name), time=f"{o.seconds:.3f}",
                             classname=f"tamp.validate.{o.suite}" if o.suite else "tamp.validate")
        if o.report is None:
            ET.SubElement(case, "error", message=_text(o.error or "unreadable"), type="unreadable-input").text = _text(o.error)
        elif not o.report.valid:
            first = o.report.failures[0]
            ET.SubElement(case, "failure", message=_text(o.report.headline), type=first.kind).text = _text(o.report.render())
        else:
            ET.SubElement(case, "system-out").text = _text(o.report.headline)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(path: str | Path, outcomes: list[Outcome]) -> Path:
    data = junit_xml(outcomes)
    return Path(write_atomically(path, lambda f: f.write(data)))
