// Runs the Khronos glTF-Validator (npm gltf-validator) on one .glb/.gltf and prints its report
// as JSON on stdout. Usage: node validate.js VALIDATOR_DIR FILE
// (VALIDATOR_DIR: the folder holding node_modules/gltf-validator). Exit 0 when a report was made.
'use strict';
const fs = require('fs');
const path = require('path');
const [validatorDir, file] = process.argv.slice(2);
const validator = require(path.join(validatorDir, 'node_modules', 'gltf-validator'));
const bytes = new Uint8Array(fs.readFileSync(file));
validator
  .validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  })
  .then((report) => process.stdout.write(JSON.stringify(report, null, 1) + '\n'))
  .catch((error) => {
    process.stderr.write('gltf-validator: ' + error + '\n');
    process.exit(1);
  });
