// @ts-check
// The banner above the race: a sticky note (a link's problems, a crash) or a transient one that
// fades after a few seconds (a push, a copied link); `info` styles it as news, not trouble.
import { $ } from './page-state.js';

let sticky = false;

/** Shows `text`; a transient note hides itself after 6 s unless a sticky one replaced it. */
export function showBanner(/** @type {string} */ text, transient = false, { info = false } = {}) {
  const b = $('#banner');
  $('#banner .banner-text').textContent = text;
  b.hidden = false;
  sticky = !transient;
  b.classList.toggle('info', info);
  if (transient) setTimeout(() => { if (!sticky) b.hidden = true; }, 6000);
}

/** Hides the banner (with `onlyTransient`, only a transient one). */
export function hideBanner(onlyTransient = false) {
  if (onlyTransient && sticky) return;
  $('#banner').hidden = true;
  sticky = false;
}
