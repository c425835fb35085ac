"""``waypath``: serve, plan, check and run Moving AI scenarios from a shell.

Exit codes: 0 success; 1 a check failed (a certificate, or a scenario's length
disagreed); 2 the command line or an input file is wrong; 3 the service
answered with a problem; 4 the service could not be reached.
"""

from __future__ import annotations

import json
import statistics
import time
from pathlib import Path
from typing import Annotated, Any

import httpx
import typer

from service.client import Client, WaypathProblem
from service.offline_check import recheck
from service.scenarios import Scenario, agrees, read_map, read_scenarios

__all__ = ["app", "endpoint_for", "main"]

app = typer.Typer(help="waypath: robot motion planning with certificates.", no_args_is_help=True)

URL = Annotated[str, typer.Option("--url", envvar="WAYPATH_URL", help="the service's base URL")]
EXIT_FAILED, EXIT_USAGE, EXIT_PROBLEM, EXIT_UNREACHABLE = 1, 2, 3, 4


def _fail(message: str, code: int) -> typer.Exit:
    typer.secho(message, fg=typer.colors.RED, err=True)
    return typer.Exit(code)


def _load(path: Path) -> dict[str, Any]:
    try:
        value = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise _fail(f"cannot read {path}: {exc}", EXIT_USAGE) from exc
    if not isinstance(value, dict):
        raise _fail(f"{path}: expected a JSON object", EXIT_USAGE)
    return value


def _problem(exc: WaypathProblem) -> typer.Exit:
    lines = [f"{exc.status} {exc.type}: {exc.title}", f"  {exc.detail}"]
    lines += [f"  - {'.'.join(map(str, e.get('loc', [])))}: {e.get('msg')}" for e in exc.errors]
    lines += [f"  {k} = {json.dumps(v)}" for k, v in exc.extensions.items()]
    return _fail("\n".join(lines), EXIT_PROBLEM)


def endpoint_for(request: dict[str, Any]) -> str:
    """The endpoint a request body is for, from its fields."""
    if "waypoints" in request:
        return "/v1/trajectories"
    if "target" in request:
        return "/v1/trajectories/track"
    if any(key in request for key in ("bounds", "obstacles", "occupancy")):
        return "/v1/plans" if "limits" in request else "/v1/paths"
    if "robot" in request and "goal" in request:
        return "/v1/trajectories/cartesian"
    raise _fail("cannot tell the endpoint from the request; give --endpoint", EXIT_USAGE)


@app.command("compile")
def compile_kernels() -> None:
    """Compile the numba kernels (or load them from numba's cache), a line per kernel."""
    from solvers.kernels import warm_up_with_progress

    warm_up_with_progress(lambda text: typer.echo(text, nl=False))


@app.command()
def serve(
    host: Annotated[str, typer.Option(help="address to listen on")] = "127.0.0.1",
    port: Annotated[int, typer.Option(help="port")] = 8000,
    compile_first: Annotated[
        bool, typer.Option("--compile/--no-compile", help="compile the numba kernels first")
    ] = True,
) -> None:
    """Compile the kernels (a line per step), then serve the API, /docs and /viewer."""
    import uvicorn

    if compile_first:
        typer.echo("compiling the numba kernels")
        compile_kernels()
    typer.echo(f"listening on http://{host}:{port} (viewer: /viewer, docs: /docs)")
    uvicorn.run(
        "service.app:app",
        host=host,
        port=port,
        log_level="info",
        http="service.guards_protocol:HeaderTimeoutProtocol",  # header read timeout
    )


@app.command()
def plan(
    request_file: Annotated[Path, typer.Argument(help="a request body (JSON)")],
    url: URL = "http://127.0.0.1:8000",
    endpoint: Annotated[str | None, typer.Option(help="e.g. /v1/paths; default: guessed")] = None,
    store: Annotated[bool, typer.Option(help="store the answer (prints its id)")] = False,
    csv: Annotated[Path | None, typer.Option(help="write the setpoint table (CSV) here")] = None,
    rate: Annotated[float, typer.Option(help="setpoint rate for --csv [Hz]")] = 100.0,
    svg: Annotated[Path | None, typer.Option(help="write a picture of the answer here")] = None,
    out: Annotated[
        Path | None, typer.Option(help="write the answer here (default: stdout)")
    ] = None,
) -> None:
    """Send a request; print or write the answer, its table and its picture."""
    request = _load(request_file)
    path = endpoint or endpoint_for(request)
    keep = store or csv is not None
    params = {"store": "true"} if keep and path != "/v1/paths" else {}
    try:
        with Client(url) as client:
            response = client.http.post(path, json=request, params=params)
            if response.is_error:
                raise WaypathProblem(response.status_code, response.json())
            answer = response.json()
            trajectory_id = (answer.get("trajectory") or answer).get("id")
            if csv is not None and trajectory_id:
                csv.write_text(client.table_csv(trajectory_id, rate))
            if svg is not None:
                svg.write_bytes(client.plot(answer, "svg", "auto", request))
    except WaypathProblem as exc:
        raise _problem(exc) from exc
    except httpx.HTTPError as exc:
        raise _fail(f"cannot reach {url}: {exc}", EXIT_UNREACHABLE) from exc
    text = json.dumps(answer, indent=1)
    if out is not None:
        out.write_text(text + "\n")
    else:
        typer.echo(text)
    ok = (answer.get("verification") or {}).get("ok")
    typer.echo(
        f"{path}: certificate ok = {ok}" + (f", id = {trajectory_id}" if keep else ""), err=True
    )


@app.command()
def check(answer_file: Annotated[Path, typer.Argument(help="a trajectory or plan answer")]) -> None:
    """Re-verify an answer's certificate offline with the service's independent code."""
    answer = _load(answer_file)
    try:
        report = recheck(answer)
    except (KeyError, TypeError, ValueError) as exc:
        raise _fail(f"{answer_file}: not a trajectory answer ({exc})", EXIT_USAGE) from exc
    for line in report.lines:
        typer.echo(line)
    if not report.ok:
        raise _fail("the certificate does NOT hold on the returned coefficients", EXIT_FAILED)
    typer.secho("the certificate holds on the returned coefficients", fg=typer.colors.GREEN)


def _run_scenario(client: Client, rows: list[str], scenario: Scenario, method: str) -> float:
    body = {"method": method, "occupancy": {"rows": rows}, **scenario.endpoints()}
    return float(client.path(body).length)


@app.command()
def scenarios(
    map_file: Annotated[Path, typer.Argument(help="a Moving AI .map file")],
    scen_file: Annotated[Path, typer.Argument(help="its .map.scen file")],
    url: URL = "http://127.0.0.1:8000",
    limit: Annotated[int, typer.Option(help="run at most this many scenarios")] = 100,
    every: Annotated[int, typer.Option(help="take every n-th scenario")] = 1,
    method: Annotated[str, typer.Option(help="grid method")] = "grid",
) -> None:
    """Run a Moving AI scenario file; print the agreement with its optimal lengths and timings."""
    try:
        rows = read_map(map_file)
        chosen = read_scenarios(scen_file)[:: max(every, 1)][: max(limit, 0)]
    except (OSError, ValueError) as exc:
        raise _fail(f"cannot read the scenario: {exc}", EXIT_USAGE) from exc
    times, disagreements, problems = [], [], []
    try:
        with Client(url) as client, typer.progressbar(chosen, label="scenarios") as bar:
            for scenario in bar:
                started = time.perf_counter()
                try:
                    length = _run_scenario(client, rows, scenario, method)
                except WaypathProblem as exc:
                    problems.append(f"{scenario}: {exc}")
                    continue
                times.append(time.perf_counter() - started)
                if not agrees(length, scenario.optimal):
                    disagreements.append(f"{scenario}: {length!r} != optimal {scenario.optimal!r}")
    except httpx.HTTPError as exc:
        raise _fail(f"cannot reach {url}: {exc}", EXIT_UNREACHABLE) from exc
    for line in disagreements + problems:
        typer.echo(line, err=True)
    agreed = len(times) - len(disagreements)
    typer.echo(f"{agreed}/{len(chosen)} agree with the optimal length (1e-6 relative)")
    if times:
        ms = sorted(t * 1e3 for t in times)
        p95 = ms[min(len(ms) - 1, int(0.95 * len(ms)))]
        typer.echo(f"time per request: median {statistics.median(ms):.1f} ms, p95 {p95:.1f} ms")
    if disagreements or problems:
        raise typer.Exit(EXIT_FAILED)


def main() -> None:
    """The console script ``waypath``."""
    app(prog_name="waypath")


if __name__ == "__main__":
    main()
