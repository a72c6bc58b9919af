// soilcal progress page: polls the REST API and draws with plotly.js (vendored from npm).
"use strict";

const state = { selected: null, defaults: null, drawn: {} };
const $ = (sel) => document.querySelector(sel);

async function api(path, options = {}) {
  const res = await fetch(path, options);
  const body = res.status === 204 ? null : await res.json();
  if (!res.ok) throw Object.assign(new Error(body?.error?.message || res.statusText), { body, status: res.status });
  return body;
}

function bar(fraction) {
  const pct = Math.round(100 * (fraction || 0));
  return `<span class="bar" data-progress="${pct}"><span style="width:${pct}%"></span></span> ${pct}%`;
}

function eta(seconds) {
  if (seconds == null) return "";
  return seconds > 90 ? `${Math.round(seconds / 60)} min` : `${Math.round(seconds)} s`;
}

// ---- submit form ----
async function loadDefaults() {
  await fillDefaults($("#campaign-form").preset.value);
}

// The full spec follows the preset: its heap estimator and pilot differ (quick: a smoke test).
async function fillDefaults(preset) {
  state.defaults = await api("/api/defaults?preset=" + encodeURIComponent(preset));
  $("#campaign-form textarea[name=spec]").value = JSON.stringify(state.defaults, null, 2);
}
$("#campaign-form").preset.addEventListener("change", (event) => fillDefaults(event.target.value));

$("#campaign-form").addEventListener("submit", async (event) => {
  event.preventDefault();
  const form = event.target;
  const errors = $("#form-errors");
  errors.textContent = "";
  // an unedited spec of another preset (the change event may not have refilled it yet)
  const untouched = form.spec.value === JSON.stringify(state.defaults, null, 2);
  if (untouched && state.defaults.preset !== form.preset.value) await fillDefaults(form.preset.value);
  let spec;
  try {
    spec = JSON.parse(form.spec.value || "{}");
  } catch (e) {
    errors.textContent = "The spec is not valid JSON: " + e.message;
    return;
  }
  spec.name = form.name.value;
  spec.preset = form.preset.value;
  spec.seed = Number(form.seed.value);
  spec.target = Object.assign(spec.target || {}, {
    aor_mean_deg: Number(form.aor_mean_deg.value), aor_sd_deg: Number(form.aor_sd_deg.value) });
  try {
    const created = await api("/api/campaigns", { method: "POST", headers: { "Content-Type": "application/json" },
                                                  body: JSON.stringify(spec) });
    location.hash = campaignPath(created.id);
  } catch (e) {
    const details = e.body?.error?.details;
    errors.textContent = details ? details.map((d) => `${d.field}: ${d.problem}`).join("\n") : e.message;
  }
});

// ---- campaign list ----
async function refreshList() {
  const { campaigns } = await api("/api/campaigns");
  $("#campaign-table tbody").innerHTML = campaigns.map((c) => `
    <tr data-id="${c.id}" class="${c.id === state.selected ? "selected" : ""}">
      <td>${c.id}</td><td>${escape(c.name)}</td><td class="state">${c.state}</td><td>${c.current_stage || ""}</td>
      <td class="progress">${bar(c.progress)}</td><td>${eta(c.eta_s)}</td>
      <td>${c.state === "running" || c.state === "queued" ? `<button data-cancel="${c.id}">cancel</button>` : ""}</td>
    </tr>`).join("");
}

$("#campaign-table").addEventListener("click", async (event) => {
  const cancel = event.target.dataset.cancel;
  if (cancel) {
    await api(`/api/campaigns/${cancel}/cancel`, { method: "POST" });
    return refresh();
  }
  const row = event.target.closest("tr[data-id]");
  if (row) location.hash = campaignPath(Number(row.dataset.id));
});

// ---- addresses: #/campaigns/7 opens a campaign, #/campaigns/7/runs/31 one of its runs ----
const campaignPath = (id) => `#/campaigns/${id}`;
const runPath = (id, run) => `#/campaigns/${id}/runs/${run}`;

function route() {
  const m = location.hash.match(/^#\/campaigns\/(\d+)(?:\/runs\/(\d+))?$/);
  if (!m) return;
  const id = Number(m[1]), run = m[2] ? Number(m[2]) : null;
  if (id !== state.selected) select(id);
  if (run !== (state.pinnedRun ?? null)) { state.pinnedRun = run; state.heapRun = null; }
  refresh();
}
window.addEventListener("hashchange", route);

function select(id) {
  state.selected = id;
  state.drawn = {};
  state.heapRun = null;
  state.pinnedRun = null;
  state.path = state.pathCheck = null;
  $("#detail").hidden = false;
}

// ---- one campaign ----
async function refreshDetail() {
  const id = state.selected;
  if (!id) return;
  const c = await api(`/api/campaigns/${id}`);
  $("#detail-title").textContent = `Campaign ${c.id}: ${c.name} — ${c.state}`;
  $("#stage-bars").innerHTML = `<div class="stage"><b>overall</b> <span id="overall-progress">${bar(c.progress)}</span></div>` +
    c.stages.map((s) => `<div class="stage">${s.name} (${s.state}) ${bar(s.fraction)}${s.state === "planned" ? "" :
      ` <a class="stage-csv" href="/api/campaigns/${id}/stages/${s.name}.csv" download title="runs as CSV (Design-Expert, soilcal doe analyze)">CSV</a>`}</div>`).join("");
  $("#events").innerHTML = c.events.slice(0, 12).map((e) => `<li>${new Date(e.at * 1000).toLocaleTimeString()} ${escape(e.message)}</li>`).join("");

  const { points } = await api(`/api/campaigns/${id}/points`);
  $("#points-table tbody").innerHTML = points.map((p) => `
    <tr data-run="${p.run_id}" class="${p.run_id === state.pinnedRun ? "selected" : ""}"><td><a class="run-link" href="${runPath(id, p.run_id)}">${p.run_id}</a></td><td>${p.stage}</td><td>${p.point}</td><td>${p.replicate}</td>
      <td>${p.status}${p.error ? " — " + escape(p.error) : ""}</td><td>${p.status === "running" ? bar(p.progress) + " " + (p.phase || "") : ""}</td>
      <td>${p.response == null ? "" : p.response.toFixed(2)}</td><td>${p.wall_s == null ? "" : p.wall_s.toFixed(1)}</td></tr>`).join("");

  for (const s of c.stages) {
    if (s.state === "planned") continue;
    const key = `${s.name}:${s.state}:${s.finished}`;
    if (state.drawn[s.name] === key) continue;
    const stage = await api(`/api/campaigns/${id}/stages/${s.name}`);
    drawStage(stage, c);
    state.drawn[s.name] = key;
  }
  const lastDone = points.filter((p) => p.status === "done").pop();
  const heapRun = state.pinnedRun || lastDone?.run_id;
  if (heapRun && heapRun !== state.heapRun) {
    state.heapRun = heapRun;
    const run = await api(`/api/campaigns/${id}/runs/${heapRun}`);
    if (run.result?.curve) drawShearCurve(run);
    else if (run.result?.series) drawTillageRun(run);
    else drawHeap(run);
  }
  const validating = c.stages.some((s) => /^ds(_\d+)?$/.test(s.name) && s.state !== "planned" && s.state !== "running");
  $("#validation").hidden = !validating;
  if (validating) {
    const key = c.stages.map((s) => `${s.name}:${s.state}`).join(",");
    if (state.drawn.report !== key) {
      drawValidation(await api(`/api/campaigns/${id}/report`));
      state.drawn.report = key;
    }
  }
  $("#tillage").hidden = !(c.state === "done" || c.stages.some((s) => s.name.startsWith("tillage")));
  $("#tillage-form button").disabled = c.state !== "done";
  if (c.state === "done") {
    const p = await api(`/api/campaigns/${id}/parameters`);
    const added = p.added_effect ? `<p class="ok">Added effect: <b>${escape(p.added_effect.name)}</b>,
      ${escape(p.added_effect.parameter)} = ${Number(p.added_effect.value).toPrecision(4)}${intervalText(p.added_effect.value_interval)}</p>` : "";
    $("#result").innerHTML = `${verificationText(p)}${diagnosisText(p.diagnosis)}${biasText(p.preset_bias)}${added}
      <p><a id="download-parameters" href="/api/campaigns/${id}/parameters" download="soilcal_campaign_${id}_parameters.json">parameters JSON</a>
      ${p.validation ? ` · <a href="/api/campaigns/${id}/report">validation report JSON</a>` : ""}</p>
      <pre>${escape(JSON.stringify(p.calibrated, null, 2))}</pre>`;
  } else if (c.state === "failed") {
    $("#result").innerHTML = `<p class="bad">${escape(c.error || "failed")}</p>`;
  } else {
    $("#result").innerHTML = "";
  }
}

$("#points-table").addEventListener("click", (event) => {
  const row = event.target.closest("tr[data-run]");
  if (row && !event.target.closest("a")) location.hash = runPath(state.selected, Number(row.dataset.run));
});

// The recalibrated value's profile interval, an open end marked: the data allow values beyond
// the design's edge there (stages stored before it have none).
function intervalText(vi) {
  if (!vi) return "";
  const end = (x, open, side) => (open ? (side < 0 ? "&le; " : "&ge; ") : "") + Number(x).toPrecision(3);
  return ` <span class="interval">(${Math.round(100 * vi.level)} % interval ${end(vi.low, vi.open_low, -1)} to
    ${end(vi.high, vi.open_high, 1)}${vi.dispersion > 1 ? `, widened ${Number(Math.sqrt(vi.dispersion)).toFixed(2)}x: the tests disagree` : ""})</span>`;
}

// The verification outcome, pass or fail, with its numbers and the criterion it was judged by.
function verificationText(p) {
  const v = p.verification;
  if (!v) return `<p id="verification-outcome" data-outcome="given">Given parameter set (no AoR calibration).</p>`;
  const within = v.within_target_sd ? "within" : "outside";
  return `<p id="verification-outcome" data-outcome="${p.verified ? "passed" : "failed"}" class="${p.verified ? "ok" : "bad"}">
    Verification ${p.verified ? "passed" : "failed"}: ${v.mean.toFixed(2)} &plusmn; ${v.sd.toFixed(2)} deg (n = ${v.n})
    against the measured ${v.target_mean} &plusmn; ${v.target_sd} deg: mean ${within} the measured sd, Welch p = ${v.p.toFixed(3)}
    (passes when the mean is within the measured sd and p &ge; alpha).</p>`;
}

// What the preset's coarse particles read against the paper's 1.5 mm ones (GET .../parameters:
// preset_bias): the calibrated set carries this bias of the virtual test.
function biasText(b) {
  const d = b?.over_pb_design;
  if (!d) return "";
  const sign = (x) => `${x >= 0 ? "+" : ""}${x.toFixed(1)}`;
  return `<p id="preset-bias" class="why">The virtual test against ${escape(b.against)} (${escape(b.estimator)}):
    ${sign(d.mean_deg)} deg on average over the screening's ${d.points} design points (RMS ${d.rms_deg.toFixed(1)},
    largest ${d.max_abs_deg.toFixed(1)}; ${d.columns_standing} of ${d.runs} runs left the column standing)${
    b.table6_deg != null ? `, ${sign(b.table6_deg)} deg at Table 6` : ""}.</p>`;
}

// Why no solution passed and what to change, with the numbers (GET .../parameters: diagnosis).
function diagnosisText(d) {
  if (!d) return "";
  const tries = d.what_to_try.map((t) => `<li><code>${escape(t.field)}</code>${t.value == null ? "" : ` = ${escape(t.value)}`}: ${escape(t.why)}</li>`).join("");
  return `<div id="diagnosis"><p class="why">${escape(d.why)}</p>
    ${tries ? `<p><b>What to try</b></p><ul class="what-to-try">${tries}</ul>` : ""}</div>`;
}

const layout = (title, x, y, extra = {}) => Object.assign({
  margin: { l: 50, r: 10, t: 30, b: 45 }, title: { text: title, font: { size: 13 } },
  xaxis: { title: { text: x } }, yaxis: { title: { text: y } }, showlegend: false }, extra);
const plot = (id, traces, lay) => Plotly.react(id, traces, lay, { displayModeBar: false, responsive: true });

function drawStage(stage, campaign) {
  const a = stage.analysis;
  if (!a || a.error) return;
  const target = campaign.spec.target.aor_mean_deg, sd = campaign.spec.target.aor_sd_deg;
  if (/^pb(_\d+)?$/.test(stage.name)) {
    const effects = [...a.effects].sort((p, q) => Math.abs(q.t) - Math.abs(p.t));
    plot("plot-pareto", [{ type: "bar", x: effects.map((e) => `${e.symbol} ${e.parameter}`), y: effects.map((e) => Math.abs(e.t)),
      marker: { color: effects.map((e) => (e.significant ? "#2d7d46" : "#9aa5b1")) },
      hovertext: effects.map((e) => `effect ${e.effect.toFixed(2)} deg, p = ${e.p?.toFixed(4)}`) }],
      layout(`|t| of each main effect (green: significant)${a.detectable_effect_deg != null ? `; detects ≥ ${a.detectable_effect_deg.toFixed(1)}° with 80 % power` : ""}${a.standing_columns ? `; ${a.standing_columns} runs: the column stood (no heap)` : ""}`,
        "", "|t|", { xaxis: { tickangle: -35, automargin: true } }));
  } else if (stage.name === "sa") {
    state.path = a;
    drawPath(target);
  } else if (stage.name === "sa_check") {
    state.pathCheck = a;
    drawPath(target);
  } else if (/^bb(_\d+)?$/.test(stage.name)) {
    const pv = a.predicted_vs_actual;
    const lo = Math.min(...pv.map((p) => Math.min(p.actual, p.predicted))), hi = Math.max(...pv.map((p) => Math.max(p.actual, p.predicted)));
    plot("plot-pva", [{ x: pv.map((p) => p.actual), y: pv.map((p) => p.predicted), mode: "markers" },
                      { x: [lo, hi], y: [lo, hi], mode: "lines", line: { color: "#9aa5b1" } }],
      layout(`R² ${a.r2.toFixed(3)}, adj ${a.adj_r2.toFixed(3)}${surfaceSizing(stage.design, a.solutions?.[0])}`, "actual AoR (deg)", "predicted AoR (deg)"));
    drawContour(stage, a, target);
  } else if (stage.name.startsWith("tillage")) {
    drawTillage(stage);
  } else if (stage.name.startsWith("verify")) {
    const vals = a.values;
    plot("plot-verify", [
      { x: vals.map((_, i) => i + 1), y: vals, mode: "markers", marker: { size: 10 }, name: "runs" },
      { x: [0.5, vals.length + 0.5], y: [target + sd, target + sd], mode: "lines", line: { width: 0 }, hoverinfo: "skip" },
      { x: [0.5, vals.length + 0.5], y: [target - sd, target - sd], mode: "lines", fill: "tonexty", fillcolor: "#b0002022", line: { width: 0 }, name: "measured ± sd" },
      { x: [0.5, vals.length + 0.5], y: [target, target], mode: "lines", line: { color: "#b00020" }, name: "measured mean" },
      { x: [0.5, vals.length + 0.5], y: [a.mean, a.mean], mode: "lines", line: { color: "#2d7d46", dash: "dash" }, name: "simulated mean" }],
      layout(`${a.passed ? "passed" : "failed"}: ${a.mean.toFixed(2)} ± ${a.sd.toFixed(2)} (p = ${a.p.toFixed(3)})`, "replicate", "AoR (deg)"));
  }
}

// How precisely the surface predicts: its replicates sized by the seed sd seen before it, and
// the first solution's SE (absent in campaigns stored before the surface was sized).
function surfaceSizing(design, solution) {
  const z = design.sizing;
  const sized = z ? `; ${design.replicates} replicates for SE ≤ ${z.se_deg.toFixed(2)}° (seed sd ${z.noise.sd_deg.toFixed(2)}°)` : "";
  const se = solution?.prediction_se_deg;
  return sized + (se != null ? `; solution 1 ± ${se.toFixed(2)}°` : "");
}

// The steepest path and, once run, its check: the best step and its neighbours on fresh seeds
// (the Box-Behnken centre is the step closest to the target there, "determined" when its margin
// over the runner-up exceeds 2 SE).
function drawPath(target) {
  const steps = state.path?.steps;
  if (!steps) return;
  const traces = [
    { x: steps.map((s) => s.step), y: steps.map((s) => s.mean), error_y: { array: steps.map((s) => s.sd) }, mode: "lines+markers", name: "simulated" },
    { x: steps.map((s) => s.step), y: steps.map((s) => s.predicted), mode: "lines", line: { dash: "dot" }, name: "first-order prediction" },
    { x: [steps[0].step, steps[steps.length - 1].step], y: [target, target], mode: "lines", line: { color: "#b00020" }, name: "target" }];
  let title = `best step ${state.path.best_step} (${state.path.best_relative_error_percent.toFixed(2)}% off)`;
  const check = state.pathCheck;
  if (check) {
    traces.push({ x: check.steps.map((s) => s.step + 0.08), y: check.steps.map((s) => s.mean), error_y: { array: check.steps.map((s) => s.sd) },
                  mode: "markers", marker: { symbol: "diamond", size: 9, color: "#2d7d46" }, name: "check (fresh seeds)" });
    title += `; check: step ${check.chosen_step} ` + (check.runner_up == null ? "" :
      `(${check.determined ? "determined" : "undetermined"}: margin ${check.margin_deg.toFixed(2)} ± ${check.margin_se_deg.toFixed(2)} deg over step ${check.runner_up})`);
  }
  plot("plot-path", traces, layout(title, "step", "AoR (deg)", { showlegend: true, legend: { orientation: "h", y: -0.25 } }));
}

function drawContour(stage, a, target) {
  const names = stage.design.factors.map((f) => f.name);
  const f0 = stage.design.factors[0], f1 = stage.design.factors[1];
  const grid = Array.from({ length: 41 }, (_, i) => -1 + i / 20);
  const predict = (x) => a.polynomial.reduce((sum, t) => sum + t.coef * t.exponents.reduce((p, e, j) => p * Math.pow(x[j] || 0, e), 1), 0);
  const z = grid.map((c1) => grid.map((c0) => predict([c0, c1, ...Array(names.length - 2).fill(0)])));
  const nat = (f, c) => (f.low + f.high) / 2 + c * (f.high - f.low) / 2;
  const xs = grid.map((c) => nat(f0, c)), ys = grid.map((c) => nat(f1, c));
  const sol = a.solutions?.[0];
  plot("plot-contour", [
    { type: "contour", x: xs, y: ys, z, colorscale: "Viridis", contours: { coloring: "heatmap", showlabels: true }, colorbar: { title: { text: "AoR" } } },
    { type: "contour", x: xs, y: ys, z, showscale: false, contours: { start: target, end: target, size: 1, coloring: "none" }, line: { color: "#ff3050", width: 3 }, name: "target" },
    ...(sol ? [{ x: [nat(f0, sol.coded[f0.name])], y: [nat(f1, sol.coded[f1.name])], mode: "markers", marker: { color: "#fff", size: 11, line: { color: "#000", width: 2 } }, name: "solution 1" }] : [])],
    layout(`AoR over ${stage.design.parameters[f0.name]} and ${stage.design.parameters[f1.name]}; red: ${target}°`,
      `${f0.name}: ${stage.design.parameters[f0.name]}`, `${f1.name}: ${stage.design.parameters[f1.name]}`));
}

function drawHeap(run) {
  const pts = run.result?.heap_points_mm;
  if (!pts || !pts.length) return;
  $("#heap-caption").textContent = `Heap of run ${run.run_id} (${run.stage} point ${run.point}): AoR ${run.response?.toFixed(2)}° — side view, colour = depth`;
  plot("plot-heap", [{ x: pts.map((p) => p[0]), y: pts.map((p) => p[2]), mode: "markers",
    marker: { size: pts.map((p) => Math.max(2, p[3] * 1.6)), color: pts.map((p) => p[1]), colorscale: "Earth", line: { width: 0 } } }],
    layout(`${pts.length} particles`, "x (mm)", "z (mm)", { yaxis: { title: { text: "z (mm)" }, scaleanchor: "x" } }));
}

// ---- direct shear validation ----
// The residual check per test: the shear test's F on its levels' shared scatter (doe/scatter_model),
// a one-level test's t as its p; then the joint p over the tests.
function residualTests(check) {
  if (!check) return "";
  const p = (x) => Number(x).toPrecision(2);
  const tests = check.tests.map((t) => `${escape(t.test.replace("_", " "))}: ${t.F_df ? `F(${t.levels}, ${Number(t.F_df).toFixed(1)}) = ${Number(t.F).toFixed(2)}, ` : ""}p = ${p(t.p)}${t.significant ? " fails" : ""}`);
  return `${tests.join("; ")}; joint p = ${p(check.joint_p)}`;
}

function drawValidation(r) {
  const b = r.before.direct_shear, a = r.after?.direct_shear;
  const fmt = (x, d = 2) => Number(x).toFixed(d);
  $("#validation-summary").innerHTML = `<table class="summary"><thead><tr><th></th><th>DS RMSE (kPa)</th><th>max rel. error</th>
      <th>c (kPa) sim / meas</th><th>&phi; (deg) sim / meas</th><th>AoR (deg)</th></tr></thead><tbody>
    <tr><td>before</td><td>${fmt(b.rmse_kPa)}</td><td>${fmt(100 * b.max_relative_error, 1)}%</td>
      <td>${fmt(b.cohesion_kPa, 1)} / ${fmt(b.measured_cohesion_kPa, 1)}</td><td>${fmt(b.friction_angle_deg, 1)} / ${fmt(b.measured_friction_angle_deg, 1)}</td>
      <td>${fmt(r.before.angle_of_repose.mean_deg)}</td></tr>
    ${a ? `<tr><td>after</td><td>${fmt(a.rmse_kPa)}</td><td>${fmt(100 * a.max_relative_error, 1)}%</td>
      <td>${fmt(a.cohesion_kPa, 1)} / ${fmt(a.measured_cohesion_kPa, 1)}</td><td>${fmt(a.friction_angle_deg, 1)} / ${fmt(a.measured_friction_angle_deg, 1)}</td>
      <td>${fmt(r.after.angle_of_repose.mean_deg)} ${r.after.angle_of_repose.within_measured_sd ? "(within sd)" : "(outside sd)"}</td></tr>` : ""}
    </tbody></table>
    <p id="residual-tests" class="${r.residual_significant ? "bad" : "ok"}">${r.residual_significant ? "Significant residual" : "No significant residual"}
      (${residualTests(r.before.residual)})${r.attribution ? ": " + escape(r.attribution.reason) : ""}.</p>
    ${r.agreement ? `<p id="agreement" class="${r.validated ? "ok" : r.agreement.verdict === "fails" ? "bad" : "warn"}">${r.validated ? "Validated" : r.agreement.verdict === "fails" ? "Not validated" : "Agreement undetermined"}
      (each test within &plusmn;tolerance at ${Math.round(100 * (1 - 2 * r.agreement.alpha))} %): ${escape(r.agreement_summary)}.</p>` : ""}
    ${r.residual_recheck ? `<p id="residual-recheck">Checked again on twice the seeds (${escape(r.residual_recheck.tests.join(", "))}):
      the first round was significant at ${fmt(r.residual_recheck.margin)} of its threshold.</p>` : ""}
    ${r.attribution?.seeds ? `<p id="effect-seeds">Evidence on ${escape(r.attribution.seeds.reason)}.</p>` : ""}`;
  const m = r.measured.direct_shear_points;
  const line = (env, name, color) => {
    const xs = [0, Math.max(...r.measured.levels_kPa) * 1.05];
    return { x: xs, y: xs.map((x) => env.cohesion_kPa + env.tan_phi * x), mode: "lines", line: { color, dash: "dot" }, name: `${name} Mohr-Coulomb` };
  };
  const traces = [
    { x: m.map((p) => p[0]), y: m.map((p) => p[1]), mode: "markers", marker: { color: "#000", symbol: "x", size: 9 }, name: "measured" },
    line(r.before.envelope_comparison.measured_envelope, "measured", "#000"),
    { x: r.before.simulated_points.map((p) => p[0]), y: r.before.simulated_points.map((p) => p[1]), mode: "markers", marker: { color: "#b00020", size: 8 }, name: "simulated before" },
    line(r.before.envelope_comparison.simulated_envelope, "before", "#b00020")];
  if (r.after) traces.push(
    { x: r.after.simulated_points.map((p) => p[0]), y: r.after.simulated_points.map((p) => p[1]), mode: "markers", marker: { color: "#2d7d46", size: 8 }, name: "simulated after" },
    line(r.after.envelope_comparison.simulated_envelope, "after", "#2d7d46"));
  plot("plot-envelope", traces, layout("τ against σ", "normal stress (kPa)", "shear strength (kPa)", { showlegend: true, legend: { orientation: "h", y: -0.3 } }));
  const bars = (cmp, name, color) => ({ type: "bar", name, marker: { color }, x: cmp.levels.map((l) => `${l.normal_stress_kPa} kPa`),
    y: cmp.levels.map((l) => l.residual_kPa), error_y: { array: cmp.levels.map((l) => l.standard_error_kPa) } });
  plot("plot-residual", [bars(b, "before", "#b00020"), ...(a ? [bars(a, "after", "#2d7d46")] : [])],
    layout(`RMSE ${fmt(b.rmse_kPa)}${a ? " → " + fmt(a.rmse_kPa) : ""} kPa`, "", "measured − simulated (kPa)", { showlegend: true, barmode: "group" }));
  if (r.attribution) {
    const cs = r.attribution.candidates;
    plot("plot-evidence", [{ type: "bar", x: cs.map((k) => k.name), y: cs.map((k) => Math.max(0, k.explained_fraction)),
      marker: { color: cs.map((k) => (k.name === r.attribution.chosen ? "#2d7d46" : "#9aa5b1")) },
      hovertext: cs.map((k) => `${k.parameter} = ${Number(k.value).toPrecision(3)}, AoR ${fmt(k.aor_predicted_deg)}°${k.aor_within_sd ? "" : " (AoR limit!)"}`) }],
      layout(`chosen: ${r.attribution.chosen ?? "none"}${r.attribution.seeds ? ` (${r.attribution.seeds.seeds} seed${r.attribution.seeds.seeds === 1 ? "" : "s"} per value)` : ""}`, "", "fraction of residual explained", { yaxis: { range: [0, 1], title: { text: "fraction explained" } } }));
  }
}

function drawShearCurve(run) {
  const c = run.result.curve;
  $("#shear-caption").textContent = `Direct shear run ${run.run_id} (${run.stage}) at ${run.result.normal_stress_kPa} kPa: peak ${run.result.peak_shear_kPa.toFixed(1)} kPa` +
    (run.result.bonds_formed ? `, bonds ${run.result.bonds_formed} formed / ${run.result.bonds_broken} broken` : "");
  plot("plot-shear-curve", [{ x: c.displacement_mm, y: c.shear_kPa, mode: "lines", line: { color: "#2a5d9f" } }],
    layout(`peak ${run.result.peak_shear_kPa.toFixed(1)} kPa`, "displacement (mm)", "shear stress (kPa)"));
}

// ---- tillage ----
// Draft against depth, one line per speed, with the seed sd; the trends' slopes in the title.
function drawTillage(stage) {
  const a = stage.analysis;
  const speeds = [...new Set(a.conditions.map((c) => c.condition.speed_m_s))];
  const traces = speeds.map((v) => {
    const cs = a.conditions.filter((c) => c.condition.speed_m_s === v && c.draft_N.n > 0);
    return { x: cs.map((c) => 1e3 * c.condition.depth_m), y: cs.map((c) => c.draft_N.mean), error_y: { array: cs.map((c) => c.draft_N.sd) },
             mode: "lines+markers", name: `${v} m/s` };
  });
  const trend = a.trends.map((t) => `${t.factor === "depth_m" ? "per 10 mm" : "per 0.1 m/s"} ` +
    `${(t.slope * (t.factor === "depth_m" ? 0.01 : 0.1)).toFixed(2)} ± ${(t.se * (t.factor === "depth_m" ? 0.01 : 0.1)).toFixed(2)} N` +
    `${t.significant ? "" : " (n.s.)"}`).join("; ");
  plot("plot-draft", traces, layout(`${stage.name}: ${trend || `${a.runs_finished} runs`}`, "working depth (mm)", "draft (N)",
    { showlegend: true, legend: { orientation: "h", y: -0.25 } }));
  $("#tillage-summary").innerHTML = `<p id="tillage-outcome" data-runs="${a.runs_finished}">${escape(stage.name)}: ${a.runs_finished} runs finished` +
    `${a.runs_failed ? `, ${a.runs_failed} failed` : ""}; ${a.conditions.map((c) => `${(1e3 * c.condition.depth_m).toFixed(0)} mm at ${c.condition.speed_m_s} m/s: ` +
    `${c.draft_N.mean.toFixed(2)} ${c.draft_N.n > 1 ? `± ${c.draft_N.sd.toFixed(2)} N (n = ${c.draft_N.n})` : "N (1 seed)"}`).join(", ")}.</p>`;
}

// One pull: the forces against travel (the stationary part shaded) and the furrow.
function drawTillageRun(run) {
  const r = run.result, s = r.series;
  const x = s.map((p) => 1e3 * p.x_m);
  $("#tillage-run-caption").textContent = `Tillage run ${run.run_id} (${run.stage}): draft ${r.draft_N.mean.toFixed(2)} ± ${r.draft_N.sd.toFixed(2)} N ` +
    `over the stationary part, ${r.particles} particles, bulk density ${r.bulk_density_kg_m3.toFixed(0)} kg/m³` +
    (r.compaction?.applied ? ` (compacted from ${r.compaction.fill_bulk_density_kg_m3.toFixed(0)} to the target ${r.compaction.target_kg_m3.toFixed(0)}` +
      `${r.compaction.reached ? "" : ", not reached"})` : "") +
    (r.bonds?.enabled ? `, bonds ${r.bonds.formed} formed / ${r.bonds.broken} broken` : "");
  plot("plot-tillage-run", [
    { x, y: s.map((p) => p.draft_N), mode: "lines", name: "draft", line: { color: "#2a5d9f" } },
    { x, y: s.map((p) => p.vertical_N), mode: "lines", name: "vertical", line: { color: "#2d7d46" } },
    { x, y: s.map((p) => p.lateral_N), mode: "lines", name: "lateral", line: { color: "#9aa5b1" } }],
    layout(`draft ${r.draft_N.mean.toFixed(2)} N`, "travel (mm)", "force (N)", { showlegend: true, legend: { orientation: "h", y: -0.25 } }));
  const f = r.furrow;
  plot("plot-furrow", [
    { x: f.y_mm, y: f.before_z_mm, mode: "lines", name: "before", line: { color: "#9aa5b1" } },
    { x: f.y_mm, y: f.after_z_mm, mode: "lines", name: "after", line: { color: "#8a5a2b" } }],
    layout(`over x ${f.x_from_mm.toFixed(0)}-${f.x_to_mm.toFixed(0)} mm`, "across the track y (mm)", "surface height (mm)",
      { showlegend: true, legend: { orientation: "h", y: -0.25 } }));
}

const numberList = (text) => text.split(",").map((t) => t.trim()).filter((t) => t).map(Number);

$("#tillage-form").addEventListener("submit", async (event) => {
  event.preventDefault();
  const form = event.target;
  const body = { depths_m: numberList(form.depths_m.value), speeds_m_s: numberList(form.speeds_m_s.value), replicates: Number(form.replicates.value) };
  const file = form.tool_stl.files[0];
  if (file) { body.tool_stl = await file.text(); body.tool_scale = Number(form.tool_scale.value); }
  const r = await fetch(`/api/campaigns/${state.selected}/tillage`, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  const j = await r.json();
  $("#tillage-errors").innerHTML = r.ok ? "" : (j.error.details || [{ field: j.error.field || "", problem: j.error.message }])
    .map((e) => `<div><code>${escape(e.field)}</code>: ${escape(e.problem)}</div>`).join("");
  if (r.ok) refresh();
});

function escape(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
}

async function refresh() {
  try {
    await refreshList();
    await refreshDetail();
  } catch (e) {
    console.error(e);
  }
}

loadDefaults().then(() => (location.hash ? route() : refresh()));
setInterval(refresh, 1500);
