// The progress page in a real headless Chromium (Debian's) driven by playwright-core:
// submit a quick campaign from the form, watch the progress bar reach 100 %, check every plot
// rendered, keep a screenshot, and check the verified angle of repose through the API.
//
// usage: node page_test.mjs SOILCAL_BINARY WEB_DIR ARTIFACT_DIR
import { spawn } from "node:child_process";
import { mkdirSync, rmSync } from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";
import os from "node:os";

const [binary, webDir, artifacts] = process.argv.slice(2);
const require = createRequire(path.resolve(webDir, "package.json"));
const { chromium } = require("playwright-core");

const timeoutMs = Number(process.env.SOILCAL_PAGE_TEST_TIMEOUT_S || 1500) * 1000;
const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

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
  const page = await browser.newPage({ viewport: { width: 1400, height: 2200 } });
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

  // The fitted parameter set through the API: verified, within the measured sd of the target.
  const id = await page.$eval("#campaign-table tbody tr.selected", (e) => e.dataset.id);
  const params = await (await fetch(`${url}api/campaigns/${id}/parameters`)).json();
  const v = params.verification;
  console.log(`verified AoR ${v?.mean?.toFixed(3)} +- ${v?.sd?.toFixed(3)} deg (target 44.32 +- 2.001), p = ${v?.p?.toFixed(3)}`);
  check(params.verified === true, "verification passed (Welch t-test against the measurement)");
  check(Math.abs(v.mean - 44.32) <= 2.001, "the verified AoR is within the measured sd of 44.32");
  check(typeof params.parameters.soil_soil_static_friction === "number" && typeof params.parameters.jkr_surface_energy_J_m2 === "number",
        "the parameter set is complete (Table 6 names)");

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
