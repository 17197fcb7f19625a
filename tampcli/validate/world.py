"""The objects of a task and their types, read straight from the lifted model.

The validator does not use the grounder's object tables: it is meant to be an independent
check of the grounder, so it builds its own from the domain's types and constants and the
problem's objects.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..lang.checks import closure
from ..lang.model import OBJECT, Domain, Problem


@dataclass(frozen=True)
class World:
    """object name -> every type it belongs to; type name -> its objects, in declaration order."""
    types_of: dict[str, frozenset[str]]
    objects_of: dict[str, tuple[str, ...]]
    declared: dict[str, tuple[str, ...]]      # object -> the types it was declared with

    @classmethod
    def build(cls, domain: Domain, problem: Problem) -> World:
        parents: dict[str, set[str]] = {}
        for t in domain.types:
            # a type may be declared twice with different parents (storage's `area`): take them all
            parents.setdefault(t.name, set()).update(t.parents)
        types_of: dict[str, set[str]] = {}
        declared: dict[str, tuple[str, ...]] = {}
        for obj in (*domain.constants, *problem.objects):
            # an object declared `(either a b)`, or declared twice, belongs to every type named
            mine = types_of.setdefault(obj.name, set())
            for t in obj.types:
                mine |= closure(t, parents) | {OBJECT}
            declared[obj.name] = tuple(dict.fromkeys((*declared.get(obj.name, ()), *obj.types)))
        objects_of: dict[str, list[str]] = {}
        for obj, types in types_of.items():
            for t in types:
                objects_of.setdefault(t, []).append(obj)
        return cls({o: frozenset(t) for o, t in types_of.items()},
                   {t: tuple(objs) for t, objs in objects_of.items()}, declared)

    def objects(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The objects of any of `types` (a parameter typed `(either a b)` takes either)."""
        if len(types) == 1:
            return self.objects_of.get(types[0], ())
        seen = dict.fromkeys(o for t in types for o in self.objects_of.get(t, ()))
        return tuple(seen)

    def has_type(self, obj: str, types: tuple[str, ...]) -> bool:
        mine = self.types_of.get(obj)
        return mine is not None and any(t in mine for t in types)

    def is_object(self, name: str) -> bool:
        return name in self.types_of
