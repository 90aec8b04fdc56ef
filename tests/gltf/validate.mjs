// The Khronos glTF validator on guidesim exports (docs/export.md, "What the tests check"):
//   node tests/gltf/validate.mjs FILE.glb|FILE.gltf [FILE ...]
// Prints each file's report summary (numbers of errors, warnings, infos, hints) and every
// message; exits 1 when any file has an error OR a warning (infos and hints are printed, not
// counted: 0 errors and 0 warnings is the bar), 2 on a usage error or an unreadable file.
// The validator is the npm package gltf-validator pinned in tests/gltf/package.json
// (scripts/install-deps.sh installs it into tests/gltf/node_modules).
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require(path.join(path.dirname(fileURLToPath(import.meta.url)),
                                'node_modules', 'gltf-validator'));
} catch (e) {
  console.error(`validate.mjs: error: the npm package gltf-validator is not installed in ` +
                `tests/gltf/node_modules (run scripts/install-deps.sh): ${e.message}`);
  process.exit(2);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb|FILE.gltf [FILE ...]');
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate.mjs: error: cannot read '${file}': ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // all of them
    // An export is one self-contained file: any external resource is a failure.
    externalResourceFunction: (uri) =>
      Promise.reject(new Error(`external resource '${uri}' (exports are self-contained)`)),
  });
  const issues = report.issues;
  const info = report.info || {};
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints ` +
              `(${info.version ? 'glTF ' + info.version : '?'}, ${info.drawCallCount ?? '?'} ` +
              `draw calls, ${info.animationCount ?? '?'} animations, ` +
              `${info.totalVertexCount ?? '?'} vertices, ` +
              `extensions: ${(info.extensionsUsed || []).join(', ') || 'none'})`);
  for (const m of issues.messages) {
    console.log(`  ${severities[m.severity] || m.severity}: ${m.code}: ${m.message}` +
                (m.pointer ? ` at ${m.pointer}` : '') +
                (m.offset !== undefined ? ` at byte ${m.offset}` : ''));
  }
  if (issues.numErrors > 0 || issues.numWarnings > 0) failed = true;
}
process.exit(failed ? 1 : 0);
