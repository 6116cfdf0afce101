// viewer.test.mjs: end-to-end test of `taut serve` and its page in headless Chromium.
//
//   node viewer.test.mjs --taut BUILD/taut --map MAP --start X,Y --goal X,Y --k K
//                        [--screenshot FILE] [--ros-map MAP.yaml]
//
// Starts the server on a free port, opens the page, clicks the start and the goal, waits for the
// paths, checks the side list (K entries, non-decreasing lengths), hovering, the tangent-graph
// toggle and both downloads, and saves a screenshot; then types a start and a goal. With
// --ros-map it also serves a ROS map and types the ends in metres (lengths shown in metres), and
// checks the layout of a small window. Exit 0: passed, 1: failed, 77: skipped
// (only when Chromium is not installed).
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const SKIP = 77;
const CHROMIUM = process.env.TAUT_CHROMIUM || '/usr/bin/chromium';

function parseArgs(argv) {
  const args = { start: '59,72', goal: '109,214', k: 12, screenshot: '', 'ros-map': '' };
  for (let i = 0; i < argv.length; i += 2) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in args) && key !== 'taut' && key !== 'map') throw new Error(`unknown option ${argv[i]}`);
    args[key] = argv[i + 1];
  }
  if (!args.taut || !args.map) throw new Error('usage: --taut BIN --map MAP [--start X,Y --goal X,Y --k K --screenshot FILE]');
  args.k = Number(args.k);
  return args;
}

let failures = 0;
let passes = 0;
function check(ok, what) {
  if (ok) {
    passes += 1;
    console.log(`ok: ${what}`);
  } else {
    failures += 1;
    console.log(`FAILED: ${what}`);
  }
}

// Starts `taut serve MAP --port 0` and resolves with its URL once it prints it.
function startServer(taut, map) {
  return new Promise((resolve, reject) => {
    const child = spawn(taut, ['serve', map, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error(`taut serve printed no URL in 60 s: ${out}`)), 60000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve({ child, url: m[0] });
      }
    });
    child.stderr.on('data', (d) => process.stderr.write(`[taut serve] ${d}`));
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`taut serve exited with ${code} before serving: ${out}`));
    });
  });
}

// A ROS map: the ends typed in metres, the lengths in metres, and a small window's layout.
async function rosChecks(context, args, problems) {
  const server = await startServer(args.taut, args['ros-map']);
  const origin = server.url.replace(/\/$/, '');
  try {
    const page = await context.newPage();
    page.on('pageerror', (e) => problems.push(`page error (ROS map): ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error (ROS map): ${m.text()}`); });
    await page.goto(server.url);
    await page.waitForFunction(() => document.getElementById('map-info').textContent !== '', null, { timeout: 30000 });
    check(await page.inputValue('#ends-unit') === 'metres', 'a ROS map takes typed ends in metres');
    // (-1.65, 3.65) m lies in cell (3, 3) of tests/maps/ros/office.yaml, (1.55, 1.45) m in (35, 25).
    await page.fill('#start-input', '-1.65,3.65');
    await page.fill('#goal-input', '1.55, 1.45');
    await page.press('#goal-input', 'Enter');
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    const ends = [await page.textContent('#start-text'), await page.textContent('#goal-text')];
    check(ends[0] === '3,3' && ends[1] === '35,25', `ends typed in metres are cells 3,3 and 35,25 (${ends.join(' ')})`);
    check(/-1\.65, 3\.65 m/.test(await page.textContent('#start-world')), 'the start is also shown in metres');
    const rows = await page.$$eval('#paths li', (lis) => lis.map((li) => ({
      cells: Number(li.dataset.length), metres: Number(li.dataset.lengthWorld),
      text: li.querySelector('.length').textContent })));
    const query = await page.evaluate(() => window.tautViewer.state.query);
    const api = await (await fetch(`${origin}/api/paths?${query}`)).json();
    check(rows.length > 0 && rows.every((r, i) => / m$/.test(r.text) &&
          Math.abs(r.metres - api.paths[i].length * api.frame.resolution) < 1e-6 &&
          Math.abs(Number(r.text.replace(' m', '')) - r.metres) < 6e-4),
          `lengths are shown in metres: ${rows.slice(0, 3).map((r) => r.text).join(', ')}`);
    await page.selectOption('#ends-unit', 'cells');
    check(await page.inputValue('#start-input') === '3,3', 'switching to cells shows the typed start as a cell');
    await page.fill('#start-input', '0,0');
    await page.press('#start-input', 'Enter');
    check(/blocked cell/.test(await page.textContent('#status')), 'a typed blocked cell is refused');

    // A small window: the panel goes above the map, the whole width, and the map keeps room.
    await page.setViewportSize({ width: 480, height: 760 });
    // Until the layout has followed the new width (the panel then spans it).
    await page.waitForFunction(() => document.getElementById('panel').getBoundingClientRect().width >= 470,
                               null, { timeout: 5000 }).catch(() => {});
    const box = await page.evaluate(() => {
      const p = document.getElementById('panel').getBoundingClientRect();
      const c = document.getElementById('map').getBoundingClientRect();
      return { pw: p.width, pb: p.bottom, ct: c.top, ch: c.height, cw: c.width, sw: document.documentElement.scrollWidth };
    });
    check(box.pw >= 470 && box.ct >= box.pb - 1 && box.ch >= 250 && box.cw >= 470 && box.sw <= 480,
          `a 480 px wide window puts the panel above the map (${JSON.stringify(box)})`);
    await page.close();
  } finally {
    const exited = new Promise((resolve) => server.child.on('exit', (code) => resolve(code)));
    server.child.kill('SIGTERM');
    await exited;
  }
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (!existsSync(CHROMIUM)) {
    console.log(`SKIPPED: ${CHROMIUM} is not installed (scripts/setup.sh installs Debian's chromium)`);
    return SKIP;
  }
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch (err) {
    console.log('FAILED: playwright-core is missing: run `npm ci` in tests/e2e (scripts/setup.sh does)');
    return 1;
  }

  const server = await startServer(args.taut, args.map);
  const origin = server.url.replace(/\/$/, '');
  const profile = mkdtempSync(join(tmpdir(), 'taut-e2e-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM,
      headless: true,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
        '--disable-background-networking', '--disable-component-update', '--disable-sync'],
      viewport: { width: 1280, height: 820 },
      deviceScaleFactor: 1,
      acceptDownloads: true,
    });
    const page = context.pages()[0] || await context.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
    page.on('request', (r) => {
      if (!r.url().startsWith(origin) && !r.url().startsWith('blob:')) problems.push(`outside request: ${r.url()}`);
    });

    await page.goto(server.url);
    await page.waitForFunction(() => document.getElementById('map-info').textContent !== '', null, { timeout: 30000 });
    check(true, 'the page loaded the map');

    await page.fill('#k-number', String(args.k));
    await page.dispatchEvent('#k-number', 'change');
    const [sx, sy] = args.start.split(',').map(Number);
    const [gx, gy] = args.goal.split(',').map(Number);
    const at = (x, y) => page.evaluate(([x, y]) => window.tautViewer.cellToClient(x, y), [x, y]);
    const s = await at(sx, sy);
    await page.mouse.click(s.x, s.y);
    check((await page.textContent('#start-text')) === args.start, `a click set the start to ${args.start}`);
    const g = await at(gx, gy);
    await page.mouse.click(g.x, g.y);
    check((await page.textContent('#goal-text')) === args.goal, `a click set the goal to ${args.goal}`);

    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    const lengths = await page.$$eval('#paths li', (lis) => lis.map((li) => Number(li.dataset.length)));
    check(lengths.length === args.k, `the side list shows K = ${args.k} paths (found ${lengths.length})`);
    check(lengths.every((l, i) => i === 0 || lengths[i - 1] <= l), `lengths are non-decreasing: ${lengths.map((l) => l.toFixed(2)).join(' ')}`);
    const status = await page.textContent('#status');
    check(/K paths found/.test(status), `the status says so: "${status}"`);
    const timing = await page.textContent('#timing');
    check(/search [\d.]+ ms/.test(timing), `timings are shown: "${timing}"`);

    // The list matches the API's own answer.
    const query = await page.evaluate(() => window.tautViewer.state.query);
    const api = await (await fetch(`${origin}/api/paths?${query}`)).json();
    check(api.paths.length === lengths.length &&
          api.paths.every((p, i) => Math.abs(p.length - lengths[i]) < 1e-9), 'the list matches /api/paths');

    // Hovering a row highlights it; hovering the shortest path on the map highlights its row.
    await page.hover('#paths li[data-rank="2"]');
    check(await page.evaluate(() => window.tautViewer.state.hover) === 2, 'hovering row 2 highlights path 2');
    const w = api.paths[0].waypoints;
    const mx = (w[0][0] + w[1][0]) / 2, my = (w[0][1] + w[1][1]) / 2;
    const m = await page.evaluate(([x, y]) => window.tautViewer.cellToClient(x - 0.5, y - 0.5), [mx, my]);
    await page.mouse.move(m.x, m.y);
    await page.waitForFunction(() => window.tautViewer.state.hover === 0, null, { timeout: 5000 })
      .catch(() => {});
    const hovered = await page.evaluate(() => window.tautViewer.state.hover);
    const rowClass = await page.getAttribute('#paths li[data-rank="0"]', 'class');
    check(hovered === 0 && /hover/.test(rowClass), `hovering the shortest path highlights row 0 (hover ${hovered})`);
    await page.mouse.move(5, 5);

    // Downloads: the JSON is the answer's text, the SVG a drawing of it.
    const [jsonDl] = await Promise.all([page.waitForEvent('download'), page.click('#download-json')]);
    const jsonText = readFileSync(await jsonDl.path(), 'utf8');
    check(JSON.parse(jsonText).paths.length === args.k && jsonDl.suggestedFilename() === 'taut-paths.json', 'Download JSON saves the answer');
    const [svgDl] = await Promise.all([page.waitForEvent('download'), page.click('#download-svg')]);
    const svgText = readFileSync(await svgDl.path(), 'utf8');
    check(svgText.startsWith('<?xml') && svgText.includes('<svg') && svgDl.suggestedFilename() === 'taut-paths.svg', 'Download SVG saves a drawing');

    if (args.screenshot) {
      await page.mouse.move(5, 5);
      await page.evaluate(() => document.activeElement && document.activeElement.blur());
      // Two animation frames: the repaint after the blur and the mouse move is on screen.
      await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      await page.screenshot({ path: args.screenshot });
      console.log(`wrote ${args.screenshot}`);
    }

    // Typed ends: the start and goal typed as cells (here the other way round) run the query
    // as clicks do; a cell outside the map or a malformed entry is refused with a message.
    await page.fill('#start-input', args.goal);
    await page.fill('#goal-input', args.start);
    await page.press('#goal-input', 'Enter');
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    check((await page.textContent('#start-text')) === args.goal && (await page.textContent('#goal-text')) === args.start,
          `typed ends set the start to ${args.goal} and the goal to ${args.start}`);
    const typedQuery = await page.evaluate(() => window.tautViewer.state.query);
    check(new URLSearchParams(typedQuery).get('start') === args.goal, `the typed query asks for start=${args.goal}`);
    const typedApi = await (await fetch(`${origin}/api/paths?${typedQuery}`)).json();
    const typedLengths = await page.$$eval('#paths li', (lis) => lis.map((li) => Number(li.dataset.length)));
    check(typedLengths.length === args.k && typedApi.paths.every((p, i) => Math.abs(p.length - typedLengths[i]) < 1e-9),
          `the typed query's list matches /api/paths (${typedLengths.length} paths)`);
    const queriesBefore = await page.evaluate(() => window.tautViewer.state.seq);
    await page.fill('#start-input', '9999,5');
    await page.press('#start-input', 'Enter');
    const outside = await page.textContent('#status');
    check(/outside the \d+×\d+ map/.test(outside) && await page.getAttribute('#status', 'class') === 'error',
          `a typed cell outside the map is refused: "${outside}"`);
    await page.fill('#start-input', 'here');
    await page.press('#start-input', 'Enter');
    const malformed = await page.textContent('#status');
    check(/expected x,y/.test(malformed), `a malformed entry is refused: "${malformed}"`);
    check(await page.evaluate(() => window.tautViewer.state.seq) === queriesBefore, 'refused entries send no query');
    await page.fill('#start-input', args.start);
    await page.fill('#goal-input', args.goal);
    await page.click('#ends-go');
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    check((await page.textContent('#start-text')) === args.start, 'the Go button runs the typed query');

    // While a search runs: a spinner, the elapsed time and an enabled Cancel button, which
    // aborts the request (the server cancels a search whose client went away: test_server's
    // AnAbortedFetchCancelsItsSearch). The request is held by the test, so the search cannot
    // end before the checks.
    check(await page.isDisabled('#cancel'), 'Cancel is disabled while no search runs');
    let held = null;
    await page.route('**/api/paths?*', (route) => { held = route; });
    await page.selectOption('#search', 'paper');
    await page.waitForSelector('body[data-query="loading"]', { timeout: 10000 });
    await page.waitForFunction(() => /Searching… \d+ ms/.test(document.getElementById('status').textContent) &&
        Number(document.getElementById('status').textContent.match(/\d+/)[0]) >= 200, null, { timeout: 10000 });
    check(await page.isEnabled('#cancel'), `Cancel is enabled while searching: "${await page.textContent('#status')}"`);
    check(await page.isVisible('#spinner'), 'a spinner shows while searching');
    await page.click('#cancel');
    await page.waitForSelector('body[data-query="cancelled"]', { timeout: 10000 });
    const cancelled = await page.textContent('#status');
    check(/Cancelled after \d+ ms/.test(cancelled) && await page.isDisabled('#cancel') &&
          !(await page.isVisible('#spinner')), `Cancel aborts the request: "${cancelled}"`);
    check(held !== null, 'the request had reached the network layer');
    await page.unroute('**/api/paths?*');
    await page.selectOption('#search', 'best');
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    check(/K paths found/.test(await page.textContent('#status')), 'the next query is answered after a cancel');

    await page.check('#show-graph');
    await page.waitForFunction(() => /edges/.test(document.getElementById('graph-note').textContent), null, { timeout: 30000 });
    check(true, `the tangent graph toggle draws the graph ${await page.textContent('#graph-note')}`);
    await page.uncheck('#show-graph');

    // Trajectories: the toggle asks for smooth=1, each row says its trajectory, and the canvas
    // has the trajectory's dark line at a sample in its middle.
    await page.check('#show-trajectories');
    await page.fill('#clearance', '0.25');
    await page.fill('#min-turn-radius', '1');
    await page.dispatchEvent('#min-turn-radius', 'change');
    await page.waitForFunction(() => document.querySelector('#paths li[data-trajectory]') &&
        document.body.dataset.query === 'done', null, { timeout: 30000 });
    const smooth = await page.evaluate(() => {
      const a = window.tautViewer.state.answer;
      const ok = a.paths.filter((p) => p.trajectory && p.trajectory.status === 'ok');
      if (!ok.length) return { ok: 0 };
      const pts = ok[0].trajectory.points;
      const [x, y] = pts[Math.floor(pts.length / 2)];
      const c = window.tautViewer.cellToClient(x - 0.5, y - 0.5);
      const canvas = document.getElementById('map');
      const r = canvas.getBoundingClientRect();
      const dpr = window.devicePixelRatio || 1;
      const px = Math.round((c.x - r.left) * dpr), py = Math.round((c.y - r.top) * dpr);
      const d = canvas.getContext('2d').getImageData(px - 2, py - 2, 5, 5).data;
      let darkest = 765;
      for (let i = 0; i < d.length; i += 4) darkest = Math.min(darkest, Math.max(d[i], d[i + 1], d[i + 2]));
      return { ok: ok.length, rows: document.querySelectorAll('#paths li[data-trajectory]').length,
               paths: a.paths.length, darkest };
    });
    check(smooth.ok > 0 && smooth.rows === smooth.paths && smooth.darkest < 80,
          `the trajectory toggle draws the trajectories: ${JSON.stringify(smooth)}`);
    await page.uncheck('#show-trajectories');

    // Editing the map: a shift-click on the shortest path blocks the cell there, the graph is
    // updated at once (its time shown) and the paths are recomputed on it; a shift-drag blocks
    // the cells it passes and one from a blocked cell frees them again.
    const mapCell = async (c) => {
      const mapNow = await (await fetch(`${origin}/api/map`)).json();
      return mapNow.rows[c.y][c.x];
    };
    const before = await (await fetch(`${origin}/api/paths?${await page.evaluate(() => window.tautViewer.state.query)}`)).json();
    const wp = before.paths[0].waypoints;
    const on = { x: Math.floor(wp[0][0] + (wp[1][0] - wp[0][0]) / 3), y: Math.floor(wp[0][1] + (wp[1][1] - wp[0][1]) / 3) };
    const onPage = await at(on.x, on.y);
    const editsBefore = await page.evaluate(() => window.tautViewer.state.edits);
    await page.keyboard.down('Shift');
    await page.mouse.click(onPage.x, onPage.y);
    await page.keyboard.up('Shift');
    await page.waitForFunction((n) => window.tautViewer.state.edits === n + 1, editsBefore, { timeout: 30000 });
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    const editInfo = await page.textContent('#edit-info');
    check(/1 cell blocked: graph updated in [\d.]+ ms/.test(editInfo), `a shift-click blocks a cell and shows the update time: "${editInfo}"`);
    check(await mapCell(on) === '@', `the server's map has cell ${on.x},${on.y} blocked`);
    check((await page.textContent('#start-text')) === args.start, 'the ends are kept');
    const editedQuery = await page.evaluate(() => window.tautViewer.state.query);
    const edited = await (await fetch(`${origin}/api/paths?${editedQuery}`)).json();
    const editedLengths = await page.$$eval('#paths li', (lis) => lis.map((li) => Number(li.dataset.length)));
    check(edited.paths.length === editedLengths.length && edited.paths.every((p, i) => Math.abs(p.length - editedLengths[i]) < 1e-9) &&
          edited.graph.edges === (await (await fetch(`${origin}/api/map`)).json()).graph.edges,
          'the paths were recomputed on the updated graph (the list matches /api/paths)');
    check(edited.paths[0].length >= before.paths[0].length, `the shortest path is no shorter: ${edited.paths[0].length.toFixed(3)} >= ${before.paths[0].length.toFixed(3)}`);
    // A shift-drag over free cells next to the start blocks them; a drag from a blocked cell frees.
    const row = sy + 3;
    const freeRun = [];
    for (let x = 1; x < 250 && freeRun.length < 4; ++x) {
      if (await page.evaluate(([x, y]) => window.tautViewer.state.blocked[y * 256 + x] === 0, [x, row])) freeRun.push(x);
      else freeRun.length = 0;
    }
    const a = await at(freeRun[0], row), b = await at(freeRun[3], row);
    const dragOnce = async () => {
      const n = await page.evaluate(() => window.tautViewer.state.edits);
      await page.keyboard.down('Shift');
      await page.mouse.move(a.x, a.y);
      await page.mouse.down();
      await page.mouse.move(b.x, b.y, { steps: 8 });
      await page.mouse.up();
      await page.keyboard.up('Shift');
      await page.waitForFunction((n) => window.tautViewer.state.edits === n + 1, n, { timeout: 30000 });
      await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    };
    await dragOnce();
    const dragged = await Promise.all(freeRun.map((x) => mapCell({ x, y: row })));
    check(dragged.every((c) => c === '@') && /4 cells blocked/.test(await page.textContent('#edit-info')),
          `a shift-drag blocks the cells it passes: ${dragged.join('')}`);
    await dragOnce();
    const undone = await Promise.all(freeRun.map((x) => mapCell({ x, y: row })));
    check(undone.every((c) => c === '.') && /4 cells freed/.test(await page.textContent('#edit-info')),
          `a shift-drag from a blocked cell frees them: ${undone.join('')}`);
    await page.keyboard.down('Shift');
    await page.mouse.click(onPage.x, onPage.y);
    await page.keyboard.up('Shift');
    await page.waitForFunction((n) => window.tautViewer.state.edits === n + 4, editsBefore, { timeout: 30000 });
    await page.waitForSelector('body[data-query="done"]', { timeout: 30000 });
    const restored = await page.$$eval('#paths li', (lis) => lis.map((li) => Number(li.dataset.length)));
    check(restored.length === lengths.length && restored.every((l, i) => Math.abs(l - lengths[i]) < 1e-9),
          'freeing the cell again gives the first answer back');

    // A bad K is a 400 with a message.
    const bad = await fetch(`${origin}/api/paths?start=${args.start}&goal=${args.goal}&k=0`);
    check(bad.status === 400 && /k must be/.test((await bad.json()).error), 'k=0 is a 400 with a message');

    // The command's own errors: a busy port is exit 2, an unreadable map exit 3.
    const port = new URL(origin).port;
    const busy = spawnSync(args.taut, ['serve', args.map, '--port', port], { encoding: 'utf8', timeout: 60000 });
    check(busy.status === 2 && /cannot listen on 127\.0\.0\.1:\d+/.test(busy.stderr), `a busy port is exit 2: ${busy.stderr.trim()}`);
    const missing = spawnSync(args.taut, ['serve', 'no-such.map', '--port', '0'], { encoding: 'utf8', timeout: 60000 });
    check(missing.status === 3 && /no-such\.map/.test(missing.stderr), `a missing map is exit 3: ${missing.stderr.trim()}`);

    if (args['ros-map']) await rosChecks(context, args, problems);

    check(problems.length === 0, `no page errors or outside requests${problems.length ? ': ' + problems.join('; ') : ''}`);
  } finally {
    if (context) await context.close();
    rmSync(profile, { recursive: true, force: true });
    const exited = new Promise((resolve) => server.child.on('exit', (code) => resolve(code)));
    server.child.kill('SIGTERM');
    const code = await exited;
    check(code === 0, `taut serve stopped cleanly on SIGTERM (exit ${code})`);
  }
  console.log(`${passes} passed, ${failures} failed`);
  return failures ? 1 : 0;
}

const watchdog = setTimeout(() => {
  console.log('FAILED: the test took more than 150 s');
  process.exit(1);
}, 150000);
main().then((code) => {
  clearTimeout(watchdog);
  process.exit(code);
}, (err) => {
  clearTimeout(watchdog);
  console.log(`FAILED: ${err.stack || err}`);
  process.exit(1);
});
