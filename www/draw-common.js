// @ts-check
// What every canvas of the page shares (the scene of render.js and mujoco-view.js, the charts,
// the experiment plot): the colours, the weight-rank palette, the fonts, fitted text, the rank
// ramp, a panel's label, and the types of the scene the page hands the renderers.

/** @typedef {import('./protocol.js').SideId} SideId */
/** @typedef {import('./protocol.js').ControllerInfo} ControllerInfo */
/** @typedef {import('./protocol.js').Iteration} Iteration */
/** @typedef {import('./core.js').WorldInfo} WorldInfo */
/** @typedef {import('./step-facts.js').Adaptation} Adaptation */

export const THEME = {
  bg: '#0d1117', panel: '#161b22', line: '#30363d', text: '#e6edf3', muted: '#8b949e',
  grass: '#0f1a14', asphalt: '#262c36', edge: '#9aa4b2', centre: '#3d4654',
  a: '#ff9f43', b: '#4ea8ff', bad: '#ff6b6b', good: '#56d364', busy: '#f2cc60',
};

// ColorBrewer RdYlGn (9 classes): index 0 = red (low weight) … 8 = green (high weight).
export const RDYLGN = ['#d73027', '#f46d43', '#fdae61', '#fee08b', '#ffffbf', '#d9ef8b', '#a6d96a', '#66bd63', '#1a9850'];

/** Palette index of a rank fraction (0 = best/highest weight … 1 = worst). @param {number} rank */
export function rankBucket(rank) {
  return Math.max(0, Math.min(RDYLGN.length - 1, Math.round((1 - rank) * (RDYLGN.length - 1))));
}

export const FONT = '"Inter", "Segoe UI", system-ui, -apple-system, "Helvetica Neue", Arial, sans-serif';
export const MONO = '"JetBrains Mono", "SFMono-Regular", Menlo, Consolas, "DejaVu Sans Mono", monospace';

/**
 * One side as the scene draws it: a race side, or the one-state comparison's twin.
 * @typedef {object} SceneSide
 * @property {string} id              the draw key: 'a', 'b', or the twin's `${twinOf}2`
 * @property {SideId|null} twinOf     the twin: the side whose paused state the other side's
 *   method re-planned from (drawn in the other side's colour); null for a race side
 * @property {string} color
 * @property {ControllerInfo} info
 * @property {WorldInfo} world
 * @property {Float32Array} state
 * @property {Float32Array} planned
 * @property {Float32Array} [bodies]
 * @property {Iteration|null} iteration
 * @property {boolean} inspecting     the iteration comes from a paused step's INSPECTION
 * @property {boolean} showSamples
 * @property {Float32Array|null} band       the ±1σ band (step-facts.js spread), track only
 * @property {Float32Array|null} prevMean   the previous batch's proposal mean, track only
 * @property {number|'plan'|null} pick      the picked sample (index among the kept) or the plan
 * @property {string} name
 * @property {string} detail
 * @property {string} hudLine
 * @property {boolean} busy
 * @property {string} iterLabel
 * @property {string|null} error
 * @property {boolean} snapCamera
 * @property {boolean} [faint]        small multiples: every panel draws its unselected samples alike
 * @property {{ x: number[], y: number[] }} [path]   the 2-D lesson: the point after every hop so far
 */

/**
 * Every AIS iteration of one side, drawn side by side (the paper's Fig. 1).
 * @typedef {{ side: SceneSide, iterations: Iteration[], shown: number, step: number,
 *   bands: (Float32Array|null)[]|null, changes: (Adaptation|null)[]|null }} Multiples
 */

/**
 * What the page hands the renderer each frame.
 * @typedef {object} Scene
 * @property {WorldInfo} world
 * @property {'track'|'closeup'} camera   the whole track, or one close-up per side
 * @property {SceneSide[]} sides
 * @property {number} fps
 * @property {string} footLine
 * @property {string|null} thinNote
 * @property {Multiples|null} multiples
 * @property {import('./link.js').InspectView} inspect   while paused: the lens or the covariance view instead of the world
 * @property {number|null} scrub       the AIS slider's batch while inspecting (null: the last)
 * @property {Record<SideId, import('./protocol.js').Lens|null>} lenses   each side's lens of the shown step (lens view, the lesson)
 * @property {SideId|null} [oneState]   the lens draws both methods from this side's state (one grid), or each from its own
 * @property {Record<SideId, import('./protocol.js').CovarianceImage[]|null>} covariance   each side's correlation images (covariance view)
 * @property {[number, number][]|null} [rocks]   the 2-D lesson's rocks as drawn (a dragged one where the pointer has it)
 */

/** Where a side's HUD lines were drawn (CSS px); `full`: not shortened; `room`: the widest live
 *  line would not be either; `labels`: the panel's label lines (name, batch line) not shortened;
 *  `text`: the line drawn (MuJoCo lanes).
 *  @typedef {{ x: number, y: number, w: number, h: number, full: boolean, room?: boolean, labels?: boolean, text?: string }} HudRect */

/**
 * A canvas the scene is drawn on (render.js's SceneRenderer).
 * @typedef {object} Surface
 * @property {CanvasRenderingContext2D} ctx
 * @property {number} w   CSS px
 * @property {number} h
 * @property {Record<string, HudRect>} hud
 * @property {() => void} setScreen
 */

/** `text`, shortened with an ellipsis to fit `maxWidth` px in the current font. @param {CanvasRenderingContext2D} ctx @param {string} text @param {number} maxWidth */
export function fitText(ctx, text, maxWidth) {
  if (ctx.measureText(text).width <= maxWidth) return text;
  let t = text;
  while (t.length > 3 && ctx.measureText(t + '…').width > maxWidth) t = t.slice(0, -1);
  return t + '…';
}

/** `text` made of phrases joined by " · ", fitted to `maxWidth` px by dropping whole phrases
 *  (the last but one first when `keepLast`, so a label keeps its figure; else the last), and only
 *  then shortened with an ellipsis. @param {CanvasRenderingContext2D} ctx @param {string} text
 *  @param {number} maxWidth @param {boolean} keepLast */
export function fitPhrases(ctx, text, maxWidth, keepLast) {
  const parts = text.split(' · ');
  while (parts.length > 1 && ctx.measureText(parts.join(' · ')).width > maxWidth) parts.splice(keepLast ? -2 : -1, 1);
  return fitText(ctx, parts.join(' · '), maxWidth);
}

/** `text` made of phrases joined by " · ", broken into lines of at most `maxWidth` px between
 *  phrases (a phrase wider than a line is shortened with an ellipsis), at most `maxLines` lines
 *  (phrases past the last line are dropped). @param {CanvasRenderingContext2D} ctx
 *  @param {string} text @param {number} maxWidth @param {number} maxLines @returns {string[]} */
export function wrapPhrases(ctx, text, maxWidth, maxLines) {
  /** @type {string[]} */
  const lines = [];
  let line = '';
  for (const p of text.split(' · ')) {
    const joined = line ? `${line} · ${p}` : p;
    if (!line || ctx.measureText(joined).width <= maxWidth) { line = joined; continue; }
    lines.push(fitText(ctx, line, maxWidth));
    line = p;
  }
  if (line) lines.push(fitText(ctx, line, maxWidth));
  return lines.slice(0, maxLines);
}

/** `text` broken between words into lines, line i at most `widths[i]` px wide (as many lines as
 *  widths; what is left past the last one is cut with an ellipsis).
 *  @param {CanvasRenderingContext2D} ctx @param {string} text @param {number[]} widths @returns {string[]} */
export function wrapWords(ctx, text, widths) {
  const lines = [''];
  for (const word of text.split(' ')) {
    const k = lines.length - 1;
    const next = lines[k] ? `${lines[k]} ${word}` : word;
    if (ctx.measureText(next).width <= widths[k] || !lines[k]) lines[k] = next;
    else if (lines.length < widths.length) lines.push(word);
    else { lines[k] = fitText(ctx, `${lines[k]} ${word}…`, widths[k]); break; }
  }
  return lines;
}

/** The strip under a lens or lesson map: `note` (phrases joined by " · ") wrapped to at most
 *  `maxLines` lines in 10 px type, and the strip's height with the weight-rank ramp under them.
 *  @param {CanvasRenderingContext2D} ctx @param {string} note @param {number} width @param {number} maxLines */
export function keyStrip(ctx, note, width, maxLines) {
  ctx.font = `10px ${FONT}`;
  const lines = wrapPhrases(ctx, note, width, maxLines);
  return { lines, height: 12 * lines.length + 20 };
}

/** Draws a key strip (keyStrip) at the bottom of the panel at (x0, y0, W, H): its lines, then
 *  the ramp. @param {CanvasRenderingContext2D} ctx @param {{ lines: string[], height: number }} strip
 *  @param {number} x0 @param {number} y0 @param {number} W @param {number} H */
export function drawKeyStrip(ctx, strip, x0, y0, W, H) {
  ctx.fillStyle = THEME.muted;
  ctx.font = `10px ${FONT}`;
  strip.lines.forEach((line, i) => ctx.fillText(line, x0 + 8, y0 + H - strip.height + 12 + 12 * i));
  drawRamp(ctx, x0 + 8, y0 + H - 14, Math.min(170, W - 16));
}

/** Sets the first of `sizes` (px, largest first) at which `text` fits `maxWidth`, else the last,
 *  and returns the text as it fits there (shortened only at the smallest size).
 *  @param {CanvasRenderingContext2D} ctx @param {string} text @param {number} maxWidth @param {string} weight @param {number[]} sizes */
export function fitSized(ctx, text, maxWidth, weight, sizes) {
  for (const px of sizes) {
    ctx.font = `${weight}${px}px ${FONT}`;
    if (ctx.measureText(text).width <= maxWidth) return text;
  }
  return fitText(ctx, text, maxWidth);
}

/** The weight-rank key: "weight rank: low ▮▮▮ high", `w` px wide at (x, y). @param {CanvasRenderingContext2D} ctx @param {number} x @param {number} y @param {number} w */
export function drawRamp(ctx, x, y, w) {
  const bw = Math.max(40, w - 118);
  ctx.font = `10px ${FONT}`;
  ctx.fillStyle = THEME.muted;
  ctx.fillText('weight rank: low', x, y + 8);
  const rx = x + ctx.measureText('weight rank: low').width + 6;
  RDYLGN.forEach((c, i) => { ctx.fillStyle = c; ctx.fillRect(rx + (i * bw) / RDYLGN.length, y, bw / RDYLGN.length + 0.5, 9); });
  ctx.fillStyle = THEME.muted;
  ctx.fillText('high', rx + bw + 5, y + 8);
}

/**
 * A panel's label (name, detail, iteration line) on top and its strip (HUD line, rank key, fps)
 * at the bottom; returns where the HUD line went.
 * @param {CanvasRenderingContext2D} ctx @param {SceneSide} side @param {number} x0 @param {number} y0
 * @param {number} w @param {number} h @param {Scene} scene @returns {HudRect}
 */
export function drawPanelLabel(ctx, side, x0, y0, w, h, scene) {
  ctx.fillStyle = 'rgba(13,17,23,0.82)';
  ctx.fillRect(x0, y0, w, 40);
  ctx.fillStyle = side.color;
  // A label that does not fit takes a size smaller or two before it is shortened.
  const name = `${side.name}  ${side.detail || ''}`, iter = side.iterLabel || '';
  const nameShown = fitSized(ctx, name, w - 20, '700 ', [13, 12, 11]);
  ctx.fillText(nameShown, x0 + 10, y0 + 17);
  ctx.fillStyle = THEME.text;
  // Too long at the smallest size: whole phrases go first (the last, a figure, stays).
  const sized = fitSized(ctx, iter, w - 20, '', [11, 10.5, 10]);
  const iterShown = sized === iter ? iter : fitPhrases(ctx, iter, w - 20, true);
  ctx.fillText(iterShown, x0 + 10, y0 + 33);
  // Bottom strip: timing and the colour key.
  ctx.fillStyle = 'rgba(13,17,23,0.82)';
  ctx.fillRect(x0, y0 + h - 44, w, 44);
  ctx.fillStyle = side.busy ? THEME.busy : THEME.text;
  ctx.font = `11px ${MONO}`;
  // Too long: whole phrases go from the end (a pool's "· N workers" first), then an ellipsis.
  const hudText = side.hudLine || '';
  const shown = fitPhrases(ctx, hudText, w - 20, false);
  ctx.fillText(shown, x0 + 10, y0 + h - 28);
  drawRamp(ctx, x0 + 10, y0 + h - 16, Math.min(150, w - 20));
  if (scene.fps != null && side.id === scene.sides[scene.sides.length - 1].id) {
    ctx.fillStyle = THEME.muted; ctx.textAlign = 'right';
    ctx.fillText(`${scene.fps.toFixed(0)} fps`, x0 + w - 10, y0 + h - 8);
    ctx.textAlign = 'left';
  }
  return { x: x0, y: y0, w, h, full: shown === hudText, labels: nameShown === name && iterShown === iter };
}

/** The boxes of `n` panels on `r`: side by side, or one above the other when the canvas is
 *  portrait (a phone), so each panel keeps a square's room. @param {Surface} r @param {number} n
 *  @returns {{ x0: number, y0: number, W: number, H: number }[]} */
export function panelBoxes(r, n) {
  const k = Math.max(1, n), gap = 8, stacked = k > 1 && r.h > 1.2 * r.w;
  const W = stacked ? r.w - 2 * gap : (r.w - gap * (k + 1)) / k;
  const H = stacked ? (r.h - gap * (k + 1)) / k : r.h - 2 * gap;
  return Array.from({ length: k }, (_, i) => (stacked ? { x0: gap, y0: gap + i * (H + gap), W, H } : { x0: gap + i * (W + gap), y0: gap, W, H }));
}

/**
 * One panel per side of `scene` (its compare twin left out), side by side on `r`: each filled,
 * titled with the side's name and detail, then handed to `draw` with its box.
 * @param {Surface} r @param {Scene} scene
 * @param {(side: SceneSide, x0: number, y0: number, W: number, H: number) => void} draw
 */
export function eachSidePanel(r, scene, draw) {
  const ctx = r.ctx;
  const list = scene.sides.filter((s) => !s.twinOf);
  const boxes = panelBoxes(r, list.length);
  list.forEach((side, i) => {
    const { x0, y0, W, H } = boxes[i];
    ctx.fillStyle = THEME.panel;
    ctx.fillRect(x0, y0, W, H);
    ctx.font = `700 13px ${FONT}`;
    ctx.fillStyle = side.color;
    ctx.fillText(fitText(ctx, `${side.name}  ${side.detail}`, W - 16), x0 + 8, y0 + 17);
    draw(side, x0, y0, W, H);
  });
}
