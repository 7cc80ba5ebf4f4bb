"""The common base of the result dataclasses: their JSON form (:func:`jsonable`) and ``from_dict``."""
from __future__ import annotations

import math
from dataclasses import fields, is_dataclass

import numpy as np

from ..errors import InputError

__all__ = ["jsonable"]


def jsonable(value):
    """Plain-JSON form of a result value: dataclasses field by field (fields marked ``json=False`` left
    out), tuples to lists, numpy scalars and arrays to Python numbers and lists, non-finite floats to None."""
    if is_dataclass(value) and not isinstance(value, type):
        if hasattr(value, "to_dict") and not isinstance(value, _ResultBase):
            return jsonable(value.to_dict())
        return {f.name: jsonable(getattr(value, f.name)) for f in fields(value) if f.metadata.get("json", True)}
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _tuples(v):
    return tuple(_tuples(x) for x in v) if isinstance(v, list) else v


class _ResultBase:
    #: field name -> result class of its value (or of each element of a tuple-valued field)
    _nested: dict = {}

    def to_dict(self) -> dict:
        """JSON-ready dict of the fields (see :func:`jsonable`)."""
        return jsonable(self)

    @classmethod
    def from_dict(cls, data: dict):
        """Rebuild from :meth:`to_dict` output (e.g. ``racewave score --json`` read back); unknown keys are
        ignored, lists become tuples."""
        if isinstance(data, cls):
            return data
        if not isinstance(data, dict):
            raise InputError(f"{cls.__name__}.from_dict needs a dict, got {type(data).__name__}")
        kwargs = {}
        for f in fields(cls):
            if f.name not in data or not f.metadata.get("json", True):
                continue
            v = data[f.name]
            sub = cls._nested.get(f.name)
            if sub is not None and v is not None:
                v = tuple(sub.from_dict(x) for x in v) if isinstance(v, list) else sub.from_dict(v)
            elif not isinstance(v, dict):
                v = _tuples(v)
            kwargs[f.name] = v
        try:
            return cls(**kwargs)
        except TypeError as e:
            raise InputError(f"{cls.__name__}.from_dict: {e}") from None
