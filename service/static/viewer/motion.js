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
      const i = occ.info, o = i.origin.position, r = i.resolution, th = occ.threshold ?? 50;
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

  function armPoints(robot, q) { // planar links (x-y) or a standard DH chain (x-z projection)
    const links = robot.links || PLANAR_PRESETS[robot.preset];
    if (links) {
      let x = 0, y = 0, a = 0; const pts = [[0, 0]];
      links.forEach((l, i) => { a += q[i]; x += l * Math.cos(a); y += l * Math.sin(a); pts.push([x, y]); });
      return pts;
    }
    let T = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]; const pts = [[0, 0]];
    robot.dh.forEach((row, i) => {
      const prism = row.joint === "prismatic", th = (prism ? 0 : q[i]) + (row.theta || 0);
      const d = (row.d || 0) + (prism ? q[i] : 0), al = row.alpha || 0, a = row.a || 0;
      const ct = Math.cos(th), st = Math.sin(th), ca = Math.cos(al), sa = Math.sin(al);
      const L = [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d]];
      T = T.map((r) => [0, 1, 2, 3].map((c) => r[0] * L[0][c] + r[1] * L[1][c] + r[2] * L[2][c] + (c === 3 ? r[3] : 0)));
      pts.push([T[0][3], T[2][3]]);
    });
    return pts;
  }

  function canDrawArm(robot) {
    return !!robot && !robot.shape && !!(robot.links || PLANAR_PRESETS[robot.preset] || robot.dh);
  }

  // A scene: {duration, label, note, draw(ctx, canvas, t)} for any answer we can show.
  function scene(request, answer) {
    request = request || {};
    const traj = answer.trajectory || (answer.coefficients ? answer : null);
    const path = answer.path;
    if (path && path[0] && path[0].length <= 3 && !answer.coefficients) {
      const robot = request.robot || {}, box = bounds(request, answer);
      const timed = !!answer.trajectory;
      const t0 = timed ? traj.breakpoints[0] : 0, dur = timed ? traj.duration : path.length - 1;
      return {
        duration: dur, label: timed ? "t" : "path vertex",
        note: timed ? "The robot follows the timed trajectory (x, y, theta)." :
          "A path has no timing: the slider moves along its vertices.",
        draw(ctx, canvas, t) {
          const v = view(canvas, box);
          drawWorld(ctx, v, request);
          drawLine(ctx, v, path, "#c0392b", 1.5);
          drawLine(ctx, v, answer.smoothed_path, "#27ae60", 2);
          const pose = timed ? evaluate(traj.breakpoints, traj.coefficients, t0 + t) : pathPose(path, t);
          drawRobot(ctx, v, robot, pose);
        },
      };
    }
    if (!traj) return null;
    const t0 = traj.breakpoints[0];
    if (canDrawArm(request.robot)) {
      const robot = request.robot, reach = 1.2 * armReach(robot, traj);
      const planar = !robot.dh;
      return {
        duration: traj.duration, label: "t",
        note: planar ? "Planar arm, x-y plane; the red line is the hand's path." :
          "DH arm, x-z projection of its joint origins; the red line is the hand's path.",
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

  return { evaluate, scene };
})();
