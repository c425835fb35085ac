// waypath viewer: navigation answers. A session's known map (GET /v1/navigation/{id}) with its
// path; a simulation's true map, the cells its sensor has discovered so far and the travelled path.
"use strict";

const Navigation = (() => {
  // Any occupancy of the API as {rows (row 0 at the origin), resolution, origin}.
  function grid(occ) {
    if (occ.info) {
      const i = occ.info, th = occ.threshold ?? 65, rows = [];
      for (let r = 0; r < i.height; r++) {
        let s = "";
        for (let c = 0; c < i.width; c++) { const d = occ.data[r * i.width + c]; s += d < 0 ? "?" : d >= th ? "@" : "."; }
        rows.push(s);
      }
      return { rows, resolution: i.resolution, origin: [i.origin.position.x, i.origin.position.y] };
    }
    let rows = occ.rows;
    if (typeof rows === "number") rows = Array.from({ length: rows }, () => "?".repeat(occ.cols));
    else if (occ.unknown) rows = rows.map((r) => "?".repeat(r.length));
    return { rows, resolution: occ.resolution || 1, origin: occ.origin || [0, 0] };
  }

  const blocked = (ch) => !".GS?".includes(ch);

  // The documented sensor (solvers/navigation/sensor.py): cells whose centre is within range
  // of the robot cell's centre; "rays": only those whose Bresenham line passes free cells.
  function sense(g, ri, rj, rangeCells, model) {
    const rows = g.rows.length, cols = g.rows[0].length, reach = Math.floor(rangeCells + 1e-9), seen = [];
    for (let ti = Math.max(0, ri - reach); ti < Math.min(rows, ri + reach + 1); ti++) {
      for (let tj = Math.max(0, rj - reach); tj < Math.min(cols, rj + reach + 1); tj++) {
        if ((ti - ri) ** 2 + (tj - rj) ** 2 > rangeCells ** 2 + 1e-9) continue;
        if (model === "rays" && !visible(g, ri, rj, ti, tj)) continue;
        seen.push(ti * cols + tj);
      }
    }
    return seen;
  }

  function visible(g, ri, rj, ti, tj) {
    let i = ri, j = rj, err;
    const di = Math.abs(ti - ri), dj = Math.abs(tj - rj), si = ti > ri ? 1 : -1, sj = tj > rj ? 1 : -1;
    err = di - dj;
    while (i !== ti || j !== tj) {
      if (blocked(g.rows[i][j]) && (i !== ri || j !== rj)) return false;
      const e2 = 2 * err;
      if (e2 > -dj) { err -= dj; i += si; }
      if (e2 < di) { err += di; j += sj; }
    }
    return true;
  }

  function view(canvas, g) {
    const w = g.rows[0].length * g.resolution, h = g.rows.length * g.resolution, m = 20;
    const s = Math.min((canvas.width - 2 * m) / w, (canvas.height - 2 * m) / h);
    return { s, x: (x) => m + (x - g.origin[0]) * s, y: (y) => canvas.height - m - (y - g.origin[1]) * s };
  }

  function cells(ctx, v, g, colour) {
    const r = g.resolution;
    g.rows.forEach((row, i) => [...row].forEach((ch, j) => {
      const c = colour(ch, i, j);
      if (!c) return;
      ctx.fillStyle = c;
      ctx.fillRect(v.x(g.origin[0] + j * r), v.y(g.origin[1] + (i + 1) * r), r * v.s + 0.5, r * v.s + 0.5);
    }));
  }

  function line(ctx, v, pts, colour, width) {
    if (!pts || pts.length < 2) return;
    ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(v.x(p[0]), v.y(p[1])) : ctx.moveTo(v.x(p[0]), v.y(p[1])))); ctx.stroke();
  }

  function robotAndGoal(ctx, v, robot, at, goal) {
    const radius = robot && robot.shape === "circle" ? robot.radius * v.s : 5;
    ctx.fillStyle = "rgba(230,126,0,0.6)"; ctx.strokeStyle = "#e67e00"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(v.x(at[0]), v.y(at[1]), Math.max(4, radius), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    ctx.fillStyle = "#000"; ctx.beginPath(); ctx.arc(v.x(goal[0]), v.y(goal[1]), 6, 0, 2 * Math.PI); ctx.fill();
  }

  // POST /v1/navigation (or its observations): the session as the service knows it now.
  async function sessionScene(created, answer) {
    const r = await fetch(`/v1/navigation/${answer.id}`);
    const session = await r.json();
    if (!r.ok) return null;
    const g = Object.assign(grid(created.occupancy), { rows: session.known });
    const path = session.path.length ? session.path : [session.position];
    return {
      duration: Math.max(1, path.length - 1), label: "path cell",
      note: `Navigation session ${answer.id.slice(0, 8)}: the map as the service knows it (dark blocked, ` +
        `blue-grey unknown: planned through as free), the current path; ${session.observations} observations so far.`,
      draw(ctx, canvas, t) {
        const v = view(canvas, g);
        cells(ctx, v, g, (ch) => (ch === "?" ? "#cfd6e4" : blocked(ch) ? "#555" : null));
        line(ctx, v, path, "#c0392b", 2);
        const k = Math.min(path.length - 1, Math.round(t));
        robotAndGoal(ctx, v, created.robot, path[k], created.goal);
      },
    };
  }

  // POST /v1/navigation/simulate: replay the loop's sensing along the travelled cells.
  function simulationScene(request, answer) {
    const g = grid(request.truth), cols = g.rows[0].length, r = g.resolution;
    const rangeCells = request.sensor.range / r, model = request.sensor.model || "disc";
    const cellOf = (p) => [Math.floor((p[1] - g.origin[1]) / r), Math.floor((p[0] - g.origin[0]) / r)];
    const firstSeen = new Map(); // cell -> the step that first saw it
    answer.travelled.forEach((p, k) => {
      const [i, j] = cellOf(p);
      sense(g, i, j, rangeCells, model).forEach((c) => { if (!firstSeen.has(c)) firstSeen.set(c, k); });
    });
    const steps = answer.travelled.length;
    return {
      duration: Math.max(1, steps - 1), label: "step",
      note: `Simulation (${answer.planner}, ${answer.status}): the true map faint, the cells the ` +
        `${model} sensor (range ${request.sensor.range} m) has discovered by this step solid ` +
        `(dark blocked, light free), the travelled path red; ${answer.replans} replans, length ` +
        `${answer.length.toFixed(3)} m against the optimal ${answer.optimal_length.toFixed(3)} m.`,
      draw(ctx, canvas, t) {
        const k = Math.min(steps - 1, Math.round(t)), v = view(canvas, g);
        cells(ctx, v, g, (ch, i, j) => {
          const seen = firstSeen.get(i * cols + j), known = seen !== undefined && seen <= k;
          if (blocked(ch)) return known ? "#444" : "#ddd";
          return known ? "#eaf4e4" : null;
        });
        line(ctx, v, answer.travelled.slice(0, k + 1), "#c0392b", 2);
        robotAndGoal(ctx, v, request.robot, answer.travelled[k], request.goal);
      },
    };
  }

  return { grid, sense, sessionScene, simulationScene };
})();
