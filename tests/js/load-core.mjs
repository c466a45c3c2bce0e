// @ts-check
// The node tests' core: the wasm module of www/pkg (as scripts/build-web.sh builds it), loaded
// once and installed as the page's modules expect (www/core.js).
import fs from 'node:fs';
import init, * as wasm from '../../www/pkg/mpopi.js';
import { installCore } from '../../www/core.js';

await init({ module_or_path: fs.readFileSync(new URL('../../www/pkg/mpopi_bg.wasm', import.meta.url)) });
installCore(wasm);

export { wasm };
