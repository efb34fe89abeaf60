"""`last_result`: a function's last answer, kept while it is asked again with
the very same arguments.

The GUI asks the same questions of the same frozen Scene many times a frame
(is it edited? where are the light markers?). functools.lru_cache would hash
the whole nested scene on every call, which costs more than some answers;
here a call whose arguments are the same objects as the last call's (`is`),
or equal numbers and strings, returns the last result without hashing.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, ParamSpec, TypeVar

P = ParamSpec("P")
R = TypeVar("R")
_PLAIN = (int, float, str, bool)


def last_result(fn: Callable[P, R]) -> Callable[P, R]:
    held: list[Any] = []  # [args, result] of the last call

    @functools.wraps(fn)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        if kwargs:  # not remembered: the GUI's calls are positional
            return fn(*args, **kwargs)
        if held and len(held[0]) == len(args) and all(
                a is b or (type(a) in _PLAIN and type(a) is type(b) and a == b)
                for a, b in zip(held[0], args, strict=True)):
            result: R = held[1]
            return result
        result = fn(*args, **kwargs)
        held[:] = [args, result]
        return result

    return wrapper
