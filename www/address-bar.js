// @ts-check
// The address bar's URL, kept up to date from the live page: what Copy link copies and what
// opening it replays (the applied race, and the page parameters link.js's table says Copy link
// carries, each read from the live page state).
import { app, stepsShown } from './page-state.js';
import { linkOf, livePage } from './link.js';

/** The address bar's URL (what Copy link copies): the applied race, and every page parameter
 *  Copy link carries as the live page shows it (link.js's table: each one's `live`). */
export function updateUrl() {
  const page = livePage({
    scenario: app.scenario ? app.scenario.id : null, playing: app.playing, step: stepsShown(),
    inspect: app.inspect, lensFrom: app.lensFrom, lensAxes: app.lensAxes, cores: app.cores,
  });
  history.replaceState(null, '', `${location.pathname}?${linkOf(app.applied, page)}`);
}
