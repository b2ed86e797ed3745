"""The compiled dispatch over the registered primitives: one `if kind == K` chain per part that
compiled code calls by kind, generated from the registry (registry.py) when this module is first
imported, so adding a primitive needs no edit here. Unknown kinds give NaN.

  prim_distance(p, kind, o, A, h, r)                  exact signed distance (the primitive's `distance`)
  prim_collision_distance(p, kind, o, A, h, r)        the simulator's check (its `collision`)
  prim_law_surface(P, kind, c, A, h, r, off, kappa)   the law's (s, d) jets (its `law_surface`)
  prim_law_distance(p, kind, c, A, h, r, off, kappa)  the value of s (its `law_distance`)

The generated text is compiled with this file's name, so numba caches it beside this module; the
functions' names carry a digest of the registry (kinds, names, functions), so another registry
compiles anew. numba's cache does not follow calls into other files: after editing a primitive's
compiled code, clear the cache (docs/ARCHITECTURE.md, "How to add a primitive").
"""
from __future__ import annotations

import hashlib
import math  # noqa: F401  (used by the generated text)

from numba import njit

from .registry import PRIMITIVES

_OPT = dict(cache=True, fastmath=False, nogil=True)

_PARTS = (   # (name, arguments, the primitive's attribute, its arguments, the unknown kind's value)
    ("prim_distance", "p, kind, o, A, h, r", "distance", "p, o, A, h, r", "math.nan"),
    ("prim_collision_distance", "p, kind, o, A, h, r", "collision_distance", "p, o, A, h, r", "math.nan"),
    ("prim_law_surface", "P, kind, c, A, h, r, off, kappa", "law_surface", "P, c, A, h, r, off, kappa",
     "(math.nan, math.nan, math.nan), ((math.nan, math.nan, math.nan), (math.nan, math.nan, math.nan), "
     "(math.nan, math.nan, math.nan))"),
    ("prim_law_distance", "p, kind, c, A, h, r, off, kappa", "law_distance", "p, c, A, h, r, off, kappa", "math.nan"),
)


def _digest(prims) -> str:
    def fn(f):
        f = getattr(f, "py_func", f)
        return f"{f.__module__}.{f.__qualname__}"
    key = "|".join(f"{p.kind}:{p.name}:" + ",".join(fn(getattr(p, a)) for _, _, a, _, _ in _PARTS) for p in prims)
    return hashlib.sha256(key.encode()).hexdigest()[:10]


def generate(prims) -> tuple[str, dict]:
    """(source text, the globals it calls) of the dispatch over `prims`."""
    tag = _digest(prims)
    lines, names = [], {}
    for name, args, attr, call, unknown in _PARTS:
        lines.append(f"def {name}_{tag}({args}):")
        for p in prims:
            g = f"_{attr}_{p.kind}"
            names[g] = getattr(p, attr)
            lines += [f"    if kind == {p.kind}:", f"        return {g}({call})"]
        lines += [f"    return {unknown}", "", ""]
    return "\n".join(lines), names


SOURCE, _CALLED = generate(list(PRIMITIVES.values()))
TAG = _digest(list(PRIMITIVES.values()))
globals().update(_CALLED)
exec(compile(SOURCE, __file__, "exec"), globals())   # noqa: S102  (the generated dispatch, see the docstring)
prim_distance = njit(**_OPT)(globals()[f"prim_distance_{TAG}"])
prim_collision_distance = njit(**_OPT)(globals()[f"prim_collision_distance_{TAG}"])
prim_law_surface = njit(**_OPT)(globals()[f"prim_law_surface_{TAG}"])
prim_law_distance = njit(**_OPT)(globals()[f"prim_law_distance_{TAG}"])
