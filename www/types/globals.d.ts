// The page's global: the test hook main.js installs (www/test-hook.js).
interface Window {
  mpopi: import('../test-hook.js').Hook;
}
