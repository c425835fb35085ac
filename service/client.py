"""A Python client of waypath (httpx; sync :class:`Client` and async :class:`AsyncClient`).

>>> from service.client import Client, to_ppoly
>>> with Client("http://127.0.0.1:8000") as waypath:
...     answer = waypath.trajectory({"method": "cubic", "waypoints": [[0], [1]], "times": [0, 1]})
...     q = to_ppoly(answer)(0.5)

Every method sends one request and returns the answer's schemas model (bytes
for pictures, text for CSV). An error answer raises :class:`WaypathProblem`
with the problem's ``type``, ``detail``, ``errors`` and extension members.
``stream`` yields :class:`~schemas.setpoints.SetpointEvent` objects as they
arrive (Server-Sent Events, via httpx-sse). The call descriptions are shared
(:mod:`service._client_calls`); the two classes only send them.
"""

from __future__ import annotations

from collections.abc import AsyncIterator, Awaitable, Callable, Iterator
from types import TracebackType
from typing import Any, Generic, ParamSpec, TypeVar, overload

import httpx
from httpx_sse import aconnect_sse, connect_sse

from schemas.setpoints import SetpointEvent
from service._client_calls import (
    Call,
    WaypathProblem,
    calls,
    problem_of,
    setpoint_of,
    to_ppoly,
)

__all__ = ["AsyncClient", "Client", "Endpoint", "WaypathProblem", "to_ppoly"]

T = TypeVar("T")
P = ParamSpec("P")
DEFAULT_TIMEOUT = 120.0


def _headers(api_key: str | None) -> dict[str, str]:
    return {"Authorization": f"Bearer {api_key}"} if api_key else {}


def _read(call: Call[T], response: httpx.Response) -> T:
    if response.is_error:
        raise problem_of(response)
    return call.parse(response)


class Endpoint(Generic[P, T]):
    """One endpoint, defined once for both clients from its :class:`Call` builder.

    On a :class:`Client` it is a method returning ``T``; on an :class:`AsyncClient`
    a method returning an awaitable of ``T``. The parameters are the builder's.
    """

    def __init__(self, builder: Callable[P, Call[T]]) -> None:
        self.builder = builder
        self.__doc__ = builder.__doc__

    @overload
    def __get__(self, client: None, owner: type[Any]) -> Endpoint[P, T]: ...
    @overload
    def __get__(self, client: Client, owner: type[Any]) -> Callable[P, T]: ...
    @overload
    def __get__(self, client: AsyncClient, owner: type[Any]) -> Callable[P, Awaitable[T]]: ...
    def __get__(self, client: Any, owner: type[Any]) -> Any:
        if client is None:
            return self
        builder = self.builder

        def method(*args: P.args, **kwargs: P.kwargs) -> Any:
            return client._send(builder(*args, **kwargs))

        method.__doc__ = builder.__doc__
        return method


class _Endpoints:
    """Every endpoint, by the name of its builder in :class:`service._client_calls.calls`."""

    livez = Endpoint(calls.livez)
    readyz = Endpoint(calls.readyz)
    solvers = Endpoint(calls.solvers)
    openapi = Endpoint(calls.openapi)
    metrics = Endpoint(calls.metrics)
    trajectory = Endpoint(calls.trajectory)
    cartesian = Endpoint(calls.cartesian)
    track = Endpoint(calls.track)
    path = Endpoint(calls.path)
    plan = Endpoint(calls.plan)
    arm_plan = Endpoint(calls.arm_plan)
    scene_check = Endpoint(calls.scene_check)
    robots = Endpoint(calls.robots)
    robot_poses = Endpoint(calls.robot_poses)
    navigation = Endpoint(calls.navigation)
    navigation_observations = Endpoint(calls.navigation_observations)
    navigation_session = Endpoint(calls.navigation_session)
    delete_navigation = Endpoint(calls.delete_navigation)
    simulate_navigation = Endpoint(calls.simulate_navigation)
    retarget = Endpoint(calls.retarget)
    track_observation = Endpoint(calls.track_observation)
    delete_trajectory = Endpoint(calls.delete_trajectory)
    stored = Endpoint(calls.stored)
    stored_list = Endpoint(calls.stored_list)
    table = Endpoint(calls.table)
    table_csv = Endpoint(calls.table_csv)
    joint_trajectory = Endpoint(calls.joint_trajectory)
    stored_plot = Endpoint(calls.stored_plot)
    plot = Endpoint(calls.plot)
    create_program = Endpoint(calls.create_program)
    programs = Endpoint(calls.programs)
    program = Endpoint(calls.program)
    delete_program = Endpoint(calls.delete_program)
    add_point = Endpoint(calls.add_point)
    replay = Endpoint(calls.replay)
    record_program = Endpoint(calls.record_program)


class Client(_Endpoints):
    """Synchronous client; use as a context manager or call :meth:`close`."""

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8000",
        *,
        api_key: str | None = None,
        timeout: float = DEFAULT_TIMEOUT,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        self.http = httpx.Client(
            base_url=base_url, headers=_headers(api_key), timeout=timeout, transport=transport
        )

    def _send(self, call: Call[T]) -> T:
        response = self.http.request(call.method, call.path, params=call.params, json=call.json)
        return _read(call, response)

    def stream(
        self, trajectory_id: str, rate: float, *, realtime: bool = True
    ) -> Iterator[SetpointEvent]:
        """Setpoints of ``/stream`` as they arrive; ends after the ``end`` event."""
        call = calls.stream(trajectory_id, rate, realtime)
        with connect_sse(self.http, "GET", call.path, params=call.params) as source:
            if source.response.is_error:
                source.response.read()
                raise problem_of(source.response)
            for event in source.iter_sse():
                if event.event == "end":
                    return
                if event.event == "message":
                    yield setpoint_of(event.data)

    def close(self) -> None:
        """Close the connection pool."""
        self.http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


class AsyncClient(_Endpoints):
    """Asynchronous client: the same methods, each awaited (``await client.plan(...)``)."""

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8000",
        *,
        api_key: str | None = None,
        timeout: float = DEFAULT_TIMEOUT,
        transport: httpx.AsyncBaseTransport | None = None,
    ) -> None:
        self.http = httpx.AsyncClient(
            base_url=base_url, headers=_headers(api_key), timeout=timeout, transport=transport
        )

    async def _send(self, call: Call[T]) -> T:
        response = await self.http.request(
            call.method, call.path, params=call.params, json=call.json
        )
        return _read(call, response)

    async def stream(
        self, trajectory_id: str, rate: float, *, realtime: bool = True
    ) -> AsyncIterator[SetpointEvent]:
        """Setpoints of ``/stream`` as they arrive; ends after the ``end`` event."""
        call = calls.stream(trajectory_id, rate, realtime)
        async with aconnect_sse(self.http, "GET", call.path, params=call.params) as source:
            if source.response.is_error:
                await source.response.aread()
                raise problem_of(source.response)
            async for event in source.aiter_sse():
                if event.event == "end":
                    return
                if event.event == "message":
                    yield setpoint_of(event.data)

    async def aclose(self) -> None:
        """Close the connection pool."""
        await self.http.aclose()

    async def __aenter__(self) -> AsyncClient:
        return self

    async def __aexit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        await self.aclose()
