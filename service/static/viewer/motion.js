// waypath viewer: evaluating answers and drawing them on a canvas (plain JS, no build step).
"use strict";

const Motion = (() => {
  const PLANAR_PRESETS = { planar_2r: [1.0, 1.0], planar_3r: [1.0, 1.0, 0.5] };

  // Piecewise polynomial of the contract: coefficients[m][j][k], local time, ascending powers.
  function evaluate(bp, coeffs, t) {
    let lo = 0, hi = bp.length - 2;
    t = Math.min(Math.max(t, bp[0]), bp[bp.length - 1]);
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (bp[mid] <= t) lo = mid; else hi = mid - 1; }
    const tau = t - bp[lo];
    return coeffs[lo].map((c) => { let v = 0; for (let k = c.length - 1; k >= 0; k--) v = v * tau + c[k]; return v; });
  }

  function pathPose(path, s) { // s in [0, path.length - 1]: linear between vertices
    const i = Math.min(Math.floor(s), path.length - 2), f = s - i;
    if (path.length === 1) return path[0];
    return path[i].map((v, d) => v + f * (path[i + 1][d] - v));
  }

  function bounds(request, answer) {
    if (request && request.bounds) return request.bounds;
    const occ = request && request.occupancy;
    if (occ && occ.rows) {
      const r = occ.resolution || 1, o = occ.origin || [0, 0];
      return [o[0], o[1], o[0] + occ.rows[0].length * r, o[1] + occ.rows.length * r];
    }
    if (occ && occ.info) {
      const i = occ.info, o = i.origin.position;
      return [o.x, o.y, o.x + i.width * i.resolution, o.y + i.height * i.resolution];
    }
    const pts = answer.path || [[-1, -1], [1, 1]];
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    return [Math.min(...xs) - 1, Math.min(...ys) - 1, Math.max(...xs) + 1, Math.max(...ys) + 1];
  }

  function view(canvas, box) { // world -> canvas, y up, equal scale, 20 px margin
    const [x0, y0, x1, y1] = box, m = 20;
    const s = Math.min((canvas.width - 2 * m) / (x1 - x0 || 1), (canvas.height - 2 * m) / (y1 - y0 || 1));
    return { s, x: (x) => m + (x - x0) * s, y: (y) => canvas.height - m - (y - y0) * s };
  }

  function poly(ctx, v, pts, close) {
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(v.x(p[0]), v.y(p[1])) : ctx.moveTo(v.x(p[0]), v.y(p[1]))));
    if (close) ctx.closePath();
  }

  function boxCorners(c, size, angle) {
    const [w, h] = [size[0] / 2, size[1] / 2], ca = Math.cos(angle || 0), sa = Math.sin(angle || 0);
    return [[-w, -h], [w, -h], [w, h], [-w, h]].map(([a, b]) => [c[0] + a * ca - b * sa, c[1] + a * sa + b * ca]);
  }

  function drawWorld(ctx, v, request) {
    ctx.fillStyle = "#777";
    for (const ob of request.obstacles || []) {
      if (ob.type === "circle") {
        ctx.beginPath(); ctx.arc(v.x(ob.center[0]), v.y(ob.center[1]), ob.radius * v.s, 0, 2 * Math.PI); ctx.fill();
      } else {
        poly(ctx, v, ob.type === "box" ? boxCorners(ob.center, ob.size, ob.angle) : ob.vertices, true); ctx.fill();
      }
    }
    const occ = request.occupancy;
    if (occ && occ.rows) {
      const r = occ.resolution || 1, o = occ.origin || [0, 0];
      occ.rows.forEach((row, i) => [...row].forEach((ch, j) => {
        if (".GS".includes(ch)) return;
        ctx.fillStyle = ch === "?" ? "#ccd" : "#777";
        ctx.fillRect(v.x(o[0] + j * r), v.y(o[1] + (i + 1) * r), r * v.s + 0.5, r * v.s + 0.5);
      }));
    } else if (occ && occ.info) {
      const i = occ.info, o = i.origin.position, r = i.resolution, th = occ.threshold ?? 65;
      occ.data.forEach((d, k) => {
        if (d >= 0 && d < th) return;
        const col = k % i.width, row = Math.floor(k / i.width);
        ctx.fillStyle = d < 0 ? "#ccd" : "#777";
        ctx.fillRect(v.x(o.x + col * r), v.y(o.y + (row + 1) * r), r * v.s + 0.5, r * v.s + 0.5);
      });
    }
    if (request.bounds) {
      const [x0, y0, x1, y1] = request.bounds;
      ctx.strokeStyle = "#000"; ctx.lineWidth = 1; poly(ctx, v, [[x0, y0], [x1, y0], [x1, y1], [x0, y1]], true); ctx.stroke();
    }
  }

  // The robot's body around its reference point at heading theta (a disc: null).
  function body(robot, theta) {
    if (robot.shape !== "rod" && robot.shape !== "rectangle") return null;
    return boxCorners([0, 0], [robot.length, robot.shape === "rod" ? 0 : robot.width], theta);
  }

  function hull(points) { // Andrew's monotone chain
    const p = points.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    if (p.length < 3) return p;
    const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const lo = [], up = [];
    for (const q of p) { while (lo.length >= 2 && cross(lo[lo.length - 2], lo[lo.length - 1], q) <= 0) lo.pop(); lo.push(q); }
    for (const q of p.reverse()) { while (up.length >= 2 && cross(up[up.length - 2], up[up.length - 1], q) <= 0) up.pop(); up.push(q); }
    return lo.slice(0, -1).concat(up.slice(0, -1));
  }

  const sum = (pts, shape) => hull([].concat(...pts.map((p) => shape.map((b) => [p[0] + b[0], p[1] + b[1]]))));

  // Convex pieces whose union, grown by `disc`, is the C-space obstacle of `outline` (the
  // obstacle's vertices) for a robot body `shape` (symmetric, so -B = B): the obstacle swept
  // along its own boundary (A + B = A u U_edges (e + B) for a connected B).
  function grownPieces(outline, convex, shape) {
    if (!shape) return [outline];
    if (convex) return [sum(outline, shape)];
    return [outline].concat(outline.map((p, i) => sum([p, outline[(i + 1) % outline.length]], shape)));
  }

  function obstacleOutlines(request) {
    const out = [];
    for (const ob of request.obstacles || []) {
      if (ob.type === "circle") out.push({ pts: [ob.center], convex: true, radius: ob.radius });
      else if (ob.type === "box") out.push({ pts: boxCorners(ob.center, ob.size, ob.angle), convex: true, radius: 0 });
      else out.push({ pts: ob.vertices, convex: false, radius: 0 });
    }
    const occ = request.occupancy && (request.occupancy.rows || request.occupancy.info) ? Navigation.grid(request.occupancy) : null;
    if (occ) {
      const r = occ.resolution, o = occ.origin;
      occ.rows.forEach((row, i) => [...row].forEach((ch, j) => {
        if (".GS".includes(ch)) return;
        const x = o[0] + j * r, y = o[1] + i * r;
        out.push({ pts: [[x, y], [x + r, y], [x + r, y + r], [x, y + r]], convex: true, radius: 0 });
      }));
    }
    return out;
  }

  const MAX_GROWN = 20000;

  // The grown (C-space) obstacles at heading theta, drawn under the obstacles in light orange.
  function drawGrown(ctx, v, request, outlines, theta) {
    const robot = request.robot || {}, shape = body(robot, theta);
    const disc = (robot.shape === "circle" ? robot.radius : 0) + (request.clearance || 0);
    if ((!shape && disc <= 0) || outlines.length > MAX_GROWN) return false;
    ctx.fillStyle = ctx.strokeStyle = "#f6d7b0"; ctx.lineJoin = "round";
    for (const ob of outlines) {
      for (const piece of grownPieces(ob.pts, ob.convex, shape)) {
        const grow = disc + ob.radius; // a circle obstacle: its centre grown by its radius
        if (piece.length === 1) {
          ctx.beginPath(); ctx.arc(v.x(piece[0][0]), v.y(piece[0][1]), grow * v.s, 0, 2 * Math.PI); ctx.fill(); continue;
        }
        poly(ctx, v, piece, true); ctx.fill();
        if (grow > 0) { ctx.lineWidth = 2 * grow * v.s; ctx.stroke(); }
      }
    }
    ctx.lineJoin = "miter";
    return true;
  }

  function drawLine(ctx, v, pts, color, width) {
    if (!pts || pts.length < 2) return;
    ctx.strokeStyle = color; ctx.lineWidth = width; poly(ctx, v, pts, false); ctx.stroke();
  }

  function drawRobot(ctx, v, robot, pose) {
    const shape = robot.shape || "point", theta = pose.length > 2 ? pose[2] : robot.heading || 0;
    ctx.strokeStyle = "#e67e00"; ctx.fillStyle = "rgba(230,126,0,0.35)"; ctx.lineWidth = 2;
    if (shape === "circle") {
      ctx.beginPath(); ctx.arc(v.x(pose[0]), v.y(pose[1]), robot.radius * v.s, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    } else if (shape === "rod" || shape === "rectangle") {
      const w = shape === "rod" ? 0 : robot.width;
      poly(ctx, v, boxCorners(pose, [robot.length, w], theta), true); ctx.fill(); ctx.stroke();
    }
    ctx.fillStyle = "#e67e00"; ctx.beginPath(); ctx.arc(v.x(pose[0]), v.y(pose[1]), 4, 0, 2 * Math.PI); ctx.fill();
  }

  function armPoints(robot, q) { // a planar arm's joints in its x-y plane
    const links = robot.links || PLANAR_PRESETS[robot.preset];
    let x = 0, y = 0, a = 0; const pts = [[0, 0]];
    links.forEach((l, i) => { a += q[i]; x += l * Math.cos(a); y += l * Math.sin(a); pts.push([x, y]); });
    return pts;
  }

  function canDrawArm(robot) {
    return !!robot && !robot.shape && !!(robot.links || PLANAR_PRESETS[robot.preset]);
  }

  // A scene: {duration, label, note, draw(ctx, canvas, t)} for any answer we can show.
  function scene(request, answer) {
    request = request || {};
    const traj = answer.trajectory || (answer.coefficients ? answer : null);
    const path = answer.path;
    if (path && path[0] && path[0].length <= 3 && !answer.coefficients) {
      const robot = request.robot || {}, box = bounds(request, answer);
      const timed = !!answer.trajectory, outlines = obstacleOutlines(request);
      const grown = !!body(robot, 0) || robot.shape === "circle" || (request.clearance || 0) > 0;
      const turning = path[0].length > 2;
      const t0 = timed ? traj.breakpoints[0] : 0, dur = timed ? traj.duration : path.length - 1;
      return {
        duration: dur, label: timed ? "t" : "path vertex",
        note: (timed ? "The robot follows the timed trajectory (x, y, theta)." :
          "A path has no timing: the slider moves along its vertices.") +
          (!grown ? "" : outlines.length > MAX_GROWN ? ` Too many obstacle cells (${outlines.length}) to draw the grown obstacles.` :
            turning ? " Light orange: the C-space obstacles at the robot's heading now (a slice of the (x, y, theta) obstacles)." :
              " Light orange: the C-space obstacles (the obstacles grown by the robot and the clearance)."),
        draw(ctx, canvas, t) {
          const v = view(canvas, box);
          const pose = timed ? evaluate(traj.breakpoints, traj.coefficients, t0 + t) : pathPose(path, t);
          drawGrown(ctx, v, request, outlines, pose.length > 2 ? pose[2] : robot.heading || 0);
          drawWorld(ctx, v, request);
          drawLine(ctx, v, path, "#c0392b", 1.5);
          drawLine(ctx, v, answer.smoothed_path, "#27ae60", 2);
          drawRobot(ctx, v, robot, pose);
        },
      };
    }
    if (!traj) return null;
    const t0 = traj.breakpoints[0];
    if (canDrawArm(request.robot)) {
      const robot = request.robot, reach = 1.2 * armReach(robot, traj);
      return {
        duration: traj.duration, label: "t",
        note: "Planar arm, x-y plane; the red line is the hand's path.",
        draw(ctx, canvas, t) {
          const v = view(canvas, [-reach, -reach, reach, reach]);
          const hand = [];
          for (let k = 0; k <= 100; k++) {
            const q = evaluate(traj.breakpoints, traj.coefficients, t0 + (traj.duration * k) / 100);
            const pts = armPoints(robot, q); hand.push(pts[pts.length - 1]);
          }
          drawLine(ctx, v, hand, "#c0392b", 1);
          const pts = armPoints(robot, evaluate(traj.breakpoints, traj.coefficients, t0 + t));
          drawLine(ctx, v, pts, "#2c5f8a", 5);
          ctx.fillStyle = "#000"; pts.forEach((p) => { ctx.beginPath(); ctx.arc(v.x(p[0]), v.y(p[1]), 4, 0, 2 * Math.PI); ctx.fill(); });
        },
      };
    }
    return jointGauges(traj, t0);
  }

  function armReach(robot, traj) {
    let r = 0.1;
    for (let k = 0; k <= 20; k++) {
      const q = evaluate(traj.breakpoints, traj.coefficients, traj.breakpoints[0] + (traj.duration * k) / 20);
      armPoints(robot, q).forEach((p) => { r = Math.max(r, Math.abs(p[0]), Math.abs(p[1])); });
    }
    return r;
  }

  function jointGauges(traj, t0) {
    let lo = Infinity, hi = -Infinity;
    for (let k = 0; k <= 200; k++) {
      evaluate(traj.breakpoints, traj.coefficients, t0 + (traj.duration * k) / 200).forEach((q) => { lo = Math.min(lo, q); hi = Math.max(hi, q); });
    }
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    return {
      duration: traj.duration, label: "t",
      note: "No robot model in the request: each joint is a gauge (its position between the motion's extremes).",
      draw(ctx, canvas, t) {
        const q = evaluate(traj.breakpoints, traj.coefficients, t0 + t), rowH = Math.min(40, (canvas.height - 20) / q.length);
        ctx.font = "12px sans-serif";
        q.forEach((value, j) => {
          const y = 10 + j * rowH, x = 60 + ((value - lo) / (hi - lo)) * (canvas.width - 100);
          ctx.fillStyle = "#ddd"; ctx.fillRect(60, y + 4, canvas.width - 100, rowH - 10);
          ctx.fillStyle = `hsl(${(j * 57) % 360},60%,45%)`; ctx.fillRect(x - 3, y, 6, rowH - 2);
          ctx.fillStyle = "#000"; ctx.fillText(`q${j} ${value.toFixed(3)}`, 4, y + rowH / 2 + 4);
        });
      },
    };
  }

  return { evaluate, scene, canDrawArm, hull };
})();
