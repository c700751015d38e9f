#!/usr/bin/env node
// Validates .gltf or .glb files with the Khronos glTF validator.
//   validate-gltf.js FILE          prints the file's issue counts as JSON
//   validate-gltf.js FILE FILE...  prints a JSON array of them, each with its "file"
//                                  (one node start-up for many files: the soak test)
// Exits 1 when any file has errors or warnings, 2 when the validator fails to run.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const files = process.argv.slice(2);
if (files.length === 0) { console.error('usage: validate-gltf.js FILE [FILE...]'); process.exit(2); }

async function validate(file) {
  const data = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)), (err, d) => err ? reject(err) : resolve(new Uint8Array(d)));
    }),
  });
  return {
    errors: report.issues.numErrors, warnings: report.issues.numWarnings,
    infos: report.issues.numInfos, hints: report.issues.numHints,
    messages: report.issues.messages.filter((m) => m.severity <= 1),
  };
}

(async () => {
  const summaries = [];
  for (const file of files) {
    try {
      summaries.push(files.length === 1 ? await validate(file) : { file, ...(await validate(file)) });
    } catch (e) {
      console.error(`validate-gltf: ${file}: ${e}`);
      process.exit(2);
    }
  }
  console.log(JSON.stringify(files.length === 1 ? summaries[0] : summaries, null, 1));
  process.exit(summaries.every((s) => s.errors === 0 && s.warnings === 0) ? 0 : 1);
})();
