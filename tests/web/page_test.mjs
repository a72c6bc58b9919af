// The progress page in a real headless Chromium (Debian's) driven by playwright-core:
// submit a quick campaign from the form, watch the progress bar reach 100 %, check every plot
// rendered, keep a screenshot, and check that the page shows the verification outcome, pass or
// fail, with the numbers the API has (and, on a failure, why and what to try). Whether a quick
// campaign calibrates is decided by seed noise (a smoke preset): the test asserts what the page
// does with either outcome, never which outcome it is.
//
// usage: node page_test.mjs SOILCAL_BINARY WEB_DIR ARTIFACT_DIR
//   SOILCAL_PAGE_SEED   the campaign's seed (default 1)
import { spawn } from "node:child_process";
import { mkdirSync, readFileSync, rmSync } from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";
import os from "node:os";

const [binary, webDir, artifacts] = process.argv.slice(2);
const require = createRequire(path.resolve(webDir, "package.json"));
const { chromium } = require("playwright-core");

const timeoutMs = Number(process.env.SOILCAL_PAGE_TEST_TIMEOUT_S || 1500) * 1000;
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

// The page states the verification outcome the API reports, with its numbers; a failure also
// says why (the means tried against the band) and what to try (fields of the plan with values).
async function checkVerificationShown(page, params) {
  const v = params.verification;
  console.log(`verification ${params.verified ? "passed" : "failed"}: ${v.mean.toFixed(3)} +- ${v.sd.toFixed(3)} deg ` +
              `(target ${v.target_mean} +- ${v.target_sd}), p = ${v.p.toFixed(3)}`);
  check(typeof params.verified === "boolean", `the API reports the verification outcome (verified = ${params.verified})`);
  const outcome = await page.$eval("#verification-outcome", (e) => ({ o: e.dataset.outcome, text: e.textContent })).catch(() => null);
  check(outcome?.o === (params.verified ? "passed" : "failed"), `the page shows the outcome (${outcome?.o})`);
  check(outcome?.text.includes(v.mean.toFixed(2)) && outcome?.text.includes(v.sd.toFixed(2)) && outcome?.text.includes(v.p.toFixed(3)),
        "the outcome carries the verified mean, sd and Welch p");
  if (params.verified) {
    check(Math.abs(v.mean - v.target_mean) <= v.target_sd && v.p >= 0.05, "a passed verification meets its criterion");
    check(await page.$("#diagnosis") === null, "a passed verification shows no diagnosis");
    return;
  }
  const d = params.diagnosis;
  check(d && d.attempts.length >= 1 && d.what_to_try.length >= 1, "a failed verification comes with a diagnosis (why, what to try)");
  const why = await page.$eval("#diagnosis .why", (e) => e.textContent).catch(() => "");
  check(d.attempts.every((a) => why.includes(a.mean_deg.toFixed(2))), "the page says why: every verified mean against the band");
  const tries = await page.$$eval("#diagnosis .what-to-try li", (li) => li.map((e) => e.textContent));
  check(tries.length === d.what_to_try.length && tries.every((t) => /\d/.test(t)),
        `the page lists what to try with numbers (${tries.length}: ${tries.map((t) => t.split(":")[0]).join("; ")})`);
}

// The parameter set downloads as a JSON file with every factor and a finite value for each.
async function checkParametersDownload(page, spec) {
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download-parameters")]);
  const file = await download.path();
  const doc = JSON.parse(readFileSync(file, "utf8"));
  const names = spec.factors.map((f) => f.parameter);
  check(names.every((n) => Number.isFinite(doc.parameters?.[n])) && Object.values(doc.parameters).every(Number.isFinite),
        `the parameter set downloads complete (${Object.keys(doc.parameters || {}).length} parameters, every factor)`);
}

// A campaign opens from its address after a reload, a run link opens that run, back returns.
// The calibrated soil in the subsoiler bin, from the page: a depth below the bin is refused
// naming the field; two depths run, the draft plot, a run's forces and the furrow are drawn.
async function checkTillage(page, url, id) {
  await page.goto(`${url}#/campaigns/${id}`);
  await page.waitForSelector("#tillage:not([hidden])");
  await page.fill("#tillage-form input[name=depths_m]", "0.02, 0.9");
  await page.click("#tillage-form button");
  await page.waitForFunction(() => document.querySelector("#tillage-errors").textContent.includes("depths_m[1]"));
  check(true, "a working depth below the bin is refused naming depths_m[1]");
  await page.fill("#tillage-form input[name=depths_m]", "0.02, 0.04");
  await page.click("#tillage-form button");
  await page.waitForFunction(() => document.querySelector("#tillage-outcome")?.dataset.runs === "2" &&
    document.querySelector("#plot-tillage-run .main-svg") && document.querySelector("#plot-furrow .main-svg") &&
    document.querySelector("#campaign-table tbody tr.selected .state")?.textContent === "done", null, { timeout: timeoutMs });
  const tillage = (await (await fetch(`${url}api/campaigns/${id}/parameters`)).json()).tillage;
  const drafts = tillage.analysis.conditions.map((c) => c.draft_N.mean);
  check(drafts.length === 2 && drafts[1] > drafts[0],
        `the draft rises with working depth (${drafts.map((d) => d.toFixed(2)).join(" N, ")} N at 20, 40 mm)`);
  const points = await page.$$eval("#plot-draft .scatterlayer .point", (e) => e.length);
  check(points === 2, `the draft plot shows both conditions (${points})`);
  await page.locator("#tillage").screenshot({ path: path.join(artifacts, "tillage_panel.png") });  // docs/images/tillage_page.png
}

async function checkAddresses(page, url, id) {
  await page.goto(`${url}#/campaigns/${id}`);
  await page.reload();
  await page.waitForFunction((cid) => document.querySelector("#detail-title")?.textContent.startsWith(`Campaign ${cid}:`) &&
                                      document.querySelector("#campaign-table tbody tr.selected")?.dataset.id === String(cid), id);
  check(true, `#/campaigns/${id} opens the campaign after a reload`);
  // A locator, not an element handle: the table is redrawn on every poll.
  const link = page.locator("#points-table tbody tr a.run-link").first();
  const run = Number(await link.textContent());
  await link.click();
  await page.waitForFunction((r) => document.querySelector("#heap-caption").textContent.startsWith(`Heap of run ${r} `), run);
  check(await page.evaluate(() => location.hash) === `#/campaigns/${id}/runs/${run}`, `a run link opens run ${run} at its own address`);
  await page.goBack();
  await page.waitForFunction((cid) => location.hash === `#/campaigns/${cid}`, id);
  check(true, "the back button returns to the campaign");
}

mkdirSync(artifacts, { recursive: true });
const db = path.join(os.tmpdir(), `soilcal_page_${process.pid}.sqlite`);
for (const s of ["", "-wal", "-shm"]) rmSync(db + s, { force: true });

const server = spawn(binary, ["serve", "--port", "0", "--db", db, "--workers", "2", "--web", webDir], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve, reject) => {
  let out = "";
  server.stdout.on("data", (d) => {
    out += d;
    const m = out.match(/serving (http:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  server.on("exit", (code) => reject(new Error(`server exited with ${code}`)));
  setTimeout(() => reject(new Error("server did not start")), 20000);
});
console.log(`server at ${url}`);

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 2200 }, acceptDownloads: true });
  page.on("pageerror", (e) => failures.push(`page error: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => document.querySelector("textarea[name=spec]").value.includes("plackett") ||
                                   document.querySelector("textarea[name=spec]").value.includes("\"pb\""));
  const spec = JSON.parse(await page.inputValue("textarea[name=spec]"));
  check(spec.plan.pb.runs === 12 && spec.target.aor_mean_deg === 44.32, "the form is filled with the paper's plan");

  // A wrong value is refused with the field named, and nothing is created.
  await page.fill("input[name=aor_mean_deg]", "120");
  await page.click("button[type=submit]");
  await page.waitForFunction(() => document.querySelector("#form-errors").textContent.includes("target.aor_mean_deg"));
  check(true, "an out-of-range target is refused naming target.aor_mean_deg");

  await page.fill("input[name=aor_mean_deg]", "44.32");
  await page.fill("input[name=seed]", process.env.SOILCAL_PAGE_SEED || "1");
  await page.selectOption("select[name=preset]", "quick");
  await page.click("button[type=submit]");
  await page.waitForSelector("#campaign-table tbody tr[data-id]");
  const started = Date.now();
  let last = -1;
  while (Date.now() - started < timeoutMs) {
    const pct = await page.$eval("#overall-progress .bar", (e) => Number(e.dataset.progress)).catch(() => 0);
    const st = await page.$eval("#campaign-table tbody tr.selected .state", (e) => e.textContent).catch(() => "");
    if (pct !== last) { console.log(`progress ${pct}% (${st}) after ${Math.round((Date.now() - started) / 1000)} s`); last = pct; }
    if (st === "done" || st === "failed" || st === "cancelled") break;
    await page.waitForTimeout(2000);
  }
  await page.waitForTimeout(3000);  // one more poll draws the last plots
  const state = await page.$eval("#campaign-table tbody tr.selected .state", (e) => e.textContent);
  check(state === "done", `the campaign finished (state ${state})`);
  const pct = await page.$eval("#overall-progress .bar", (e) => Number(e.dataset.progress));
  check(pct === 100, `the progress bar reached 100% (${pct}%)`);
  for (const id of ["plot-pareto", "plot-path", "plot-pva", "plot-contour", "plot-verify", "plot-heap"]) {
    const drawn = await page.$eval(`#${id}`, (e) => e.classList.contains("js-plotly-plot") && e.querySelectorAll("svg.main-svg").length > 0);
    check(drawn, `plot ${id} rendered`);
  }
  const contourLines = await page.$$eval("#plot-contour .contourlines path", (p) => p.length).catch(() => 0);
  check(contourLines > 0, `the contour plot has contour lines (${contourLines})`);
  await page.screenshot({ path: path.join(artifacts, "campaign_page.png"), fullPage: true });
  console.log(`screenshot: ${path.join(artifacts, "campaign_page.png")}`);

  const id = await page.$eval("#campaign-table tbody tr.selected", (e) => e.dataset.id);
  check(await page.evaluate(() => location.hash) === `#/campaigns/${id}`, "the open campaign has its own address (#/campaigns/ID)");
  const params = await (await fetch(`${url}api/campaigns/${id}/parameters`)).json();
  await checkVerificationShown(page, params);
  // the virtual test's bias against the 1.5 mm particles, over the screening's design
  const bias = params.preset_bias?.over_pb_design;
  const biasShown = await page.$eval("#preset-bias", (e) => e.textContent).catch(() => "");
  check(bias && biasShown.includes(`RMS ${bias.rms_deg.toFixed(1)}`) && biasShown.includes(`${bias.points} design points`),
        `the page states the preset's bias over the PB design (${biasShown.replace(/\s+/g, " ").trim().slice(0, 90)})`);
  // the surface's precision: the first solution's SE in the predicted-against-actual title
  const bb = await (await fetch(`${url}api/campaigns/${id}/stages/bb`)).json();
  const se = bb.analysis?.solutions?.[0]?.prediction_se_deg;
  const pvaTitle = await page.$eval("#plot-pva .gtitle", (e) => e.textContent).catch(() => "");
  check(se != null && pvaTitle.includes(`solution 1 ± ${se.toFixed(2)}°`),
        `the surface plot states the first solution's prediction SE (${pvaTitle})`);
  await checkParametersDownload(page, spec);
  await checkAddresses(page, url, id);
  await checkTillage(page, url, id);

  // Direct shear measurements arrive after the AoR calibration: the campaign goes on to validate
  // the parameters on them, and the page shows the envelope and the residual per normal stress.
  // Up to 60 kPa: the AoR calibration leaves the shear modulus in the PB range (1e6-5e6 Pa),
  // and such soft spheres overlap beyond half a radius at 200-300 kPa (the paper raised it to
  // 3e7 Pa for its DS test; the hidden-effect test covers 50-300 kPa with Table 6).
  const ds = { direct_shear: [15, 30, 45, 60].map((s) => ({ normal_stress_kPa: s, shear_strength_kPa: [8 + 0.5 * s, 10 + 0.5 * s, 9 + 0.5 * s] })) };
  const posted = await (await fetch(`${url}api/campaigns/${id}/measurements`, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(ds) })).json();
  check(posted.validation_started === true, "posting direct shear data to the finished campaign starts its validation");
  await page.waitForFunction(() => (!document.querySelector("#validation").hidden &&
    document.querySelector("#plot-envelope .main-svg") && document.querySelector("#plot-residual .main-svg")) ||
    document.querySelector("#campaign-table tbody tr.selected .state")?.textContent === "failed", null, { timeout: timeoutMs });
  const after = await (await fetch(`${url}api/campaigns/${id}`)).json();
  check(after.state !== "failed", `the validation runs (state ${after.state}${after.error ? ": " + after.error : ""})`);
  const report = await (await fetch(`${url}api/campaigns/${id}/report`)).json();
  check(report.before.direct_shear.levels.length === 4, "the report compares the 4 measured normal stresses");
  const envelopePoints = await page.$$eval("#plot-envelope .scatterlayer .point", (e) => e.length);
  const expected = report.measured.direct_shear_points.length + report.before.simulated_points.length;
  check(envelopePoints === expected && report.before.simulated_points.length >= 4,
        `the envelope plot shows every measured and simulated point (${envelopePoints} of ${expected})`);
  check(/RMSE/.test(await page.$eval("#plot-residual", (e) => e.textContent)), "the residual plot names the RMSE");
  // the residual per test: the shear test's F on its shared scatter, the AoR's p, the joint p
  const residualTests = await page.$eval("#residual-tests", (e) => e.textContent).catch(() => "");
  check(/direct shear: F\(\d+, [\d.]+\) = [\d.]+, p = [\d.e+-]+/.test(residualTests) && /aor: p = /.test(residualTests) && /joint p = /.test(residualTests),
        `the page states the residual per test (${residualTests.trim().slice(0, 160)})`);
  // validated means agreement within the tolerances; the page says which, and why not
  const agreement = await page.$eval("#agreement", (e) => e.textContent).catch(() => "");
  check(/^(Validated|Not validated|Agreement undetermined)/.test(agreement.trim()) && /aor (agrees|undetermined|fails)/.test(agreement),
        `the page states the agreement per test (${agreement.trim().slice(0, 120)})`);
  // the added effect's interval as the result line prints it (the recal stage is not reached
  // here): an open end marked, the widening when the tests conflict
  const interval = await page.evaluate(() => intervalText({ low: 2.18e5, high: 3.04e5, level: 0.95, open_low: false, open_high: true, dispersion: 1.74 }));
  check(/\(95 % interval 2\.18e\+5 to\s+&ge; 3\.04e\+5, widened 1\.32x: the tests disagree\)/.test(interval),
        `the added effect's interval names its level, open end and widening (${interval.replace(/\s+/g, " ")})`);
  await page.screenshot({ path: path.join(artifacts, "validation_page.png"), fullPage: true });
  await fetch(`${url}api/campaigns/${id}/cancel`, { method: "POST" });
} catch (e) {
  failures.push(`exception: ${e.stack || e}`);
} finally {
  await browser.close();
  server.kill("SIGTERM");
}
console.log(`${failures.length === 0 ? "PASS" : "FAIL"}: ${failures.length} failure(s)`);
for (const f of failures) console.log(`  - ${f}`);
process.exit(failures.length === 0 ? 0 : 1);
