"""The path methods, one module each; every module registers itself in ``PATH_METHODS``.

:data:`solvers.paths.registry.PATH_METHODS` imports every module here on first
use. Adding a method: a module here that registers its plan function with the
request fields it reads and its flags, a named example in
``schemas/examples/paths.py``, a section in ``docs/paths.md`` and the name in
``schemas/paths.py``'s ``PathMethodName`` (a test ties it to the registry).
"""
