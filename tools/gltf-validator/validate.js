// Validates one glTF / GLB file with the pinned Khronos glTF validator and
// prints its report as JSON on stdout. Exit 0 when the report has no error,
// 1 when it has some, 2 when the file cannot be read.
//   node tools/gltf-validator/validate.js FILE
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: validate.js FILE');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
validator
  .validateBytes(bytes, {
    uri: path.basename(file),
    // External resources are not followed: famcbench writes self-contained .glb files.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} refused`)),
  })
  .then((report) => {
    console.log(JSON.stringify(report, null, 2));
    process.exit(report.issues.numErrors === 0 ? 0 : 1);
  })
  .catch((e) => {
    console.error(`${file}: ${e}`);
    process.exit(2);
  });
