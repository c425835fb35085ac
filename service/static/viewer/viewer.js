// waypath viewer: pick or paste a request, send it, see plots, motion, certificate, problems.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { examples: [], scene: null, playing: false, t: 0, last: 0, plotUrls: [], sessions: {} };

function setStatus(text) { $("status").textContent = text; }

function showProblem(problem) {
  const box = $("problem");
  if (!problem) { box.hidden = true; box.textContent = ""; return; }
  const lines = [`${problem.title || "Error"} (${problem.status || "?"}, ${problem.type || ""})`];
  if (problem.detail) lines.push(problem.detail);
  for (const e of problem.errors || []) lines.push(`• ${(e.loc || []).join(".")}: ${e.msg}`);
  const known = new Set(["type", "title", "status", "detail", "errors", "instance"]);
  for (const [k, v] of Object.entries(problem)) if (!known.has(k)) lines.push(`${k}: ${JSON.stringify(v)}`);
  box.textContent = lines.join("\n");
  box.hidden = false;
}

async function loadExamples() {
  const spec = await (await fetch("/openapi.json")).json();
  const select = $("example");
  for (const [path, ops] of Object.entries(spec.paths)) {
    const op = ops.post;
    if (!op || path.includes("{") || path === "/v1/plots") continue;
    const media = ((op.requestBody || {}).content || {})["application/json"] || {};
    for (const [name, ex] of Object.entries(media.examples || {})) {
      state.examples.push({ path, name, value: ex.value });
      const opt = document.createElement("option");
      opt.value = String(state.examples.length - 1);
      opt.textContent = `${path} — ${name}`;
      select.appendChild(opt);
    }
  }
  pickExample();
}

function pickExample() {
  const ex = state.examples[Number($("example").value)];
  if (!ex) return;
  $("endpoint").value = ex.path;
  $("body").value = JSON.stringify(ex.value, null, 1);
}

async function send() {
  let request;
  try { request = JSON.parse($("body").value); } catch (err) {
    showProblem({ title: "The request is not JSON", detail: String(err) }); return;
  }
  const endpoint = $("endpoint").value.trim();
  const url = endpoint + ($("store").checked ? (endpoint.includes("?") ? "&" : "?") + "store=true" : "");
  setStatus("sending…");
  document.body.dataset.state = "sending";
  const started = performance.now();
  const r = await fetch(url, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(request) });
  const answer = r.status === 204 ? {} : await r.json();
  setStatus(`${r.status} in ${(performance.now() - started).toFixed(0)} ms`);
  if (!r.ok) { showProblem(answer); document.body.dataset.state = "problem"; return; }
  showProblem(null);
  if (endpoint === "/v1/navigation" && answer.id) state.sessions[answer.id] = request;
  await showAnswer(request, answer, endpoint);
  if ($("store").checked || endpoint.startsWith("/v1/programs")) refreshLists();
}

async function fetchPlot(body, view) {
  const r = await fetch(`/v1/plots?format=svg&view=${view}`, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  });
  if (!r.ok) { showProblem(await r.json()); return null; }
  return URL.createObjectURL(await r.blob());
}

async function showPlots(request, answer) {
  state.plotUrls.forEach((u) => URL.revokeObjectURL(u));
  state.plotUrls = [];
  const views = [];
  const navigation = !!(answer.travelled || (answer.id && answer.position)); // no server plot
  if (answer.path && !navigation && !answer.coefficients) views.push("path"); // an arm plan: joints
  if (answer.coefficients || answer.trajectory) views.push("trajectory");
  const robot = request && request.robot;
  if (answer.coefficients && robot && !robot.shape && (robot.links || robot.dh || robot.preset || robot.urdf)) views.push("arm");
  const holder = $("plots");
  holder.replaceChildren();
  for (const view of views) {
    const body = view === "trajectory" && !request ? answer : Object.assign({}, answer, { request });
    const url = await fetchPlot(body, view);
    if (!url) continue;
    state.plotUrls.push(url);
    const img = document.createElement("img");
    img.alt = `${view} plot`;
    img.className = "plot";
    img.src = url;
    holder.appendChild(img);
  }
}

function showCertificate(verification) {
  const body = $("certificate").querySelector("tbody");
  body.replaceChildren();
  const verdict = $("verdict");
  if (!verification) { verdict.textContent = "No certificate in this answer."; return; }
  verdict.innerHTML = "";
  const span = document.createElement("span");
  span.className = verification.ok ? "ok" : "bad";
  span.textContent = verification.ok ? "ok: every check holds" : "NOT ok: failing checks in red";
  verdict.append(span, ` (tolerance ${verification.tolerance}, ${verification.checks.length} checks)`);
  const fmt = (x) => (x === null || x === undefined ? "" : typeof x === "number" ? Number(x.toPrecision(6)) : String(x));
  for (const c of verification.checks) {
    const tr = document.createElement("tr");
    if (!c.ok) tr.className = "fail";
    for (const key of ["kind", "quantity", "joint", "t", "expected", "actual", "residual", "ok", "note"]) {
      const td = document.createElement("td");
      td.textContent = fmt(c[key]);
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
}

function drawScene() {
  const canvas = $("scene"), ctx = canvas.getContext("2d");
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (!state.scene) return;
  state.scene.draw(ctx, canvas, state.t);
  $("clock").textContent = `${state.scene.label} = ${state.t.toFixed(3)} / ${state.scene.duration.toFixed(3)}`;
  $("time").value = String(Math.round((1000 * state.t) / (state.scene.duration || 1)));
}

function tick(now) {
  if (!state.playing || !state.scene) return;
  state.t += (now - state.last) / 1000;
  state.last = now;
  if (state.t >= state.scene.duration) { state.t = state.scene.duration; state.playing = false; $("play").textContent = "Play"; }
  drawScene();
  if (state.playing) requestAnimationFrame(tick);
}

function play() {
  if (!state.scene) return;
  state.playing = !state.playing;
  $("play").textContent = state.playing ? "Pause" : "Play";
  if (state.playing) {
    if (state.t >= state.scene.duration) state.t = 0;
    state.last = performance.now();
    requestAnimationFrame(tick);
  }
}

// The animation for an answer: navigation, a 3-D arm (geometry from /v1/robots/fk), or 2-D.
async function sceneFor(request, answer, endpoint) {
  const navigation = /^\/v1\/navigation(\/[^/]+\/observations)?$/.exec(endpoint || "");
  if (navigation && answer.id && state.sessions[answer.id]) return Navigation.sessionScene(state.sessions[answer.id], answer);
  if (answer.travelled && request && request.truth) return Navigation.simulationScene(request, answer);
  if (request && Arm3D.wants(request.robot)) {
    try { return await Arm3D.scene(request, answer); } catch (err) { showProblem(err.problem || { title: "3-D view failed", detail: String(err) }); return null; }
  }
  return Motion.scene(request, answer);
}

async function showAnswer(request, answer, endpoint) {
  $("answer").textContent = JSON.stringify(answer, null, 1).slice(0, 200000);
  showCertificate(answer.verification);
  state.scene = await sceneFor(request, answer, endpoint);
  state.t = 0;
  $("scene-note").textContent = state.scene ? state.scene.note :
    "This answer has nothing to animate (no path, travelled cells or piecewise polynomial).";
  drawScene();
  await showPlots(request, answer);
  document.body.dataset.state = "shown"; // every plot is in place (the browser test waits for it)
}

function listItem(text, onOpen) {
  const li = document.createElement("li"), a = document.createElement("a");
  a.textContent = text;
  a.addEventListener("click", onOpen);
  li.appendChild(a);
  return li;
}

async function openTrajectory(id) {
  const r = await fetch(`/v1/trajectories/${id}`);
  const answer = await r.json();
  if (!r.ok) { showProblem(answer); return; }
  showProblem(null);
  setStatus(`stored trajectory ${id}`);
  await showAnswer(null, answer);
}

async function openProgram(id) {
  const program = await (await fetch(`/v1/programs/${id}`)).json();
  $("endpoint").value = `/v1/programs/${id}/replay`;
  $("body").value = JSON.stringify({ method: "cubic", speed: program.speed ?? 1.0 }, null, 1);
  $("answer").textContent = JSON.stringify(program, null, 1);
  setStatus(`program ${program.name}: ${(program.points || []).length} points; Send replays it`);
}

async function refreshLists() {
  const trajectories = await (await fetch("/v1/trajectories?limit=50")).json();
  $("trajectories").replaceChildren(...trajectories.trajectories.map((t) =>
    listItem(`${t.method}, ${t.dof} joints, ${t.duration.toFixed(3)} s (${t.id.slice(0, 8)})`, () => openTrajectory(t.id))));
  const programs = await (await fetch("/v1/programs?limit=50")).json();
  $("programs").replaceChildren(...programs.programs.map((p) =>
    listItem(`${p.name}, ${p.dof} joints (${p.id.slice(0, 8)})`, () => openProgram(p.id))));
}

$("example").addEventListener("change", pickExample);
$("send").addEventListener("click", () => send().catch((err) => showProblem({ title: "Request failed", detail: String(err) })));
$("play").addEventListener("click", play);
Arm3D.attach($("scene"), () => { if (state.scene && state.scene.threeD) drawScene(); });
$("refresh").addEventListener("click", refreshLists);
$("time").addEventListener("input", () => {
  if (!state.scene) return;
  state.t = (Number($("time").value) / 1000) * state.scene.duration;
  drawScene();
});
loadExamples().then(refreshLists);
