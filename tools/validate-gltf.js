#!/usr/bin/env node
// Validates a .gltf or .glb file with the Khronos glTF validator and prints the
// issue counts as JSON; exits 1 when the file has errors or warnings.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) { console.error('usage: validate-gltf.js FILE'); process.exit(2); }
const data = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(data, {
  uri: path.basename(file),
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)), (err, d) => err ? reject(err) : resolve(new Uint8Array(d)));
  }),
}).then((report) => {
  const summary = {
    errors: report.issues.numErrors, warnings: report.issues.numWarnings,
    infos: report.issues.numInfos, hints: report.issues.numHints,
    messages: report.issues.messages.filter((m) => m.severity <= 1),
  };
  console.log(JSON.stringify(summary, null, 1));
  process.exit(summary.errors === 0 && summary.warnings === 0 ? 0 : 1);
}).catch((e) => { console.error(`validate-gltf: ${file}: ${e}`); process.exit(2); });
