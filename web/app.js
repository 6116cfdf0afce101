// app.js: the taut viewer: draws the map on a canvas, asks /api/paths, shows the paths by rank.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('map');
  const ctx = canvas.getContext('2d');

  const state = {
    map: null,          // /api/map: {file, width, height, graph, limits, rows}
    blocked: null,      // Uint8Array, row-major, 1 = blocked
    mapImage: null,     // one pixel per cell, drawn scaled without smoothing: crisp at any zoom
    view: { scale: 1, ox: 0, oy: 0 },  // screen = o + cell * scale, in CSS pixels
    start: null,
    goal: null,
    next: 'start',
    answer: null,       // parsed answer of the last query
    answerText: '',     // its exact text, for the JSON download
    query: '',          // its query string, for the SVG download
    hover: -1,          // rank of the highlighted path
    graph: null,        // /api/graph
    graphPath: null,    // Path2D of its segments, in cell units
    showGraph: false,
    showTrajectories: false,  // ask for smooth=1 and draw each path's trajectory
    seq: 0,             // answers to older requests are dropped
    controller: null,   // AbortController of the request in flight
    ticker: 0,          // interval showing its elapsed time
    edits: 0,           // map edits answered by /api/update
    editing: false,     // an edit is being sent
  };

  // The colour of a rank, as the SVG writer draws it (src/io/svg.cpp, path_colour).
  function pathColour(rank) {
    if (rank === 0) return '#d62728';
    let hue = (200 + (rank - 1) * 137.508) % 360;
    if (hue > 340 || hue < 20) hue = (hue + 40) % 360;
    return `hsl(${Math.round(hue)},70%,${rank % 2 ? 38 : 48}%)`;
  }

  // ---- loading the map ----

  async function loadMap() {
    const res = await fetch('/api/map');
    if (!res.ok) throw new Error(`GET /api/map: HTTP ${res.status}`);
    const map = await res.json();
    state.map = map;
    const w = map.width, h = map.height;
    state.blocked = new Uint8Array(w * h);
    const image = new ImageData(w, h);
    for (let y = 0; y < h; ++y) {
      const row = map.rows[y];
      for (let x = 0; x < w; ++x) {
        const b = row.charCodeAt(x) !== 46;  // '.'
        state.blocked[y * w + x] = b ? 1 : 0;
        const i = 4 * (y * w + x);
        const v = b ? [52, 52, 56] : [250, 250, 246];
        image.data[i] = v[0]; image.data[i + 1] = v[1]; image.data[i + 2] = v[2];
        image.data[i + 3] = 255;
      }
    }
    const off = document.createElement('canvas');
    off.width = w; off.height = h;
    off.getContext('2d').putImageData(image, 0, 0);
    state.mapImage = off;

    const name = map.file.split('/').pop();
    $('map-name').textContent = name;
    document.title = `taut: ${name}`;
    showMapInfo();
    if (map.frame) {
      // A ROS map: start and goal are typed in metres by default, lengths shown in metres.
      const metres = document.createElement('option');
      metres.value = 'metres';
      metres.textContent = 'metres';
      $('ends-unit').append(metres);
      $('ends-unit').value = 'metres';
    }
    showEnds();
    const maxK = map.limits.max_k;
    $('k-number').max = maxK;
    $('k').max = Math.min(maxK, 100);
    fitView();
    draw();
  }

  function showMapInfo() {
    const map = state.map;
    $('map-info').textContent =
        `${map.width} × ${map.height} cells · tangent graph ${map.graph.nodes} nodes, ` +
        `${map.graph.edges} edges (${map.graph.ms.toFixed(1)} ms)` +
        (map.frame ? ` · ${map.frame.resolution} m per cell` : '');
  }

  // ---- editing the map: shift-click or shift-drag toggles cells (/api/update) ----

  // Sets a cell here (the server is told on release): the blocked array and its map pixel.
  function paintCell(c, blocked) {
    const i = c.y * state.map.width + c.x;
    if (state.blocked[i] === (blocked ? 1 : 0)) return false;
    state.blocked[i] = blocked ? 1 : 0;
    const g = state.mapImage.getContext('2d');
    g.fillStyle = blocked ? 'rgb(52,52,56)' : 'rgb(250,250,246)';
    g.fillRect(c.x, c.y, 1, 1);
    return true;
  }

  // The cells a drag passed from a to b (every cell the segment between their centres meets,
  // sampled at a quarter cell), painted.
  function paintLine(a, b, paint) {
    const n = Math.max(1, Math.ceil(4 * Math.hypot(b.x - a.x, b.y - a.y)));
    for (let i = 0; i <= n; ++i) {
      const c = { x: Math.round(a.x + (b.x - a.x) * i / n), y: Math.round(a.y + (b.y - a.y) * i / n) };
      if (!inMap(c)) continue;
      const key = c.y * state.map.width + c.x;
      if (paint.cells.has(key)) continue;
      if (paintCell(c, paint.value)) paint.cells.set(key, c);
    }
  }

  // Sends the painted cells (in requests of at most 400 cells: the request line's cap), then
  // shows the update time and re-runs the query on the new graph.
  async function sendEdit(paint) {
    const cells = [...paint.cells.values()];
    draw();
    if (cells.length === 0) return;
    state.editing = true;
    document.body.dataset.edit = 'sending';
    let total = 0, changed = 0, last = null;
    try {
      for (let i = 0; i < cells.length; i += 400) {
        const list = cells.slice(i, i + 400).map((c) => `${c.x},${c.y}`).join(';');
        const res = await fetch(`/api/update?${paint.value ? 'block' : 'free'}=${list}`);
        const body = await res.json();
        if (!res.ok) throw new Error(body.error || `HTTP ${res.status}`);
        total += body.update_ms;
        changed += body.changed;
        last = body;
      }
    } catch (err) {
      for (const c of cells) paintCell(c, !paint.value);  // as the server still has them
      state.editing = false;
      document.body.dataset.edit = 'error';
      showStatus(`The map edit was refused: ${err.message}`, true);
      draw();
      return;
    }
    state.editing = false;
    state.edits += 1;
    state.map.graph.nodes = last.nodes;
    state.map.graph.edges = last.edges;
    showMapInfo();
    $('edit-info').textContent =
        `${changed} ${changed === 1 ? 'cell' : 'cells'} ${paint.value ? 'blocked' : 'freed'}: ` +
        `graph updated in ${total.toFixed(2)} ms (version ${last.version})`;
    document.body.dataset.edit = 'done';
    state.graph = null;  // the tangent graph drawn is the old one
    state.graphPath = null;
    if (state.showGraph) toggleGraph();
    const endBlocked = [state.start, state.goal].find((c) => c && isBlocked(c));
    if (endBlocked) {
      ++state.seq;
      clearAnswer();
      showStatus(`Cell ${endBlocked.x},${endBlocked.y} is blocked now: pick another end.`, true);
    } else if (state.start && state.goal) {
      runQuery();
    }
    draw();
  }

  // ---- the view: pan, zoom, cells ----

  function resizeCanvas() {
    const dpr = window.devicePixelRatio || 1;
    const r = canvas.getBoundingClientRect();
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
  }

  function fitView() {
    const r = canvas.getBoundingClientRect();
    const w = state.map.width, h = state.map.height;
    const scale = Math.min((r.width - 24) / w, (r.height - 24) / h);
    state.view.scale = Math.max(scale, 0.05);
    state.view.ox = (r.width - w * state.view.scale) / 2;
    state.view.oy = (r.height - h * state.view.scale) / 2;
  }

  function toScreen(x, y) {
    const v = state.view;
    return [v.ox + x * v.scale, v.oy + y * v.scale];
  }

  function eventPoint(ev) {
    const r = canvas.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }

  function cellAt(px, py) {
    const v = state.view;
    return { x: Math.floor((px - v.ox) / v.scale), y: Math.floor((py - v.oy) / v.scale) };
  }

  // Map units (x right, y down) to world metres, as WorldFrame::to_world (ROS maps only).
  function toWorld(mx, my) {
    const f = state.map.frame;
    const [ox, oy, yaw] = f.origin;
    const lx = f.resolution * mx, ly = f.resolution * (state.map.height - my);
    return [ox + Math.cos(yaw) * lx - Math.sin(yaw) * ly, oy + Math.sin(yaw) * lx + Math.cos(yaw) * ly];
  }

  // World metres to the cell under the point, as WorldFrame::to_cell: floor in the world's
  // upward rows (a point on an edge belongs to the cell east / north of it), then flip.
  function toCell(wx, wy) {
    const f = state.map.frame;
    const [ox, oy, yaw] = f.origin;
    let gx = wx - ox, gy = wy - oy;
    if (yaw !== 0) {
      const c = Math.cos(yaw), s = Math.sin(yaw);
      [gx, gy] = [c * gx + s * gy, -s * gx + c * gy];
    }
    return { x: Math.floor(gx / f.resolution), y: state.map.height - 1 - Math.floor(gy / f.resolution) };
  }

  function metresText(c) {
    const [wx, wy] = toWorld(c.x + 0.5, c.y + 0.5);
    return `${+wx.toFixed(3)},${+wy.toFixed(3)}`;
  }

  function inMap(c) {
    return c.x >= 0 && c.y >= 0 && c.x < state.map.width && c.y < state.map.height;
  }

  function isBlocked(c) {
    return state.blocked[c.y * state.map.width + c.x] === 1;
  }

  // ---- drawing ----

  let kTimer = 0;  // a K change waits for the slider to rest before it queries
  let drawPending = false;
  function draw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      render();
    });
  }

  function render() {
    const dpr = window.devicePixelRatio || 1;
    const v = state.view;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#e9e9e4';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!state.map) return;
    const w = state.map.width, h = state.map.height;

    // Map and cell lines in a transform where one unit is one cell.
    ctx.setTransform(dpr * v.scale, 0, 0, dpr * v.scale, dpr * v.ox, dpr * v.oy);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(state.mapImage, 0, 0);
    ctx.lineWidth = 1 / v.scale;
    ctx.strokeStyle = '#9a9a94';
    ctx.strokeRect(0, 0, w, h);
    if (v.scale >= 10) {
      // Cell lines only where they are visible.
      const x0 = Math.max(0, Math.floor(-v.ox / v.scale));
      const y0 = Math.max(0, Math.floor(-v.oy / v.scale));
      const x1 = Math.min(w, Math.ceil((canvas.width / dpr - v.ox) / v.scale));
      const y1 = Math.min(h, Math.ceil((canvas.height / dpr - v.oy) / v.scale));
      ctx.beginPath();
      for (let x = x0; x <= x1; ++x) { ctx.moveTo(x, y0); ctx.lineTo(x, y1); }
      for (let y = y0; y <= y1; ++y) { ctx.moveTo(x0, y); ctx.lineTo(x1, y); }
      ctx.strokeStyle = 'rgba(120,120,110,0.25)';
      ctx.stroke();
    }
    if (state.showGraph && state.graphPath) {
      ctx.lineWidth = 0.8 / v.scale;
      ctx.strokeStyle = 'rgba(70,110,160,0.35)';
      ctx.stroke(state.graphPath);
    }

    // Paths in screen pixels, so lines keep their width at any zoom; rank 0 on top.
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    const paths = state.answer ? state.answer.paths : [];
    const hover = state.hover;
    for (let r = paths.length - 1; r >= 0; --r) {
      if (r === hover) continue;
      strokePath(paths[r], pathColour(r), r === 0 ? 4 : 2.2, hover >= 0 ? 0.3 : (r === 0 ? 1 : 0.85));
    }
    if (hover >= 0 && hover < paths.length) {
      strokePath(paths[hover], '#ffffff', (hover === 0 ? 4 : 2.2) + 5, 0.9);
      strokePath(paths[hover], pathColour(hover), (hover === 0 ? 4 : 2.2) + 2, 1);
    }
    // Trajectories: a dark line over each path's colour, the hovered one on top.
    if (state.showTrajectories) {
      for (let r = paths.length - 1; r >= 0; --r) {
        const t = paths[r].trajectory;
        if (!t || t.status !== 'ok' || (hover >= 0 && r !== hover)) continue;
        strokePoints(t.points, '#202020', r === hover ? 2.4 : 1.4, 0.9);
      }
    }
    if (state.start) drawStart(state.start);
    if (state.goal) drawGoal(state.goal);
  }

  function strokePath(path, colour, width, alpha) {
    strokePoints(path.waypoints, colour, width, alpha);
  }

  function strokePoints(pts, colour, width, alpha) {
    ctx.beginPath();
    for (let i = 0; i < pts.length; ++i) {
      const [sx, sy] = toScreen(pts[i][0], pts[i][1]);
      if (i === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
    }
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.stroke();
    ctx.globalAlpha = 1;
  }

  function markerRadius() {
    return Math.max(5, Math.min(9, state.view.scale * 0.45));
  }

  function drawStart(c) {
    const [x, y] = toScreen(c.x + 0.5, c.y + 0.5);
    ctx.beginPath();
    ctx.arc(x, y, markerRadius(), 0, 2 * Math.PI);
    ctx.fillStyle = '#2ca02c';
    ctx.fill();
    ctx.lineWidth = 2;
    ctx.strokeStyle = '#ffffff';
    ctx.stroke();
  }

  function drawGoal(c) {
    const [x, y] = toScreen(c.x + 0.5, c.y + 0.5);
    const r = markerRadius() * 1.3;
    ctx.beginPath();
    ctx.moveTo(x, y - r); ctx.lineTo(x + r, y); ctx.lineTo(x, y + r); ctx.lineTo(x - r, y);
    ctx.closePath();
    ctx.fillStyle = '#1f4fd6';
    ctx.fill();
    ctx.lineWidth = 2;
    ctx.strokeStyle = '#ffffff';
    ctx.stroke();
  }

  // ---- hovering: the path nearest the pointer within a few pixels ----

  function pathNear(px, py) {
    const paths = state.answer ? state.answer.paths : [];
    let best = -1, bestD = 7 * 7;
    for (let r = 0; r < paths.length; ++r) {
      const pts = paths[r].waypoints;
      for (let i = 0; i + 1 < pts.length; ++i) {
        const [ax, ay] = toScreen(pts[i][0], pts[i][1]);
        const [bx, by] = toScreen(pts[i + 1][0], pts[i + 1][1]);
        const dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
        const t = len2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / len2)) : 0;
        const ex = ax + t * dx - px, ey = ay + t * dy - py;
        const d = ex * ex + ey * ey;
        if (d < bestD) { bestD = d; best = r; }
      }
    }
    return best;
  }

  function setHover(rank, fromList) {
    if (rank === state.hover) return;
    state.hover = rank;
    for (const li of $('paths').children) li.classList.toggle('hover', Number(li.dataset.rank) === rank);
    if (rank >= 0 && !fromList) {
      const li = $('paths').children[rank];
      if (li) li.scrollIntoView({ block: 'nearest' });
    }
    draw();
  }

  // ---- pointer: drag pans, a click sets an end, the wheel zooms ----

  let drag = null;
  let paint = null;  // a shift-drag: {value: block or free, cells: Map, last: cell}
  canvas.addEventListener('pointerdown', (ev) => {
    if (ev.button !== 0) return;
    const [px, py] = eventPoint(ev);
    if (ev.shiftKey && state.map && !state.editing) {
      const c = cellAt(px, py);
      if (!inMap(c)) return;
      paint = { value: !isBlocked(c), cells: new Map(), last: c, id: ev.pointerId };
      paintLine(c, c, paint);
      canvas.setPointerCapture(ev.pointerId);
      draw();
      return;
    }
    drag = { px, py, ox: state.view.ox, oy: state.view.oy, moved: false, id: ev.pointerId };
    canvas.setPointerCapture(ev.pointerId);
  });
  canvas.addEventListener('pointermove', (ev) => {
    const [px, py] = eventPoint(ev);
    if (paint) {
      const c = cellAt(px, py);
      paintLine(paint.last, c, paint);
      paint.last = c;
      draw();
      return;
    }
    if (drag) {
      if (!drag.moved && Math.hypot(px - drag.px, py - drag.py) > 4) {
        drag.moved = true;
        canvas.classList.add('panning');
      }
      if (drag.moved) {
        state.view.ox = drag.ox + px - drag.px;
        state.view.oy = drag.oy + py - drag.py;
        draw();
      }
      return;
    }
    if (!state.map) return;
    const c = cellAt(px, py);
    let text = inMap(c) ? `cell ${c.x},${c.y}${isBlocked(c) ? ' (blocked)' : ''}` : '';
    if (text && state.map.frame) {
      const v = state.view;
      const [wx, wy] = toWorld((px - v.ox) / v.scale, (py - v.oy) / v.scale);
      text += ` · ${wx.toFixed(2)}, ${wy.toFixed(2)} m`;
    }
    $('cursor').textContent = text;
    setHover(pathNear(px, py), false);
  });
  canvas.addEventListener('pointerup', (ev) => {
    if (paint) {
      const p = paint;
      paint = null;
      sendEdit(p);
      return;
    }
    if (!drag) return;
    const wasClick = !drag.moved;
    drag = null;
    canvas.classList.remove('panning');
    if (wasClick && state.map) {
      const [px, py] = eventPoint(ev);
      pick(cellAt(px, py));
    }
  });
  canvas.addEventListener('pointercancel', () => {
    if (paint) {
      const p = paint;
      paint = null;
      sendEdit(p);
    }
    drag = null;
    canvas.classList.remove('panning');
  });
  canvas.addEventListener('pointerleave', () => {
    $('cursor').textContent = '';
    if (!drag) setHover(-1, false);
  });
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    if (!state.map) return;
    const [px, py] = eventPoint(ev);
    const v = state.view;
    const unit = ev.deltaMode === 1 ? 33 : ev.deltaMode === 2 ? 400 : 1;
    const factor = Math.exp(-ev.deltaY * unit * 0.0015);
    const scale = Math.max(0.02, Math.min(400, v.scale * factor));
    v.ox = px - (px - v.ox) * (scale / v.scale);
    v.oy = py - (py - v.oy) * (scale / v.scale);
    v.scale = scale;
    draw();
  }, { passive: false });
  canvas.addEventListener('dblclick', (ev) => ev.preventDefault());

  function pick(c) {
    if (!inMap(c)) return;
    if (isBlocked(c)) {
      showStatus(`Cell ${c.x},${c.y} is blocked: pick a free cell.`, true);
      return;
    }
    if (state.next === 'start') {
      state.start = c;
      state.goal = null;
      state.next = 'goal';
      if (state.controller) state.controller.abort();  // the old query's answer is not wanted
      state.controller = null;
      ++state.seq;
      stopProgress();
      clearAnswer();
      showStatus('Now click the goal.', false);
    } else {
      state.goal = c;
      state.next = 'start';
    }
    showEnds();
    draw();
    if (state.start && state.goal) runQuery();
  }

  function showEnds() {
    $('start-text').textContent = state.start ? `${state.start.x},${state.start.y}` : 'click the map';
    $('goal-text').textContent = state.goal ? `${state.goal.x},${state.goal.y}` :
        (state.start ? 'click the map' : '–');
    const frame = state.map && state.map.frame;
    $('start-world').textContent = frame && state.start ? `(${metresText(state.start).replace(',', ', ')} m)` : '';
    $('goal-world').textContent = frame && state.goal ? `(${metresText(state.goal).replace(',', ', ')} m)` : '';
    // The typed fields follow the ends set by clicks, in the chosen unit.
    const metres = $('ends-unit').value === 'metres';
    for (const [end, id] of [[state.start, 'start-input'], [state.goal, 'goal-input']]) {
      const input = $(id);
      input.classList.remove('bad');
      input.value = end ? (metres ? metresText(end) : `${end.x},${end.y}`) : '';
    }
    $('start-input').placeholder = $('goal-input').placeholder = metres ? 'x,y in metres' : 'x,y (column,row)';
  }

  // ---- typed ends: "x,y" cells, or metres for a ROS map ----

  // A typed end as a free cell of the map, or {error}.
  function parseEnd(text, what) {
    const metres = $('ends-unit').value === 'metres';
    const m = text.trim().match(/^\(?\s*([-+]?[\d.]+(?:e[-+]?\d+)?)\s*[,\s]\s*([-+]?[\d.]+(?:e[-+]?\d+)?)\s*\)?$/i);
    const x = m ? Number(m[1]) : NaN, y = m ? Number(m[2]) : NaN;
    if (!Number.isFinite(x) || !Number.isFinite(y)) {
      return { error: `${what}: expected x,y ${metres ? 'in metres' : 'as whole cells (column,row)'}, found '${text.trim()}'` };
    }
    let c;
    if (metres) {
      c = toCell(x, y);
    } else {
      if (!Number.isInteger(x) || !Number.isInteger(y)) {
        return { error: `${what}: cells are whole numbers (column,row), found '${text.trim()}'` };
      }
      c = { x, y };
    }
    const where = metres ? `${what} ${x},${y} m (cell ${c.x},${c.y})` : `${what} ${c.x},${c.y}`;
    if (!inMap(c)) return { error: `${where} is outside the ${state.map.width}×${state.map.height} map.` };
    if (isBlocked(c)) return { error: `${where} is a blocked cell: pick a free cell.` };
    return { cell: c };
  }

  function typedEnds(ev) {
    ev.preventDefault();
    if (!state.map) return;
    const s = parseEnd($('start-input').value, 'Start');
    const g = parseEnd($('goal-input').value, 'Goal');
    $('start-input').classList.toggle('bad', !!s.error);
    $('goal-input').classList.toggle('bad', !!g.error);
    if (s.error || g.error) {
      showStatus(s.error || g.error, true);
      return;
    }
    state.start = s.cell;
    state.goal = g.cell;
    state.next = 'start';
    showEnds();
    draw();
    runQuery();
  }
  $('ends-form').addEventListener('submit', typedEnds);
  $('ends-unit').addEventListener('change', showEnds);

  // ---- queries ----

  function currentK() {
    const n = Number($('k-number').value);
    const max = state.map ? state.map.limits.max_k : 1000;
    return Math.max(1, Math.min(max, Number.isFinite(n) ? Math.round(n) : 10));
  }

  function queryString() {
    const p = new URLSearchParams();
    p.set('start', `${state.start.x},${state.start.y}`);
    p.set('goal', `${state.goal.x},${state.goal.y}`);
    p.set('k', String(currentK()));
    p.set('search', $('search').value);
    const turn = $('max-turn').value.trim();
    if (turn !== '') p.set('max_turn', turn);
    const ratio = $('max-ratio').value.trim();
    if (ratio !== '') p.set('max_length_ratio', ratio);
    const small = $('min-obstacle').value.trim();
    if (small !== '' && small !== '0') p.set('min_obstacle', small);
    if (state.showTrajectories) {
      p.set('smooth', '1');
      p.set('clearance', $('clearance').value.trim() || '0');
      p.set('min_turn_radius', $('min-turn-radius').value.trim() || '0');
    }
    return p.toString();
  }

  // While a request runs: a spinner, "Searching… N ms" and the Cancel button. Aborting the
  // fetch closes its connection, and the server cancels a search whose client went away.
  function startProgress(t0) {
    stopProgress();
    $('spinner').hidden = false;
    $('cancel').disabled = false;
    const tick = () => showStatus(`Searching… ${Math.round(performance.now() - t0)} ms`, false);
    tick();
    state.ticker = setInterval(tick, 100);
  }

  function stopProgress() {
    clearInterval(state.ticker);
    state.ticker = 0;
    $('spinner').hidden = true;
    $('cancel').disabled = true;
  }

  function cancelQuery() {
    if (!state.controller) return;
    state.controller.abort();  // runQuery's fetch rejects with an AbortError and says so
  }

  async function runQuery() {
    clearTimeout(kTimer);  // this query reads the current K: a pending K change is served
    if (!state.start || !state.goal) return;
    if (state.controller) state.controller.abort();  // a newer query replaces it
    const seq = ++state.seq;
    const query = queryString();
    const controller = new AbortController();
    state.controller = controller;
    document.body.dataset.query = 'loading';
    const t0 = performance.now();
    startProgress(t0);
    let res, text;
    try {
      res = await fetch(`/api/paths?${query}`, { signal: controller.signal });
      text = await res.text();
    } catch (err) {
      if (seq !== state.seq) return;
      state.controller = null;
      stopProgress();
      if (err.name === 'AbortError') {
        document.body.dataset.query = 'cancelled';
        showStatus(`Cancelled after ${Math.round(performance.now() - t0)} ms.`, false);
        return;
      }
      document.body.dataset.query = 'error';
      showStatus(`The server did not answer (${err.message}).`, true);
      return;
    }
    if (seq !== state.seq) return;
    state.controller = null;
    stopProgress();
    const roundTrip = performance.now() - t0;
    let body;
    try {
      body = JSON.parse(text);
    } catch (err) {
      document.body.dataset.query = 'error';
      showStatus(`HTTP ${res.status}: the answer is not JSON.`, true);
      return;
    }
    if (!res.ok) {
      clearAnswer();
      document.body.dataset.query = 'error';
      showStatus(body.error || `HTTP ${res.status}`, true);
      return;
    }
    state.answer = body;
    state.answerText = text;
    state.query = query;
    state.hover = -1;
    showAnswer(roundTrip);
    document.body.dataset.query = 'done';
    draw();
  }

  function clearAnswer() {
    state.answer = null;
    state.answerText = '';
    state.hover = -1;
    $('paths').replaceChildren();
    $('timing').textContent = '';
    $('download-json').disabled = true;
    $('download-svg').disabled = true;
  }

  function showStatus(text, isError) {
    const s = $('status');
    s.textContent = text;
    s.classList.toggle('error', isError);
    s.classList.remove('muted');
  }

  const statusText = {
    k_reached: 'K paths found',
    exhausted: 'every class there is was found',
    time_limit: 'the time limit ran out: the paths found so far',
    memory_limit: 'the memory cap was hit: the paths found so far',
    cancelled: 'cancelled',
  };

  function showAnswer(roundTrip) {
    const a = state.answer;
    const n = a.paths.length;
    let text = `${n} ${n === 1 ? 'path' : 'paths'} (${a.search} search, k = ${a.k}): ` +
        (statusText[a.status] || a.status) + '.';
    if (!a.reachable) text = 'No path: the goal lies in another free region than the start.';
    showStatus(text, n === 0);
    const t = a.timing_ms;
    $('timing').textContent = t ?
        `connect ${t.connect.toFixed(2)} ms · search ${t.search.toFixed(2)} ms · ` +
        `server ${t.total.toFixed(2)} ms · round trip ${roundTrip.toFixed(1)} ms` : '';
    const list = $('paths');
    const items = a.paths.map((p, r) => {
      const li = document.createElement('li');
      li.dataset.rank = String(r);
      li.dataset.length = String(p.length);
      if (r === 0) li.classList.add('shortest');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = pathColour(r);
      const rank = document.createElement('span');
      rank.className = 'rank';
      rank.textContent = `#${r}`;
      const length = document.createElement('span');
      length.className = 'length';
      if (a.frame) {
        // A ROS map: metres, the length in cells in the tooltip.
        const m = p.length_world ?? p.length * a.frame.resolution;
        li.dataset.lengthWorld = String(m);
        length.textContent = `${m.toFixed(3)} m`;
        length.title = `${p.length.toFixed(3)} cells`;
      } else {
        length.textContent = p.length.toFixed(3);
      }
      const bends = document.createElement('span');
      bends.className = 'bends';
      const b = Math.max(0, p.waypoints.length - 2);
      bends.textContent = `${b} ${b === 1 ? 'bend' : 'bends'}`;
      li.append(swatch, rank, length, bends);
      if (p.trajectory) {
        // The trajectory's length (in metres on a ROS map), or why the class has none.
        const t = p.trajectory;
        const smooth = document.createElement('span');
        smooth.className = 'trajectory';
        const m = a.frame ? a.frame.resolution : 1;
        smooth.textContent = t.status === 'ok' ?
            `~ ${(t.length * m).toFixed(3)}${a.frame ? ' m' : ''}` : `infeasible: ${t.reason}`;
        smooth.title = t.status === 'ok' ? `trajectory: ${t.points.length} samples, ${t.arcs} arcs` : t.detail;
        li.dataset.trajectory = t.status;
        li.append(smooth);
      }
      li.addEventListener('mouseenter', () => setHover(r, true));
      li.addEventListener('mouseleave', () => setHover(-1, true));
      return li;
    });
    list.replaceChildren(...items);
    $('download-json').disabled = false;
    $('download-svg').disabled = false;
  }

  // ---- the tangent graph ----

  async function toggleGraph() {
    state.showGraph = $('show-graph').checked;
    if (state.showGraph && !state.graph) {
      $('graph-note').textContent = '(loading…)';
      const res = await fetch('/api/graph');
      const g = await res.json();
      state.graph = g;
      const p = new Path2D();
      for (const [x0, y0, x1, y1] of g.segments) { p.moveTo(x0, y0); p.lineTo(x1, y1); }
      state.graphPath = p;
      $('graph-note').textContent = g.listed < g.edges ?
          `(${g.listed} of ${g.edges} edges, sampled)` : `(${g.edges} edges)`;
    }
    draw();
  }

  // ---- downloads ----

  function download(href, name) {
    const a = document.createElement('a');
    a.href = href;
    a.download = name;
    document.body.append(a);
    a.click();
    a.remove();
  }

  $('download-json').addEventListener('click', () => {
    if (!state.answerText) return;
    const url = URL.createObjectURL(new Blob([state.answerText], { type: 'application/json' }));
    download(url, 'taut-paths.json');
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  });
  $('download-svg').addEventListener('click', () => {
    if (state.query) download(`/api/paths.svg?${state.query}`, 'taut-paths.svg');
  });

  // ---- controls ----

  function kChanged(fromSlider) {
    if (fromSlider) $('k-number').value = $('k').value;
    else $('k').value = String(Math.min(Number($('k').max), currentK()));
    clearTimeout(kTimer);
    kTimer = setTimeout(runQuery, 150);
  }
  $('k').addEventListener('input', () => kChanged(true));
  $('k-number').addEventListener('change', () => kChanged(false));
  $('search').addEventListener('change', runQuery);
  $('max-turn').addEventListener('change', runQuery);
  $('max-ratio').addEventListener('change', runQuery);
  $('min-obstacle').addEventListener('change', runQuery);
  $('show-graph').addEventListener('change', toggleGraph);
  $('show-trajectories').addEventListener('change', () => {
    state.showTrajectories = $('show-trajectories').checked;
    $('trajectory-options').hidden = !state.showTrajectories;
    if (state.start && state.goal) runQuery(); else draw();
  });
  $('clearance').addEventListener('change', () => { if (state.showTrajectories) runQuery(); });
  $('min-turn-radius').addEventListener('change', () => { if (state.showTrajectories) runQuery(); });
  $('cancel').addEventListener('click', cancelQuery);
  window.addEventListener('keydown', (ev) => { if (ev.key === 'Escape') cancelQuery(); });
  window.addEventListener('resize', () => { resizeCanvas(); draw(); });

  // For tests and the console: where a cell's centre is on the page.
  window.tautViewer = {
    cellToClient(x, y) {
      const r = canvas.getBoundingClientRect();
      const [sx, sy] = toScreen(x + 0.5, y + 0.5);
      return { x: r.left + sx, y: r.top + sy };
    },
    state,
  };

  resizeCanvas();
  loadMap().catch((err) => {
    document.body.dataset.query = 'error';
    showStatus(`Could not load the map: ${err.message}`, true);
  });
})();
