#!/usr/bin/env node
// Opens RUN_DIR/report.html in headless Chromium (Debian's `chromium`) and checks that the page
// logs no console error, needs no network, shows the error plot with exactly one series per
// mode of RUN_DIR/summary.json on a logarithmic axis where every mode's line stands clear of the
// floor, one trajectory plot per mode with the walls and the truth and estimate of every robot,
// and the maps; then saves a screenshot as RUN_DIR/report.png.
// Usage: check_report.cjs RUN_DIR [--chromium PATH]. Exit 0 pass, 1 fail, 64 usage.
"use strict";
const { spawnSync } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

// Per Chromium invocation; the run is killed past it. A loaded 2-core machine took 107 s to
// dump the DOM of a 40 s paper run's page (7 MB, mostly the maps), an idle one a few seconds.
const kTimeoutMs = 150000;
// A readable error line: its median sits at least this fraction of the plot's height above the
// x axis (on one linear axis a centimetre line under a metre line sits at about 1 %).
const kMinMedianHeight = 0.05;

function pointList(text) {
  return text.trim().split(/\s+/).filter((p) => p.length > 0).map((p) => p.split(",").map(Number));
}

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted.length === 0 ? NaN : sorted[Math.floor(sorted.length / 2)];
}

// The visible error plot: a log y axis (data-y-scale), one readable series per mode.
function checkErrorPlot(plot, modes, failures) {
  if (!/data-y-scale="log"/.test(plot[1])) failures.push("the error plot's axis is not logarithmic");
  const frame = plot[2].match(/<rect class="frame" x="([^"]+)" y="([^"]+)" width="([^"]+)" height="([^"]+)"/);
  if (!frame) failures.push("the error plot has no frame");
  const series = [...plot[2].matchAll(/<polyline class="series" data-mode="([^"]+)"[^>]*points="([^"]*)"/g)];
  const seriesModes = series.map((s) => s[1]).sort();
  if (JSON.stringify(seriesModes) !== JSON.stringify([...modes].sort())) {
    failures.push(`plot series ${seriesModes.join(",")} but modes ${modes.join(",")}`);
  }
  for (const s of series) {
    const points = pointList(s[2]);
    if (points.length < 2) {
      failures.push(`series ${s[1]} has no line`);
      continue;
    }
    if (!frame) continue;
    const bottom = Number(frame[2]) + Number(frame[4]);
    const height = (bottom - median(points.map((p) => p[1]))) / Number(frame[4]);
    if (!(height >= kMinMedianHeight)) {
      failures.push(`series ${s[1]} lies flat on the axis (median at ${(100 * height).toFixed(1)} % of the height)`);
    }
  }
}

// One trajectory plot per mode: walls, and a truth and an estimate track of every robot.
function checkTrajectories(html, summary, failures) {
  let tracks = 0;
  for (const mode of Object.keys(summary.modes)) {
    const escaped = mode.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");
    const plot = html.match(new RegExp(`<svg class="trajectories" data-mode="${escaped}"[^>]*>([\\s\\S]*?)</svg>`));
    if (!plot) {
      failures.push(`no trajectory plot of mode ${mode}`);
      continue;
    }
    if (!/<g class="walls"[^>]*><line /.test(plot[1])) failures.push(`trajectories of ${mode}: no walls`);
    for (const robot of Object.keys(summary.modes[mode].robots)) {
      const track = (kind) => {
        const m = plot[1].match(new RegExp(`<polyline class="track" data-robot="${robot}" data-kind="${kind}"[^>]*points="([^"]*)"`));
        return m ? m[1] : null;
      };
      const truth = track("truth");
      const estimate = track("estimate");
      for (const [kind, points] of [["truth", truth], ["estimate", estimate]]) {
        if (points === null || pointList(points).length < 2) {
          failures.push(`trajectories of ${mode}: robot ${robot} has no ${kind} track`);
        } else {
          tracks++;
        }
      }
      if (truth !== null && truth === estimate) failures.push(`trajectories of ${mode}: robot ${robot}'s estimate is its truth`);
    }
  }
  return tracks;
}

function chromium(binary, profile, extra, url) {
  const args = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
    `--user-data-dir=${profile}`, "--enable-logging=stderr", "--v=0",
    "--virtual-time-budget=3000", ...extra, url,
  ];
  const result = spawnSync(binary, args, { encoding: "utf8", timeout: kTimeoutMs, killSignal: "SIGKILL",
                                           maxBuffer: 256 * 1024 * 1024 });
  if (result.error) throw new Error(`${binary}: ${result.error.message}`);
  return result;
}

function main() {
  const args = process.argv.slice(2);
  let runDir;
  let binary = "chromium";
  for (let i = 0; i < args.length; i++) {
    if (args[i] === "--chromium") binary = args[++i];
    else runDir = args[i];
  }
  if (!runDir) {
    console.error("usage: check_report.cjs RUN_DIR [--chromium PATH]");
    return 64;
  }
  const report = path.resolve(runDir, "report.html");
  const summary = JSON.parse(fs.readFileSync(path.resolve(runDir, "summary.json"), "utf8"));
  const modes = Object.keys(summary.modes);
  const html = fs.readFileSync(report, "utf8");
  const failures = [];

  // Self-contained: nothing fetched from elsewhere.
  const external = html.match(/(?:src|href)\s*=\s*"(?!data:|#)[^"]*"/g);
  if (external) failures.push(`external references: ${external.slice(0, 3).join(", ")}`);

  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "report-check-"));
  try {
    const url = "file://" + report;
    const dom = chromium(binary, profile, ["--dump-dom"], url);
    if (dom.status !== 0) failures.push(`chromium --dump-dom exited ${dom.status}: ${dom.stderr.slice(-500)}`);
    // Console messages are logged as `...:CONSOLE(line)] "text", source: ...` by Chromium.
    const consoleLines = dom.stderr.split("\n").filter((l) => /CONSOLE\(\d+\)|Uncaught/.test(l));
    const consoleErrors = consoleLines.filter((l) => /ERROR|Uncaught|Error/.test(l));
    if (consoleErrors.length > 0) failures.push(`console errors: ${consoleErrors.join(" | ")}`);

    // The visible plot (the selected robot's) holds one series per mode.
    const plots = [...dom.stdout.matchAll(/<svg class="plot"([^>]*)>([\s\S]*?)<\/svg>/g)];
    const visible = plots.filter((p) => !/display:\s*none/.test(p[1]));
    if (plots.length === 0) failures.push("no error plot in the page");
    if (visible.length !== 1) failures.push(`${visible.length} plots visible, expected 1`);
    for (const plot of visible) checkErrorPlot(plot, modes, failures);
    const tracks = checkTrajectories(dom.stdout, summary, failures);
    const maps = (dom.stdout.match(/<img [^>]*src="data:image\/png;base64,/g) || []).length;
    if (maps < modes.length) failures.push(`${maps} map images, expected at least ${modes.length}`);
    if (!/aria-label="ground truth"/.test(dom.stdout)) failures.push("no ground-truth map");
    if (!/<table id="summary">/.test(dom.stdout)) failures.push("no summary table");

    const screenshot = path.resolve(runDir, "report.png");
    fs.rmSync(screenshot, { force: true });
    const shot = chromium(binary, profile, [`--screenshot=${screenshot}`, "--window-size=1280,1700",
                                            "--hide-scrollbars"], url);
    if (shot.status !== 0 || !fs.existsSync(screenshot) || fs.statSync(screenshot).size < 10000) {
      failures.push(`no screenshot written (chromium exit ${shot.status})`);
    }
    if (failures.length === 0) {
      console.log(`${report}: OK: ${plots.length} robot plots, ${modes.length} log-axis series each ` +
                  `(${modes.join(", ")}), ${tracks} trajectory tracks, ${maps} maps, no console errors; ` +
                  `screenshot ${screenshot}`);
    }
  } finally {
    fs.rmSync(profile, { recursive: true, force: true });
  }
  for (const failure of failures) console.error(`${report}: FAIL: ${failure}`);
  return failures.length === 0 ? 0 : 1;
}

try {
  process.exit(main());
} catch (error) {
  console.error(`check_report: ${error.message}`);
  process.exit(1);
}
