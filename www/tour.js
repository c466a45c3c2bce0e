// @ts-check
// The guided tour ("Show me"): a few stops, each a scenario preset run to a chosen control step
// and paused, with what to look at outlined and said in an overlay card (Next / Back /
// "Explore from here", which leaves the tour and keeps the state; "Resume tour" returns).
//
// Honesty rule: a stop's text may state only what the scenario's measured texts in
// scenarios.js (title, watch, sentence) say; every number or measured claim it makes is listed
// in `claims`, and the tour test checks each one is a verbatim part of those texts. The rest of
// a stop's text says how to read the page, not what it shows.

/** @typedef {import('./form.js').Scenario} Scenario */
/**
 * A stop. `targets`: CSS selectors to outline; `keep`: what the text talks about besides them, for
 * the card to leave clear where it can; `view`: the inspector's state on arrival (`multiples`: the
 * side drawn side by side, or ''; `inspect`: the lens or the covariance view, or '').
 * @typedef {{ scenario: string, step: number, targets: string[], keep?: string[], view: { multiples: string, inspect?: import('./link.js').InspectView }, title: string, text: string, claims: string[] }} Stop
 */
/**
 * What the tour needs of the race:
 *  - scenarios: the scenario presets
 *  - reveal(el): shows the tab that holds `el`
 *  - at(sc): { same: the race runs `sc` with its start seed, steps: [a, b] control steps taken,
 *      stopped: both workers paused, inspected: both have the INSPECTION of their current step }
 *  - open(sc, step): rebuild the race as the scenario at its seed and run it to `step`
 *  - runTo(step): run the current race on to `step`
 *  - view({ multiples, inspect }): set the inspector (side by side or not, the lens or the
 *      covariance view or neither; the slider on the final batch)
 * @typedef {{ scenarios: Scenario[], reveal?: (el: Element) => void,
 *   at: (sc: Scenario) => { same: boolean, steps: number[], stopped: boolean, inspected: boolean },
 *   open: (sc: Scenario, step: number) => void, runTo: (step: number) => void, view: (v?: { multiples?: string, inspect?: import('./link.js').InspectView }) => void }} TourHooks
 */
/**
 * The tour's elements.
 * @typedef {{ button: HTMLButtonElement, card: HTMLElement, count: HTMLElement, title: HTMLElement, text: HTMLElement,
 *   status: HTMLElement, back: HTMLButtonElement, next: HTMLButtonElement, explore: HTMLButtonElement, rings: HTMLElement }} TourEls
 */

/** The stops. @type {Stop[]} */
export const STOPS = [
  {
    scenario: 'lesson-2d', step: 3, targets: ['.canvas-wrap', '#scrub'], view: { multiples: '', inspect: '' },
    title: 'A whole plan as one dot',
    text: 'Here a plan is one hop, two numbers, so every sampled plan is a dot on the cost landscape of this step (bright: cheap; the bright band is the valley floor). '
      + 'A, MPPI 200: one cloud of 200 dots around “stay put”. B, μ-AIS 40×5: five batches of 40; between batches μ-AIS moves the centre of its cloud to the batch’s average weighted by exp(−cost/λ_ais), which its cheapest few samples dominate. The slider shows the last batch, ℓ = 4: drag AIS iteration down to ℓ = 0 and back to see the batches one by one. '
      + 'Over the measured seeds the whole trip costs 366.2 for MPPI against 289.7 for μ-AIS. Click the landscape to start both proposals somewhere else.',
    claims: ['MPPI 200', 'μ-AIS 40×5', 'the whole trip costs 366.2 for MPPI against 289.7 for μ-AIS', 'Click the landscape to start both proposals somewhere else'],
  },
  {
    scenario: 'lesson-2d', step: 3, targets: ['#lesson-lambda'], view: { multiples: '', inspect: '' },
    title: 'What λ does',
    text: 'The plan is the weighted average of a batch, with weights w ∝ exp(−S/λ): a small λ follows the cheapest sample, a large one averages bad samples in. '
      + 'The chart is measured, 1000 seeds a point, each side at every λ of the grid: MPPI depends on λ far more than the MPOPI methods. Both sides run here at λ = 1, where each is near its own best. '
      + 'Drag the λ slider: the step re-plans, and beside the chart each side’s ESS says how many samples share the weight. Measured with each method at its own best λ, μ-AIS 40×5 costs less than MPPI 400 at its best.',
    claims: ['MPPI depends on λ far more than the MPOPI methods', 'μ-AIS 40×5 costs less than MPPI 400 at its best'],
  },
  {
    scenario: 'cars4-750', step: 30, targets: ['.canvas-wrap'], view: { multiples: '' },
    title: 'Two clouds of sampled futures',
    text: 'Each thin line is one sampled future, coloured by weight rank (red low, green high); the bold line is the plan. '
      + 'A (orange): MPPI’s single cloud of 750 samples over 8 action channels; B (blue): CE 150×5, which draws 5 batches of 150 and refits the cloud between them.',
    claims: ['MPPI’s single cloud of 750 samples over 8 action channels', '150×5'],
  },
  {
    scenario: 'cars4-750', step: 40, targets: ['.batch-chart'], keep: ['.canvas-wrap'], view: { multiples: '', inspect: '' },
    title: 'The same, in 400 dimensions',
    text: 'The race plans 50 steps of 4 cars × 2 channels: 400 numbers, no longer one dot. The outlined chart, Cost per batch, draws this step’s sample costs batch by batch instead (above the better side’s best, log scale; a click enlarges it), '
      + 'and under each batch the share of its samples that met no penalty (no collision, no drift past 45°, no step off the track). Compare B’s ℓ = 0 with its ℓ = 4, and both with A’s one batch.',
    claims: [],
  },
  {
    scenario: 'cars4-750', step: 40, targets: ['.canvas-wrap', '#sel-inspect'], view: { multiples: '', inspect: 'lens' },
    title: 'Through the lens',
    text: 'Show → lens draws this paused step as in the 2-D lesson, on a plane of the 400-number plans. By default both methods plan from A’s state (B’s method on a copy: the race is untouched), on the plane from A’s plan to B’s plan, over one heatmap with one colour scale: the two clouds differ only by the method. '
      + 'Each batch is a cloud of dots (the sequences its proposal drew), each proposal an ellipse, each plan a star; the heatmap is the cost of the plane’s sequences rolled out from that state (negative: a net reward). Enlarge gives the panels the whole window; From chooses B’s state, or each side’s own.',
    claims: [],
  },
  {
    scenario: 'car1-starved', step: 40, targets: ['.canvas-wrap', '#sel-multiples'], view: { multiples: 'b' },
    title: 'The elites, batch by batch',
    text: 'All 3 batches of CMA-ES 50×3 in this step in one viewport, elites bold, proposal mean dashed: each batch is drawn from the proposal CMA-ES adapted to the previous batch’s best samples. Compare the faint lines of ℓ = 0 and ℓ = 2, and read each batch’s ±1σ band and how far its mean moved in the inspector below: a cloud need not narrow to move onto a better line. '
      + 'Over 10 seeds CMA-ES 50×3 drove 2 laps in 95.9 s on average, MPPI 150 in 101.0 s.',
    claims: ['CMA-ES 50×3', 'each batch is drawn from the proposal CMA-ES adapted to the previous batch’s best samples', '95.9', '101.0', 'MPPI 150'],
  },
  {
    scenario: 'car1-starved', step: 40, targets: ['#sample-card'], view: { multiples: '' },
    title: 'Ask the step yourself',
    text: 'Point at any thin line or a plan (or press ] and [) and the card under the slider splits that sample’s cost into its terms: speed bonus, distance from the centre line, drift and off-track penalties, with its weight, rank and whether CMA-ES kept it as an elite. '
      + '“What would B do from A’s state?” re-plans this very step with B’s method from A’s state and plan, on a copy: the two clouds then differ only by the method, and the race is untouched.',
    claims: [],
  },
  {
    scenario: 'cars4-750', step: 120, targets: ['[data-chart="speed"]'], view: { multiples: '' },
    title: 'Four cars: the Speed curve',
    text: 'Mean speed over each team’s 4 cars in this run so far. Over the 10 measured seeds CE kept all four of its cars on a clean, fast line (mean speed 12.5 against 8.0 m/s), and clean 2-lap finishes were 0/10 vs 10/10 (MPPI 750 vs CE 150×5) at the paper’s λ = 10. '
      + 'The same seeds at other λ (the scenario’s Measured sentence): 0/10 against 10/10 holds at λ = 1, 10, 1000, not at λ = 100, where MPPI 750 finishes 9/10 (its 2 laps slower: CE 150×5 faster, intervals apart).',
    claims: ['all four of its cars on a clean, fast line', 'mean speed 12.5 against 8.0 m/s', '0/10 vs 10/10', 'MPPI 750', 'CE 150×5', '0/10 against 10/10 holds at λ = 1, 10, 1000, not at λ = 100, where MPPI 750 finishes 9/10', 'CE 150×5 faster, intervals apart'],
  },
  {
    scenario: 'car1-1125', step: 30, targets: ['#claim', '#scenario-verdict'], keep: ['#summary'], view: { multiples: '' },
    title: 'Not always',
    text: 'With 1125 rollouts per step, MPPI 1125 and CE 375×3 drove 2 laps in 95.5 s and 95.5 s on average over 10 seeds: a near tie, CE 375×3 is ahead only on reward per step, and only slightly (the header and the tag say the same). At this generous budget adapting buys almost nothing.',
    claims: ['1125 rollouts per step', 'MPPI 1125', 'CE 375×3', '95.5', 'ahead only on reward per step, and only slightly', 'At this generous budget adapting buys almost nothing'],
  },
];

export class Tour {
  /** @param {TourEls} els @param {TourHooks} hooks */
  constructor(els, hooks) {
    this.els = els;
    this.hooks = hooks;
    this.index = 0;
    this.active = false;   // the card is shown
    this.started = false;  // a tour was started and not finished (Resume offered)
    this.arrived = false;
    /** performance.now() at arrival. */
    this.arrivedAt = 0;
    /** @type {HTMLElement[]} */
    this.rings = [];
    /** @type {ReturnType<typeof setInterval>|undefined} */
    this.timer = undefined;
    this.following = false; // a requestAnimationFrame loop keeps placing the rings
    els.button.onclick = () => (this.active ? null : this.started ? this.resume() : this.start());
    els.back.onclick = () => this.go(this.index - 1);
    els.next.onclick = () => (this.index + 1 < STOPS.length ? this.go(this.index + 1) : this.finish());
    els.explore.onclick = () => this.explore();
    window.addEventListener('resize', () => this.place());
    this.updateButton();
  }

  start() { this.started = true; this.go(0); }

  resume() { this.go(this.index); }

  /** @param {number} i */
  go(i) {
    if (i < 0 || i >= STOPS.length) return;
    this.index = i;
    this.active = true;
    this.started = true;
    this.arrived = false;
    const stop = STOPS[i];
    const sc = this.scenarioOf(stop);
    const now = this.hooks.at(sc);
    this.hooks.view({ multiples: '' });
    if (!now.same || Math.max(...now.steps) > stop.step) this.hooks.open(sc, stop.step);
    else if (Math.min(...now.steps) < stop.step) this.hooks.runTo(stop.step);
    this.render();
    clearInterval(this.timer);
    this.timer = setInterval(() => this.tick(), 100);
    this.tick();
    // The rings follow their targets every frame (the panels' text can move them after arrival).
    if (!this.following) {
      this.following = true;
      const follow = () => { if (!this.active) { this.following = false; return; } this.place(); requestAnimationFrame(follow); };
      requestAnimationFrame(follow);
    }
  }

  tick() {
    if (!this.active) return;
    const stop = STOPS[this.index];
    if (!this.arrived) {
      const now = this.hooks.at(this.scenarioOf(stop));
      if (now.same && now.steps.every((s) => s === stop.step) && now.stopped && now.inspected) {
        this.arrived = true;
        this.arrivedAt = performance.now();
        this.hooks.view(stop.view);
        this.render();
      }
    }
  }

  /** The scenario a stop runs. @param {Stop} stop */
  scenarioOf(stop) {
    const sc = this.hooks.scenarios.find((x) => x.id === stop.scenario);
    if (!sc) throw new Error(`the tour's stop '${stop.title}' names no scenario of the page (${stop.scenario})`);
    return sc;
  }

  /** Leaves the tour; the race, its step and the inspector stay as they are. */
  explore() {
    this.active = false;
    clearInterval(this.timer);
    this.els.card.hidden = true;
    this.clearRings();
    this.updateButton();
  }

  finish() {
    this.explore();
    this.started = false;
    this.index = 0;
    this.updateButton();
  }

  updateButton() {
    const b = this.els.button;
    b.textContent = this.active ? 'Tour on' : this.started ? `Resume tour (${this.index + 1}/${STOPS.length})` : 'Show me';
    b.disabled = this.active;
    b.title = this.started && !this.active ? 'Back to the tour stop you left' : `A guided tour in ${STOPS.length} stops: what to look at, and what was measured`;
  }

  render() {
    const stop = STOPS[this.index];
    const e = this.els;
    e.card.hidden = false;
    e.count.textContent = `${this.index + 1} / ${STOPS.length}`;
    e.title.textContent = stop.title;
    e.text.textContent = stop.text;
    e.status.textContent = this.arrived ? `Paused at control step ${stop.step}.` : `Running to control step ${stop.step}…`;
    e.back.disabled = this.index === 0;
    e.next.textContent = this.index + 1 < STOPS.length ? 'Next' : 'Finish';
    this.clearRings();
    if (this.arrived) {
      this.scrollToTargets(stop);
      for (const sel of stop.targets) {
        const ring = document.createElement('div');
        ring.className = 'tour-ring';
        ring.dataset.target = sel;
        e.rings.append(ring);
        this.rings.push(ring);
      }
    }
    this.updateButton();
    this.place();
  }

  /** Brings what the stop outlines into view (a phone stacks the panels below the race): all of
   *  it at the bottom of the screen, the room above it for the card, when it fits; else its top.
   *  @param {Stop} stop */
  scrollToTargets(stop) {
    const els = /** @type {Element[]} */ (stop.targets.map((sel) => document.querySelector(sel)).filter(Boolean));
    // A target in a tab not shown (the laptop's Numbers) is shown first.
    for (const el of els) if (!el.getClientRects().length && this.hooks.reveal) this.hooks.reveal(el);
    const rs = els.map((el) => el.getBoundingClientRect());
    if (!rs.length) return;
    const top = Math.min(...rs.map((r) => r.top)), bottom = Math.max(...rs.map((r) => r.bottom)), H = window.innerHeight;
    if (top >= 0 && bottom <= H) return;
    // Their bottom at the screen's bottom while they fit on it (the card then covers at most the
    // top of a tall target, e.g. the title strip over a phone's small multiples, never a control
    // below it); a union taller than the screen from its top.
    window.scrollBy(0, bottom - top <= H - 24 ? bottom - (H - 12) : top - 12);
  }

  clearRings() { for (const r of this.rings) r.remove(); this.rings = []; }

  /** Outlines the targets and puts the card in the first place of the window that covers none;
   *  where every place covers one (a phone, whose race fills the screen), in the one that covers
   *  the least of them, each target counted by the share of it covered (so a small control, like
   *  the Side by side menu, stays clear and the card sits on a corner of the large canvas instead). */
  place() {
    if (!this.active) return;
    // For a moment after arriving, panels still filling in (the inspector's texts) can push the
    // targets off a phone's screen: bring them back into view.
    if (this.arrived && performance.now() - this.arrivedAt < 1500) this.scrollToTargets(STOPS[this.index]);
    /** @type {DOMRect[]} */
    const rects = [];
    for (const ring of this.rings) {
      const el = ring.dataset.target ? document.querySelector(ring.dataset.target) : null;
      const r = el ? el.getBoundingClientRect() : null;
      ring.hidden = !r || r.width === 0;
      if (!r) continue;
      Object.assign(ring.style, { left: `${r.left - 4}px`, top: `${r.top - 4}px`, width: `${r.width + 8}px`, height: `${r.height + 8}px` });
      rects.push(r);
    }
    const card = this.els.card, W = window.innerWidth, H = window.innerHeight, m = 12, gap = 10;
    const hits = (/** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ w, /** @type {number} */ h) => rects.some((r) => x < r.right && x + w > r.left && y < r.bottom && y + h > r.top);
    const u = rects.length ? {
      left: Math.min(...rects.map((r) => r.left)), right: Math.max(...rects.map((r) => r.right)),
      top: Math.min(...rects.map((r) => r.top)), bottom: Math.max(...rects.map((r) => r.bottom)),
    } : null;
    const clampY = (/** @type {number} */ y, /** @type {number} */ h) => Math.max(m, Math.min(H - h - m, y));
    const clampX = (/** @type {number} */ x, /** @type {number} */ w) => Math.max(m, Math.min(W - w - m, x));
    // Candidates: beside the outlined area (left, right), below it, above it, then the corners.
    const full = Math.min(360, W - 2 * m);
    /** @type {[number, number|null, number][]} */
    const cands = [];
    if (u) {
      const wl = Math.min(360, u.left - gap - m - 4), wr = Math.min(360, W - u.right - gap - m - 4);
      if (wl >= 260) cands.push([u.left - gap - 4 - wl, u.top, wl]);
      if (wr >= 260) cands.push([u.right + gap + 4, u.top, wr]);
      cands.push([u.left, u.bottom + gap + 4, full], [u.left, null, full]);
    }
    cands.push([m, H, full], [W, H, full], [W, m + 60, full], [m, m + 60, full], [m, m, full]);
    // Beside, below and above each target on its own too (a tall union leaves no room around it).
    for (const r of rects) cands.push([r.left, r.bottom + gap + 4, full], [r.left, r.top - gap - 4, full]);
    /** The share of each target the card at (x, y, w, h) covers, summed. @param {number} x @param {number} y @param {number} w @param {number} h */
    const covered = (x, y, w, h) => rects.reduce((sum, r) => {
      const ix = Math.max(0, Math.min(x + w, r.right) - Math.max(x, r.left)), iy = Math.max(0, Math.min(y + h, r.bottom) - Math.max(y, r.top));
      return sum + (ix * iy) / Math.max(1, r.width * r.height);
    }, 0);
    // What the stop's text also talks about: kept clear where a place allows it.
    const keep = (STOPS[this.index].keep || []).map((sel) => document.querySelector(sel)).filter(Boolean).map((el) => /** @type {Element} */ (el).getBoundingClientRect());
    const spares = (/** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ w, /** @type {number} */ h) => keep.every((r) => x >= r.right || x + w <= r.left || y >= r.bottom || y + h <= r.top);
    /** @type {number[]|null} */
    let pick = null;
    let best = Infinity;
    for (const [x0, y0, w] of cands) {
      card.style.width = `${w}px`;
      const h = card.offsetHeight || 180;
      const y = y0 == null ? (u ? u.top : 0) - gap - 4 - h : y0;
      const x = clampX(x0, w), yy = clampY(y, h);
      if (!hits(x, yy, w, h) && spares(x, yy, w, h)) { pick = [x, yy, w]; break; }
      // Covering a kept area counts, less than covering a target.
      const c = covered(x, yy, w, h) + (spares(x, yy, w, h) ? 0 : 0.5);
      if (c < best) { best = c; pick = [x, yy, w]; }
    }
    if (!pick) pick = [m, clampY(H, card.offsetHeight || 180), full];
    Object.assign(card.style, { left: `${pick[0]}px`, top: `${pick[1]}px`, width: `${pick[2]}px` });
  }

  /** For the tests: where the tour is. */
  snapshot() {
    const stop = STOPS[this.index];
    return { active: this.active, started: this.started, index: this.index, count: STOPS.length, arrived: this.arrived, step: stop.step, scenario: stop.scenario, targets: this.rings.map((r) => r.dataset.target) };
  }
}
