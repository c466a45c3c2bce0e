// @ts-check
// Number and text formatting shared by the page's panels, charts and canvases (no DOM).

/** A number in few characters: k and M above 10⁴ and 10⁶, no decimals from 100 on, else
 *  `digits` decimals; '—' for a missing or non-finite value. @param {number|null|undefined} v */
export function fmt(v, digits = 1) {
  if (v == null || !Number.isFinite(v)) return '—';
  const a = Math.abs(v);
  if (a >= 1e6) return (v / 1e6).toFixed(2) + 'M';
  if (a >= 1e4) return (v / 1e3).toFixed(1) + 'k';
  if (a >= 100) return v.toFixed(0);
  return v.toFixed(digits);
}

/** `text` cut to `max` characters (with an ellipsis and the full length). @param {unknown} text @param {number} max */
export function cut(text, max) {
  const s = String(text);
  return s.length <= max ? s : `${s.slice(0, max)}… (${s.length} characters)`;
}

/** The core's `message` whole, except that a quoted value in it longer than `max` characters is
 *  cut as the core cuts a bad disturb entry (the core echoes other values whole, so a
 *  5000-character value would otherwise fill the banner). @param {string} message */
export function echoCut(message, max = 60) {
  return String(message).replace(new RegExp(`"([^"]{${max + 1},})"`, 'g'), (_, v) => `"${v.slice(0, max)}…"`);
}

/** `text` with its first letter capitalised. @param {string} text */
export function capitalise(text) { return text ? text[0].toUpperCase() + text.slice(1) : text; }

/** The core's lower-case phrase as a sentence: capitalised, with a full stop. @param {string} text */
export function sentence(text) {
  const s = capitalise(text.trim());
  return /[.!?]$/.test(s) || !s ? s : `${s}.`;
}

/** An exception's message (the core throws Errors; anything else is shown as it is). @param {unknown} e */
export function errorText(e) {
  return e && typeof e === 'object' && 'message' in e && e.message ? String(e.message) : String(e);
}
