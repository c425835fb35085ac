"""Imported once by the planner pool's fork server: every worker forks from a warm process.

Importing this module loads the solvers and compiles (or loads from numba's
cache) every compiled kernel, so a worker that replaces a killed one is ready
in milliseconds rather than the seconds an import of numpy, scipy, casadi and
numba takes.
"""

from __future__ import annotations

from solvers.kernels import warm_up

__all__: list[str] = []

warm_up()


def _import_adapters() -> None:
    """Import every adapter module, so no call pays for its import in a fresh worker."""
    import importlib
    import pkgutil

    import service.adapters

    for module in pkgutil.iter_modules(service.adapters.__path__):
        importlib.import_module(f"service.adapters.{module.name}")


_import_adapters()


def _first_request() -> None:
    """Plan one small cubic end to end: the lazy parts of a first answer happen here, once."""
    from schemas.trajectories import TrajectoryRequest
    from service.adapters.trajectories import plan_request

    body = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}
    plan_request(TrajectoryRequest.model_validate(body), 1000)


_first_request()
