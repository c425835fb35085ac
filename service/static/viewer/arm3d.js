// waypath viewer: a 3-D arm drawn from the service's geometry (POST /v1/robots/fk).
// Orthographic projection on a 2-D canvas, painter's order, no library. Drag to turn the view.
"use strict";

const Arm3D = (() => {
  const PLANAR_PRESETS = new Set(["planar_2r", "planar_3r"]);
  const MAX_POSES = 20000; // the endpoint's cap on samples x shapes (schemas/poses.py)
  const camera = { azimuth: -0.6, elevation: 0.45 };

  // A robot this module draws: anything with kinematics that is not a planar arm.
  function wants(robot) {
    return !!robot && !robot.shape && !robot.links && !PLANAR_PRESETS.has(robot.preset) &&
      !!(robot.preset || robot.dh || robot.urdf);
  }

  async function fk(body) {
    const r = await fetch("/v1/robots/fk", {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
    });
    const answer = await r.json();
    if (!r.ok) throw Object.assign(new Error(answer.detail || "fk failed"), { problem: answer });
    return answer;
  }

  function matrix(row) { return [[row[0], row[1], row[2], row[3]], [row[4], row[5], row[6], row[7]], [row[8], row[9], row[10], row[11]]]; }
  function apply(m, p) { return [0, 1, 2].map((i) => m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3]); }

  // Points whose convex hull is the shape (a sphere and a capsule are handled by radius).
  function outlinePoints(shape, m) {
    const ring = (z, r) => Array.from({ length: 16 }, (_, k) => {
      const a = (2 * Math.PI * k) / 16; return apply(m, [r * Math.cos(a), r * Math.sin(a), z]);
    });
    if (shape.kind === "box") {
      const [a, b, c] = shape.size.map((s) => s / 2), out = [];
      for (const x of [-a, a]) for (const y of [-b, b]) for (const z of [-c, c]) out.push(apply(m, [x, y, z]));
      return out;
    }
    if (shape.kind === "cylinder") return ring(-shape.height / 2, shape.radius).concat(ring(shape.height / 2, shape.radius));
    if (shape.kind === "mesh") return shape.vertices.map((v) => apply(m, v));
    return [];
  }

  // Each primitive: {depth, kind, points (world), radius} for painter's order.
  function primitives(shapes, poses, colorOf) {
    return shapes.map((shape, i) => {
      const m = matrix(poses[i]), centre = [m[0][3], m[1][3], m[2][3]];
      const item = { shape, centre, color: colorOf(shape, i), radius: shape.radius || 0 };
      if (shape.kind === "sphere") item.points = [centre];
      else if (shape.kind === "capsule") item.points = [apply(m, [0, 0, -shape.height / 2]), apply(m, [0, 0, shape.height / 2])];
      else item.points = outlinePoints(shape, m);
      return item;
    });
  }

  function projector(canvas, box) {
    const ca = Math.cos(camera.azimuth), sa = Math.sin(camera.azimuth);
    const ce = Math.cos(camera.elevation), se = Math.sin(camera.elevation);
    const raw = (p) => { // right, up, depth (towards the viewer)
      const x = ca * p[0] - sa * p[1], y = sa * p[0] + ca * p[1];
      return [x, ce * p[2] - se * y, se * p[2] + ce * y];
    };
    const corners = [];
    for (const x of [box[0][0], box[1][0]]) for (const y of [box[0][1], box[1][1]]) for (const z of [box[0][2], box[1][2]]) corners.push(raw([x, y, z]));
    const lo = [0, 1].map((d) => Math.min(...corners.map((c) => c[d]))), hi = [0, 1].map((d) => Math.max(...corners.map((c) => c[d])));
    const m = 20, s = Math.min((canvas.width - 2 * m) / (hi[0] - lo[0] || 1), (canvas.height - 2 * m) / (hi[1] - lo[1] || 1));
    const ox = (canvas.width - s * (hi[0] - lo[0])) / 2, oy = (canvas.height - s * (hi[1] - lo[1])) / 2;
    return { s, depth: (p) => raw(p)[2], xy: (p) => { const r = raw(p); return [ox + (r[0] - lo[0]) * s, canvas.height - oy - (r[1] - lo[1]) * s]; } };
  }

  function paint(ctx, v, item) {
    ctx.fillStyle = item.color; ctx.strokeStyle = "rgba(0,0,0,0.45)"; ctx.lineWidth = 1;
    const pts = item.points.map((p) => v.xy(p));
    if (item.shape.kind === "sphere") {
      ctx.beginPath(); ctx.arc(pts[0][0], pts[0][1], Math.max(1, item.radius * v.s), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    } else if (item.shape.kind === "capsule") {
      ctx.lineCap = "round"; ctx.strokeStyle = item.color; ctx.lineWidth = Math.max(2, 2 * item.radius * v.s);
      ctx.beginPath(); ctx.moveTo(...pts[0]); ctx.lineTo(...pts[1]); ctx.stroke(); ctx.lineCap = "butt";
    } else {
      const h = Motion.hull(pts);
      ctx.beginPath(); h.forEach((p, i) => (i ? ctx.lineTo(...p) : ctx.moveTo(...p))); ctx.closePath(); ctx.fill(); ctx.stroke();
    }
  }

  function polyline(ctx, v, pts, color, width) {
    if (pts.length < 2) return;
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(...v.xy(p)) : ctx.moveTo(...v.xy(p)))); ctx.stroke();
  }

  function bounds(geometry, extra) {
    const pts = [].concat(...geometry.frames, extra);
    geometry.poses.forEach((row) => row.forEach((m, i) => {
      const r = geometry.shapes[i].radius || 0; pts.push([m[3] - r, m[7] - r, m[11] - r], [m[3] + r, m[7] + r, m[11] + r]);
    }));
    geometry.objects.forEach((o) => primitives([o], [o.pose], () => "").forEach((it) => it.points.forEach((p) => pts.push(p))));
    const lo = [0, 1, 2].map((d) => Math.min(...pts.map((p) => p[d]))), hi = [0, 1, 2].map((d) => Math.max(...pts.map((p) => p[d])));
    const pad = 0.05 * Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.2);
    return [lo.map((x) => x - pad), hi.map((x) => x + pad)];
  }

  // The scene object: {duration, label, note, draw(ctx, canvas, t)}.
  async function scene(request, answer) {
    const traj = answer.trajectory || (answer.coefficients ? answer : null);
    const configurations = !traj && request.configurations;
    if (!traj && !configurations) return null;
    const first = await fk({ robot: request.robot, scene: request.scene || null, configurations: [configurations ? configurations[0] : firstPosition(traj)] });
    let geometry;
    if (configurations) geometry = await fk({ robot: request.robot, configurations });
    else {
      const samples = Math.max(2, Math.min(241, Math.floor(MAX_POSES / Math.max(1, first.shapes.length))));
      geometry = await fk({ robot: request.robot, trajectory: { breakpoints: traj.breakpoints, coefficients: traj.coefficients }, samples });
    }
    geometry.objects = first.objects;
    const hand = geometry.frames.map((f) => f[f.length - 1]);
    const marks = [];
    const goal = request.goal && !Array.isArray(request.goal) ? request.goal : null;
    if (goal && goal.position && goal.position.length === 3) marks.push(goal.position);
    const target = request.target && request.target.position && request.target.position.length === 3 ? request.target : null;
    const box = bounds(geometry, marks.concat(target ? [target.position] : []));
    const count = geometry.frames.length, duration = configurations ? count - 1 : traj.duration;
    const colliding = (k) => new Set(((answer.configurations || [])[k] || { colliding: [] }).colliding.map((c) => c.link));
    const parts = [
      `${geometry.robot}: ${geometry.shapes.length ? `${geometry.shapes.length} collision shapes` : "joint frames (no collision model)"}`,
      geometry.objects.length ? `${geometry.objects.length} scene objects` : "no scene",
      configurations ? "the slider steps through the configurations (colliding links in red)" : `${count} poses sampled by /v1/robots/fk; the red line is the hand's path`,
      "orthographic view, drag to turn it",
    ];
    return {
      duration, label: configurations ? "configuration" : "t", note: parts.join("; ") + ".", threeD: true,
      draw(ctx, canvas, t) {
        const k = Math.min(count - 1, Math.max(0, Math.round((t / (duration || 1)) * (count - 1))));
        const v = projector(canvas, box);
        drawFloor(ctx, v, box);
        const hits = colliding(k);
        const items = primitives(geometry.objects, geometry.objects.map((o) => o.pose), () => "rgba(150,120,90,0.55)")
          .concat(primitives(geometry.shapes, geometry.poses[k], (s) => (hits.has(s.id) ? "rgba(220,40,40,0.85)" : "rgba(70,120,190,0.8)")));
        items.sort((a, b) => v.depth(a.centre) - v.depth(b.centre)).forEach((it) => paint(ctx, v, it));
        if (!configurations) polyline(ctx, v, hand, "#c0392b", 1.5);
        polyline(ctx, v, geometry.frames[k], geometry.shapes.length ? "#222" : "#2c5f8a", geometry.shapes.length ? 1.5 : 6);
        ctx.fillStyle = "#000";
        geometry.frames[k].forEach((p) => { const [x, y] = v.xy(p); ctx.beginPath(); ctx.arc(x, y, 3, 0, 2 * Math.PI); ctx.fill(); });
        marks.forEach((p) => star(ctx, v.xy(p), "#27ae60"));
        if (target) {
          const tt = configurations ? 0 : traj.breakpoints[0] + t, vel = target.velocity || [0, 0, 0];
          star(ctx, v.xy(target.position.map((x, d) => x + vel[d] * tt)), "#8e44ad");
        }
      },
    };
  }

  function firstPosition(traj) { return traj.coefficients[0].map((c) => c[0]); }

  function star(ctx, [x, y], color) {
    ctx.fillStyle = color; ctx.beginPath();
    for (let k = 0; k < 10; k++) { const r = k % 2 ? 3 : 8, a = (Math.PI * k) / 5 - Math.PI / 2; ctx.lineTo(x + r * Math.cos(a), y + r * Math.sin(a)); }
    ctx.closePath(); ctx.fill();
  }

  function drawFloor(ctx, v, box) { // the base's axes (x red, y green, z blue) and the z = floor outline
    const z = box[0][2], [x0, y0] = box[0], [x1, y1] = box[1];
    polyline(ctx, v, [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z], [x0, y0, z]], "#ccc", 1);
    const len = 0.15;
    polyline(ctx, v, [[0, 0, 0], [len, 0, 0]], "#d33", 2);
    polyline(ctx, v, [[0, 0, 0], [0, len, 0]], "#3a3", 2);
    polyline(ctx, v, [[0, 0, 0], [0, 0, len]], "#33d", 2);
  }

  // Drag on the canvas to turn the view; `redraw` is called after each move.
  function attach(canvas, redraw) {
    let last = null;
    canvas.addEventListener("pointerdown", (e) => { last = [e.clientX, e.clientY]; });
    window.addEventListener("pointerup", () => { last = null; });
    canvas.addEventListener("pointermove", (e) => {
      if (!last) return;
      camera.azimuth += (e.clientX - last[0]) * 0.01;
      camera.elevation = Math.max(-1.5, Math.min(1.5, camera.elevation + (e.clientY - last[1]) * 0.01));
      last = [e.clientX, e.clientY];
      redraw();
    });
  }

  return { wants, scene, attach };
})();
