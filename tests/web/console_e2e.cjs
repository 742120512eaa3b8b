// End-to-end test of the operator's console in Debian's chromium (playwright-core from npm).
// Usage: node console_e2e.cjs ITMNAV WORK_DIR NODE_MODULES [--mission DIR] [--world DIR]
// Builds a small world and mission in WORK_DIR unless given, serves them with `itmnav view`,
// and checks what the issue asks: every layer loaded (counted from the page), the colouring
// toggles, a clicked cell's cost terms equal the planner's own numbers, a goal picked on a
// world plans a global path and the mission's first leg arrives, bad requests get clear HTTP
// errors, nothing outside the folder is served, the screenshot is not blank, no console errors.
// Prints the page load time and the frame rate (headless chromium, SwiftShader).
'use strict';
const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const path = require('path');

const [itmnav, work, modules] = process.argv.slice(2, 5);
const flag = (name) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : null; };
const { chromium } = require(path.join(modules, 'playwright-core'));

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}

function serve(dir, args) {
  return new Promise((resolve, reject) => {
    const p = spawn(itmnav, args || ['view', dir, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    p.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/at (http:\/\/\S+\/)/);
      if (m) resolve({ proc: p, url: m[1] });
    });
    p.on('exit', (code) => reject(new Error(`itmnav view ${dir} exited with ${code}: ${out}`)));
    setTimeout(() => reject(new Error(`itmnav view ${dir}: no URL after 20 s`)), 20000);
  });
}

async function request(url, method = 'GET', body) {
  const res = await fetch(url, { method, body, headers: body ? { 'Content-Type': 'application/json' } : {} });
  let json = null;
  try { json = await res.json(); } catch { /* binary */ }
  return { status: res.status, json };
}

async function openPage(browser, url, errors) {
  const [vw, vh] = (process.env.CONSOLE_VIEWPORT || '1280x800').split('x').map(Number);
  const page = await browser.newPage({ viewport: { width: vw, height: vh } });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.itmnavConsole && window.itmnavConsole.state.loaded, null, { timeout: 120000 });
  return { page, loadMs: Date.now() - t0 };
}

async function missionChecks(browser, missionDir) {
  const legs = fs.readFileSync(path.join(missionDir, 'legs.jsonl'), 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const { proc, url } = await serve(missionDir);
  const errors = [];
  try {
    const { page, loadMs } = await openPage(browser, url, errors);
    console.log(`page load: ${loadMs} ms for ${legs.length} legs (${legs.filter((l) => l.itm_file).length} ITMs)`);
    const counts = await page.evaluate(() => window.itmnavConsole.layerCounts());
    console.log(`layers: ${JSON.stringify(counts)}`);
    const mfps = await page.evaluate(() => window.itmnavConsole.measureFps(2000));
    const mtri = await page.evaluate(() => window.itmnavConsole.triangles());
    const mmov = mtri > 500000 ? await page.evaluate(() => window.itmnavConsole.measureMovingFps(2000)) : null;
    console.log(`mission page: ${mtri} triangles shown, ${mfps.toFixed(1)} frames/s (continuous rendering, 1280x800)` +
      (mmov ? `; while the view moves ${mmov.fps.toFixed(1)} frames/s (${mmov.coarse_triangles} coarse triangles, half resolution)` : ''));
    const itms = legs.filter((l) => l.itm_file).length;
    check(counts.itms === itms, `ITM layer holds one mesh per leg with an ITM (${counts.itms} of ${itms})`);
    check(counts.scan_origins === legs.length, `a scan origin per leg (${counts.scan_origins})`);
    check(counts.local_plans === legs.filter((l) => l.local_path && l.local_path.length > 1).length, `a local plan per planned leg (${counts.local_plans})`);
    check(counts.splines >= 1 && counts.waypoints >= 1, 'splines and way-points shown');
    for (const name of ['terrain', 'dem', 'global_path', 'true_track', 'odometry_track'])
      check(counts[name] === 1, `layer ${name} loaded (${counts[name]})`);
    check(counts.start_goal === 2, 'start and goal markers');

    // Colouring: slope, then the planner's cost per metre; the face colours must change.
    const leg = legs.find((l) => l.plan_itm_file && l.plan_cells.length > 3);
    const file = leg.plan_itm_file, k = Math.floor(leg.plan_cells.length / 2), face = leg.plan_cells[k];
    const before = await page.evaluate(([f, c]) => window.itmnavConsole.colourOf(f, c), [file, face]);
    await page.selectOption('#colour', 'cost_per_m');
    await page.waitForFunction(() => window.itmnavConsole.state.colour === 'cost_per_m');
    await page.waitForTimeout(200);
    const after = await page.evaluate(([f, c]) => window.itmnavConsole.colourOf(f, c), [file, face]);
    check(JSON.stringify(before) !== JSON.stringify(after), `colouring toggled: face ${face} ${before.map((v) => v.toFixed(2))} -> ${after.map((v) => v.toFixed(2))}`);
    const legend = await page.evaluate(() => document.getElementById('legend').title);
    check(/cost/.test(legend), `legend names the attribute ('${legend}')`);

    // Click a cell of the local plan; its terms must be the planner's. Its ITM alone is shown:
    // the maps, registered, coincide where they overlap, and the click could hit another's cell.
    await page.evaluate((f) => window.itmnavConsole.soloItm(f), file);
    await page.evaluate(([f, c]) => window.itmnavConsole.focusCell(f, c, 0.3), [file, face]);
    await page.waitForTimeout(300);
    const at = await page.evaluate(([f, c]) => window.itmnavConsole.cellScreenPosition(f, c), [file, face]);
    await page.mouse.click(at.x, at.y);
    await page.waitForFunction(() => window.itmnavConsole.state.lastCell !== null, null, { timeout: 20000 });
    const shownId = Number(await page.textContent('#cellinfo td[data-key="cell id"]'));
    check(shownId === face, `click on plan cell ${face} shows cell ${shownId}`);
    const cell = await page.evaluate(() => window.itmnavConsole.state.lastCell);
    const on = cell.on_plans.find((p) => p.leg === leg.index && p.step === k);
    check(!!on, `the cell is reported on leg ${leg.index}'s plan, step ${k}`);
    if (on) {
      check(on.planner_edge_cost === leg.plan_edge_costs[k], `planner's edge cost from legs.jsonl: ${leg.plan_edge_costs[k]} = ${on.planner_edge_cost}`);
      check(on.terms.cost === leg.plan_edge_costs[k], `cost model's terms give the planner's cost bit for bit (${on.terms.cost})`);
      const t = on.terms;
      const product = t.distance_m * t.alpha * t.beta * t.gamma * t.area_term;
      check(Math.abs(product - t.cost) <= 1e-12 * Math.max(1, t.cost), `Eq. 1: d ${t.distance_m.toFixed(4)} * alpha ${t.alpha.toFixed(3)} * beta ${t.beta} * gamma ${t.gamma} * area ${t.area_term.toFixed(3)} = cost`);
      const planner = (await page.textContent('#onplans td.planner')).trim();
      check(planner === leg.plan_edge_costs[k].toFixed(6), `panel shows the planner's cost (${planner})`);
      const rows = await page.$$eval('#movesin tr', (r) => r.length - 1);
      check(rows === cell.moves_in.length && rows >= 1, `panel lists θ, φ, roughness, α, β, γ, area for ${rows} moves in`);
    }
    await page.evaluate(() => window.itmnavConsole.soloItm());  // every ITM shown again

    // The timeline: a leg shows its scan and, on demand, the triangles its filters removed.
    await page.evaluate(() => window.itmnavConsole.fitAll());
    await page.click('#legs button[data-leg="0"]');
    await page.waitForFunction(() => window.itmnavConsole.layerCounts().scan === 1, null, { timeout: 30000 });
    await page.check('input[data-layer="filtered"]');
    await page.waitForFunction(() => window.itmnavConsole.layerCounts().filtered === 1, null, { timeout: 60000 });
    const legView = await page.evaluate(() => ({
      itms: window.itmnavConsole.visibleItms(), filtered: window.itmnavConsole.filteredFaces(), status: document.getElementById('status').textContent }));
    check(legView.itms === 1, `selecting leg 0 shows its ITM only (${legView.itms} visible)`);
    check(legView.filtered > 100, `leg 0's filtered-out triangles shown: ${legView.status}`);
    await page.click('#legs button[data-leg="0"]');

    // Safety: nothing outside the folder, clear errors for bad requests.
    for (const bad of ['../etc/passwd', '/etc/passwd', 'a/../../x', '..%2f..%2fetc%2fpasswd'])
      check([403, 404].includes((await request(`${url}files/${bad}`)).status), `files/${bad} refused`);
    check((await request(`${url}api/mesh?file=${encodeURIComponent('/etc/passwd')}`)).status === 403, 'absolute mesh path refused (403)');
    check((await request(`${url}api/cell?file=${file}&face=999999999`)).status === 404, 'face out of range: 404');
    check((await request(`${url}api/cell?file=${file}&face=abc`)).status === 400, 'face not a number: 400');
    check((await request(`${url}api/plan`, 'POST', '{"to": [1, 1]}')).status === 409, 'goal on a mission folder (not a world): 409');

    const pixels = await page.evaluate(() => window.itmnavConsole.pixelStats());
    await page.evaluate(() => window.itmnavConsole.fitAll());
    await page.click('#orbit');
    await page.waitForTimeout(300);
    const shot = path.join(work, 'console_mission.png');
    await page.screenshot({ path: shot });
    // The saved file itself, decoded by the browser: its pixels must show the scene.
    const png = fs.readFileSync(shot).toString('base64');
    const overview = await page.evaluate((b64) => window.itmnavConsole.pixelStats(b64), png);
    check(overview.width === 1280 && overview.distinct > 200 && overview.not_background > 0.1,
      `screenshot ${shot} not blank: ${overview.distinct} colours, ${(100 * overview.not_background).toFixed(0)} % of its pixels neither background nor panel`);
    check(pixels.distinct > 20, `zoomed cell view not blank (${pixels.distinct} colours)`);
    const scale = await page.textContent('#scalelabel');
    check(/\d+ (m|cm)/.test(scale), `scale bar reads '${scale}'`);
    await page.close();
  } finally {
    proc.kill('SIGTERM');
  }
  check(errors.length === 0, `no console errors on the mission page${errors.length ? ': ' + errors.join(' | ') : ''}`);
}

async function worldChecks(browser, worldDir) {
  const { proc, url } = await serve(worldDir);
  const errors = [];
  try {
    const { page, loadMs } = await openPage(browser, url, errors);
    const triangles = await page.evaluate(() => window.itmnavConsole.triangles());
    const fps = await page.evaluate(() => window.itmnavConsole.measureFps(3000));
    const moving = await page.evaluate(() => window.itmnavConsole.measureMovingFps(3000));
    console.log(`world page: ${triangles} triangles shown, loaded in ${loadMs} ms, ${fps.toFixed(1)} frames/s (continuous rendering, 1280x800); ` +
      `while the view moves ${moving.fps.toFixed(1)} frames/s (${moving.coarse_triangles} coarse triangles, half resolution)`);
    check(moving.coarse_triangles > 0 && moving.coarse_triangles < triangles / 3, 'a coarse copy for moving views');
    check(triangles > 100000, `world mesh shown (${triangles} triangles)`);
    const counts = await page.evaluate(() => window.itmnavConsole.layerCounts());
    check(counts.world === 1 && counts.dem === 1, 'world mesh and global DEM loaded');

    // Bad requests before a mission runs.
    check((await request(`${url}api/missions`, 'POST', '{not json')).status === 400, 'malformed body: 400');
    check((await request(`${url}api/missions`, 'POST', '{"to": [500, 500]}')).status === 422, 'goal off the map: 422');
    check((await request(`${url}api/plan`, 'POST', '{"to": "east"}')).status === 400, 'goal not [x, y]: 400');

    // The operator picks a goal 9 m east of the default start, sees the global path, confirms.
    const folder = (await request(`${url}api/folder`)).json;
    const start = folder.world.default_start, goal = [start[0] + 9, start[1]];
    await page.click('#topdown');
    await page.waitForTimeout(300);
    await page.click('#pickgoal');
    const at = await page.evaluate(([x, y]) => window.itmnavConsole.worldScreenPosition(x, y), goal);
    await page.mouse.click(at.x, at.y);
    await page.waitForFunction(() => !document.getElementById('run').disabled, null, { timeout: 30000 });
    const gp = await page.evaluate(() => ({ n: window.itmnavConsole.layerCounts().global_path, goal: window.itmnavConsole.state.goal }));
    check(gp.n === 1, `global path shown to the picked goal (${gp.goal.map((v) => v.toFixed(1))})`);
    check(Math.hypot(gp.goal[0] - goal[0], gp.goal[1] - goal[1]) < 0.5, 'the click landed where aimed');
    await page.click('#run');
    // While it runs: a second mission is refused and the first goes on untouched.
    let status = (await request(`${url}api/status`)).json;
    for (let k = 0; k < 100 && !status.running && !status.mission; ++k) status = (await request(`${url}api/status`)).json;
    check(status.running, `the mission runs (${status.mission})`);
    const again = await request(`${url}api/missions`, 'POST', JSON.stringify({ to: goal }));
    check(again.status === 409, `second mission while one runs: ${again.status} (${again.json && again.json.error})`);
    const still = (await request(`${url}api/status`)).json;
    check(still.mission === status.mission, 'the running mission is untouched');
    await page.waitForFunction(() => window.itmnavConsole.layerCounts().itms >= 1, null, { timeout: 120000 });
    const first = await page.evaluate(() => ({ legs: window.itmnavConsole.state.legs.length, counts: window.itmnavConsole.layerCounts(), live: !window.itmnavConsole.state.mission.done }));
    check(first.legs >= 1 && first.counts.itms >= 1, `first leg arrived on the page (${first.legs} legs, ${first.counts.itms} ITMs)`);
    await page.waitForFunction(() => window.itmnavConsole.state.mission.done || window.itmnavConsole.state.polling === null, null, { timeout: 180000 });
    const done = (await request(`${url}api/status`)).json;
    check(!done.running && !done.error, `console mission finished (${done.mission}${done.error ? ': ' + done.error : ''})`);
    check(fs.existsSync(path.join(worldDir, done.mission, 'mission.json')), `${done.mission}/mission.json written`);
    await page.screenshot({ path: path.join(work, 'console_world.png') });
    await page.close();
  } finally {
    proc.kill('SIGTERM');
  }
  check(errors.length === 0, `no console errors on the world page${errors.length ? ': ' + errors.join(' | ') : ''}`);
}

// `itmnav mission ... --serve 0`: the page follows the mission while it runs.
async function serveChecks(browser, worldDir) {
  const out = path.join(work, 'served_mission');
  fs.rmSync(out, { recursive: true, force: true });
  // The world's length (16 legs, 5 s here; 18 m took 2 s, and a page opened in SwiftShader after a
  // fast machine had finished it): the page must open while the mission still runs.
  const { proc, url } = await serve(out, ['-q', 'mission', '--world', worldDir, '--from', '4,15', '--to', '56,15', '--out', out, '--serve', '0']);
  const errors = [];
  try {
    const { page } = await openPage(browser, url, errors);
    const early = await page.evaluate(() => ({ live: !window.itmnavConsole.state.mission.done, legs: window.itmnavConsole.state.legs.length }));
    await page.waitForFunction(() => window.itmnavConsole.state.mission.done || window.itmnavConsole.state.polling === null, null, { timeout: 300000 });
    const late = await page.evaluate(() => ({ legs: window.itmnavConsole.state.legs.length, counts: window.itmnavConsole.layerCounts() }));
    const legs = fs.readFileSync(path.join(out, 'legs.jsonl'), 'utf8').trim().split('\n').length;
    check(early.live, `mission --serve: the page opened while the mission ran (${early.legs} legs then)`);
    check(late.legs === legs && late.counts.itms === legs, `mission --serve: every leg arrived without a reload (${late.legs} of ${legs})`);
    check(late.counts.global_path === 1 && late.counts.true_track === 1, 'mission --serve: the final summary replaced the live tracks');
    await page.close();
  } finally {
    proc.kill('SIGTERM');
  }
  check(errors.length === 0, `no console errors on the live page${errors.length ? ': ' + errors.join(' | ') : ''}`);
}

// A folder of missions (an experiment's --missions-dir, a world's missions/): listed, the first shown.
async function folderChecks(browser, dir) {
  const { proc, url } = await serve(dir);
  const errors = [];
  try {
    const folder = (await request(`${url}api/folder`)).json;
    const { page } = await openPage(browser, url, errors);
    const options = await page.$$eval('#missions option', (o) => o.map((x) => x.value));
    check(folder.kind === 'folder' && options.length === folder.missions.length && options.length >= 1,
      `folder of missions: ${options.length} listed (${options.join(', ')})`);
    const counts = await page.evaluate(() => window.itmnavConsole.layerCounts());
    check(counts.itms >= 1, `the first mission shown (${counts.itms} ITMs)`);
    await page.close();
  } finally {
    proc.kill('SIGTERM');
  }
  check(errors.length === 0, `no console errors on the folder page${errors.length ? ': ' + errors.join(' | ') : ''}`);
}

(async () => {
  fs.mkdirSync(work, { recursive: true });
  let world = flag('--world'), mission = flag('--mission');
  if (!world) {
    world = path.join(work, 'world');
    fs.rmSync(world, { recursive: true, force: true });
    execFileSync(itmnav, ['-q', 'terrain', '--seed', '3', '--out', world], { stdio: 'inherit' });
  }
  if (!mission) {
    mission = path.join(work, 'mission');
    fs.rmSync(mission, { recursive: true, force: true });
    execFileSync(itmnav, ['-q', 'mission', '--world', world, '--from', '4,15', '--to', '16,15', '--out', mission], { stdio: 'inherit' });
  }
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  try {
    await missionChecks(browser, mission);
    if (!process.argv.includes('--no-world')) await worldChecks(browser, world);
    if (!process.argv.includes('--no-serve')) await serveChecks(browser, world);
    await folderChecks(browser, path.dirname(mission));
  } finally {
    await browser.close();
  }
  console.log(failures ? `${failures} check(s) failed` : 'all console checks passed');
  process.exit(failures ? 1 : 0);
})().catch((e) => { console.error(e); process.exit(1); });
